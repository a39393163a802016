"""The named actions: they write ``pico.memory`` (and tell the Mapper what happened)."""

from __future__ import annotations

import logging
import math
from typing import Any

import numpy as np

from pico_fsm.behaviour.arms import SIDE_BEARINGS, axis_offset_rad, closed_arm
from pico_fsm.behaviour.compass import axis_of, axis_within, sample_drift, update_drift
from pico_fsm.behaviour.controllers import (
    mouth_xy,
    nearest_in,
    pair_between_walls,
)
from pico_fsm.behaviour.geometry import (
    HALF_PI,
    corridor_state,
    minima_in,
    near_minima,
    scan_points,
)
from pico_fsm.behaviour.mapper import Mapper
from pico_fsm.behaviour.model import Pico
from pico_fsm.behaviour.registry import library
from pico_fsm.behaviour.replay import ReplayError, ReplayPlan
from pico_fsm.behaviour.strategies import SIDES, make_strategy
from pico_fsm.messages import Situation

log = logging.getLogger(__name__)


@library.action("remember_width")
def remember_width(
    pico: Pico,
    angle_tolerance_deg: float = 15.0,
    max_distance_m: float = 1.0,
    width_tolerance: float = 0.25,
    side_window_deg: float = 50.0,
    foot_span_deg: float = 10.0,
) -> None:
    """Store the corridor width d_left + d_right (for one-wall centring in Enter Crossing).

    From the wall pair ~180° apart when there is one (as ``between_walls`` finds it: within
    ``width_tolerance`` of the width already remembered, so a corner cannot corrupt it). The
    first time, when the pair has already broken up at the mouth of a crossing, from the lateral
    distances d·|sin θ| of the wall ends PICO is passing: on each side the minimum nearest to 90°
    between 90° − angle_tolerance and 90° + side_window. Otherwise unchanged.
    """
    if pico.percept is None:
        return
    p = pico.percept
    pair = pair_between_walls(
        pico, angle_tolerance_deg, max_distance_m, width_tolerance, foot_span_deg
    )
    if pair is not None:
        pico.memory.corridor_width_m = pair[0].distance + pair[1].distance
        return
    if pico.memory.corridor_width_m is not None:
        return
    minima = near_minima(p.extrema.minima, max_distance_m)
    tol = math.radians(angle_tolerance_deg)
    lo, hi = HALF_PI - tol, HALF_PI + math.radians(side_window_deg)
    sides = [minima_in(minima, lo, hi), minima_in(minima, -hi, -lo)]
    ends = [min(side, key=lambda m: abs(abs(m.angle) - HALF_PI)) for side in sides if side]
    if len(ends) == 2:
        pico.memory.corridor_width_m = sum(abs(m.distance * math.sin(m.angle)) for m in ends)


@library.action("check_ahead")
def check_ahead(pico: Pico, min_free_m: float = 0.95, half_deg: float = 5.0) -> None:
    """At a crossing centre: an opening ahead must read free at least ``min_free_m`` straight
    ahead (±``half_deg``), else it is taken for the crossing's type without it (e.g. a
    left_straight for a left_corner; ``memory.crossing`` too, for the turn-complete rules).

    A real arm ahead goes on for at least a cell beyond the crossing's half (in the course's
    mazes ≥ 0.35 + 0.7 m). A corner into an arm wider than the corridor PICO came by has its
    far wall beyond one corridor width (the patterns' ``free``) until just before the centre,
    and its straight type's centre rule can fire there: PICO went on ahead into the wall
    (Safety), the Mapper's node wrong and the arm to the side never explored."""
    s = pico.situation
    if "ahead" not in s.openings or pico.crossings is None:
        return
    ahead = nearest_in(pico, -half_deg, half_deg)
    if ahead is None or ahead[1] >= min_free_m:
        return
    want = set(s.openings) - {"ahead"}
    for pattern in pico.crossings.spec.patterns:
        if pattern.crossing and pattern.code is not None and set(pattern.openings) == want:
            log.debug("t=%.3f %s: ahead reads %.2f m, taken for %s", pico.t, s.crossing,
                      ahead[1], pattern.name)  # fmt: skip
            pico.situation = Situation(
                pattern.name, frozenset(pattern.openings), s.at_centre, pattern.code
            )
            pico.memory.crossing = pattern.name  # (after record_crossing: the turn's rules)
            return


