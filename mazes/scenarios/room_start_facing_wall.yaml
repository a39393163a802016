name: room_start_facing_wall
description: >-
  PICO starts in a 2 × 3-cell room with no inner walls, facing the room's left wall half a cell
  away; it must find the room's only opening (bottom right), take the corridor behind it and get
  out of the maze without touching a wall. The room must not be taken for the outside.
maze:
  wall_thickness_m: 0.1
  grid: |
    o---o---o---o
    |           |
    o   o   o   o
    | <         |
    o---o---o   o
            |   |
            o   o
            |   |
            o   o
widths_m: [0.8, 1.0, 1.2]
seeds: [0, 1, 2, 3, 4]
expect:
  states: [DriveSafe_Room]
  exit_cell: [3, 2]
  no_contact: true
  time_limit_s: 120
