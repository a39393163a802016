"""The named conditions of Drive Safe and Decision Making: pure reads of ``pico``.

(The one exception is ``stuck``, which keeps its progress reference point in ``pico.memory``;
it is idempotent within a tick.)
"""

from __future__ import annotations

import math

import numpy as np

from pico_fsm.behaviour.controllers import (
    TURN_TARGET_RAD,
    mouth_xy,
    nearest_in,
    pair_between_walls,
    turn_target_error,
    turned_rad,
)
from pico_fsm.behaviour.geometry import (
    percept_nearest_m,
    sector,
    wrap_angle,
)
from pico_fsm.behaviour.model import Pico
from pico_fsm.behaviour.registry import library


def _between(
    pico: Pico,
    angle_tolerance_deg: float,
    max_distance_m: float,
    width_tolerance: float,
    foot_span_deg: float,
) -> bool:
    pair = pair_between_walls(
        pico, angle_tolerance_deg, max_distance_m, width_tolerance, foot_span_deg
    )
    return pair is not None


@library.condition("between_walls")
def between_walls(
    pico: Pico,
    angle_tolerance_deg: float = 15.0,
    max_distance_m: float = 1.0,
    width_tolerance: float = 0.25,
    foot_span_deg: float = 10.0,
) -> bool:
    """Two wall minima within max_distance, one left one right, 180° ± tolerance apart.

    Only feet of straight walls count (the range ``foot_span_deg`` either side is about
    d/cos(span); 0 accepts any minimum): the corner of an opening also passes ±90°. Once a
    corridor width is remembered, the pair must span it within ``width_tolerance`` (a fraction;
    0 disables).
    """
    return _between(pico, angle_tolerance_deg, max_distance_m, width_tolerance, foot_span_deg)


@library.condition("corridor_of_any_width")
def corridor_of_any_width(
    pico: Pico,
    angle_tolerance_deg: float = 15.0,
    max_distance_m: float = 1.0,
    foot_span_deg: float = 10.0,
) -> bool:
    """A wall pair as ``between_walls`` finds it, whatever its width: a corridor leaving a room
    (the remembered width is the last corridor's, never assumed to be this one's)."""
    return _between(pico, angle_tolerance_deg, max_distance_m, 0.0, foot_span_deg)


@library.condition("entering_crossing")
def entering_crossing(
    pico: Pico,
    angle_tolerance_deg: float = 15.0,
    max_distance_m: float = 1.0,
    width_tolerance: float = 0.25,
    foot_span_deg: float = 10.0,
) -> bool:
    """No wall pair 180° ± tolerance apart any more (see between_walls): entering a crossing."""
    if pico.percept is None:
        return False
    return not _between(pico, angle_tolerance_deg, max_distance_m, width_tolerance, foot_span_deg)


def _nearest_m(
    pico: Pico, view_deg: float, raw_window_deg: float = 5.0, corner_margin_m: float = 0.08
) -> float:
    if pico.percept is None:
        return math.inf
    return percept_nearest_m(pico.percept, math.radians(view_deg), raw_window_deg, corner_margin_m)


@library.condition("wall_too_close")
def wall_too_close(
    pico: Pico,
    safety_distance_m: float = 0.30,
    view_deg: float = 125.0,
    raw_window_deg: float = 5.0,
    corner_margin_m: float = 0.08,
) -> bool:
    """Something is closer than the safety distance (a minimum, or any range within ±view_deg;
    a wall end the averaging smears is taken from the raw scan, see ``safety_ranges``)."""
    return _nearest_m(pico, view_deg, raw_window_deg, corner_margin_m) < safety_distance_m


@library.condition("clear_of_walls")
def clear_of_walls(
    pico: Pico,
    release_distance_m: float = 0.35,
    view_deg: float = 125.0,
    middle_share: float = 0.95,
    min_release_m: float = 0.31,
    raw_window_deg: float = 5.0,
    corner_margin_m: float = 0.08,
) -> bool:
    """Everything is farther than the release distance (hysteresis above the safety one).

    In a corridor narrower than twice the release distance (0.8 m cells with thick walls leave
    0.65 m) even the middle is nearer than that: there the release is ``middle_share`` of half
    the remembered corridor width, never below ``min_release_m`` (keep it above the safety
    distance, or Safety would re-trigger at once).
    """
    if pico.percept is None:
        return False
    release = release_distance_m
    width = pico.memory.corridor_width_m
    if width is not None:
        release = max(min_release_m, min(release, middle_share * width / 2.0))
    return _nearest_m(pico, view_deg, raw_window_deg, corner_margin_m) > release


