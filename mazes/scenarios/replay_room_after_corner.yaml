name: replay_room_after_corner
description: >-
  PICO starts in a corridor that turns right at a corner into a short corridor, which opens into
  the middle of a 3 × 3-cell room's side; the exit is in the room's far corner. The replay turns
  at the corner, and the room it comes to next is crossed straight to its mouth.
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
seeds: [0, 1, 2, 3, 4]
expect:
  states: [DriveSafe_Normal, DriveSafe_Room]
  exit_cell: [0, 4]
  no_contact: true
  time_limit_s: 120
  replay:
    states: [DriveSafe_ToMouth]
    max_ratio: 1.1
