name: room_sign_lane_mouth_missed
description: >-
  PICO starts in a 2 × 3-cell room; an arrow sign on the wall of the corridor leaving its
  bottom-left corner points down it. The corridor ends after two cells in a wall, its way on
  turning right to the exit. The corridor's wall pair is not recognised from the sign's lane
  (SignMouth's max_distance_m cut to 0.01 m, as when a mouth is missed): SignLane drives on down
  the corridor until its end wall is near, SignLaneBlocked gives PICO back to following the wall,
  and it gets out round the corner without touching a wall.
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
    |       |   |
    o---o   o---o
  signs:
    - {cell: [2, 0], wall: west, points: left}
widths_m: [0.8, 1.0, 1.2]
choice: right
seeds: [0, 1, 2, 3, 4]
set:
  - robot.camera.enabled=true
  - drive_safe.transitions.SignMouth.conditions.corridor_of_any_width.params.max_distance_m=0.01
expect:
  states: [DriveSafe_RoomLook, DriveSafe_ToSign, DriveSafe_SignTurn, DriveSafe_SignLane, DriveSafe_Room]
  exit_cell: [3, 1]
  no_contact: true
  time_limit_s: 120
