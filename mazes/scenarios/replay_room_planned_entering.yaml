name: replay_room_planned_entering
description: >-
  The maze of replay_room_after_long_corridor: a corridor five cells long opens into the middle
  of a 3 × 3-cell room's near side; the room's far left corner opens into a corridor that leads
  right, out of the maze. Exploring follows the room's wall round (right first) to that corner.
  Replaying with RoomInView off and PlannedRoom due only past the mouth (near_m 0: not within
  0.3 m of it heading any way, which is still in Normal), PICO reaches the corridor's end,
  Enter Crossing begins there, and PlannedRoom crosses straight to the far corner from it
  (EnterCrossing -> ToMouth).
maze:
  wall_thickness_m: 0.1
  grid: |
    o---o---o---o---o---o
    |
    o   o---o---o---o---o
    |           |
    o   o   o   o
    |           |
    o   o   o   o
    |           |
    o---o   o---o
        |   |
        o   o
        |   |
        o   o
        |   |
        o   o
        |   |
        o   o
        |   |
        o   o---o
        |     < |
        o---o---o
widths_m: [1.0]
# RoomInView off and PlannedRoom only past_m past the mouth: due in Enter Crossing, not Normal
set:
  - drive_safe.transitions.RoomInView.conditions.room_in_view.params.look_m=0
  - drive_safe.transitions.PlannedRoom.conditions.planned_room.params.near_m=0
seeds: [0, 1, 2, 3, 4]
expect:
  states: [DriveSafe_Normal, DriveSafe_Room]
  exit_cell: [0, 4]
  no_contact: true
  time_limit_s: 150
  replay:
    states: [Turning, DriveSafe_EnterCrossing, DriveSafe_ToMouth]
    max_ratio: 1.1
