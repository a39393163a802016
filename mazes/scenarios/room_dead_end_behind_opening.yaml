name: room_dead_end_behind_opening
description: >-
  A corridor leads into a 2 × 3-cell room with two more openings: one on the right, right behind
  which is a one-cell dead end, and one at the top left to the exit. With the right-first
  strategy PICO looks into the dead end first, turns back into the room and gets out by the other
  opening without touching a wall.
maze:
  wall_thickness_m: 0.1
  grid: |
    o   o
    |   |
    o   o---o---o---o
    |               |
    o   o   o   o---o
    |           |
    o---o   o---o
        |   |
        o   o
        | ^ |
        o---o
widths_m: [0.8, 1.0, 1.2]
choice: right
seeds: [0, 1, 2, 3, 4]
expect:
  exit_cell: [0, 0]
  no_contact: true
  time_limit_s: 90
