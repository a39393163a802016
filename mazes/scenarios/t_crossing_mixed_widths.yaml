name: t_crossing_mixed_widths
description: >-
  A T-crossing seen from a wide stem whose side branches are half as wide: at 1.0 m the stem is
  1.4 m and the branches 0.7 m (at 1.2 m: 1.68 and 0.84 m). PICO keeps centred in the stem,
  detects the T, turns left into the narrow branch without assuming the stem's width there, and
  gets out without touching a wall.
maze:
  wall_thickness_m: 0.1
  column_scale: [1, 1, 1.4, 1, 1]
  row_scale: [0.7, 1, 1, 1, 1]
  grid: |
    o---o---o---o---o---o
      .
    o---o---o   o---o---o
            |   |
            o   o
            |   |
            o   o
            |   |
            o   o
            | ^ |
            o---o
widths_m: [1.0, 1.2]
choice: left
seeds: [0, 1, 2, 3, 4]
expect:
  crossing: t_crossing
  states: [DriveSafe_Normal, DriveSafe_EnterCrossing, AtCrossing, Turning, DriveSafe_ExitCrossing]
  exit_cell: [0, 0]
  no_contact: true
  time_limit_s: 90
