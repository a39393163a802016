name: room_sign_goal_lost
description: >-
  The room of room_sign_beside_mouth (the sign on the left corridor's wall points out along it,
  right_first would take the dead end first), with sign_goal_lost's limit cut to 1 s: PICO sees
  the sign and sets off towards its lane, but is not there in time (as when Safety's detours
  lose the lane). SignGoalLost takes it back to following the room's wall, and exploring still
  gets out — by the dead end first, or by the sign when it sees it again.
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
seeds: [0, 1, 2, 3, 4]
set:
  - robot.camera.enabled=true
  - drive_safe.transitions.SignGoalLost.conditions.sign_goal_lost.params.seconds=1.0
expect:
  states: [DriveSafe_RoomLook, DriveSafe_ToSign, DriveSafe_Room]
  exit_cell: [3, 0]
  no_contact: true
  time_limit_s: 150
