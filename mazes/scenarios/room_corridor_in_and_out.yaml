name: room_corridor_in_and_out
description: >-
  A corridor leads into a 2 × 3-cell room and another leaves it on the far side, in line; PICO
  drives in, crosses the room (a situation of its own, not the outside) and leaves by the far
  corridor without touching a wall.
maze:
  wall_thickness_m: 0.1
  grid: |
    o   o   o   o
        |   |
        o   o
        |   |
    o---o   o---o
    |           |
    o   o   o   o
    |           |
    o---o   o---o
        |   |
        o   o
        | ^ |
        o---o
widths_m: [0.8, 1.0, 1.2]
seeds: [0, 1, 2, 3, 4]
expect:
  states: [DriveSafe_Normal, DriveSafe_Room]
  exit_cell: [0, 1]
  no_contact: true
  time_limit_s: 90
