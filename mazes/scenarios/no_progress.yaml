name: no_progress
description: >-
  Stuck detection (Decision Making's NoProgress): with a progress requirement PICO cannot meet
  (100 m and a full turn within 1 s), PICO backs off and decides again after each window, up to
  NoProgress's max_count (3) times, then the run ends in Stuck, long before it reaches the exit.
maze:
  wall_thickness_m: 0.1
  grid: |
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
set:
  - decision_making.transitions.NoProgress.conditions.stuck.params.window_s=1.0
  - decision_making.transitions.NoProgress.conditions.stuck.params.min_progress_m=100.0
  - decision_making.transitions.NoProgress.conditions.stuck.params.min_turn_deg=360.0
expect:
  states: [DriveSafe_Normal, BackOff, DriveSafe_Normal, BackOff, Stuck]
  no_contact: true
  time_limit_s: 15
