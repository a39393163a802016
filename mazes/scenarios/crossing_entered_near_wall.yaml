name: crossing_entered_near_wall
description: >-
  PICO starts at the mouth of a T-crossing close to the right wall and turned 45° towards it:
  it enters the crossing too close to the stem's wall end, Safety Driving moves it away without
  touching, and Enter Crossing resumes (Safety returns to the state it interrupted); then the
  right branch as usual.
maze:
  wall_thickness_m: 0.1
  grid: |
    o---o---o---o---o---o
      .
    o---o---o   o---o---o
            |   |
            o   o
            | ^ |
            o---o
widths_m: [0.8, 1.0, 1.2]
choice: right
seeds: [0, 1, 2, 3, 4]
spawn: {wall_distance_m: 0.33, heading_deg: -45.0, forward_m: 0.2}
expect:
  crossing: t_crossing
  states: [DriveSafe_EnterCrossing, DriveSafe_Safety, DriveSafe_EnterCrossing, AtCrossing, Turning]
  exit_cell: [0, 4]
  no_contact: true
  time_limit_s: 60