@library.condition("at_crossing_centre")
def at_crossing_centre(pico: Pico) -> bool:
    """PICO is in the middle of a crossing (the pattern's centre rules hold)."""
    return pico.situation.crossing is not None and pico.situation.at_centre


@library.condition("dead_end")
def dead_end(pico: Pico, pattern: str = "dead_end") -> bool:
    """The situation is the dead-end pattern at its centre (walls ahead, left and right)."""
    return pico.situation.crossing == pattern and pico.situation.at_centre


@library.condition("open_space")
def open_space(pico: Pico, pattern: str = "open_space") -> bool:
    """PICO sees open space: the exit pattern of crossings.yaml matches (finished)."""
    return pico.situation.crossing == pattern


@library.condition("turn_complete")
def turn_complete(
    pico: Pico,
    min_fraction: float = 0.6,
    max_overshoot_deg: float = 30.0,
    axis_tolerance_deg: float = 5.0,
    axis_exact_deg: float = 2.0,
    unreferenced_overshoot_deg: float = 0.0,
) -> bool:
    """The minima are in the crossing's turn-complete regions for the chosen direction.

    Only once odometry says ``min_fraction`` of the turn is done (some views look the same before
    and after a turn); and always once the turn exceeds its target by ``max_overshoot_deg``, so a
    missed detection cannot spin PICO for ever. A crossing without rules for the choice ends the
    turn by odometry at its target.

    With a heading reference (``calibrate_heading``) the turn also has to reach the maze axis it
    aims for: within ``axis_tolerance_deg`` when the minima agree, within ``axis_exact_deg``
    alone (the regions are wide — a turn they end 12° short sends PICO out on a slant).
    Without one it ends ``unreferenced_overshoot_deg`` past its target by odometry at the
    latest.
    """
    choice = pico.memory.turn_choice
    target = abs(TURN_TARGET_RAD.get(choice or "ahead", 0.0))
    if target == 0.0 or pico.percept is None:
        return True
    turned = turned_rad(pico)
    if turned >= target + math.radians(max_overshoot_deg):
        return True
    if turned < min_fraction * target:
        return False
    to_axis = turn_target_error(pico)
    if to_axis is None and turned >= target + math.radians(unreferenced_overshoot_deg):
        return True
    if to_axis is not None:
        if abs(to_axis) <= math.radians(axis_exact_deg):
            return True
        if abs(to_axis) > math.radians(axis_tolerance_deg):
            return False
    patterns = pico.crossings
    crossing = pico.memory.crossing
    if patterns is None or not patterns.has_turn_rules(crossing, choice):
        return turned >= target or to_axis is not None
    return bool(patterns.turn_complete(pico.percept, crossing, choice, pico.memory.pattern_width_m))


@library.condition("going_ahead")
def going_ahead(pico: Pico) -> bool:
    """The direction chosen at the crossing is ahead: no turn needed."""
    return pico.memory.turn_choice == "ahead"


@library.condition("choice_is")
def choice_is(pico: Pico, direction: str = "left") -> bool:
    """The direction chosen at the crossing is ``direction`` (right / ahead / left / back)."""
    return pico.memory.turn_choice == direction


@library.condition("view_unusable")
def view_unusable(
    pico: Pico,
    max_dropout_fraction: float = 0.02,
    max_scan_age_s: float = 0.06,
    hold_s: float = 0.1,
) -> bool:
    """The laser's view cannot be trusted: more than ``max_dropout_fraction`` of the beams read
    0, inf or NaN, or the scan is older than ``max_scan_age_s`` (a frozen laser, missing scans)
    — or it was so within the last ``hold_s`` (the averaging buffer still holds those scans)."""
    p = pico.percept
    if p is None:
        return False
    age = p.t - p.scan_stamp if p.scan_stamp is not None else 0.0
    mem = pico.memory
    if p.dropout_fraction > max_dropout_fraction or age > max_scan_age_s:
        mem.view_unusable_t = p.t
    return mem.view_unusable_t is not None and p.t - mem.view_unusable_t <= hold_s


