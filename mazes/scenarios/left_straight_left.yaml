name: left_straight_left
description: A junction open to the left and ahead; PICO turns left.
maze:
  wall_thickness_m: 0.1
  grid: |
    o---o---o   o
            |   |
    o---o---o   o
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
# Every arm ends open: the exit is seen through the one ahead (a cell away, ±16°), and
# choose_direction would take it first (prefer_open_space). The turn is what is tested here.
set:
  - decision_making.states.AtCrossing.on_enter.choose_direction.params.prefer_open_space=false
choice: left
seeds: [0, 1, 2, 3, 4]
expect:
  crossing: left_straight
  states: [DriveSafe_Normal, DriveSafe_EnterCrossing, AtCrossing, Turning, DriveSafe_ExitCrossing]
  exit_cell: [1, 0]
  no_contact: true
  time_limit_s: 60
