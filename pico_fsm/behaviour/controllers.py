"""The seed's Drive Safe node: one controller per state, each a pure function of ``pico``.

Sign conventions: ``angular_z`` > 0 turns left (counter-clockwise); the offset p is how far PICO
is to the right of the path's middle, the heading ψ its yaw relative to the path (+ left); see
:mod:`pico_fsm.behaviour.geometry`. Every law below is ω = K·(ψ_desired − ψ), with
ψ_desired = asin(βp/√(1+β²p²)) (the seed's exponential decay towards the middle).

Why these default gains (Normal Driving): linearised, p'' + K p' + vKβ p = 0, critically damped
at K = 4vβ. With v = 0.3 m/s and β = 1.5 /m that is K = 1.8; K = 3.0 is well over-damped (no
overshoot) while K·τ stays far below 1/e for the ≈ 0.06 s lag of the 5-scan averaging, so the
delayed heading loop does not ring either. tests/test_behaviour_controllers.py checks it in
closed loop.
"""

from __future__ import annotations

import math

import numpy as np

from pico_fsm.behaviour.compass import axis_error, axis_of, axis_within, error_to
from pico_fsm.behaviour.geometry import (
    HALF_PI,
    closest,
    corridor_state,
    desired_heading,
    minima_in,
    near_minima,
    nearest_obstacle,
    nearest_to_angle,
    one_wall_state,
    pair_state,
    percept_safety_ranges,
    scan_points,
    sector,
    wall_feet,
    wall_pair,
    wrap_angle,
)
from pico_fsm.behaviour.model import Pico
from pico_fsm.behaviour.registry import library
from pico_fsm.messages import STOP, Extremum, Percept, Twist

# The direction of each choice as a turn on the spot; "back" turns counter-clockwise.
TURN_TARGET_RAD = {"ahead": 0.0, "left": HALF_PI, "right": -HALF_PI, "back": math.pi}


def _clip(value: float, limit: float) -> float:
    return max(-limit, min(limit, value))


def _minima(pico: Pico, max_distance_m: float) -> tuple[Extremum, ...]:
    if pico.percept is None:
        return ()
    return near_minima(pico.percept.extrema.minima, max_distance_m)


def _feet(pico: Pico, minima: tuple[Extremum, ...], foot_span_deg: float) -> tuple[Extremum, ...]:
    """The minima that are feet of straight walls (not an opening's corner)."""
    if pico.percept is None:
        return ()
    p = pico.percept
    return wall_feet(minima, p.ranges, p.angles, math.radians(foot_span_deg))


def steer(
    offset_m: float, heading_rad: float, beta: float, gain: float, max_heading_deg: float
) -> float:
    """ω (rad/s, uncapped) that brings PICO to the middle of the path: K·(ψ_desired − ψ)."""
    return gain * (desired_heading(offset_m, beta, math.radians(max_heading_deg)) - heading_rad)


def drive(omega: float, speed_mps: float, max_angular_rps: float, slow_down: float) -> Twist:
    """Cap ω and slow down while turning hard (``slow_down`` of the speed at full ω)."""
    w = _clip(omega, max_angular_rps)
    share = abs(w) / max_angular_rps if max_angular_rps > 0.0 else 0.0
    return Twist(linear_x=max(0.0, speed_mps * (1.0 - slow_down * share)), angular_z=w)


def turned_rad(pico: Pico) -> float:
    """How far PICO has turned since ``start_turn``, in the direction of the chosen turn (rad).

    Odometry yaw is wrapped; the result lies in [−60°, 300°) so a small wobble the wrong way at
    the start is not read as a nearly full turn.
    """
    start = pico.memory.turn_start_yaw
    if start is None or pico.percept is None:
        return 0.0
    sign = -1.0 if pico.memory.turn_choice == "right" else 1.0
    diff = sign * wrap_angle(pico.percept.odometry.yaw - start)
    lead = math.radians(60.0)
    return (diff + lead) % (2.0 * math.pi) - lead