@library.condition("stuck")
def stuck(
    pico: Pico, window_s: float = 5.0, min_progress_m: float = 0.05, min_turn_deg: float = 10.0
) -> bool:
    """No progress for ``window_s`` simulated seconds: moved less than ``min_progress_m`` and
    turned less than ``min_turn_deg`` (odometry) since the last progress."""
    if pico.percept is None:
        return False
    mem = pico.memory
    pose = pico.percept.odometry
    yaw0 = pose.yaw if mem.last_progress_yaw is None else mem.last_progress_yaw
    moved = math.dist((pose.x, pose.y), mem.last_progress_xy) >= min_progress_m
    turned = abs(wrap_angle(pose.yaw - yaw0)) >= math.radians(min_turn_deg)
    if moved or turned or pico.t < mem.last_progress_t or mem.last_progress_yaw is None:
        # Progress (or a new episode): restart the window from here.
        mem.last_progress_xy = (pose.x, pose.y)
        mem.last_progress_t = pico.t
        mem.last_progress_yaw = pose.yaw
        return False
    return pico.t - mem.last_progress_t > window_s


@library.condition("time_limit")
def time_limit(pico: Pico, max_time_s: float = 0.0) -> bool:
    """The run's simulated-time limit is reached: ``memory.time_limit_s``, which the episode
    sets from ``run.episode.max_time_s`` or ``--max-time`` (one limit, one place). A positive
    ``max_time_s`` is an extra limit of the machine's own, for a machine run without one."""
    limits = [v for v in (pico.memory.time_limit_s, max_time_s) if v is not None and v > 0.0]
    return bool(limits) and pico.t >= min(limits)


@library.condition("retries_left")
def retries_left(pico: Pico, counter: str = "back_offs", max_count: int = 3) -> bool:
    """The ``count`` action has counted ``counter`` at most ``max_count`` times (counted on
    entry: the state that counts may be entered ``max_count`` times)."""
    return int(pico.memory.counts.get(counter, 0)) <= max_count


@library.condition("sees_open_space")
def sees_open_space(
    pico: Pico, view_deg: float = 45.0, beyond_m: float = 6.5, fraction: float = 0.8
) -> bool:
    """At least ``fraction`` of the valid beams within ±``view_deg`` ahead read beyond
    ``beyond_m``: still looking out of the maze (Exit's hold; no wall came into view)."""
    p = pico.percept
    if p is None or not len(p.angles):
        return False
    beams = sector(p.angles, -math.radians(view_deg), math.radians(view_deg))
    ranges = np.asarray(p.ranges, dtype=float)[beams]
    usable = ~np.isnan(ranges)
    if p.valid is not None and len(p.valid) == len(p.angles):
        usable &= np.asarray(p.valid)[beams]
    if not usable.any():
        return False
    return float(np.mean(ranges[usable] > beyond_m)) >= fraction


@library.condition("away_from_crossing")
def away_from_crossing(pico: Pico, widths: float = 0.75, default_width_m: float = 1.0) -> bool:
    """PICO has driven ``widths`` corridor widths (odometry) from the last crossing centre.

    Exit Crossing ends when a wall pair appears; where the new path has no wall on one side (the
    next crossing follows at once) it never does, so this lets Enter Crossing take over.
    """
    if pico.percept is None:
        return False
    start = pico.memory.crossing_xy
    if start is None:
        return False
    width = pico.memory.corridor_width_m or default_width_m
    pose = pico.percept.odometry
    return math.dist((pose.x, pose.y), start) >= widths * width


def _past_entry(pico: Pico, widths: float, min_distance_m: float, default_width_m: float) -> bool:
    # Odometry's straight line from ``mark_entry`` (where the corridor ended), in widths.
    start = pico.memory.entry_xy
    if pico.percept is None or start is None:
        return False
    width = pico.memory.corridor_width_m or default_width_m
    pose = pico.percept.odometry
    return math.dist((pose.x, pose.y), start) >= max(min_distance_m, widths * width)


@library.condition("crossing_unresolved")
def crossing_unresolved(
    pico: Pico,
    widths: float = 1.3,
    min_distance_m: float = 1.0,
    max_time_s: float = 15.0,
    default_width_m: float = 1.0,
) -> bool:
    """Enter Crossing has gone ``widths`` corridor widths (at least ``min_distance_m``) from
    where the corridor ended, or ``max_time_s``, and no crossing pattern put it at a centre:
    this is no crossing but an open area (a room), or one too wide to read.

    The distance is odometry's straight line from ``mark_entry``; the width the remembered one.
    """
    entered_t = pico.memory.entry_t
    if entered_t is not None and pico.t - entered_t >= max_time_s:
        return True
    return _past_entry(pico, widths, min_distance_m, default_width_m)


@library.condition("past_corridor_end")
def past_corridor_end(
    pico: Pico, widths: float = 0.3, min_distance_m: float = 0.25, default_width_m: float = 1.0
) -> bool:
    """PICO has gone ``widths`` remembered corridor widths (at least ``min_distance_m``) past
    where the corridor ended (``mark_entry``): far enough in to tell a room from a crossing."""
    return _past_entry(pico, widths, min_distance_m, default_width_m)


