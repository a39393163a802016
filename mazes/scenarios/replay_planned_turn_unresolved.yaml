name: replay_planned_turn_unresolved
description: >-
  The maze of replay_seen_corner: from the start a T-crossing leads right round a long loop to a
  T whose upper arm is the exit, and left two cells to a corner up to that same T. Exploring
  right first takes the long way; the replay turns left at the first T by the mapped graph.
  With PlannedTurnUnresolved's crossing_unresolved cut to 0.4 corridor widths (0.4 m) past
  where the corridor ended, Enter Crossing is unresolved before the T's centre is found, at a
  node the way turns at: PICO turns by the plan there (EnterCrossing -> Turning), not by a
  crossing centre, and still drives the short way out. (At its own distances, 1.3 widths,
  Enter Crossing finds the centre of every crossing of the suite first: the transition is for
  a centre missed, after Safety on a straight-through crossing, EMC pick 2 s260159.)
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
widths_m: [1.0]
choice: right
# unresolved 0.4 m past where Enter Crossing began: before the T's centre is found, the node
# still ahead (at 0.2 m PICO turned into the corner's wall and Safety took it round, 2.35 x)
set:
  - decision_making.transitions.PlannedTurnUnresolved.conditions.crossing_unresolved.params.widths=0.4
  - decision_making.transitions.PlannedTurnUnresolved.conditions.crossing_unresolved.params.min_distance_m=0.4
seeds: [0, 1, 2, 3, 4]
expect:
  exit_cell: [0, 0]
  no_contact: true
  time_limit_s: 120
  replay:
    states: [DriveSafe_EnterCrossing, Turning, DriveSafe_ExitCrossing]
    max_ratio: 1.2
