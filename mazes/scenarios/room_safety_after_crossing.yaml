name: room_safety_after_crossing
description: >-
  Crossing a room, Safety catches the far wall: here CrossRoom's NextWall is retuned to look
  for the wall ahead only at 0.25 m, nearer than Safety's 0.30 m. PICO circles a closed block,
  turns away and crosses the room (CrossRoom); Safety stops it short of the outer wall and, once
  clear, sends it on along the walls (Room), not across the room again; it follows the outer wall
  to the opening and gets out without touching a wall.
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
seeds: [0, 1, 2, 3, 4]
expect:
  states: [DriveSafe_CrossRoom, DriveSafe_Safety, DriveSafe_Room]
  exit_cell: [6, 6]
  no_contact: true
  time_limit_s: 240
set:
  - drive_safe.transitions.NextWall.conditions.wall_ahead.params.distance_m=0.25
