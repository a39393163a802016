name: room_sign_seen_following_the_wall
description: >-
  PICO starts in a 2 × 3-cell room with two openings in its bottom wall: the right one leads into
  a corridor that ends after two cells, the left one to the exit. An arrow sign on the left
  corridor's inner wall faces into that corridor, pointing out along it: looking round in the
  room PICO does not see it (its face turned away from the room's middle). Following the wall on
  the right (right_first) PICO explores the dead end first; back in the room, following the wall
  on, it sees the sign (SignInRoom from Room, not from looking round), drives to its lane and
  leaves by the left opening.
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
  signs:
    - {cell: [2, 0], wall: east, points: right}
widths_m: [0.8, 1.0, 1.2]
choice: right
seeds: [0, 1, 2, 3, 4]
set:
  - robot.camera.enabled=true
expect:
  states: [DriveSafe_Room, DriveSafe_RoomLook, DriveSafe_Room, TurnBack, DriveSafe_Room,
           DriveSafe_ToSign, DriveSafe_SignTurn, DriveSafe_SignLane, DriveSafe_Normal]
  exit_cell: [3, 0]
  no_contact: true
  time_limit_s: 150
