name: fault_dropouts_replay_room
description: >-
  The room of room_two_openings_one_dead_end with laser dropouts in one scan of twenty. Each
  time the view is unusable PICO stops (Blind) and goes on in the Drive Safe state it was in:
  exploring, following the room's wall; replaying, crossing the room straight to the left
  opening (ToMouth) — it stops and goes on with the crossing, and gets out without contact.
maze:
  wall_thickness_m: 0.1
  grid: |
    o---o---o---o
    |           |
    o   o   o   o
    |     ^     |
    o   o---o   o
    |   |   |   |
    o   o   o   o
    |   |   |   |
    o   o---o---o
widths_m: [1.0]
choice: right
seeds: [0, 1, 2]
expect:
  exit_cell: [3, 0]
  no_contact: true
  time_limit_s: 200
  replay:
    states: [DriveSafe_Room, DriveSafe_ToMouth, Blind, DriveSafe_ToMouth, DriveSafe_Normal]
set:
  - robot.faults.dropouts.probability=0.05