@library.action("record_crossing")
def record_crossing(pico: Pico) -> None:
    """Store the matched crossing type (for the turn-complete rules and the run's log)."""
    pico.memory.crossing = pico.situation.crossing


def _choosable(pico: Pico) -> list[str]:
    return [d for d in SIDES if d in pico.situation.openings]


def _rng(pico: Pico) -> Any:
    return pico.memory.rng


def _by_strategy(pico: Pico, strategy: str, options: list[str]) -> str:
    chooser = pico.memory.strategies.get(strategy)
    if chooser is None:
        chooser = make_strategy(strategy, _rng(pico))
        pico.memory.strategies[strategy] = chooser
    choice = chooser.choose(options)
    chooser.taken(choice)
    return choice


def _odometry(pico: Pico) -> tuple[tuple[float, float], float]:
    if pico.percept is None:
        return (0.0, 0.0), 0.0
    pose = pico.percept.odometry
    return (pose.x, pose.y), pose.yaw


def open_space_sides(
    pico: Pico, beyond_m: float = 20.0, sector_deg: float = 25.0, fraction: float = 0.9
) -> list[str]:
    """The sides (right / ahead / left) the laser sees open space through: at least
    ``fraction`` of the beams within ±``sector_deg`` of the side read beyond ``beyond_m`` (more
    than any maze is long: nothing there, the way out)."""
    if pico.percept is None or not len(pico.percept.angles):
        return []
    angles, ranges = pico.percept.angles, pico.percept.ranges
    half = math.radians(sector_deg)
    sides = []
    for side, centre in (("right", -HALF_PI), ("ahead", 0.0), ("left", HALF_PI)):
        sel = np.abs(angles - centre) <= half
        if sel.any() and float(np.mean(ranges[sel] >= beyond_m)) >= fraction:
            sides.append(side)
    return sides


def _closed_sides(pico: Pico, sides: list[str], **params: float) -> list[str]:
    """Of ``sides``, those whose arm the latest scan shows closed (arms.closed_arm), each
    along its maze axis (the heading corrected by the compass drift)."""
    p = pico.percept
    if p is None or not len(p.angles) or not sides:
        return []
    ranges = p.raw if p.raw is not None else p.ranges
    valid = p.valid if p.raw is not None else None
    offset = axis_offset_rad(p.odometry.yaw, pico.memory.yaw_drift_rad or 0.0)
    return [
        side
        for side in sides
        if closed_arm(p.angles, ranges, valid, SIDE_BEARINGS[side] + offset, **params)
    ]


def _deepest(pico: Pico, sides: list[str], margin_m: float, window_deg: float) -> list[str]:
    """Of ``sides``, those whose maze axis (its nearest reading within ±``window_deg``) reads
    free within ``margin_m`` of the farthest."""
    p = pico.percept
    if p is None or not len(p.angles) or len(sides) < 2:
        return []
    offset = axis_offset_rad(p.odometry.yaw, pico.memory.yaw_drift_rad or 0.0)
    depth: dict[str, float] = {}
    for side in sides:
        axis_deg = math.degrees(SIDE_BEARINGS[side] + offset)
        reading = nearest_in(pico, axis_deg - window_deg, axis_deg + window_deg)
        depth[side] = reading[1] if reading is not None else math.inf
    far = max(depth.values())
    return [s for s in sides if depth[s] >= far - margin_m]


