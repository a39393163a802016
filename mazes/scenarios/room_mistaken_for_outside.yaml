name: room_mistaken_for_outside
description: >-
  Exit only when out: with open_space retuned to the old 2 m threshold (in widths, as the
  first version had it), the middle of a 3 × 3-cell room of 1.3 m cells looks like the outside and Decision
  Making goes to Exit; as walls come into view ahead (WallsAgain: sees_open_space fails) it goes
  back to exploring instead of standing in front of a wall, and gets out by the room's far
  corridor without touching anything.
maze:
  wall_thickness_m: 0.1
  grid: |
    o   o   o   o
        |   |
    o---o   o---o
    |           |
    o   o   o   o
    |           |
    o   o   o   o
    |           |
    o---o   o---o
        |   |
        o   o
        | ^ |
        o---o
widths_m: [1.2]
seeds: [0, 1, 2, 3, 4]
set:
  - crossings.patterns.open_space.match.0.beyond_m=2.0
  - decision_making.transitions.WallsAgain.unless.sees_open_space.params.beyond_m=2.0
expect:
  states: [DriveSafe_Normal, Exit, DriveSafe_Normal]
  exit_cell: [0, 1]
  no_contact: true
  time_limit_s: 120
