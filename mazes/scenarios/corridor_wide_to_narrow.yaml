name: corridor_wide_to_narrow
description: >-
  A 1.6 m corridor that narrows to 0.7 m along its length: the wide part spans both columns
  (0.8 + 0.7 of the width, 0.1 m walls), its left wall steps in by 0.9 m and the narrow part
  goes on in the right column. PICO starts on the wide part's centre line and meets the step
  as a wall ahead while the wall pair goes on (BlockedAhead): Room follows the right wall — the
  long way round the wide part, as the right-hand rule goes — into the narrow part, where Normal
  centres with that corridor's own width; out without touching a wall.
maze:
  wall_thickness_m: 0.1
  column_scale: [0.8, 0.7]
  grid: |
    o   o   o
        |   |
        o   o
        |   |
        o   o
        |   |
    o---o   o
    |       |
    o   o   o
    |       |
    o   o   o
    |     ^ |
    o---o---o
widths_m: [1.0]
seeds: [0, 1, 2, 3, 4]
spawn: {lateral_m: 0.45}
expect:
  states: [DriveSafe_Normal, DriveSafe_Room, DriveSafe_Normal]
  exit_cell: [0, 1]
  no_contact: true
  time_limit_s: 120