@library.action("choose_direction")
def choose_direction(
    pico: Pico,
    strategy: str = "right_first",
    loop_tolerance_m: float = 0.5,
    return_tolerance_m: float = 0.5,
    prefer_open_space: bool = True,
    open_space_beyond_m: float = 20.0,
    open_space_sector_deg: float = 12.0,
    open_space_fraction: float = 0.9,
    follow_signs: bool = True,
    sign_ahead_widths: float = 2.0,
    sign_behind_widths: float = 1.2,
    sign_lateral_widths: float = 0.8,
    sign_axis_tolerance_deg: float = 30.0,
    dead_ends_seen: bool = True,
    dead_end_max_depth_m: float = 6.0,
    dead_end_from_m: float = 0.85,
    dead_end_half_width_m: float = 1.0,
    dead_end_sector_deg: float = 45.0,
    dead_end_wall_margin_m: float = 0.1,
    dead_end_min_gap_m: float = 0.7,
    dead_end_min_line_m: float = 0.25,
    dead_end_axis_window_deg: float = 2.0,
    dead_end_beyond_m: float = 0.3,
    dead_end_corner_m: float = 0.2,
    dead_end_view_slack_deg: float = 15.0,
    dead_end_edge_deg: float = 6.0,
    dead_end_keep_last: bool = True,
    deepest_first: bool = False,
    deepest_margin_m: float = 0.5,
    deepest_window_deg: float = 2.0,
) -> None:
    """Choose the way out of this crossing (memory.turn_choice) by the Mapper, or by the strategy.

    With a Mapper: the crossing is reported (``arrive``), the Mapper chooses among the unexplored
    openings (or backtracks), and the choice is reported at once (``turned``) — its node is
    rewritten in the new frame. Without one: the strategy picks among the openings. A dead end
    (only "back" open) is ``turn_back``. Strategies: right_first, left_first, straight_first,
    first_exit, balanced, random (the run's seeded Generator). ``loop_tolerance_m``: a crossing
    this near (odometry) one on the Mapper's path is that crossing again (a loop closes);
    ``return_tolerance_m``: returning from a dead end, a crossing farther than this from the node
    returned to is one missed on the way out.
    ``prefer_open_space``: an unexplored opening the laser sees open space through (see
    :func:`open_space_sides`) is taken first. ``follow_signs``: then the way a confirmed arrow
    sign of this crossing points (pico_fsm.behaviour.signs; the camera must be on), if it is an
    unexplored opening: a sign at most ``sign_ahead_widths`` corridor widths ahead,
    ``sign_behind_widths`` behind and ``sign_lateral_widths`` to a side;
    ``sign_axis_tolerance_deg``: how far off a quarter turn the sign's direction may be.
    ``dead_ends_seen``: an unexplored opening the laser shows closed — its far wall at most
    ``dead_end_max_depth_m`` away, every beam within ±``dead_end_sector_deg`` of its axis that
    ends ``dead_end_from_m`` or more along it ending within ``dead_end_half_width_m`` of the
    axis and within ``dead_end_wall_margin_m`` of its side wall's line, the far wall near
    enough for a gap of ``dead_end_min_gap_m`` to show, no side wall nearer its axis than
    ``dead_end_min_line_m`` (pico_fsm.behaviour.arms.closed_arm, whose other parameters the
    remaining ``dead_end_*`` are) — is a dead end at once
    (``Mapper.dead_seen``); with ``dead_end_keep_last`` not the last unexplored one, and never
    the one a sign points down (the sign is followed, as before).
    ``deepest_first``: else, of the unexplored openings, the strategy chooses among those that
    read free (along their maze axis, within ±``deepest_window_deg``) within
    ``deepest_margin_m`` of the farthest.
    """
    from pico_fsm.behaviour.signs import mark_used, sign_choice

    sign = (
        sign_choice(
            pico,
            sign_ahead_widths,
            sign_behind_widths,
            sign_lateral_widths,
            sign_axis_tolerance_deg,
        )
        if follow_signs
        else None
    )
    options = _choosable(pico)
    if sign is not None and sign[0] not in options:
        sign = None  # pointing at a wall of this crossing: another crossing's sign (seen behind)
    code = pico.situation.code
    if not options and "back" in pico.situation.openings:
        turn_back(pico)
        return
    mapper = pico.mapper
    if mapper is not None and code is not None:
        mapper.loop_tolerance_m = float(loop_tolerance_m)  # the YAML's, not the default
        mapper.return_tolerance_m = float(return_tolerance_m)
        xy, yaw = _odometry(pico)
        mapper.arrive(code, xy, heading_rad=yaw)
        prefer = (
            open_space_sides(pico, open_space_beyond_m, open_space_sector_deg, open_space_fraction)
            if prefer_open_space
            else []
        )
        for side in prefer:  # the way out in view through an opening of this crossing: open
            if side in options:
                mapper.open_seen(side)
        if dead_ends_seen and isinstance(mapper, Mapper):
            unexplored = mapper.unexplored()
            for side in _closed_sides(
                pico,
                [o for o in unexplored if o not in prefer and (sign is None or o != sign[0])],
                max_depth_m=dead_end_max_depth_m,
                from_m=dead_end_from_m,
                half_width_m=dead_end_half_width_m,
                sector_deg=dead_end_sector_deg,
                wall_margin_m=dead_end_wall_margin_m,
                min_gap_m=dead_end_min_gap_m,
                min_line_m=dead_end_min_line_m,
                axis_window_deg=dead_end_axis_window_deg,
                beyond_m=dead_end_beyond_m,
                corner_m=dead_end_corner_m,
                view_slack_deg=dead_end_view_slack_deg,
                edge_deg=dead_end_edge_deg,
            ):
                if dead_end_keep_last and len(mapper.unexplored()) < 2:
                    break  # the last way on is driven, not turned back from
                mapper.dead_seen(side)
        if sign is not None and not set(prefer) & set(options):  # open space comes first
            prefer = [sign[0]]
        if deepest_first and isinstance(mapper, Mapper) and not set(prefer) & set(options):
            prefer = _deepest(pico, mapper.unexplored(), deepest_margin_m, deepest_window_deg)
        try:
            choice = mapper.choose(strategy, prefer=prefer)
        except ReplayError as lost:  # the plan does not fit this crossing: LostAtCrossing
            assert isinstance(mapper, ReplayPlan)
            mapper.lose(str(lost))
            choice = _by_strategy(pico, strategy, options) if options else "back"
        mapper.turned(choice)
    elif options:
        way = sign[0] if sign is not None else None
        choice = way if way in options else _by_strategy(pico, strategy, options)
    else:
        choice = "back"
    if sign is not None:
        mark_used(pico, sign[1], sign[0], choice)
    pico.memory.turn_choice = choice
    log.debug("t=%.3f choose %s at %s %s", pico.t, choice, pico.situation.crossing, options)