def off_axis_rad(pico: Pico) -> float | None:
    """How far PICO is turned off the nearest maze axis, once the heading reference is known."""
    drift = pico.memory.yaw_drift_rad
    if drift is None or pico.percept is None:
        return None
    return axis_error(pico.percept.odometry.yaw, drift)


def turn_target_error(pico: Pico) -> float | None:
    """How far PICO still is from the maze axis the turn aims for (rad, + left of it): the axis
    nearest the heading at ``start_turn``, turned by the choice. None without a reference."""
    mem, drift = pico.memory, pico.memory.yaw_drift_rad
    if mem.turn_start_yaw is None or drift is None or pico.percept is None:
        return None
    target = axis_of(mem.turn_start_yaw, drift) + TURN_TARGET_RAD.get(mem.turn_choice or "", 0.0)
    return error_to(pico.percept.odometry.yaw, drift, target)


def pair_between_walls(
    pico: Pico,
    angle_tolerance_deg: float,
    max_distance_m: float,
    width_tolerance: float,
    foot_span_deg: float,
) -> tuple[Extremum, Extremum] | None:
    """The seed's between-walls pair (:func:`wall_pair`) against the remembered width."""
    if pico.percept is None:
        return None
    return wall_pair(
        pico.percept,
        angle_tolerance_deg,
        max_distance_m,
        pico.memory.corridor_width_m,
        width_tolerance,
        foot_span_deg,
    )


def corridor_middle_xy(
    pico: Pico, angle_tolerance_deg: float, max_distance_m: float, foot_span_deg: float
) -> tuple[float, float] | None:
    """The point of the corridor's centre line beside PICO (odometry), from the wall pair of any
    width PICO is between (the seed's posFromMiddle = width/2 − d_right, square to PICO's
    heading): where PICO is in a mouth, whichever side of it it drives on. None: no pair."""
    pair = pair_between_walls(pico, angle_tolerance_deg, max_distance_m, 0.0, foot_span_deg)
    if pair is None or pico.percept is None:
        return None
    _, offset, _ = corridor_state(pair[0], pair[1])
    pose = pico.percept.odometry
    # offset > 0: PICO is right of the middle; the middle lies that far to its left.
    return pose.x - offset * math.sin(pose.yaw), pose.y + offset * math.cos(pose.yaw)


def mouth_xy(
    pico: Pico, angle_tolerance_deg: float, max_distance_m: float, foot_span_deg: float
) -> tuple[float, float]:
    """The point a room's mouth is known by: the corridor's centre line beside PICO
    (:func:`corridor_middle_xy`), PICO's own position without a wall pair."""
    middle = corridor_middle_xy(pico, angle_tolerance_deg, max_distance_m, foot_span_deg)
    if middle is not None or pico.percept is None:
        return middle or (0.0, 0.0)
    pose = pico.percept.odometry
    return pose.x, pose.y


def hold_axis(
    pico: Pico,
    guard_deg: float,
    axis_gain: float,
    speed_mps: float,
    max_angular_rps: float,
    slow_down: float,
    axis_rad: float | None = None,
) -> Twist | None:
    """Turn back towards the maze axis when PICO is more than ``guard_deg`` off it (else None):
    the nearest axis, or ``axis_rad`` (a drift-corrected yaw, ``compass.axis_of``) if given.

    The crossing laws steer by minima that, in a wide crossing or a room, may be a far corner
    seen at a slant: they can lead PICO on a diagonal. The heading reference bounds that.
    """
    err = off_axis_rad(pico)
    drift = pico.memory.yaw_drift_rad
    if axis_rad is not None and drift is not None and pico.percept is not None:
        err = error_to(pico.percept.odometry.yaw, drift, axis_rad)
    if err is None or abs(err) <= math.radians(guard_deg):
        return None
    return drive(-axis_gain * err, speed_mps, max_angular_rps, slow_down)


