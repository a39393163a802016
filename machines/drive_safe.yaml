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

  - name: Room
    description: >-
      An open area — walls in view, but no corridor pair and no crossing pattern: follow the wall
      on the strategy's side past every mouth, into each corridor in turn (the Mapper keeps the
      room as one node whose branches are its mouths).
    drive: 1
    controller: follow_wall
    params:
      side: right                # the strategy's side: right for right_first, left for left_first
      distance_m: 0.45           # laser to the followed wall
      beta: 2.0                  # 1/m: the seed's exponential decay towards that distance
      gain: 2.0                  # 1/s
      speed_mps: 0.2
      max_angular_rps: 0.8
      max_heading_deg: 35.0
      slow_down: 0.6
      wall_from_deg: 15.0        # the followed wall: the nearest range this far off ahead ...
      wall_to_deg: 135.0         # ... up to here, on the side
      lost_beyond_m: 1.2         # no wall that near on the side: straight on along the axis
      front_half_deg: 20.0       # a wall within front_turn_m in ±this ahead: turn on the spot
      front_turn_m: 0.6
      turn_rps: 0.6
      axis_gain: 2.0
    on_enter: [enter_room]

  - name: Safety
    description: Safety Driving — a minimum too close; creep away from it, then go back.
    drive: 1
    controller: safety_escape
    params:
      speed_mps: 0.05
      angular_rps: 0.4
      max_distance_m: 1.0
      raw_window_deg: 5.0        # running median of the latest raw scan (see wall_too_close)
      corner_margin_m: 0.08

transitions:
  - name: ToSafety
    source: [Normal, EnterCrossing, ExitCrossing, Room]
    dest: Safety
    conditions:
      - name: wall_too_close
        # laser to wall: 10 cm of body clearance. The averaged ranges smear a narrow wall end
        # several cm too far; where a running median of the latest raw scan over raw_window_deg
        # reads more than corner_margin_m nearer, that is used instead (a dust burst is narrower).
        params: {safety_distance_m: 0.30, raw_window_deg: 5.0, corner_margin_m: 0.08}

  - name: CrossingAhead
    source: Normal
    dest: EnterCrossing
    conditions:
      - name: entering_crossing
        params: {angle_tolerance_deg: 15.0, max_distance_m: 1.0}
    before:  # the width of the corridor PICO leaves, for one-wall centring in the crossing
      - name: remember_width
        params: {angle_tolerance_deg: 15.0, max_distance_m: 1.0, side_window_deg: 50.0}
      - mark_entry  # where the corridor ended: crossing_unresolved, a room's mouth

  - name: BetweenWalls
    source: [EnterCrossing, ExitCrossing]
    dest: Normal
    conditions:
      - name: between_walls
        params: {angle_tolerance_deg: 15.0, max_distance_m: 1.0}

  # The new path has no wall pair (a wall on one side only: the next crossing follows at once):
  # once clear of the crossing just left, Enter Crossing looks for the next one's centre.
  - name: NextCrossing
    source: ExitCrossing
    dest: EnterCrossing
    conditions:
      - name: away_from_crossing
        params: {widths: 0.75}  # × the remembered corridor width from the last crossing centre
    before: [mark_entry]

  # No crossing centre where one should long have been: an open area (a room), or a crossing
  # too wide for the remembered width. Follow the wall instead.
  - name: InRoom
    source: EnterCrossing
    dest: Room
    conditions:
      - name: crossing_unresolved
        params: {widths: 1.3, min_distance_m: 1.0, max_time_s: 15.0}

  # A wall pair again: a corridor leaves the room here. Any width: the remembered one is the
  # last corridor's, not this one's.
  - name: RoomMouth
    source: Room
    dest: Normal
    conditions:
      - name: corridor_of_any_width
        params: {angle_tolerance_deg: 15.0, max_distance_m: 1.0}
    before: [leave_room, measure_width]

  # Safety returns to the state it interrupted, once every minimum is beyond the release distance
  # (in a corridor narrower than 2 × 0.35 m: beyond middle_share of its half width, >= 0.31 m).
  - name: SafeToNormal
    source: Safety
    dest: Normal
    conditions:
      - {name: came_from, params: {state: Normal}}
      - {name: clear_of_walls, params: {release_distance_m: 0.35, middle_share: 0.95, min_release_m: 0.31, raw_window_deg: 5.0, corner_margin_m: 0.08}}
  - name: SafeToEnter
    source: Safety
    dest: EnterCrossing
    conditions:
      - {name: came_from, params: {state: EnterCrossing}}
      - {name: clear_of_walls, params: {release_distance_m: 0.35, middle_share: 0.95, min_release_m: 0.31, raw_window_deg: 5.0, corner_margin_m: 0.08}}
  - name: SafeToExit
    source: Safety
    dest: ExitCrossing
    conditions:
      - {name: came_from, params: {state: ExitCrossing}}
      - {name: clear_of_walls, params: {release_distance_m: 0.35, middle_share: 0.95, min_release_m: 0.31, raw_window_deg: 5.0, corner_margin_m: 0.08}}
  - name: SafeToRoom
    source: Safety
    dest: Room
    conditions:
      - {name: came_from, params: {state: Room}}
      - {name: clear_of_walls, params: {release_distance_m: 0.35, middle_share: 0.95, min_release_m: 0.31, raw_window_deg: 5.0, corner_margin_m: 0.08}}
