# Decision Making — the seed's parent node. It embeds Drive Safe (included, not copied) and
# publishes the Drive message as the `drive` of each state: 1 drive between walls, 0 stop and
# turn, 2 exit the crossing. At the centre of a crossing it asks the Mapper for a direction and
# turns; at a dead end it turns back; in open space it has found the exit.
#
# Retune one value for a run with --set, e.g.
#   --set decision_making.states.AtCrossing.on_enter.choose_direction.params.strategy=left_first
#   --set decision_making.transitions.GiveUp.unless.retries_left.params.max_count=1
# The time limit is the run's (machines/run.yaml's run.episode.max_time_s, or --max-time).
#
# Guard order (docs/machines.md): transitions on DriveSafe here preempt Drive Safe's own;
# '*' transitions (every non-final state) come first of all.
name: DecisionMaking
description: Explore the maze crossing by crossing until open space (the exit) is reached.
# The conditions, actions and controllers named below (and the `drive` state key).
library: [pico_fsm.behaviour.library]
# Parameters for every use in this file (a use's own params override them).
defaults:
  view_unusable: {max_dropout_fraction: 0.02, max_scan_age_s: 0.06, hold_s: 0.1}
  time_limit: {max_time_s: 0.0}  # 0: the run's limit (run.episode.max_time_s / --max-time)
initial: DriveSafe