def straight_on(pico: Pico, axis_gain: float, speed_mps: float, max_angular_rps: float) -> Twist:
    """No wall to steer by: straight on, along the maze axis when the reference is known."""
    err = off_axis_rad(pico)
    if err is None:
        return Twist(linear_x=speed_mps)
    return Twist(linear_x=speed_mps, angular_z=_clip(-axis_gain * err, max_angular_rps))


def corner_pair(
    minima: tuple[Extremum, ...], corner_min_deg: float, corner_max_deg: float
) -> tuple[Extremum, Extremum] | None:
    """The nearest minimum ahead-left and ahead-right (the seed's "two front minima")."""
    lo, hi = math.radians(corner_min_deg), math.radians(corner_max_deg)
    left = closest(minima_in(minima, lo, hi))
    right = closest(minima_in(minima, -hi, -lo))
    return (left, right) if left is not None and right is not None else None


@library.controller("follow_corridor")
def follow_corridor(
    pico: Pico,
    beta: float = 1.5,
    gain: float = 3.0,
    speed_mps: float = 0.3,
    max_angular_rps: float = 1.0,
    angle_tolerance_deg: float = 15.0,
    max_distance_m: float = 1.0,
    max_heading_deg: float = 30.0,
    slow_down: float = 0.5,
    width_tolerance: float = 0.25,
    foot_span_deg: float = 10.0,
) -> Twist:
    """Normal Driving: centre between the two walls ~180° apart (the seed's exponential decay).

    beta (1/m) sets how fast the offset decays per metre driven, gain (1/s) how hard the heading
    follows; without a wall pair PICO drives straight on, slowly. The pair is chosen as in
    ``between_walls`` (same tolerances).
    """
    pair = pair_between_walls(
        pico, angle_tolerance_deg, max_distance_m, width_tolerance, foot_span_deg
    )
    if pair is None:
        return Twist(linear_x=0.5 * speed_mps)
    _, offset, heading = corridor_state(*pair)
    return drive(
        steer(offset, heading, beta, gain, max_heading_deg), speed_mps, max_angular_rps, slow_down
    )


@library.controller("enter_crossing")
def enter_crossing(
    pico: Pico,
    beta: float = 1.5,
    gain: float = 3.0,
    speed_mps: float = 0.2,
    max_angular_rps: float = 0.8,
    max_distance_m: float = 1.2,
    front_window_deg: float = 15.0,
    side_window_deg: float = 20.0,
    corner_min_deg: float = 10.0,
    corner_max_deg: float = 80.0,
    default_width_m: float = 1.0,
    max_heading_deg: float = 30.0,
    slow_down: float = 0.5,
    max_wall_factor: float = 0.75,
    foot_span_deg: float = 10.0,
    axis_guard_deg: float = 12.0,
    axis_gain: float = 2.0,
    hold_entry_axis: bool = True,
) -> Twist:
    """Enter Crossing: drive straight into the middle of the crossing (the seed's three cases).

    Wall ahead (a minimum near 0°): keep it at 0°. One side wall only (near ±90°): centre on it
    with the remembered corridor width (a wall foot within ``max_wall_factor`` × width).
    Otherwise: centre between the two front corner minima. More than ``axis_guard_deg`` off the
    maze axis (heading reference): turn back to it first (``hold_axis``) — with
    ``hold_entry_axis`` to the axis of the corridor PICO entered by (``mark_entry``), not the
    nearest: a Safety escape off a corner can turn PICO past 45°, and a crossing reached facing
    another arm is recorded in the wrong frame (its real way on taken for the way back).
    """
    axis = pico.memory.entry_axis_rad if hold_entry_axis else None
    guarded = hold_axis(
        pico, axis_guard_deg, axis_gain, speed_mps, max_angular_rps, slow_down, axis
    )
    if guarded is not None:
        return guarded
    minima = _minima(pico, max_distance_m)
    front = nearest_to_angle(minima, 0.0, math.radians(front_window_deg))
    if front is not None:
        return drive(gain * front.angle, speed_mps, max_angular_rps, slow_down)
    width = pico.memory.corridor_width_m or default_width_m
    # A side wall is the foot of a straight wall near ±90° at a plausible distance for this
    # corridor (not a far wall seen through an opening, not the end of the wall just left).
    walls = _feet(pico, minima_in(minima, -math.inf, math.inf, 0.0, max_wall_factor * width),
                  foot_span_deg)  # fmt: skip
    window = math.radians(side_window_deg)
    left = nearest_to_angle(walls, HALF_PI, window)
    right = nearest_to_angle(walls, -HALF_PI, window)
    if left is not None and right is not None:
        if abs(left.angle - HALF_PI) <= abs(right.angle + HALF_PI):
            right = None
        else:
            left = None
    if right is not None:
        offset, heading = one_wall_state(right, "right", width)
    elif left is not None:
        offset, heading = one_wall_state(left, "left", width)
    else:
        corners = corner_pair(minima, corner_min_deg, corner_max_deg)
        if corners is None:
            return straight_on(pico, axis_gain, speed_mps, max_angular_rps)
        offset, heading = pair_state(*corners)
    return drive(
        steer(offset, heading, beta, gain, max_heading_deg), speed_mps, max_angular_rps, slow_down
    )


