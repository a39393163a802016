name: fault_frozen_four_way_left
description: >-
  Issue 14: a frozen laser (the last scan re-sent for up to 0.5 s, about once in 4 s) at a 4-way crossing; PICO waits for fresh scans.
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
choice: left
seeds: [0, 1, 2]
expect:
  crossing: four_way
  states: [DriveSafe_Normal, DriveSafe_EnterCrossing, AtCrossing, Turning, DriveSafe_ExitCrossing]
  exit_cell: [1, 0]
  no_contact: true
  time_limit_s: 90
# Every arm ends open: the exit is seen through the one ahead (a cell away, ±16°), and
# choose_direction would take it first (prefer_open_space). The turn is what is tested here.
set:
  - decision_making.states.AtCrossing.on_enter.choose_direction.params.prefer_open_space=false
  - robot.faults.frozen.probability=0.01
  - robot.noise.range_sigma_m=0.03
