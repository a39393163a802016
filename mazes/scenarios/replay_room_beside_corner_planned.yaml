name: replay_room_beside_corner_planned
description: >-
  PICO starts a cell short of a corner that turns right straight into the middle of a 3 × 3-cell
  room's near side; the room's far left corner opens into a corridor that leads right, out of the
  maze. Exploring turns at the corner and follows the room's wall round (right first) to that
  corner. Replaying with RoomInView off, PICO turns at the corner and, still leaving it (Exit
  Crossing), is past the mouth exploring entered the room by: PlannedRoom crosses straight to
  the far corner (ExitCrossing -> ToMouth).
maze:
  wall_thickness_m: 0.1
  grid: |
    o---o---o---o---o---o
    |
    o   o---o---o---o---o
    |           |
    o   o   o   o
    |           |
    o   o   o   o
    |           |
    o---o   o---o---o
        |         < |
        o---o---o---o
widths_m: [1.0]
# RoomInView off: PlannedRoom crosses the room once PICO has turned into its mouth
set: [drive_safe.transitions.RoomInView.conditions.room_in_view.params.look_m=0]
seeds: [0, 1, 2, 3, 4]
expect:
  states: [DriveSafe_Normal, DriveSafe_Room]
  exit_cell: [0, 4]
  no_contact: true
  time_limit_s: 150
  replay:
    states: [Turning, DriveSafe_ExitCrossing, DriveSafe_ToMouth]
    max_ratio: 1.1