@library.controller("turn_in_place")
def turn_in_place(
    pico: Pico,
    angular_speed_rps: float = 0.8,
    min_angular_rps: float = 0.25,
    slow_within_deg: float = 25.0,
) -> Twist:
    """Turn on the spot towards the chosen direction (Drive 0): left, right, or back (180° ccw).

    Slows down over the last ``slow_within_deg`` of the odometry target so the (lagging)
    turn-complete minima are not overshot; never below ``min_angular_rps`` until the turn-complete
    condition ends the state.
    """
    choice = pico.memory.turn_choice
    target = TURN_TARGET_RAD.get(choice or "ahead", 0.0)
    if target == 0.0:
        return STOP
    remaining = abs(target) - turned_rad(pico)
    to_axis = turn_target_error(pico)
    if to_axis is not None and abs(to_axis) < math.radians(slow_within_deg):
        remaining = -math.copysign(1.0, target) * to_axis  # the maze axis, not odometry's count
    ramp = max(0.0, remaining) / math.radians(slow_within_deg) if slow_within_deg > 0 else 1.0
    speed = max(min_angular_rps, min(angular_speed_rps, angular_speed_rps * ramp))
    return Twist(angular_z=math.copysign(speed, target))


@library.controller("exit_crossing")
def exit_crossing(
    pico: Pico,
    beta: float = 1.5,
    gain: float = 2.0,
    speed_mps: float = 0.2,
    max_angular_rps: float = 0.8,
    max_distance_m: float = 1.2,
    side_window_deg: float = 20.0,
    corner_min_deg: float = 10.0,
    corner_max_deg: float = 80.0,
    max_heading_deg: float = 30.0,
    slow_down: float = 0.5,
    foot_span_deg: float = 10.0,
    axis_guard_deg: float = 12.0,
    axis_gain: float = 2.0,
    hold_exit_within_deg: float = 60.0,
) -> Twist:
    """Exit Crossing: drive straight out into the new path after the turn.

    Two front corner minima (near ±45°): centre between them. Else a wall minimum near −90° or
    +90°: keep it there (heading only: the new path's width is unknown). Else straight on. More
    than ``axis_guard_deg`` off the maze axis (heading reference): back to it first — the axis
    the turn ended on (``mark_exit_axis``) while PICO is within ``hold_exit_within_deg`` of it
    (a Safety escape turned it less than that), else the nearest.
    """
    axis = pico.memory.exit_axis_rad
    p, drift = pico.percept, pico.memory.yaw_drift_rad
    if axis is not None:
        axis = (
            None
            if p is None or drift is None
            else axis_within(p.odometry.yaw, drift, axis, hold_exit_within_deg)
        )
    guarded = hold_axis(
        pico, axis_guard_deg, axis_gain, speed_mps, max_angular_rps, slow_down, axis
    )
    if guarded is not None:
        return guarded
    minima = _minima(pico, max_distance_m)
    corners = corner_pair(minima, corner_min_deg, corner_max_deg)
    if corners is not None:
        offset, heading = pair_state(*corners)
        omega = steer(offset, heading, beta, gain, max_heading_deg)
        return drive(omega, speed_mps, max_angular_rps, slow_down)
    window = math.radians(side_window_deg)
    feet = _feet(pico, minima, foot_span_deg)
    left = nearest_to_angle(feet, HALF_PI, window)
    right = nearest_to_angle(feet, -HALF_PI, window)
    walls = [(m.angle - HALF_PI, m) for m in (left,) if m is not None]
    walls += [(m.angle + HALF_PI, m) for m in (right,) if m is not None]
    if not walls:
        return straight_on(pico, axis_gain, speed_mps, max_angular_rps)
    error, _ = min(walls, key=lambda e: abs(e[0]))  # the wall closest to square
    return drive(gain * error, speed_mps, max_angular_rps, slow_down)


