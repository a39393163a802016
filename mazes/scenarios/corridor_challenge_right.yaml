name: corridor_challenge_right
description: >-
  The seed's first competition: drive down a corridor and take the first exit, here on the right,
  at a distance PICO does not know; the corridor goes on past it
maze:
  wall_thickness_m: 0.1
  grid: |
    o---o---o---o
        |   |
        o   o---o
        |
        o   o---o
        |   |
        o   o
        |   |
        o   o
        |   |
        o   o
        |   |
        o   o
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
  crossing: right_straight
  states: [DriveSafe_Normal, DriveSafe_EnterCrossing, AtCrossing, Turning, DriveSafe_ExitCrossing]
  exit_cell: [1, 2]
  no_contact: true
  time_limit_s: 60
