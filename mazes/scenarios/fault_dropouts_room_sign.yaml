name: fault_dropouts_room_sign
description: >-
  PICO starts in a 2 × 3-cell room with two openings in its bottom wall: the right one leads into
  a corridor that ends after two cells, the left one to the exit, and an arrow sign on the left
  corridor's wall points out along it. The strategy is right_first (the wall on the right would
  bring PICO to the dead end first); with the camera on, PICO looks round in the room, sees the
  sign, drives to its lane and leaves by the left opening without the dead end.
maze:
  wall_thickness_m: 0.1
  grid: |
    o---o---o---o
    |           |
    o   o   o   o
    |     ^     |
    o   o---o   o
    |   |   |   |
    o   o   o   o
    |   |   |   |
    o   o---o---o
  signs:
    - {cell: [2, 0], wall: west, points: left}
widths_m: [0.8, 1.0, 1.2]
choice: right
seeds: [0, 1]
set:
  - robot.camera.enabled=true
  - robot.faults.dropouts.probability=0.05
  - robot.noise.range_sigma_m=0.03
expect:
  states: [DriveSafe_Room, DriveSafe_RoomLook, DriveSafe_ToSign, DriveSafe_SignTurn, DriveSafe_SignLane,
           DriveSafe_Normal]
  exit_cell: [3, 0]
  no_contact: true
  time_limit_s: 120
