name: right_straight_right
description: A junction open to the right and ahead; PICO turns right.
maze:
  wall_thickness_m: 0.1
  grid: |
    o   o---o---o
    |   |
    o   o---o---o
    |
    o   o---o---o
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
# Every arm ends open: the exit is seen through the one ahead (a cell away, ±16°), and
# choose_direction would take it first (prefer_open_space). The turn is what is tested here.
set:
  - decision_making.states.AtCrossing.on_enter.choose_direction.params.prefer_open_space=false
choice: right
seeds: [0, 1, 2, 3, 4]
expect:
  crossing: right_straight
  states: [DriveSafe_Normal, DriveSafe_EnterCrossing, AtCrossing, Turning, DriveSafe_ExitCrossing]
  exit_cell: [1, 2]
  no_contact: true
  time_limit_s: 60
