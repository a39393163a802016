name: room_with_pillar
description: >-
  A corridor leads into a 3 × 3-cell room whose way out is straight across, but a free-standing
  wall piece (one cell long, between two posts, touching no other wall) stands across the line
  between the two openings. PICO must get round the pillar and out by the far corridor without
  touching it or any wall.
maze:
  wall_thickness_m: 0.1
  grid: |
    o   o   o   o
        |   |
    o---o   o---o
    |           |
    o   o---o   o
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
  time_limit_s: 120
