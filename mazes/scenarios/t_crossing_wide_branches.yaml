name: t_crossing_wide_branches
description: >-
  A T-crossing seen from a narrow stem whose side branches are twice as wide: at 1.0 m the stem
  is 0.7 m and the branches 1.4 m (at 1.2 m: 0.84 and 1.68 m). PICO keeps centred in the stem,
  detects the T although its arms are wider than the corridor it came by, turns left into the
  wide branch without assuming the stem's width there, and gets out without touching a wall.
maze:
  wall_thickness_m: 0.1
  column_scale: [1, 1, 0.7, 1, 1]
  row_scale: [1.4, 1, 1, 1, 1]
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
