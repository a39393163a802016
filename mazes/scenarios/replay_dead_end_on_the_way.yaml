name: replay_dead_end_on_the_way
description: >-
  A T off the start corridor; both its arms lead round a block to the exit in the top wall.
  Exploring right first goes right and out. Then the maze changes: the right arm is shut just
  before the top row, and the replay meets a dead end on its way. The plan no longer fits
  (LostAtDeadEnd): PICO explores from there, back through the T, and gets out by the left arm.
maze:
  wall_thickness_m: 0.1
  grid: |
    o---o   o---o
    |           |
    o   o---o   o
    |   |   |   |
    o   o---o   o
    |           |
    o---o   o---o
        | ^ |
        o---o
widths_m: [1.0]
choice: right
seeds: [0, 1, 2, 3, 4]
expect:
  exit_cell: [0, 1]
  no_contact: true
  time_limit_s: 120
  replay:
    grid: |
      o---o   o---o
      |           |
      o   o---o---o
      |   |   |   |
      o   o---o   o
      |           |
      o---o   o---o
          | ^ |
          o---o
    states: [DriveSafe_Normal, AtCrossing, TurnBack, AtCrossing]
