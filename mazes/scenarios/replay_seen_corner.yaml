name: replay_seen_corner
description: >-
  From the start a T-crossing leads right round a long loop (two corners, a corridor of three
  cells) to a T whose upper arm is the exit, and left two cells to a corner up to that same T.
  Right-first, exploring takes the long way and never drives the short one, but it sees it: from
  the first T the left arm reads free to the corner's wall, from the last T the lower arm reads
  free down to it. Replayed over the graph it mapped, PICO turns left at the first T, turns at the
  corner it only saw (PlannedTurn, by odometry) and drives up through the last T and out.
maze:
  wall_thickness_m: 0.1
  grid: |
    o   o---o---o---o---o
    |                   |
    o   o---o---o---o   o
    |   |           |   |
    o   o---o---o---o   o
    |                   |
    o---o---o   o---o---o
    |       | ^ |       |
    o---o---o---o---o---o
widths_m: [0.8, 1.0, 1.2, 1.4]
choice: right
seeds: [0, 1]
expect:
  exit_cell: [0, 0]
  no_contact: true
  time_limit_s: 120
  replay:
    states: [DriveSafe_Normal, Turning, DriveSafe_Normal]
    max_ratio: 1.2
