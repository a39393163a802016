name: left_corner
description: A corner to the left; PICO follows it.
maze:
  wall_thickness_m: 0.1
  grid: |
    o---o---o---o
                |
    o---o---o   o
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
seeds: [0, 1, 2, 3, 4]
expect:
  crossing: left_corner
  states: [DriveSafe_Normal, DriveSafe_EnterCrossing, AtCrossing, Turning, DriveSafe_ExitCrossing]
  exit_cell: [0, 0]
  no_contact: true
  time_limit_s: 60