@library.action("start_turn")
def start_turn(pico: Pico) -> None:
    """Store the odometry yaw at the start of the turn (turn_in_place, turn_complete read it)."""
    pico.memory.turn_start_yaw = _odometry(pico)[1]


@library.action("calibrate_heading")
def calibrate_heading(
    pico: Pico,
    gain: float = 0.05,
    max_heading_deg: float = 10.0,
    angle_tolerance_deg: float = 15.0,
    max_distance_m: float = 1.0,
    width_tolerance: float = 0.25,
    foot_span_deg: float = 10.0,
) -> None:
    """Measure odometry's yaw drift off the maze axes between two walls (a ``during`` action).

    The wall pair is found as ``between_walls`` finds it; PICO's heading relative to it (within
    ``max_heading_deg``: a steep view of the walls is less precise) gives one drift sample,
    averaged with ``gain`` per tick (pico_fsm.behaviour.compass).
    """
    pair = pair_between_walls(
        pico, angle_tolerance_deg, max_distance_m, width_tolerance, foot_span_deg
    )
    if pico.percept is None or pair is None:
        return
    _, _, heading = corridor_state(*pair)
    if abs(heading) > math.radians(max_heading_deg):
        return
    sample = sample_drift(pico.percept.odometry.yaw, heading)
    pico.memory.yaw_drift_rad = update_drift(pico.memory.yaw_drift_rad, sample, gain)


