name: replay_room_after_corner_planned
description: >-
  replay_room_after_corner with RoomInView off (look_m 0): PlannedRoom crosses the room instead,
  from 0.2 m past the mouth exploring entered it by (Normal -> ToMouth).
maze:
  wall_thickness_m: 0.1
  grid: |
    o---o---o---o---o   o
    |   |   |           |
    o---o---o   o   o   o
    |                   |
    o   o---o   o   o   o
    |   |   |           |
    o   o---o---o---o---o
    | ^ |
    o---o
widths_m: [1.0]
set: [drive_safe.transitions.RoomInView.conditions.room_in_view.params.look_m=0]
seeds: [0, 1, 2, 3, 4]
expect:
  states: [DriveSafe_Normal, DriveSafe_Room]
  exit_cell: [0, 4]
  no_contact: true
  time_limit_s: 120
  replay:
    states: [DriveSafe_ToMouth]
    max_ratio: 1.1