@library.controller("safety_escape")
def safety_escape(
    pico: Pico,
    speed_mps: float = 0.05,
    angular_rps: float = 0.4,
    max_distance_m: float = 1.0,
    escape_deg: float = 30.0,
    view_deg: float = 125.0,
    raw_window_deg: float = 5.0,
    corner_margin_m: float = 0.08,
) -> Twist:
    """Safety Driving: creep away from the closest obstacle, turning away from it.

    Linear speed −v·cos θ moves away along the heading (back off from a wall ahead, forward from
    one behind); the turn brings the obstacle to 90° + escape_deg on its side, so PICO leaves a
    side wall at escape_deg instead of spinning parallel to it.
    """
    p = pico.percept
    if p is None:
        return STOP
    # The same ranges as wall_too_close: escape from the wall end that triggered Safety.
    ranges = percept_safety_ranges(p, raw_window_deg, corner_margin_m)
    near = nearest_obstacle(_minima(pico, max_distance_m), ranges, p.angles, math.radians(view_deg))
    if near is None or near[1] > max_distance_m:
        return STOP
    theta = near[0]
    target = math.copysign(HALF_PI + math.radians(escape_deg), theta)
    # Turning left by dφ moves every bearing by −dφ: ω > 0 lowers θ towards the target.
    share = _clip((theta - target) / math.radians(escape_deg), 1.0)
    return Twist(linear_x=-speed_mps * math.cos(theta), angular_z=angular_rps * share)


@library.controller("stop")
def stop(pico: Pico) -> Twist:
    """Stand still (zero twist)."""
    return STOP


@library.controller("drive_out")
def drive_out(
    pico: Pico,
    speed_mps: float = 0.2,
    stop_distance_m: float = 0.3,
    view_deg: float = 30.0,
) -> Twist:
    """Exit: open space seen, keep driving straight out of the maze's mouth.

    Decision Making's own belief (open space) comes before the simulator's ground truth (the
    exit disc beyond the gap): PICO drives on until it is out. It stops if anything lies within
    ``stop_distance_m`` in the ±``view_deg`` ahead (the belief was wrong: better still than hit).
    """
    p = pico.percept
    if p is None:
        return STOP
    near = nearest_obstacle((), p.ranges, p.angles, math.radians(view_deg))  # ranges ahead only
    if near is not None and near[1] < stop_distance_m:
        return STOP
    return Twist(linear_x=speed_mps)


