name: fault_dropouts_room
description: >-
  Issue 14 in a room: laser dropouts in one scan of twenty and the Hokuyo's worst noise while
  PICO circles a closed block in a 7 × 5-cell room, turns away from it, crosses the room and
  follows the outer wall to the opening. Each time its view is unusable PICO stops (Blind) and
  then goes on in the Drive Safe state it was in — following the wall (Room) or crossing the
  room (CrossRoom) — and it gets out without touching a wall.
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
seeds: [0, 1]
expect:
  states: [DriveSafe_Room, Blind, DriveSafe_Room, DriveSafe_CrossRoom, Blind, DriveSafe_CrossRoom]
  exit_cell: [6, 6]
  no_contact: true
  time_limit_s: 300
set:
  - robot.faults.dropouts.probability=0.05
  - robot.noise.range_sigma_m=0.03
