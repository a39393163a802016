name: safety_recovery
description: >-
  PICO spawned 5 cm inside the safety distance of the right wall: Safety Driving moves it away
  without touching the wall, then Normal Driving resumes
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
    |   |
    o   o
    |   |
    o   o
    | ^ |
    o---o
widths_m: [0.8, 1.0, 1.2]
seeds: [0, 1, 2, 3, 4]
spawn: {wall_distance_m: 0.25}   # drive_safe ToSafety safety_distance_m (0.30) − 0.05
expect:
  states: [DriveSafe_Safety, DriveSafe_Normal]
  exit_cell: [0, 0]
  no_contact: true
  time_limit_s: 60