def nearest_in(
    pico: Pico, lo_deg: float, hi_deg: float, ranges: np.ndarray | None = None
) -> tuple[float, float] | None:
    """(angle rad, distance m) of the nearest valid range with lo <= angle <= hi (deg): of the
    averaged ranges, or of ``ranges`` (the same beams, e.g. ``safety_ranges``)."""
    p = pico.percept
    if p is None or not len(p.angles):
        return None
    beams = sector(p.angles, math.radians(lo_deg), math.radians(hi_deg))
    values = np.asarray(p.ranges if ranges is None else ranges, dtype=float)
    n = len(p.angles)
    if values.ndim != 1 or len(values) != n:  # (not a scan's beams: numpy's own indexing)
        return _nearest_in_numpy(p, beams, values)
    from pico_fsm.perception._kernels import nearest_kernel

    # One compiled pass: the first smallest finite valid range of the sector (np.argmin's)
    use_valid = p.valid is not None and len(p.valid) == n
    valid = np.asarray(p.valid, dtype=bool) if use_valid else _NO_MASK
    i = nearest_kernel(np.ascontiguousarray(values), valid, use_valid, beams.start, beams.stop)
    if i < 0:
        return None
    return float(p.angles[i]), float(values[i])


_NO_MASK = np.ones(0, dtype=bool)


def _nearest_in_numpy(p: Percept, beams: slice, values: np.ndarray) -> tuple[float, float] | None:
    values = values[beams]
    if not values.size:
        return None
    usable = np.isfinite(values)
    if p.valid is not None and len(p.valid) == len(p.angles):
        usable &= np.asarray(p.valid)[beams]  # the ignored edge beams and the body artefact
    values = np.where(usable, values, np.inf)
    i = int(np.argmin(values))
    if not np.isfinite(values[i]):
        return None
    return float(p.angles[beams.start + i]), float(values[i])


def open_bearing(
    pico: Pico, beyond_m: float, min_deg: float, ranges: np.ndarray | None = None
) -> float | None:
    """The bearing (rad) of the middle of the widest run of valid beams reading beyond
    ``beyond_m`` (nothing there: the outside, seen through the exit), if it spans ``min_deg``."""
    p = pico.percept
    if p is None or len(p.angles) < 2:
        return None
    from pico_fsm.perception._kernels import widest_run_kernel

    values = np.ascontiguousarray(p.ranges if ranges is None else ranges, dtype=float)
    use_valid = p.valid is not None and len(p.valid) == len(values)
    valid = np.asarray(p.valid, dtype=bool) if use_valid else _NO_MASK
    start, end = widest_run_kernel(values, valid, use_valid, float(beyond_m))
    if start < 0:
        return None
    step = abs(float(p.angles[1] - p.angles[0]))
    if (end - start) * step < math.radians(min_deg):
        return None
    return float(0.5 * (p.angles[start] + p.angles[end - 1]))


def lane_blocked(
    percept: Percept, bearing_rad: float, half_width_m: float, length_m: float
) -> float:
    """The points seen in the lane ``half_width_m`` either side of the ray from PICO at
    ``bearing_rad`` (its frame), up to ``length_m`` along it: 0.0 none, else +1.0 when most lie
    left of the ray, -1.0 right."""
    from pico_fsm.perception._kernels import lane_kernel

    x, y = scan_points(percept)
    c, s = math.cos(bearing_rad), math.sin(bearing_rad)
    # one compiled pass: along = x c + y s, across = -x s + y c per point, and the sign of the
    # sum of sign(across) over the points in the lane
    return lane_kernel(x, y, c, s, float(half_width_m), float(length_m))


def lane_blocked_numpy(
    percept: Percept, bearing_rad: float, half_width_m: float, length_m: float
) -> float:
    """:func:`lane_blocked` in numpy (the reference its kernel is tested against)."""
    x, y = scan_points(percept)
    c, s = math.cos(bearing_rad), math.sin(bearing_rad)
    along, across = x * c + y * s, -x * s + y * c
    inside = (along > 0.0) & (along < length_m) & (np.abs(across) < half_width_m)
    if not inside.any():
        return 0.0
    return 1.0 if float(np.sum(np.sign(across[inside]))) >= 0.0 else -1.0


