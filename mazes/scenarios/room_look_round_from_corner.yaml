name: room_look_round_from_corner
description: >-
  A corridor runs into a 2 × 3-cell room at its corner, its left wall going on as the room's; the
  camera is on and there is no sign. The corner reads as a crossing to the right; turned along the
  room's near wall, Enter Crossing finds no centre (the room opens on the left), stops to look
  round for a sign (LookInRoom), sees none, goes on looking for the centre
  (LookedRoundInCrossing), gives up on one (a room), follows the wall and leaves by the corridor
  at the room's far corner without touching a wall.
maze:
  wall_thickness_m: 0.1
  grid: |
    o   o   o   o
            |   |
            o   o
            |   |
    o---o---o   o
    |           |
    o   o   o   o
    |           |
    o   o---o---o
    |   |
    o   o
    | ^ |
    o---o
widths_m: [0.8, 1.0, 1.2]
seeds: [0, 1, 2, 3, 4]
set:
  - robot.camera.enabled=true
expect:
  states: [DriveSafe_Normal, DriveSafe_EnterCrossing, DriveSafe_RoomLook, DriveSafe_EnterCrossing,
           DriveSafe_Room, DriveSafe_Normal]
  exit_cell: [0, 2]
  no_contact: true
  time_limit_s: 90
