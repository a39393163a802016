name: room_start_facing_opening_off_axis
description: >-
  PICO starts in a 2 × 3-cell room facing its only opening (bottom middle), but 20° off axis; it
  must leave the room through the opening, drive the corridor behind it and get out without
  touching a wall.
maze:
  wall_thickness_m: 0.1
  grid: |
    o---o---o---o
    |     v     |
    o   o   o   o
    |           |
    o---o   o---o
        |   |
        o   o
        |   |
        o   o
widths_m: [0.8, 1.0, 1.2]
seeds: [0, 1, 2, 3, 4]
spawn: {heading_deg: 20.0}
expect:
  exit_cell: [3, 1]
  no_contact: true
  time_limit_s: 60