def clear_bearing(
    percept: Percept, bearing_rad: float, half_width_m: float, length_m: float, bend_deg: float
) -> float | None:
    """``bearing_rad`` if its lane (:func:`lane_blocked`) is free, else the nearest bearing up
    to ``bend_deg`` away from what blocks it (5° steps) whose lane is; None if there is none."""
    side = lane_blocked(percept, bearing_rad, half_width_m, length_m)
    if side == 0.0:
        return bearing_rad
    for step in range(5, int(bend_deg) + 1, 5):
        aim = bearing_rad - side * math.radians(step)
        if lane_blocked(percept, aim, half_width_m, length_m) == 0.0:
            return aim
    return None


@library.controller("follow_wall")
def follow_wall(
    pico: Pico,
    side: str = "right",
    distance_m: float = 0.4,
    beta: float = 2.0,
    gain: float = 2.0,
    speed_mps: float = 0.3,
    max_angular_rps: float = 0.8,
    max_heading_deg: float = 35.0,
    slow_down: float = 0.6,
    wall_from_deg: float = 15.0,
    wall_to_deg: float = 135.0,
    lost_beyond_m: float = 2.0,
    front_half_deg: float = 20.0,
    front_turn_m: float = 0.6,
    front_stop_m: float = 0.35,
    corner_behind_deg: float = 100.0,
    corner_hold_deg: float = 30.0,
    turn_rps: float = 0.6,
    axis_gain: float = 2.0,
    raw_window_deg: float = 5.0,
    corner_margin_m: float = 0.08,
    exit_beyond_m: float = 20.0,
    exit_min_deg: float = 8.0,
    exit_gain: float = 1.5,
    exit_lane_m: float = 0.30,
    exit_look_m: float = 1.5,
    exit_bend_deg: float = 60.0,
) -> Twist:
    """Room: follow the wall on ``side`` at ``distance_m`` (laser to wall), past every mouth.

    The nearest range on that side (``wall_from_deg``–``wall_to_deg`` off ahead) is the wall; the
    seed's law holds its bearing square to PICO (heading) and its distance (offset) with the
    exponential decay ψ_desired = asin(βe/√(1+β²e²)). Round the end of the wall (a corridor's
    mouth) the nearest point slides backwards and the same law turns PICO round it, into the
    mouth, even with a wall ahead (a mouth in a room's corner) unless it is nearer than
    ``front_stop_m`` (held until the end is ``corner_hold_deg`` nearer ahead than
    ``corner_behind_deg``). Otherwise a wall ahead within ``front_turn_m``
    (±``front_half_deg``): turn on the spot away from the side (an inner corner of the room).
    No wall within
    ``lost_beyond_m`` on that side (the middle of a room, the start): straight on along the maze
    axis until a wall comes up ahead. With a wall on the other side nearer than twice the
    distance (a narrow mouth), it keeps to the middle between the two. The outside seen through
    a gap — beams reading beyond ``exit_beyond_m`` over at least ``exit_min_deg`` — comes
    first: it steers for the middle of that gap (ω = ``exit_gain`` · bearing) — where the lane
    to it (``exit_lane_m`` either side, the first ``exit_look_m``) is free; where a corner cuts
    into that lane, for the nearest bearing up to ``exit_bend_deg`` away from the corner whose
    lane is free (past the corner first, then round it to the gap); with none free (the gap
    seen round a bend) it follows the wall.
    """
    p = pico.percept
    if p is None:
        return STOP
    # The end of a thin wall (a pillar's) reads too far in the averaged scan: as Safety does,
    # take the raw scan's running median where it is markedly nearer.
    ranges = percept_safety_ranges(p, raw_window_deg, corner_margin_m)
    s = -1.0 if side == "right" else 1.0
    lo, hi = wall_from_deg, wall_to_deg
    wall = nearest_in(pico, -hi, -lo, ranges) if s < 0 else nearest_in(pico, lo, hi, ranges)
    if wall is not None and wall[1] > lost_beyond_m:
        wall = None
    # The followed wall ends beside PICO (its nearest point behind the side, past
    # ``corner_behind_deg``): a mouth there, round the end into it, whatever lies ahead —
    # unless something is nearer ahead than ``front_stop_m``.
    # Held until the end has come corner_hold_deg nearer ahead than that: turning round it
    # brings the end forward, and losing the rounding there turned PICO away from the mouth.
    behind = corner_behind_deg - (corner_hold_deg if pico.memory.rounding else 0.0)
    rounding = wall is not None and s * wall[0] > math.radians(behind)
    pico.memory.rounding = rounding
    front = nearest_in(pico, -front_half_deg, front_half_deg, ranges)
    # The outside seen through a gap (the exit): make for it, whatever wall is followed.
    out = open_bearing(pico, exit_beyond_m, exit_min_deg, ranges)
    # No free lane towards it (seen round a bend): the wall leads there, not a straight line
    # into the bend's corner.
    aim = None
    if out is not None and (front is None or front[1] >= front_stop_m):
        aim = clear_bearing(p, out, exit_lane_m, exit_look_m, exit_bend_deg)
    if aim is not None:
        return drive(exit_gain * aim, speed_mps, max_angular_rps, slow_down)
    limit = front_stop_m if rounding else front_turn_m
    if front is not None and front[1] < limit:
        return Twist(linear_x=0.0, angular_z=-s * turn_rps)
    if wall is None:
        return straight_on(pico, axis_gain, speed_mps, max_angular_rps)
    theta, d = wall
    # A wall as near on the other side (a corridor narrower than twice the distance): keep to
    # its middle instead.
    other = nearest_in(pico, lo, hi, ranges) if s < 0 else nearest_in(pico, -hi, -lo, ranges)
    target = distance_m if other is None else min(distance_m, 0.5 * (d + other[1]))
    toward = s * (s * HALF_PI - theta)  # + = PICO points towards the wall
    desired = desired_heading(d - target, beta, math.radians(max_heading_deg))
    return drive(-s * gain * (toward - desired), speed_mps, max_angular_rps, slow_down)