@library.action("turn_back")
def turn_back(pico: Pico) -> None:
    """Dead end: choose "back" and tell the Mapper (its branch becomes a dead end)."""
    pico.memory.turn_choice = "back"
    if pico.mapper is not None:
        xy, yaw = _odometry(pico)
        pico.mapper.dead_end(xy, heading_rad=yaw)


@library.action("mark_state_entry")
def mark_state_entry(pico: Pico) -> None:
    """Store the simulated time the state was entered (the runtime also does it on every entry)."""
    pico.state_entered_t = pico.t


@library.action("mark_crossing")
def mark_crossing(pico: Pico) -> None:
    """Store the odometry position of this crossing centre (``away_from_crossing`` reads it)."""
    pico.memory.crossing_xy = _odometry(pico)[0]


@library.action("mark_entry")
def mark_entry(
    pico: Pico,
    ahead_half_deg: float = 5.0,
    depth_min: float = 0.5,
    depth_max: float = 1.0,
    wide_depth_min: float = 1.5,
    wide_depth_max: float = 2.4,
    wide_span: float = 1.5,
    flat_tolerance_m: float = 0.08,
    axis_within_deg: float = 20.0,
) -> None:
    """Store where and when PICO left the corridor for a crossing (``crossing_unresolved`` and
    the room's entry mouth read it), and the crossing's depth: the wall straight ahead
    (±``ahead_half_deg``) seen from the corridor's end is as far as the crossing's arms are
    wide. Within ``depth_min``–``depth_max`` × the corridor width it scales the crossing
    patterns until PICO is between walls again (``Memory.pattern_width_m``); else the
    corridor's width does (nothing near ahead; or a wall farther on: the end of an arm that
    goes on ahead, which must not make the crossing look deeper than it is).

    From ``wide_depth_min`` to ``wide_depth_max`` × the width, the wall ahead is a crossing's
    far wall too when it runs on flat (within ``flat_tolerance_m``) for ``wide_span`` × the
    corridor width to either side of PICO's axis: side arms much wider than the corridor PICO
    came by (an arm going on ahead ends in a wall only as wide as itself, between its own side
    walls).

    With the heading reference, also the maze axis PICO drives along (``entry_axis_rad``),
    which Enter Crossing holds — if PICO is within ``axis_within_deg`` of it (turned further,
    e.g. by Safety, which axis it means is not clear: None, the nearest axis then)."""
    pico.memory.entry_xy = _odometry(pico)[0]
    pico.memory.entry_t = pico.t
    drift = pico.memory.yaw_drift_rad
    yaw = _odometry(pico)[1]
    pico.memory.entry_axis_rad = (
        None if drift is None else axis_within(yaw, drift, axis_of(yaw, drift), axis_within_deg)
    )
    pico.memory.crossing_depth_m = None
    width = pico.memory.corridor_width_m
    ahead = nearest_in(pico, -ahead_half_deg, ahead_half_deg)
    if not width or ahead is None or ahead[1] < depth_min * width:
        return
    depth = ahead[1]
    if depth <= depth_max * width or (
        wide_depth_min * width <= depth <= wide_depth_max * width
        and _flat_wall_spans(pico, depth, wide_span * width, flat_tolerance_m)
    ):
        pico.memory.crossing_depth_m = depth


