# Drive Safe — the seed's four driving states. Decision Making (decision_making.yaml) includes
# this file as its state DriveSafe; it also loads, checks and draws on its own.
#
# Retune one value for a run with --set, e.g.
#   --set drive_safe.states.Normal.params.beta=3
#   --set drive_safe.transitions.ToSafety.conditions.wall_too_close.params.safety_distance_m=0.32
# (list elements are addressed by their `name`). The Python defaults of the registered
# callables equal the values below; this file is the source of truth.
#
# Guards are tried per tick in the order documented in docs/machines.md: a parent's transition
# (Decision Making's, on DriveSafe) preempts these; among these, the first written wins.
name: DriveSafe
description: Drive between the walls, into and out of crossings, away from walls that are too close.
# The conditions, actions and controllers named below (and the `drive` state key).
library: [pico_fsm.behaviour.library]
# Parameters for every use in this file (a use's own params override them).
defaults:
  clear_of_walls:
    {release_distance_m: 0.35, middle_share: 0.95, min_release_m: 0.31, raw_window_deg: 5.0, corner_margin_m: 0.08,
     view_deg: 125.0}
  wall_too_close: {view_deg: 125.0}     # the minima Safety looks at: ±view_deg of ahead
  safety_escape: {escape_deg: 30.0, view_deg: 125.0}
  # The wall pair's feet (minima within foot_span_deg are one wall) and the remembered width's
  # tolerance, as between_walls and remember_width read them (&wall_pair below).
  follow_corridor: {width_tolerance: 0.25, foot_span_deg: 10.0}
  calibrate_heading: {width_tolerance: 0.25, foot_span_deg: 10.0}
  enter_crossing: {max_wall_factor: 0.75, foot_span_deg: 10.0}
  exit_crossing: {foot_span_deg: 10.0}
  measure_width: {angle_tolerance_deg: 15.0, max_distance_m: 1.0, foot_span_deg: 10.0}
  # Where the corridor ended: the crossing's depth ahead (±ahead_half_deg), taken within
  # depth_min..depth_max corridor widths; default_width_m until a width is known. Enter
  # Crossing begins up to ~0.15 m before the corridor's end, so the far wall of an arm as wide
  # as the corridor reads 1.1-1.2 widths away: scaled by that, the centre came ~0.1 m early and
  # PICO left the turn beside the corner post (Safety, then lost in the crossing under noise).
  # Only a crossing narrower than the corridor scales the patterns (depth_max 1.0) — or one
  # whose arms are much wider (a T off a narrow stem): a far wall wide_depth_min..wide_depth_max
  # widths away that runs on flat for wide_span widths to both sides.
  mark_entry:
    ahead_half_deg: 5.0
    depth_min: 0.5
    depth_max: 1.0
    wide_depth_min: 1.5
    wide_depth_max: 2.4
    wide_span: 1.5
    flat_tolerance_m: 0.08
    # ... and the maze axis PICO drives along, which Enter Crossing holds (hold_entry_axis), if
    # PICO is within this of it (further off, after a Safety turn, the nearest axis is held)
    axis_within_deg: 20.0
  # join_m: two room tracks this near are one free space — a replay may switch from one to
  # the other there (less than twice Safety's 0.30 m: tracks on both sides of a thin wall are
  # farther apart). Without it a replay drove both whole tracks round a room (1.6 x).
  trace_room: {sample_m: 0.25, join_m: 0.3}
  # A mouth is recorded as the point of its corridor's centre line beside PICO (from the wall
  # pair, as RoomMouth's corridor_of_any_width reads it), and met again up to along_m along its
  # corridor (within the Mapper's loop tolerance across it): a wide corridor's pair shows up
  # only where PICO drives near its middle, so the same mouth is met up to ~1 m apart.
  leave_room: &mouth {along_m: 1.2, angle_tolerance_deg: 15.0, max_distance_m: 1.0, foot_span_deg: 10.0}
  at_dead_mouth: *mouth
  # ... at most max_turns times per room node (a way back recorded where it is not met again:
  # every mouth dead, none the one it came in by — EMC pick 9 s721014 circled a small room)
  # own_mouths: also at the room's own dead mouths — off: a room known again by its track has
  # the known one's mouths as dead copies, one beside the way it came in by (EMC pick 8
  # s987276: turned back there, circled the room ~300 s, timeout; off it exits, ratio 5.46).
  into_dead_mouth: {<<: *mouth, path_rooms: true, max_turns: 2, own_mouths: false}
  skip_mouth: *mouth
  # A room entered by a way none of its mouths was recorded at is a room on the path again
  # when where PICO drove in it passes within track_tolerance_m of the entry (the wall track
  # runs distance_m off the walls, across each mouth): its known mouths are dead ends from here.
  enter_room: {track_tolerance_m: 0.5}
  away_from_crossing: {default_width_m: 1.0}
  crossing_unresolved: {default_width_m: 1.0}
  past_corridor_end: {default_width_m: 1.0}
