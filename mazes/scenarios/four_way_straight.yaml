name: four_way_straight
description: A 4-way crossing; PICO goes straight on.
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
choice: ahead
seeds: [0, 1, 2, 3, 4]
expect:
  crossing: four_way
  states: [DriveSafe_Normal, DriveSafe_EnterCrossing, AtCrossing, DriveSafe_ExitCrossing, DriveSafe_Normal]
  exit_cell: [0, 2]
  no_contact: true
  time_limit_s: 60