states:
  - name: DriveSafe
    description: Drive message 1 (or 2 right after a turn) — Drive Safe drives.
    include: drive_safe.yaml

  - name: AtCrossing
    description: Centre of a crossing reached — stop, record its type, ask the Mapper.
    drive: 0
    controller: stop
    on_enter:
      - record_crossing
      # An opening ahead must read free this far (±half_deg) at the centre — a real arm goes on
      # a cell beyond the crossing's half (>= 0.35 + 0.7 m) —, else the crossing is its type
      # without it: a corner into an arm wider than the corridor came by read "free ahead" at
      # its far wall, and PICO went on into it
      - name: check_ahead
        params: {min_free_m: 0.95, half_deg: 5.0}
      - mark_crossing  # where it is, for Exit Crossing's away_from_crossing
      - name: choose_direction
        params:
          strategy: right_first  # right_first, left_first, straight_first, first_exit, balanced, random
          # A crossing whose odometry position lies this near one on the Mapper's path is that
          # crossing again (a loop): more than the odometry drift around a loop, less than a cell.
          loop_tolerance_m: 0.5
          # Returning from a dead end, a crossing farther than this from the node returned to is
          # one driven through unnoticed on the way out: it becomes a node (ahead = came from).
          return_tolerance_m: 0.5
          # Take an unexplored opening the laser sees open space through first (the exit): at
          # least open_space_fraction of the beams within ±open_space_sector_deg of it read
          # beyond open_space_beyond_m (longer than any maze; the Hokuyo reaches 30 m). Only the
          # exit lets a beam out: a sector as narrow as the exit's gap seen from the crossing
          # before it (a cell's gap 1.3 m away spans ±17°; ±25° missed it and PICO explored the
          # other way first).
          prefer_open_space: true
          open_space_beyond_m: 20.0
          open_space_sector_deg: 12.0
          open_space_fraction: 0.9
          # Arrow signs (the camera on: --set robot.camera.enabled=true): then the way a sign
          # confirmed by the Vision node points, when it is one of the unexplored openings —
          # the nearest sign of this crossing that has not decided before: in corridor widths,
          # at most sign_ahead_widths ahead (the far wall, or the next cell's), at most
          # sign_behind_widths behind and sign_lateral_widths to a side (the crossing's side
          # walls), its direction within sign_axis_tolerance_deg of a quarter turn.
          follow_signs: true
          sign_ahead_widths: 2.0
          sign_behind_widths: 1.2
          sign_lateral_widths: 0.8
          sign_axis_tolerance_deg: 30.0
          # A dead end seen from the crossing is not driven: an unexplored opening whose far
          # wall reads at most dead_end_max_depth_m away, every beam within ±dead_end_sector_deg
          # of its axis that ends dead_end_from_m or more along it (past the crossing: half the
          # widest corridor and a margin) ending within dead_end_half_width_m of the axis and
          # within dead_end_wall_margin_m of its side wall's line (no gap a corridor could
          # leave by), the far wall near enough for a gap of dead_end_min_gap_m (the narrowest
          # corridor) to show behind that line, is recorded a dead end (code 4) at once. A beam
          # that does not read leaves the opening open; the one a sign points down is followed.
          # Seeds 0-2, EMC picks 1/4/5/8/9: mean ratio 1.710/1.990/2.166/2.158/2.069 ->
          # 1.642/1.973/2.132/2.147/2.058, pick 5 61 -> 62/63 exits, no contacts; grid 1.385 -> 1.292.
          dead_ends_seen: true
          dead_end_max_depth_m: 6.0
          dead_end_from_m: 0.85
          dead_end_half_width_m: 1.0
          dead_end_sector_deg: 45.0
          dead_end_wall_margin_m: 0.1
          dead_end_min_gap_m: 0.7
          dead_end_min_line_m: 0.25
          # The far wall is the nearest reading within ±dead_end_axis_window_deg of the axis; a
          # beam more than dead_end_beyond_m past it is a gap; the side walls' lines are read
          # from beams ending dead_end_corner_m or more short of it; up to
          # dead_end_view_slack_deg of the sector may lie out of view, and the outermost
          # dead_end_edge_deg of the view (the body blocks them) are left out.
          dead_end_axis_window_deg: 2.0
          dead_end_beyond_m: 0.3
          dead_end_corner_m: 0.2
          dead_end_view_slack_deg: 15.0
          dead_end_edge_deg: 6.0
          # ... but not the last unexplored opening: turned back at a corner by a view, PICO left
          # the crossing the way it came in and got lost in the corner (EMC pick 10 s825332 s0:
          # timeout; pick 5 s153218 4.9 -> 8.2): that one is driven, as before.
          dead_end_keep_last: true
          # Then, of the unexplored openings, the strategy chooses among those that read free
          # along their maze axis within deepest_margin_m of the farthest (off: all of them;
          # on, seed 0 of EMC picks 0-6: mean ratio 1.733 -> 1.742, mixed, pick 3 1.51 -> 1.63).
          deepest_first: false
          deepest_margin_m: 0.5
          deepest_window_deg: 2.0  # an opening's reading: the nearest within ± this of its axis
      # For the mapped graph (a replay's shortest way): how far each opening reads free along
      # its maze axis (the nearest beam within ±window_deg). Two crossings the views show a way
      # between — one straight down an opening of the other, within lateral_m of its line, or
      # round a corner where two openings' views meet — are linked if the view reaches within
      # short_m of the far crossing (the corner), the link at most max_link_m long (two 2-cell arms
      # of 1.4 m corridors and their crossings' half-widths: 6 m was too short).
      - name: record_view
        params: {window_deg: 2.0, lateral_m: 0.35, short_m: 0.15, max_link_m: 8.0}

  - name: Turning
    description: Drive message 0 — turn on the spot towards the chosen opening.
    drive: 0
    controller: turn_in_place
    params:
      angular_speed_rps: 0.8
      min_angular_rps: 0.25
      slow_within_deg: 25.0     # slow down over the last degrees of the odometry target
    on_enter: [start_turn]

  - name: TurnBack
    description: Dead end — turn 180° and drive back (the Mapper marks the branch).
    drive: 0
    controller: turn_in_place
    params:
      angular_speed_rps: 0.8
      min_angular_rps: 0.25
      slow_within_deg: 25.0
    on_enter: [record_crossing, mark_crossing, turn_back, start_turn]

  - name: Exit
    description: >-
      Open space — drive straight on out of the maze's mouth (the simulator says when PICO is
      out); walls in view again: the belief was wrong, back to exploring.
    drive: 1
    controller: drive_out
    params:
      speed_mps: 0.2
      stop_distance_m: 0.3      # anything this near ahead: stop (the belief was wrong)
      view_deg: 30.0

  - name: BackOff
    description: No progress — creep back and decide again (a bounded number of times).
    drive: 1
    controller: back_off
    params:
      speed_mps: 0.1            # blind backwards (the laser sees 270° ahead): 1 s, 10 cm
      angular_rps: 0.4          # turning away from the nearest thing seen
      body_radius_m: 0.2        # robot.yaml footprint_diameter_m / 2
      rear_margin_m: 0.15       # something seen this near the path backwards: only turn
    on_enter:
      - {name: count, params: {counter: back_offs}}
      - restart_progress
  - name: Blind
    description: >-
      The laser's view is unusable (dropouts, a frozen laser, missing scans) — stop and wait for
      clean scans, then go on in the state it interrupted.
    drive: 1
    controller: stop
    on_enter: [mark_blind]  # a look round interrupted leaves the time blind out
  - name: Stuck
    description: No odometry progress for too long.
    drive: 0
    outcome: stuck
  - name: TimedOut
    description: The simulated-time limit was reached.
    drive: 0
    outcome: timeout

