name: room_sign_lane_lost
description: >-
  The maze of room_sign_lane_mouth_missed, PICO starting in the room's bottom-left corner facing
  the corridor the sign points down, and sign_goal_lost's limit cut to 5 s: it reaches the sign's
  lane and turns at once, but SignLane (the mouth not recognised, as there) takes longer than that
  down the corridor. SignGoalLost gives PICO back to following the room's wall before the end wall
  is near, and it still gets out round the corner without touching a wall.
maze:
  wall_thickness_m: 0.1
  grid: |
    o---o---o---o
    |           |
    o   o   o   o
    | v         |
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
  - drive_safe.transitions.SignGoalLost.conditions.sign_goal_lost.params.seconds=5.0
expect:
  states: [DriveSafe_RoomLook, DriveSafe_ToSign, DriveSafe_SignTurn, DriveSafe_SignLane, DriveSafe_Room]
  exit_cell: [3, 1]
  no_contact: true
  time_limit_s: 120