@library.condition("situation_is")
def situation_is(pico: Pico, pattern: str = "room") -> bool:
    """The crossing pattern matched this tick is ``pattern`` (crossings.yaml)."""
    return pico.situation.crossing == pattern


@library.condition("time_in_run_below")
def time_in_run_below(pico: Pico, seconds: float = 0.05) -> bool:
    """Less than ``seconds`` of simulated time since the run began (the start's view)."""
    return pico.percept is not None and pico.t < seconds


@library.condition("returning_to_room")
def returning_to_room(pico: Pico) -> bool:
    """The Mapper is driving back into a room from one of its mouths (see ``rooms.py``)."""
    return pico.mapper is not None and pico.mapper.returning_to_room


@library.condition("in_room_pocket")
def in_room_pocket(pico: Pico, max_turn_backs: int = 1) -> bool:
    """Following a room's wall with no mouth of it being explored, after ``max_turn_backs``
    turns back at dead ends in that room (``Mapper.in_room_pocket``): a dead end here is a
    pocket of the room, which the wall leads round."""
    return pico.mapper is not None and pico.mapper.in_room_pocket(int(max_turn_backs))


@library.condition("at_dead_mouth")
def at_dead_mouth(
    pico: Pico,
    along_m: float = 1.2,
    angle_tolerance_deg: float = 15.0,
    max_distance_m: float = 1.0,
    foot_span_deg: float = 10.0,
) -> bool:
    """PICO is at a mouth of the room it is in that led to dead ends only: no corridor to
    explore there. Matched as ``leave_room`` records mouths (its corridor's centre line beside
    PICO within the Mapper's loop tolerance across, up to ``along_m`` along the corridor)."""
    mapper, p = pico.mapper, pico.percept
    if p is None or mapper is None:
        return False
    at = mouth_xy(pico, angle_tolerance_deg, max_distance_m, foot_span_deg)
    mapper.mouth_along_m = float(along_m)
    return bool(mapper.at_dead_mouth(at, heading_rad=p.odometry.yaw))


@library.condition("into_dead_mouth")
def into_dead_mouth(
    pico: Pico,
    along_m: float = 1.2,
    angle_tolerance_deg: float = 15.0,
    max_distance_m: float = 1.0,
    foot_span_deg: float = 10.0,
    path_rooms: bool = True,
    max_turns: int = 2,
    own_mouths: bool = False,
) -> bool:
    """PICO drives out of the room it is in into a corridor not worth following the wall
    through: (``own_mouths``) a mouth of the room that led to dead ends only, entered the way
    it was left by, or (``path_rooms``) a mouth of a room lower on the Mapper's path — the room
    it is in is that one again, and the corridor leads round a loop
    (``RoomMapping.into_dead_mouth``). Matched
    as ``leave_room`` records mouths (the corridor's centre line beside PICO). At most
    ``max_turns`` times per room (a way back recorded where it is not met again: circled for
    ever), then the wall is followed into such mouths as before."""
    mapper, p = pico.mapper, pico.percept
    if p is None or mapper is None:
        return False
    at = mouth_xy(pico, angle_tolerance_deg, max_distance_m, foot_span_deg)
    mapper.mouth_along_m = float(along_m)
    return bool(
        mapper.into_dead_mouth(
            at,
            p.odometry.yaw,
            path_rooms=bool(path_rooms),
            max_turns=int(max_turns),
            own_mouths=bool(own_mouths),
        )
    )


@library.condition("circling")
def circling(pico: Pico) -> bool:
    """Room's wall track has closed on itself with no mouth on the way (``track_room``)."""
    return pico.memory.circling


@library.condition("wall_ahead")
def wall_ahead(pico: Pico, distance_m: float = 0.35, half_deg: float = 20.0) -> bool:
    """Something within ``distance_m`` in ±``half_deg`` ahead (valid averaged ranges)."""
    near = nearest_in(pico, -half_deg, half_deg)
    return near is not None and near[1] < distance_m


@library.condition("followed_at_least")
def followed_at_least(pico: Pico, distance_m: float = 0.5, sample_m: float = 0.25) -> bool:
    """Room has followed its wall for ``distance_m`` (``track_room``'s track, a point every
    ``sample_m``): a corridor pair seen before that is the one Room was just entered from."""
    track = pico.memory.room_track or ()
    return (len(track) - 1) * sample_m >= distance_m