def _flat_wall_spans(pico: Pico, depth_m: float, half_span_m: float, tolerance_m: float) -> bool:
    """Whether the laser sees a wall across PICO's axis at ``depth_m`` ahead reaching at least
    ``half_span_m`` to the left and to the right, with nothing in front of it beyond half its
    depth (nearer than that: the ends of the corridor's own walls, beside PICO)."""
    along, lateral = scan_points(pico.percept)
    for side in (1.0, -1.0):
        beams = (side * lateral > 0) & (side * lateral <= half_span_m) & (along > depth_m / 2)
        if not beams.any() or np.any(np.abs(along[beams] - depth_m) > tolerance_m):
            return False
        if (side * lateral[beams]).max() < 0.9 * half_span_m:
            return False
    return True


@library.action("forget_crossing_depth")
def forget_crossing_depth(pico: Pico) -> None:
    """Between walls again: the crossing patterns scale by the corridor's width."""
    pico.memory.crossing_depth_m = None


@library.action("mark_exit_axis")
def mark_exit_axis(pico: Pico) -> None:
    """Exit Crossing begins: the maze axis the turn ended on (drift-corrected yaw; None before
    the heading reference), which Exit Crossing holds. Back from Safety (or a moment Blind)
    it is the same crossing's exit: kept as it was."""
    if pico.previous_state in ("DriveSafe_Safety", "Safety", "Blind"):
        return
    drift = pico.memory.yaw_drift_rad
    pico.memory.exit_axis_rad = None if drift is None else axis_of(_odometry(pico)[1], drift)


@library.action("enter_room")
def enter_room(pico: Pico, track_tolerance_m: float = 0.5) -> None:
    """In a room: tell the Mapper (entered where Enter Crossing began: the room's mouth). A room
    on the path whose track passes within ``track_tolerance_m`` of the entry is that room."""
    if pico.previous_state == "Blind":
        return  # back after a moment of unusable laser view: the same room, not a new one
    mapper = pico.mapper
    if mapper is not None:
        entry = pico.memory.entry_xy
        xy, yaw = _odometry(pico)
        mapper.track_tolerance_m = float(track_tolerance_m)  # the YAML's, not the default
        mapper.enter_room(entry if entry is not None else xy, heading_rad=yaw)


@library.action("leave_room")
def leave_room(
    pico: Pico,
    along_m: float = 1.2,
    angle_tolerance_deg: float = 15.0,
    max_distance_m: float = 1.0,
    foot_span_deg: float = 10.0,
) -> None:
    """Out of the room into a corridor (a wall pair again): tell the Mapper which mouth — the
    point of its centre line beside PICO (``corridor_middle_xy``, with the wall pair's
    parameters; PICO's own position without a pair). A mouth met again is the same one up to
    ``along_m`` along its corridor (``pico_fsm.behaviour.rooms.mouth_distance``)."""
    mapper = pico.mapper
    if mapper is not None:
        xy = mouth_xy(pico, angle_tolerance_deg, max_distance_m, foot_span_deg)
        mapper.mouth_along_m = float(along_m)  # the YAML's, not the default
        mapper.leave_room(xy, heading_rad=_odometry(pico)[1])


@library.action("skip_mouth")
def skip_mouth(
    pico: Pico,
    along_m: float = 1.2,
    angle_tolerance_deg: float = 15.0,
    max_distance_m: float = 1.0,
    foot_span_deg: float = 10.0,
) -> None:
    """PICO turns back out of a mouth ``into_dead_mouth`` found (``memory.turn_choice``: back,
    for ``start_turn``/``turn_complete``): the room keeps it as a dead mouth (driving out of it
    again is no new one), placed as ``leave_room`` places mouths."""
    pico.memory.turn_choice = "back"
    mapper = pico.mapper
    if mapper is not None:
        xy = mouth_xy(pico, angle_tolerance_deg, max_distance_m, foot_span_deg)
        mapper.mouth_along_m = float(along_m)
        mapper.skip_mouth(xy, heading_rad=_odometry(pico)[1])