initial: Normal

states:
  - name: Normal
    description: Normal Driving — two minima ~180° apart; converge to the middle (exponential decay).
    drive: 1
    controller: follow_corridor
    params:
      beta: 1.5                  # 1/m: how fast the offset from the middle decays per metre
      gain: 3.0                  # 1/s: K in ω = K·(netto − desired); 4·v·β is critically damped
      speed_mps: 0.3
      max_angular_rps: 1.0
      angle_tolerance_deg: 15.0  # the wall pair is 180° ± this apart
      max_distance_m: 1.0        # minima farther than this are not walls of this corridor
      max_heading_deg: 30.0      # cap of the desired heading towards the middle
      slow_down: 0.5             # share of the speed kept at full ω
    during:  # every tick between walls: how far odometry's yaw has drifted off the maze axes
      - name: calibrate_heading
        params:
          gain: 0.05               # share of each new sample in the running average
          max_heading_deg: 10.0    # only while nearly parallel to the walls
          angle_tolerance_deg: 15.0
          max_distance_m: 1.0

  - name: EnterCrossing
    description: >-
      Enter Crossing — wall ahead: keep its minimum at 0°; one side wall: centre on it with the
      remembered width; both sides open: equalise the two front minima.
    drive: 1
    controller: enter_crossing
    params:
      beta: 1.5
      gain: 3.0
      speed_mps: 0.2
      max_angular_rps: 0.8
      max_distance_m: 1.2
      front_window_deg: 15.0     # a minimum this close to 0° is "the wall ahead"
      side_window_deg: 20.0      # ... this close to ±90° is a side wall
      corner_min_deg: 10.0       # front corner minima lie between these angles (each side)
      corner_max_deg: 80.0
      default_width_m: 1.0       # until a corridor width has been remembered
      max_heading_deg: 30.0
      slow_down: 0.5
      axis_guard_deg: 12.0       # farther off the maze axis than this: turn back to it first
      axis_gain: 2.0             # 1/s: ω = −axis_gain · (angle off the axis)
      # ... the axis of the corridor entered by, not the nearest one: a Safety escape off a
      # corner turned PICO 50-80° and it reached the centre facing another arm (recorded so:
      # the real way on was taken for the way back and never explored)
      hold_entry_axis: true

  - name: ExitCrossing
    description: >-
      Exit Crossing — after the turn: equalise the minima near ±45°, or keep the wall minimum at
      −90°/+90°, until two minima ~180° apart again.
    drive: 2
    controller: exit_crossing
    params:
      beta: 1.5
      gain: 2.0
      speed_mps: 0.2
      max_angular_rps: 0.8
      max_distance_m: 1.2
      side_window_deg: 20.0
      corner_min_deg: 10.0
      corner_max_deg: 80.0
      max_heading_deg: 30.0
      slow_down: 0.5
      axis_guard_deg: 12.0
      axis_gain: 2.0
      # ... the axis the turn ended on (mark_exit_axis), while within this of it: back from a
      # Safety escape that left PICO nearer another axis, the nearest one sent it down the
      # wrong arm and on back the way it came (EMC pick 1 s424599: replay 2.37 x)
      hold_exit_within_deg: 60.0
    on_enter: [mark_exit_axis]

  - name: Room
    description: >-
      An open area — walls in view, but no corridor pair and no crossing pattern: follow the wall
      on the strategy's side past every mouth, into each corridor in turn (the Mapper keeps the
      room as one node whose branches are its mouths).
    drive: 1
    controller: follow_wall
    params:
      side: right                # the strategy's side: right for right_first, left for left_first
      distance_m: 0.4            # laser to the followed wall: the middle of a 0.8 m mouth
      beta: 2.0                  # 1/m: the seed's exponential decay towards that distance
      gain: 2.0                  # 1/s
      speed_mps: 0.3             # as Normal: at 0.2 rooms took most of 600 s (pick 6 s947982)
      max_angular_rps: 0.8
      max_heading_deg: 35.0
      slow_down: 0.6
      wall_from_deg: 15.0        # the followed wall: the nearest range this far off ahead ...
      wall_to_deg: 135.0         # ... up to here, on the side
      lost_beyond_m: 2.0         # no wall that near on the side: straight on along the axis
      front_half_deg: 20.0       # a wall within front_turn_m in ±this ahead: turn on the spot
      front_turn_m: 0.6
      front_stop_m: 0.35         # ... but rounding the end of the followed wall (a mouth): only
      corner_behind_deg: 100.0   # this near (its nearest point behind the side, past this)
      corner_hold_deg: 30.0      # ... until it is this much nearer ahead again
      turn_rps: 0.6
      axis_gain: 2.0
      raw_window_deg: 5.0        # a thin wall's end: the raw scan's running median (as Safety)
      corner_margin_m: 0.08
      exit_beyond_m: 20.0        # the outside seen through a gap this wide: make for it first
      exit_min_deg: 8.0
      exit_gain: 1.5             # 1/s: ω = exit_gain · bearing of the gap's middle
      exit_lane_m: 0.30          # ... where the lane to it is free this far either side (Safety's
      exit_look_m: 1.5           # distance: 0.25 let the lane graze a wall end, Safety again and
      exit_bend_deg: 60.0        # again; 0.35 found no lane through a 1 m gap at a slant, PICO
                                 # circled) over this length; else for the nearest bearing up to
                                 # this far away from the corner that cuts into it
    on_enter: [enter_room]
    during:  # the wall followed so far: all round it with no mouth is a pillar or an island
      - name: track_room
        params: {sample_m: 0.25, lap_tolerance_m: 0.3, min_lap_m: 3.0, min_lap_turn_deg: 270.0}
      - trace_room  # and for the map: the room passage a replay drives again

  - name: RoomTurn
    description: Round a free-standing wall — turn away from it on the spot ...
    drive: 1
    controller: turn_in_place
    params:
      angular_speed_rps: 0.8
      min_angular_rps: 0.25
      slow_within_deg: 25.0
    during: [trace_room]

  - name: MouthTurn
    description: >-
      Turn back on the spot in a mouth whose corridor is known (dead ends only, or a loop back
      onto the path), then follow the wall again: its other side leads on past the mouth.
    drive: 1
    controller: turn_in_place
    params:
      angular_speed_rps: 0.8
      min_angular_rps: 0.25
      slow_within_deg: 25.0
    during: [trace_room]

  - name: CrossRoom
    description: ... and cross the room straight on to the next wall, then follow that one.
    drive: 1
    controller: straight_ahead
    params: {speed_mps: 0.2, axis_gain: 2.0, max_angular_rps: 0.8}
    during: [trace_room]

  - name: ToMouth
    description: >-
      Replaying: across the room to the mouth the way leaves it by, along what exploring drove
      there (the mapped graph's room passage) with its corners cut where the laser shows free.
    drive: 1
    # A mouth whose corridor turns within within_m on the way (the passage to the next node at
    # most slack_m longer than that L): make for the turn and leave the way after it (else
    # ToMouth drove on out of the mouth into the wall the corridor turns at, and Safety).
    on_enter: [{name: bend_mouth, params: {within_m: 0.5, slack_m: 0.5}}]
    controller: drive_to_mouth
    params:
      speed_mps: 0.25
      approach_m: 0.6            # the track ends this far in front of the mouth, on its centre line
      clearance_m: 0.35          # laser to anything beside the straight line to a track point
      look_m: 6.0                # track points farther than this are not aimed at
      reach_m: 0.4               # a track point this near is passed
      beta: 2.0                  # 1/m: the seed's exponential decay onto the mouth's line
      max_heading_deg: 60.0
      gain: 2.0                  # 1/s
      max_angular_rps: 0.8
      turn_above_deg: 40.0       # heading error beyond this: turn on the spot first ...
      line_turn_deg: 15.0        # ... on the mouth's line beyond this (square to the corridor)
      turn_rps: 0.6
      slow_down: 0.6
      # the laser view the straight lines are checked in: Safety's (wall_too_close's running
      # median of the raw scan where it reads this much nearer). In the averaged view a thin
      # wall end reads several cm too far: the lines grazed it, Safety, again and again, and
      # ShortcutFailed followed the wall round the room after all (replay 1.6-2.4 x).
      raw_window_deg: 5.0
      corner_margin_m: 0.08
      # a later room of the way (a point of its track) seen free straight from here, within
      # this: across to it, the way between cut off (0: never); such points outside the field
      # of view less later_margin_deg are turned to first, once per room (on the spot)
      later_look_m: 6.0
      later_margin_deg: 15.0
      # ... or a crossing of the way after this room seen so, or a point of what exploring saw
      # free from it down an opening (every ray_step_m, up to ray_margin_m short of the depth
      # seen; ray_step_m 0: the crossings' views not used): there, then to the crossing
      ray_step_m: 0.25
      ray_margin_m: 0.3

  # Arrow signs in rooms (the camera on: --set robot.camera.enabled=true). A room has no
  # crossing centre where choose_direction could read a sign: PICO looks round once it is in
  # one, and a sign in view there says which way to leave (pico_fsm/behaviour/signs.py): go to
  # the lane in front of it, turn the way it points, drive on into the corridor (the Mapper
  # records the mouth as any other, so a misleading sign is recovered from like a dead end).
  - name: RoomLook
    description: In a room with the camera on — turn once round on the spot, looking for a sign.
    drive: 1
    controller: look_round
    params: {angular_speed_rps: 0.6, side: right}
    on_enter: [mark_looked_round]

  - name: ToSign
    description: A sign seen from the room — drive to the lane in front of it ...
    drive: 1
    controller: to_sign_goal
    params:
      speed_mps: 0.2
      gain: 2.0
      max_angular_rps: 0.8
      turn_first_deg: 30.0     # farther off ahead than this: turn on the spot first
      slow_within_m: 0.3
      min_speed_mps: 0.03

  - name: SignTurn
    description: ... turn the way the sign points ...
    drive: 1
    controller: turn_to_sign_way
    params: {gain: 2.0, max_angular_rps: 0.8, min_angular_rps: 0.15}

  - name: SignLane
    description: ... and drive on along the maze axis until a corridor's wall pair (its mouth).
    drive: 1
    controller: straight_ahead
    params: {speed_mps: 0.2, axis_gain: 2.0, max_angular_rps: 0.8}

  - name: Safety
    description: Safety Driving — a minimum too close; creep away from it, then go back.
    drive: 1
    on_enter: [count_shortcut_safety]  # a replay's way across a room interrupted (ShortcutFailed)
    controller: safety_escape
    params:
      speed_mps: 0.05
      angular_rps: 0.4
      max_distance_m: 1.0
      raw_window_deg: 5.0        # running median of the latest raw scan (see wall_too_close)
      corner_margin_m: 0.08

transitions:
  - name: ToSafety
    source: [Normal, EnterCrossing, ExitCrossing, Room, CrossRoom, ToMouth, ToSign, SignLane]
    dest: Safety
    conditions:
      - name: wall_too_close
        # laser to wall: 10 cm of body clearance. The averaged ranges smear a narrow wall end
        # several cm too far; where a running median of the latest raw scan over raw_window_deg
        # reads more than corner_margin_m nearer, that is used instead (a dust burst is narrower).
        params: {safety_distance_m: 0.30, raw_window_deg: 5.0, corner_margin_m: 0.08}

  # Replaying: PICO has come past_m into the way's next room by the mouth exploring entered it
  # by (within max_off_m of its line, max_heading_deg of its heading, up to max_along_m in), or
  # is within near_m of that mouth heading any way (turned round in a bend there), whether or
  # not it sees a room this time (a room's mouth onto a crossing looks like one): straight
  # across it to its mouth, as Shortcut does.
  - name: PlannedRoom
    source: [Normal, EnterCrossing, ExitCrossing]
    dest: ToMouth
    conditions:
      - name: planned_room
        params:
          {past_m: 0.2, max_along_m: 1.2, max_off_m: 0.5, max_heading_deg: 45.0, near_m: 0.3}
    before: [take_planned_room, start_shortcut]  # the room planned_room found
  # Replaying, on the way to the way's next room (no crossing to turn at before it): a point of
  # what exploring drove in it seen free straight from here (within look_m, nothing nearer than
  # clearance_m to the line, in Safety's view of wall ends): across to it now, not first to
  # where exploring came into the room (a crossing on its track the way arrives at beyond).
  - name: RoomInView
    source: [Normal, EnterCrossing, ExitCrossing]
    dest: ToMouth
    conditions:
      - name: room_in_view
        params: {look_m: 6.0, clearance_m: 0.35, raw_window_deg: 5.0, corner_margin_m: 0.08}
    before: [take_room_in_view, start_shortcut]  # the room and point room_in_view found

  # Spawned where there is no wall pair (the start room of a course maze): a room from the start.
  - name: StartInRoom
    source: Normal
    dest: Room
    conditions:
      - {name: time_in_run_below, params: {seconds: 0.05}}  # the first two scans
      - name: entering_crossing
        params: &wall_pair  # a wall pair: 180° ± tolerance apart, its feet, its width as remembered
          {angle_tolerance_deg: 15.0, max_distance_m: 1.0, width_tolerance: 0.25, foot_span_deg: 10.0}
      # and with room to move (a room's spawn is clear of its walls; one close to a wall is
      # taken for a crossing entered near it: Enter Crossing, and Safety if need be)
      - clear_of_walls
    before: [mark_entry, forget_room_track]

  # A wall ahead while the wall pair goes on, nearer than a dead end's centre (Decision
  # Making's DeadEnd comes first): the corridor narrows to one side or ends in a room's wall.
  # Follow the wall from here.
  - name: BlockedAhead
    source: Normal
    dest: Room
    conditions:
      - {name: wall_ahead, params: {distance_m: 0.35, half_deg: 20.0}}
    # in a room's mouth being explored: its corridor is a dead end, which the wall leads round
    before: [mark_entry, forget_room_track, mouth_blocked]

  - name: CrossingAhead
    source: Normal
    dest: EnterCrossing
    conditions:
      - name: entering_crossing
        params: *wall_pair
    before:  # the width of the corridor PICO leaves, for one-wall centring in the crossing
      - name: remember_width
        params: {<<: *wall_pair, side_window_deg: 50.0}
      - mark_entry  # where the corridor ended: crossing_unresolved, a room's mouth

  - name: BetweenWalls
    source: EnterCrossing
    dest: Normal
    conditions:
      - name: between_walls
        params: *wall_pair
    before: [forget_crossing_depth]
  # Out of the crossing into the new path: its width is its own (never assumed to be the old).
  - name: IntoNewPath
    source: ExitCrossing
    dest: Normal
    conditions:
      - name: corridor_of_any_width
        params: {angle_tolerance_deg: 15.0, max_distance_m: 1.0, foot_span_deg: 10.0}
    before: [forget_crossing_depth, measure_width]

  # The new path has no wall pair (a wall on one side only: the next crossing follows at once):
  # once clear of the crossing just left, Enter Crossing looks for the next one's centre.
  - name: NextCrossing
    source: ExitCrossing
    dest: EnterCrossing
    conditions:
      - name: away_from_crossing
        params: {widths: 0.75}  # × the remembered corridor width from the last crossing centre
    # The wall ahead seen from here is no crossing's depth: PICO is not at a corridor's end but
    # somewhere in the short arm, perhaps at the next centre already (EMC pick 5 s652369: a
    # loop of crossings 0.7 m apart; its half depth scaled the patterns to nothing, PICO drove
    # into the wall ahead and took the crossing for a room). The corridor's width scales them.
    before: [mark_entry, forget_crossing_depth]

  # No crossing centre where one should long have been: an open area (a room), or a crossing
  # too wide for the remembered width. Follow the wall instead.
  - name: RoomAhead
    source: EnterCrossing
    dest: Room
    conditions:
      - {name: situation_is, params: {pattern: room}}
      - {name: past_corridor_end, params: {widths: 0.3, min_distance_m: 0.25}}
    before: [forget_room_track]
  # With the camera on, look round for a sign before that (a room's sign beside its mouth is
  # seen from its middle, not from the corridor's end); no sign: on looking for the centre.
  - name: LookInRoom
    source: EnterCrossing
    dest: RoomLook
    conditions:
      - {name: look_round_due, params: {camera: true, min_apart_m: 2.0}}
      - name: room_ahead_to_look
        params: {widths: 0.9, min_distance_m: 0.7, max_time_s: 15.0, default_width_m: 1.0}
  # ... unless a wall pair of another width is there: a corridor wider (or narrower) than the
  # remembered one after all (a corner into a 1.3 m corridor from a 0.8 m one, where Exit
  # Crossing ended before the pair came in view): drive on in it, its width its own.
  - name: OtherWidth
    source: EnterCrossing
    dest: Normal
    conditions:
      - name: crossing_unresolved
        params: {widths: 1.3, min_distance_m: 1.0, max_time_s: 15.0}
      - name: corridor_of_any_width
        params: {angle_tolerance_deg: 15.0, max_distance_m: 1.0, foot_span_deg: 10.0}
    before: [forget_crossing_depth, measure_width]
  - name: InRoom
    source: EnterCrossing
    dest: Room
    conditions:
      - name: crossing_unresolved
        params: {widths: 1.3, min_distance_m: 1.0, max_time_s: 15.0}
    before: [forget_room_track]
  # Back out of a room's mouth whose corridor ended: follow the wall from the mouth on.
  - name: BackInRoom
    source: EnterCrossing
    dest: Room
    conditions: [returning_to_room]
    before: [forget_room_track]

  # Replaying, the plan knows the mouth to leave this room by: straight there.
  - name: Shortcut
    source: Room
    dest: ToMouth
    conditions: [room_shortcut]
    before: [start_shortcut]  # ShortcutFailed's clock: Safety on the way does not restart it
  # In the mouth's corridor (where exploring had a wall pair), or past the mouth anyway.
  - name: MouthCorridor
    source: ToMouth
    dest: Normal
    conditions:
      - {name: at_mouth, params: {past_m: -0.3, max_off_m: 0.4, max_heading_deg: 45.0}}
      - name: corridor_of_any_width
        params: {angle_tolerance_deg: 15.0, max_distance_m: 1.0, foot_span_deg: 10.0}
    before: [leave_room, measure_width, forget_crossing_depth]
  # past_m small: a mouth exploring recorded heading the way it then turned from (a room's
  # corner into a corridor along its wall) has a wall a little way on; Normal and Enter
  # Crossing find the turn, ToMouth would drive on into Safety.
  - name: MouthPassed
    source: ToMouth
    dest: Normal
    conditions:
      - {name: past_mouth, params: {past_m: 0.1, max_off_m: 0.5, max_heading_deg: 45.0}}
    before: [leave_room, forget_crossing_depth]
  # Not there in good time (a pillar in the way, odometry drifted, a wall the way ran into and
  # Safety backed off from, again and again: max_safety times): along the wall after all. In
  # good time: seconds, or seconds_per_m per metre of a longer track (round a room's walls).
  - name: ShortcutFailed
    source: ToMouth
    dest: Room
    conditions:
      # restart_on_cut: a cut across to a later room or crossing of the way restarts the clock
      - name: crossing_overdue
        params: {seconds: 60.0, max_safety: 4, seconds_per_m: 6.0, restart_on_cut: true}
    before: [leave_room, forget_room_track]
  # Signs in rooms (the states above). Looking round once per place (min_apart_m from the
  # last look), with the camera on; a sign in view in the room, or while looking, decides.
  - name: SignInRoom
    source: [Room, RoomLook]
    dest: ToSign
    conditions:
      - name: room_sign
        # follow_signs: false ignores signs in rooms. The sign seen within recent_s, at most
        # max_distance_m away, pointing within axis_tolerance_deg of a maze axis, on a
        # corridor's wall: the beam to opposite_widths widths out from its face ends before (a
        # wall across, not the open room). The goal: a point of its lane before it, the nearest
        # of 0.5, 1, ... approach_widths corridor widths back whose way from PICO the laser sees
        # free, half_width_m either side (Safety's 0.30 m and a little), margin_m short of any
        # wall (default_width_m until a corridor width is known).
        params:
          {follow_signs: true, max_distance_m: 3.5, recent_s: 1.0, approach_widths: 1.5,
           opposite_widths: 1.3, half_width_m: 0.32, margin_m: 0.05, axis_tolerance_deg: 30.0,
           default_width_m: 1.0}
    before:
      - enter_room  # (in a room already: the same room, nothing changes)
      - aim_at_sign  # the sign room_sign found
  - name: LookRound
    source: Room
    dest: RoomLook
    conditions:
      - {name: look_round_due, params: {camera: true, min_apart_m: 2.0}}
  - name: LookedRoundInCrossing  # no sign: back to Enter Crossing, its time-out restarted
    source: RoomLook
    dest: EnterCrossing
    conditions:
      - {name: looked_round, params: {seconds: 10.5}}
      - {name: looked_from, params: {state: EnterCrossing}}  # Blind may have come between
    before: [resume_crossing]
  - name: LookedRound  # a full turn at angular_speed_rps: 2π / 0.6 rad/s
    source: RoomLook
    dest: Room
    conditions:
      - {name: looked_round, params: {seconds: 10.5}}
  - name: AtSignGoal
    source: ToSign
    dest: SignTurn
    conditions:
      - {name: at_sign_goal, params: {reach_m: 0.08}}
  - name: SignGoalLost
    source: [ToSign, SignTurn, SignLane]
    dest: Room
    conditions:
      - {name: sign_goal_lost, params: {seconds: 20.0}}
    before: [forget_room_track]
  - name: FacingSignWay
    source: SignTurn
    dest: SignLane
    conditions:
      - {name: facing_sign_way, params: {tolerance_deg: 3.0}}
  - name: SignMouth
    source: SignLane
    dest: Normal
    conditions:
      - name: corridor_of_any_width
        params: {angle_tolerance_deg: 15.0, max_distance_m: 1.0, foot_span_deg: 10.0}
    before: [leave_room, measure_width, forget_crossing_depth]
  - name: SignLaneBlocked
    source: SignLane
    dest: Room
    conditions:
      - {name: wall_ahead, params: {distance_m: 0.35, half_deg: 20.0}}
    before: [forget_room_track]

  - name: Circling
    source: Room
    dest: RoomTurn
    conditions: [circling]
    before:  # here, not on entering RoomTurn: back from Blind, the turn goes on as it was
      - {name: set_turn, params: {direction: left}}  # away from Room's side (right)
      - start_turn
  - name: TurnedAway
    source: RoomTurn
    dest: CrossRoom
    conditions:
      - name: turn_complete
        params: {min_fraction: 0.6, max_overshoot_deg: 30.0, axis_tolerance_deg: 5.0, axis_exact_deg: 2.0,
                 unreferenced_overshoot_deg: 0.0}
  - name: NextWall
    source: CrossRoom
    dest: Room
    conditions:
      - {name: wall_ahead, params: {distance_m: 0.35, half_deg: 20.0}}
    before: [forget_room_track]

  # Following the wall out of the room into a corridor known already — one of its mouths that
  # led to dead ends only, entered the way it was left by, or a mouth of a room lower on the
  # path (this room is that one again: EMC pick 9 s918848, the start room re-entered by a way
  # none of its mouths was recorded at, its one unexplored mouth passed by in Enter Crossing,
  # the wall track took the loop through the explored west part round again and again):
  # turn back, the wall's other side leads on past the mouth.
  - name: DeadMouthAhead
    source: Room
    dest: MouthTurn
    conditions:
      - name: corridor_of_any_width
        params: {angle_tolerance_deg: 15.0, max_distance_m: 1.0, foot_span_deg: 10.0}
      - {name: followed_at_least, params: {distance_m: 0.5, sample_m: 0.25}}
      - into_dead_mouth
    before:
      - skip_mouth  # the room keeps it (driving out of it again is no new mouth); turn: back
      - start_turn
  - name: MouthTurned
    source: MouthTurn
    dest: Room
    conditions:
      - name: turn_complete
        params: {min_fraction: 0.6, max_overshoot_deg: 30.0, axis_tolerance_deg: 5.0, axis_exact_deg: 2.0,
                 unreferenced_overshoot_deg: 0.0}
    before: [forget_room_track]  # the way back out runs beside the way in: no lap

  # A wall pair again: a corridor leaves the room here. Any width: the remembered one is the
  # last corridor's, not this one's.
  - name: RoomMouth
    source: Room
    dest: Normal
    conditions:
      - name: corridor_of_any_width
        params: {angle_tolerance_deg: 15.0, max_distance_m: 1.0, foot_span_deg: 10.0}
      - {name: followed_at_least, params: {distance_m: 0.5, sample_m: 0.25}}
    unless: [at_dead_mouth]  # the corridor just driven back out of: on along the wall
    before: [leave_room, measure_width, forget_crossing_depth]

  # Safety returns to the state it interrupted, once every minimum is beyond the release distance
  # (in a corridor narrower than 2 × 0.35 m: beyond middle_share of its half width, >= 0.31 m):
  # Drive Safe's shallow history, the child exited last (docs/machines.md). After crossing a
  # room, though, it goes on along the walls (Room), not across again.
  - name: SafeAfterCrossing
    source: Safety
    dest: Room
    conditions:
      - {name: came_from, params: {state: CrossRoom}}
      - clear_of_walls
    before: [forget_room_track]  # a new wall: its track afresh (else Circling at once again)
  - name: SafeBack
    source: Safety
    dest: history
    conditions: [clear_of_walls]
