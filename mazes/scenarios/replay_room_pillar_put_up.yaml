name: replay_room_pillar_put_up
description: >-
  The room of room_two_openings_one_dead_end: PICO starts in a 2 × 3-cell room with two openings
  in its bottom wall, the right one to a dead end, the left one to the exit. Exploring right
  first tries the dead end and gets out by the left opening. Then a wall is put up in the room
  beside the start, across the straight way to the left opening that the replay would take:
  its shortcut fails (ShortcutFailed), PICO follows the room's wall and gets out all the same.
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
seeds: [0, 1, 2, 3, 4]
expect:
  exit_cell: [3, 0]
  no_contact: true
  time_limit_s: 200
  replay:
    grid: |
      o---o---o---o
      |           |
      o   o   o   o
      |   | ^     |
      o   o---o   o
      |   |   |   |
      o   o   o   o
      |   |   |   |
      o   o---o---o
    states: [DriveSafe_Room, DriveSafe_ToMouth, DriveSafe_Room]
