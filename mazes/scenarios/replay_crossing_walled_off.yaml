name: replay_crossing_walled_off
description: >-
  A T off the start corridor; both its arms lead round a block to the exit in the top wall.
  Exploring right first goes right and out. Then the maze changes: the T's right arm is walled
  off, and the replay meets a left corner where its way turns right. The plan no longer fits
  (LostAtCrossing): PICO explores from there, takes the left arm and gets out by the same exit.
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
      o   o---o   o
      |   |   |   |
      o   o---o   o
      |       |   |
      o---o   o---o
          | ^ |
          o---o
    states: [DriveSafe_Normal, DriveSafe_EnterCrossing, AtCrossing, Turning, DriveSafe_Normal]