@library.action("count")
def count(pico: Pico, counter: str = "back_offs") -> None:
    """Add one to ``memory.counts[counter]`` (``retries_left`` bounds it)."""
    pico.memory.counts[counter] = pico.memory.counts.get(counter, 0) + 1


@library.action("measure_width")
def measure_width(
    pico: Pico,
    angle_tolerance_deg: float = 15.0,
    max_distance_m: float = 1.0,
    foot_span_deg: float = 10.0,
) -> None:
    """Remember the width of the wall pair PICO is between now, whatever was remembered before
    (a corridor leaving a room: its width is its own)."""
    pair = pair_between_walls(pico, angle_tolerance_deg, max_distance_m, 0.0, foot_span_deg)
    if pair is not None:
        pico.memory.corridor_width_m = pair[0].distance + pair[1].distance


@library.action("restart_progress")
def restart_progress(pico: Pico) -> None:
    """Start the ``stuck`` window afresh from here and now (after backing off: a full window to
    make progress in before the next try)."""
    if pico.percept is not None:
        pose = pico.percept.odometry
        pico.memory.last_progress_xy = (pose.x, pose.y)
        pico.memory.last_progress_t = pico.t
        pico.memory.last_progress_yaw = pose.yaw


def track_turn(track: list[tuple[float, float]]) -> float:
    """How far the polyline ``track`` turns in all, radians, signed (left positive): ±2π for
    one lap round something, about ±π for out along a wall and back beside the same line."""
    xy = np.asarray(track, dtype=float)
    heading = np.arctan2(np.diff(xy[:, 1]), np.diff(xy[:, 0]))
    return float(np.sum(np.angle(np.exp(1j * np.diff(heading)))))


@library.action("track_room")
def track_room(
    pico: Pico,
    sample_m: float = 0.25,
    lap_tolerance_m: float = 0.3,
    min_lap_m: float = 3.0,
    min_lap_turn_deg: float = 270.0,
) -> None:
    """Every tick in Room: keep the track of the wall followed (a point every ``sample_m``);
    when PICO comes back within ``lap_tolerance_m`` of a point at least ``min_lap_m`` of track
    behind, having turned at least ``min_lap_turn_deg`` one way since (a lap, not a U-turn back
    along the same wall, as after Safety left it facing the wrong way along a wall), it has gone
    all round without a mouth: a free-standing wall (a pillar, an island of a loop) —
    ``circling`` holds, and Room crosses to another wall."""
    if pico.percept is None:
        return
    mem = pico.memory
    xy = _odometry(pico)[0]
    track = mem.room_track
    if track is None:
        mem.room_track, mem.circling = [xy], False
        return
    if math.dist(track[-1], xy) < sample_m:
        return
    track.append(xy)
    behind = int(min_lap_m / sample_m)
    if len(track) > behind:
        min_turn = math.radians(min_lap_turn_deg)
        mem.circling = any(
            math.dist(p, xy) <= lap_tolerance_m and abs(track_turn(track[i:])) >= min_turn
            for i, p in enumerate(track[:-behind])
        )


@library.action("mouth_blocked")
def mouth_blocked(pico: Pico) -> None:
    """A wall across the corridor ahead (BlockedAhead): if it is a room's mouth being explored,
    the Mapper marks it a dead end ending here (``Mapper.mouth_blocked``)."""
    mapper = pico.mapper
    if mapper is not None:
        xy, _ = _odometry(pico)
        mapper.mouth_blocked(xy)


@library.action("forget_room_track")
def forget_room_track(pico: Pico) -> None:
    """Start Room's track afresh (a new room, or a new wall after crossing to it)."""
    pico.memory.room_track, pico.memory.circling, pico.memory.rounding = None, False, False


@library.action("set_turn")
def set_turn(pico: Pico, direction: str = "left") -> None:
    """Choose a turn on the spot without the Mapper (``start_turn``/``turn_complete`` follow)."""
    pico.memory.turn_choice = direction
