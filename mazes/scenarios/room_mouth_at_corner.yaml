name: room_mouth_at_corner
description: >-
  PICO starts in a 3 × 2-cell room with two openings in its bottom wall: the right one leads into
  a corridor that ends after two cells, the left one into a bend (down one cell, west one, down
  to the exit). From the room the outside shows through the bend, but no straight lane leads to
  it: PICO follows the wall round the bend instead of steering into its corner, and gets out
  without touching a wall. Replayed over the graph it mapped, PICO crosses the room to the left
  opening (ToMouth) and out.
maze:
  wall_thickness_m: 0.1
  grid: |
    o---o---o---o---o
    |   |           |
    o   o   o   o   o
    |   |     ^     |
    o---o   o---o   o
    |       |   |   |
    o   o---o   o   o
    |   |       |   |
    o   o---o---o---o
widths_m: [0.8, 1.0, 1.2]
choice: right
seeds: [0, 1]
expect:
  exit_cell: [3, 0]
  no_contact: true
  time_limit_s: 150
  replay:
    states: [DriveSafe_Room, DriveSafe_ToMouth, DriveSafe_Normal]
    max_ratio: 1.2