@library.controller("back_off")
def back_off(
    pico: Pico,
    speed_mps: float = 0.1,
    angular_rps: float = 0.4,
    body_radius_m: float = 0.2,
    rear_margin_m: float = 0.15,
) -> Twist:
    """No progress: creep backwards, turning away from the nearest thing seen (PICO's laser has
    no view behind it, so slowly and briefly: the way it came in is the way that was free).

    Where the rearmost beams (out to ±135°) show something in the lane the body would back into
    (``body_radius_m`` plus ``rear_margin_m`` to either side and behind), it only turns: a disc
    turning on the spot touches nothing."""
    near = nearest_in(pico, -135.0, 135.0)
    turn = 0.0 if near is None else -math.copysign(angular_rps, near[0])
    if _behind_blocked(pico, body_radius_m + rear_margin_m):
        return Twist(linear_x=0.0, angular_z=turn or angular_rps)
    return Twist(linear_x=-speed_mps, angular_z=turn)


def _behind_blocked(pico: Pico, reach_m: float) -> bool:
    """Whether a seen point lies in the lane PICO would back into: ``reach_m`` to either side
    of its centre line and up to ``reach_m`` behind its centre."""
    along, lateral = scan_points(pico.percept)
    return bool(np.any((along < 0) & (along > -reach_m) & (np.abs(lateral) < reach_m)))


@library.controller("straight_ahead")
def straight_ahead(
    pico: Pico, speed_mps: float = 0.2, axis_gain: float = 2.0, max_angular_rps: float = 0.8
) -> Twist:
    """Straight on, along the maze axis when the heading reference is known (across a room)."""
    return straight_on(pico, axis_gain, speed_mps, max_angular_rps)
