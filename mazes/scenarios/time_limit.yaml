name: time_limit
description: >-
  The run's time limit (run.episode.max_time_s, here 3 s of simulated time instead of 600 s:
  Decision Making's TimeLimit reads it, one limit in one place) ends the run in TimedOut,
  whatever state PICO is in, long before it reaches the exit.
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
  - run.episode.max_time_s=3.0
expect:
  states: [DriveSafe_Normal, TimedOut]
  no_contact: true
  time_limit_s: 10
