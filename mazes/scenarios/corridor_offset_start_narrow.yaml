name: corridor_offset_start_narrow
description: >-
  The offset start in a 0.8 m corridor: 0.2 m off centre would put PICO's 0.4 m body against the
  wall, so it starts 0.1 m off centre and 15° off heading; Normal Driving brings it to the middle
  without overshoot and keeps it within 3 cm.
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
widths_m: [0.8]
seeds: [0, 1, 2, 3, 4]
spawn: {lateral_m: -0.1, heading_deg: 15.0}
expect:
  states: [DriveSafe_Normal]
  exit_cell: [0, 0]
  no_contact: true
  time_limit_s: 60
  centring: {settle_s: 8.0, tolerance_m: 0.03, max_overshoot_m: 0.01, until_s: 20.0}
