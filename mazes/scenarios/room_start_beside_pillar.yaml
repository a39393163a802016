name: room_start_beside_pillar
description: >-
  PICO spawns in a 4 × 4-cell room right beside a free-standing wall piece (a pillar), the
  pillar on its right. Room follows it until the outside comes into view through the room's
  opening, then makes for the gap and leaves, without touching the pillar or a wall. (Going all
  round a pillar with no mouth and no exit in view — circling, RoomTurn, CrossRoom — is tested
  in tests/test_behaviour_follow_wall.py and tests/test_fsm_rooms.py.)
maze:
  wall_thickness_m: 0.1
  grid: |
    o---o---o---o---o
    |               |
    o   o   o   o   o
    |     >         |
    o   o---o   o   o
    |               |
    o   o   o   o   o
    |                
    o---o---o---o---o
widths_m: [0.8, 1.0, 1.2]
seeds: [0, 1, 2, 3, 4]
expect:
  states: [DriveSafe_Normal, DriveSafe_Room, Exit]
  exit_cell: [3, 3]
  no_contact: true
  time_limit_s: 120
