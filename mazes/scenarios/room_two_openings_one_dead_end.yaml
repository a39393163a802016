name: room_two_openings_one_dead_end
description: >-
  PICO starts in a 2 × 3-cell room with two openings in its bottom wall: the right one leads into
  a corridor that ends after two cells, the left one to the exit. With the right-first strategy
  the dead end comes first; PICO turns back in it, returns through the room and gets out by the
  other opening without touching a wall. Replayed over the graph it mapped, PICO drives from the
  start straight across the room to the left opening (ToMouth) and out.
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
widths_m: [0.8, 1.0, 1.2]
choice: right
seeds: [0, 1, 2, 3, 4]
expect:
  exit_cell: [3, 0]
  no_contact: true
  time_limit_s: 150
  replay:
    states: [DriveSafe_Room, DriveSafe_ToMouth, DriveSafe_Normal]
    max_ratio: 1.2
