name: dead_end
description: A corridor that ends in a wall; PICO turns back and leaves the way it came.
maze:
  wall_thickness_m: 0.1
  grid: |
    o---o
    |   |
    o   o
    |   |
    o   o
    | ^ |
    o   o
    |   |
    o   o
widths_m: [0.8, 1.0, 1.2]
seeds: [0, 1, 2, 3, 4]
spawn: {forward_m: 0.0}
expect:
  crossing: dead_end
  states: [DriveSafe_Normal, TurnBack, DriveSafe_ExitCrossing, DriveSafe_Normal]
  exit_cell: [3, 0]
  no_contact: true
  time_limit_s: 60