transitions:
  - name: TimeLimit
    source: '*'
    dest: TimedOut
    conditions: [time_limit]  # the run's limit (run.episode.max_time_s / --max-time)

  # No progress: back off and decide again, up to max_count times; then give up (Stuck).
  - name: NoProgress
    source: '*'
    dest: BackOff
    conditions:
      - name: stuck
        params: {window_s: 5.0, min_progress_m: 0.05, min_turn_deg: 10.0}
  - name: GiveUp
    source: BackOff
    dest: Stuck
    unless:
      - name: retries_left
        params: {counter: back_offs, max_count: 3}
  - name: BackedOff
    source: BackOff
    dest: DriveSafe
    conditions:
      - {name: time_in_state_over, params: {seconds: 1.0}}

  # A view PICO cannot trust (robot.yaml's faults make these): stop before anything reads it,
  # go on where it was once the scans have been clean for hold_s. Its limits are one entry of
  # defaults: above (hold_s: at least the averaging's depth, perception.averaging.scans / 40 Hz).
  # Not from Safety: it creeps away from the wall at 5 cm/s and returns to the state it
  # interrupted (Drive Safe's history), which leaving Drive Safe for Blind would overwrite —
  # back in Normal in the middle of the crossing just turned in, PICO took it for a new one
  # (with dropouts every Safety near a crossing made a phantom node in the Mapper).
  - name: LaserBlind
    source: [DriveSafe_Normal, DriveSafe_EnterCrossing, DriveSafe_ExitCrossing, DriveSafe_Room,
             DriveSafe_RoomTurn, DriveSafe_MouthTurn, DriveSafe_CrossRoom, DriveSafe_ToMouth,
             DriveSafe_RoomLook,
             DriveSafe_ToSign, DriveSafe_SignTurn, DriveSafe_SignLane, Exit]
    dest: Blind
    conditions: [view_unusable]
  - name: SeeingOut
    source: Blind
    dest: Exit
    conditions: [{name: came_from, params: {state: Exit}}]
    unless: [view_unusable]
  # Back in the Drive Safe state Blind interrupted (its shallow history: the child left last),
  # as it was: a turn away from an island goes on (Circling set it), a room's wall track too.
  - name: Seeing
    source: Blind
    dest: DriveSafe.history
    unless: [view_unusable]

  - name: OpenSpace
    source: DriveSafe
    dest: Exit
    conditions:
      - name: open_space
        params: {pattern: open_space}

  # Walls ahead again: not the outside after all (a room, a wide crossing): explore on.
  - name: WallsAgain
    source: Exit
    dest: DriveSafe
    unless:
      - name: sees_open_space
        params: {view_deg: 45.0, beyond_m: 6.5, fraction: 0.8}

  # ... but not in a room with none of its mouths being explored, once PICO has turned back at
  # max_turn_backs dead ends in it: a pocket of the room (too wide for a wall pair) that the
  # wall followed leads round and out of. Turned back each time, the wall followed the other
  # way led into the same pocket again (EMC pick 10 s825332, 450 s). Never turned back there,
  # pick 11 s542743 timed out (6.7 x before); with 1 it exits at 593 s (7.9 x); with 2 it is
  # as before (6.7 x) but pick 10 s825332 s0 times out again.
  - name: DeadEnd
    source: DriveSafe
    dest: TurnBack
    conditions:
      - name: dead_end
        params: {pattern: dead_end}
    unless:
      - {name: in_room_pocket, params: {max_turn_backs: 1}}

  - name: CrossingCentre
    source: DriveSafe_EnterCrossing
    dest: AtCrossing
    conditions: [at_crossing_centre]

  # Replaying: the way turns at a node exploring only saw (a crossing it drove through
  # uncounted, a corner two views met at): turn there (at most ahead_m short of it, reach_m past
  # or aside), a centre found or not. Not from Normal: Normal hands over to Enter Crossing where
  # the corridor's wall pair ends, well before a crossing's centre, so Normal at a node means a
  # wall pair on both sides there — the node's odometry is off by half a width or more, and the
  # turn would go into a wall (it never fired in the scenario suite).
  - name: PlannedTurn
    source: DriveSafe_EnterCrossing
    dest: Turning
    conditions: [{name: planned_turn, params: {reach_m: 0.25, ahead_m: 0.02}}]
    before: [mark_crossing, take_planned_turn]  # the turn planned_turn found
  # ... and at any node the way turns at when Enter Crossing found no centre there (InRoom's
  # test, tried before it): after Safety on a straight-through crossing, Enter Crossing ran on
  # to the corner after it unresolved and took it for a room; Room's wall following turned PICO
  # back and the plan never recovered (EMC pick 2 s260159: 3.5 x, two replays not out).
  - name: PlannedTurnUnresolved
    source: DriveSafe_EnterCrossing
    dest: Turning
    conditions:
      - name: crossing_unresolved
        params: {widths: 1.3, min_distance_m: 1.0, max_time_s: 15.0, default_width_m: 1.0}
      - {name: planned_turn_at_any_node, params: {reach_m: 0.5, ahead_m: 0.5}}
    before: [mark_crossing, take_planned_turn]

  # Replaying, the plan can no longer be followed (pico_fsm/behaviour/fallback.py): a crossing
  # without the opening the way leaves by, a dead end or a room the way does not cross (one
  # crossed along its wall after its shortcut failed, ShortcutFailed), or longer on the way
  # than margin_s plus seconds_per_m per metre of it. Plan the way again over the mapped graph
  # from where PICO is (replan_or_explore: from the node within within_m, what was found shut
  # avoided; at most max_replans times a run), else explore from here as a first run does: a
  # fresh Mapper, its start where PICO is, takes the plan's place. The state begins again with
  # it (the crossing chosen at, the dead end turned back from, the room followed round).
  - name: LostAtCrossing
    source: AtCrossing
    dest: AtCrossing
    conditions: [{name: replay_lost, params: &lost {seconds_per_m: 12.0, margin_s: 60.0}}]
    before:  # the reason replay_lost found
      # room_shuts_passage: lost in a room off the way, the passage that led into it is shut
      - name: replan_or_explore
        params: &replan {max_replans: 2, within_m: 0.6, room_within_m: 3.0, room_shuts_passage: true}
  - name: LostAtDeadEnd
    source: TurnBack
    dest: TurnBack
    conditions: [{name: replay_lost, params: *lost}]
    before:
      - {name: replan_or_explore, params: *replan}
  - name: LostInRoom
    source: DriveSafe_Room
    dest: DriveSafe_Room
    conditions: [{name: replay_lost, params: *lost}]
    before:
      - forget_room_track
      - {name: replan_or_explore, params: *replan}

  - name: GoAhead
    source: AtCrossing
    dest: DriveSafe_ExitCrossing
    conditions: [going_ahead]

  - name: StartTurn
    source: AtCrossing
    dest: Turning
    unless: [going_ahead]

  - name: TurnDone
    source: Turning
    dest: DriveSafe_ExitCrossing
    conditions:
      - name: turn_complete
        # with the heading reference: also within axis_tolerance_deg of the maze axis aimed
        # for (or within axis_exact_deg alone); without it, at the latest unreferenced_overshoot_deg
        # past the target by odometry (the minima never agreeing, it ran on 30° and PICO left on
        # a slant with no axis to hold: EMC pick 10 s149414 s0, replay 1.34 x; 1.04 with 0)
        params: {min_fraction: 0.6, max_overshoot_deg: 30.0, axis_tolerance_deg: 5.0, axis_exact_deg: 2.0,
                 unreferenced_overshoot_deg: 0.0}

  - name: TurnedBack
    source: TurnBack
    dest: DriveSafe_ExitCrossing
    conditions:
      - name: turn_complete
        params: {min_fraction: 0.6, max_overshoot_deg: 30.0, axis_tolerance_deg: 5.0, axis_exact_deg: 2.0,
                 unreferenced_overshoot_deg: 0.0}
