name: four_way_right
description: A 4-way crossing; PICO turns right.
maze:
  wall_thickness_m: 0.1
  grid: |
    o---o---o   o---o---o
            |   |
    o---o---o   o---o---o
      .
    o---o---o   o---o---o
            |   |
            o   o
            |   |
            o   o
            |   |
            o   o
            |   |
            o   o
            | ^ |
            o---o
widths_m: [0.8, 1.0, 1.2]
choice: right
seeds: [0, 1, 2, 3, 4]
expect:
  crossing: four_way
  states: [DriveSafe_Normal, DriveSafe_EnterCrossing, AtCrossing, Turning, DriveSafe_ExitCrossing]
  exit_cell: [1, 4]
  no_contact: true
  time_limit_s: 60
