name: replay_room_after_long_corridor
description: >-
  PICO starts facing a corner that turns right into a corridor five cells long, which opens into
  the middle of a 3 × 3-cell room's near side; the room's far left corner opens into a corridor
  that leads right, out of the maze. Exploring follows the room's wall round (right first) to that
  corner. Replaying, PICO turns at the corner and, driving down the long corridor between its
  walls (Normal), sees the room's track ahead and crosses straight to the far corner from there
  (RoomInView, Normal -> ToMouth).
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
    o---o   o---o
        |   |
        o   o
        |   |
        o   o
        |   |
        o   o
        |   |
        o   o
        |   |
        o   o---o
        |     < |
        o---o---o
widths_m: [1.0]
# RoomInView looks 4 m (not 6): from the corner the room's far wall is within 6 m already
set: [drive_safe.transitions.RoomInView.conditions.room_in_view.params.look_m=4.0]
seeds: [0, 1, 2, 3, 4]
expect:
  states: [DriveSafe_Normal, DriveSafe_Room]
  exit_cell: [0, 4]
  no_contact: true
  time_limit_s: 150
  replay:
    states: [Turning, DriveSafe_Normal, DriveSafe_ToMouth]
    max_ratio: 1.1
