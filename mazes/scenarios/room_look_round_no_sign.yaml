name: room_look_round_no_sign
description: >-
  A corridor leads into a 2 × 3-cell room and another leaves it on the far side, in line; the
  camera is on and there is no sign. In the room PICO stops to look round for one (LookRound),
  sees none, follows the room's wall again (LookedRound) and leaves by the far corridor without
  touching a wall.
maze:
  wall_thickness_m: 0.1
  grid: |
    o   o   o   o
        |   |
        o   o
        |   |
    o---o   o---o
    |           |
    o   o   o   o
    |           |
    o---o   o---o
        |   |
        o   o
        | ^ |
        o---o
widths_m: [0.8, 1.0, 1.2]
seeds: [0, 1]
set:
  - robot.camera.enabled=true
expect:
  states: [DriveSafe_Normal, DriveSafe_Room, DriveSafe_RoomLook, DriveSafe_Room, DriveSafe_Normal]
  exit_cell: [0, 1]
  no_contact: true
  time_limit_s: 90
