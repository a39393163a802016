name: room_island_circling
description: >-
  PICO starts in a 7 × 5-cell room right beside a closed block (an island) on its right, so the
  first wall Room follows is the island's. All round it with no mouth on the way, Room's wall
  track closes on itself (Circling): PICO turns away from the island (RoomTurn), crosses the room
  to the outer wall (CrossRoom), follows that one (Room) to the room's opening and gets out
  without touching a wall.
maze:
  wall_thickness_m: 0.1
  grid: |
    o---o---o---o---o---o---o---o
    |                           |
    o   o   o   o   o   o   o   o
    |                           |
    o   o   o   o---o   o   o   o
    |         ^ |   |           |
    o   o   o   o---o   o   o   o
    |                           |
    o   o   o   o   o   o   o   o
    |                           |
    o---o---o---o---o---o---o   o
                            |   |
                            o   o
                            |   |
                            o   o
widths_m: [0.8, 1.0, 1.2]
seeds: [0, 1, 2]
expect:
  states: [DriveSafe_Room, DriveSafe_RoomTurn, DriveSafe_CrossRoom, DriveSafe_Room]
  exit_cell: [6, 6]
  no_contact: true
  time_limit_s: 240
