"""Across a room on the replay, along exploring's track with its corners cut (``ToMouth``).

Exploring crosses a room by following its wall (``pico_fsm.behaviour.rooms``), which is the long
way round; the mapped graph keeps what it drove there as a room passage (odometry points from
the mouth it entered by, or the spawn, to the mouth it left by; ``pico_fsm.behaviour.mapgraph``)
and each mouth's corridor heading. On the replay the plan names the room's track and mouth
(``CrossingMap.room_target``), and ``drive_to_mouth`` drives it like a string pulled taut:

1. it aims at the farthest point of the track (within ``look_m``) that the laser shows free
   of anything nearer than ``clearance_m`` to the straight line there — free space exploring
   drove through, the wall-following detours cut off;
2. the track ends ``approach_m`` in front of the mouth, on its corridor's centre line, and at
   the mouth: once there, along that line into the corridor with the seed's exponential decay
   onto it, ψ = −atan(β·e) (e the offset from the line), until ``at_mouth`` hands over to
   Normal.

3. past the room: a point of a later room of the way, a crossing of the way or a point of what
   exploring saw free from one down an opening (``later_look_m``, ``ray_step_m``), in view and
   free, is cut across to, the way between done (turned to on the spot first, once, when it
   lies behind: no way driven); the way's next room is crossed from where its track comes
   into view (``room_in_view``, RoomInView), and a mouth whose corridor turns at once is made
   for at the turn (``bend_mouth``);
4. back from Safety the aim is found again, and after ``max_safety`` interruptions
   ShortcutFailed follows the wall after all.

A heading error over ``turn_above_deg`` (on the mouth's line: ``line_turn_deg``) is turned on
the spot first. Headings are maze axes
corrected by the heading reference (``pico_fsm.behaviour.compass``). Safety still guards: a
wall (or a pillar) nearer than its distance interrupts, and Drive Safe's history comes back.
"""

from __future__ import annotations

import math

import numpy as np

from pico_fsm.behaviour.geometry import (
    line_offsets,
    percept_safety_ranges,
    points_of,
    readable_ranges,
    scan_points,
    wrap_angle,
)
from pico_fsm.behaviour.loops import XY
from pico_fsm.behaviour.model import Pico, found_now, remember_found
from pico_fsm.behaviour.registry import library
from pico_fsm.behaviour.replay import ReplayPlan
from pico_fsm.messages import STOP, Percept, Twist

QUARTER = 0.5 * math.pi
PLANNED_TURN = "planned_turn"  # the crossing type of a turn the replay makes by odometry


def _axis(heading: int, pico: Pico) -> float:
    """The odometry yaw of maze axis ``heading`` (quarter turns), drift-corrected."""
    drift = pico.memory.yaw_drift_rad or 0.0
    return heading * QUARTER + drift


def visible(
    percept: Percept,
    points: np.ndarray,
    clearance_m: float,
    raw_window_deg: float | None = None,
    corner_margin_m: float = 0.08,
) -> np.ndarray:
    """Per odometry point (rows of ``points``): whether the straight line from PICO to it is
    free, in the latest view, of anything nearer than ``clearance_m`` to it, and the beam
    towards it usable and reading at least that far. A point outside the laser's field of view
    is not; nor is one whose own beam is masked (averaging while PICO turns on the spot masks
    beams, and a wall there would then block nothing). With ``raw_window_deg`` the view is
    Safety's (``safety_ranges``: a wall end the averaging smears several cm too far is taken
    from the raw scan, as ``wall_too_close`` takes it)."""
    pose = percept.odometry
    rel = points - np.array([pose.x, pose.y])
    c, s = math.cos(pose.yaw), math.sin(pose.yaw)
    fx, fy = c * rel[:, 0] + s * rel[:, 1], -s * rel[:, 0] + c * rel[:, 1]  # robot frame
    dist = np.hypot(fx, fy)
    angles = np.asarray(percept.angles)
    ranges = _view_ranges(percept, raw_window_deg, corner_margin_m)
    ox, oy = scan_points(percept) if raw_window_deg is None else points_of(ranges, angles)
    ux, uy = fx / np.maximum(dist, 1e-9), fy / np.maximum(dist, 1e-9)
    blocked = _blocked(ox, oy, ux, uy, dist, float(clearance_m))
    bearing = np.arctan2(fy, fx)
    in_view = (bearing >= angles[0]) & (bearing <= angles[-1]) if len(angles) else bearing < 0
    reaches = _beam_reaches(percept, ranges, bearing, dist - clearance_m)
    return in_view & ~blocked & reaches


def _blocked(
    ox: np.ndarray, oy: np.ndarray, ux: np.ndarray, uy: np.ndarray, d: np.ndarray, c: float
) -> np.ndarray:
    # Per line: a scan point ahead on it within the clearance (one compiled pass; bit for bit
    # its numpy reference, tests/test_kernels_match_numpy.py).
    from pico_fsm.perception._kernels import blocked_kernel

    def f64(a: np.ndarray) -> np.ndarray:
        return np.ascontiguousarray(a, dtype=np.float64)

    return blocked_kernel(f64(ox), f64(oy), f64(ux), f64(uy), f64(d), c)


def _view_ranges(
    percept: Percept, raw_window_deg: float | None, corner_margin_m: float
) -> np.ndarray:
    # The averaged ranges as readable_ranges gives them, or Safety's (see ``visible``).
    if raw_window_deg is None or percept.raw is None:
        return readable_ranges(percept)
    return readable_ranges(percept, percept_safety_ranges(percept, raw_window_deg, corner_margin_m))


def _beam_reaches(
    percept: Percept, ranges: np.ndarray, bearing: np.ndarray, dist: np.ndarray
) -> np.ndarray:
    # The beam nearest each bearing is not masked and reads at least ``dist`` (no return, +inf,
    # reads beyond anything; a dropout, 0 or NaN, reads nothing).
    angles = np.asarray(percept.angles)
    if not len(angles):
        return np.zeros(len(bearing), dtype=bool)
    step = (angles[-1] - angles[0]) / max(len(angles) - 1, 1)
    i = np.clip(np.rint((bearing - angles[0]) / step), 0, len(angles) - 1).astype(int)
    return ranges[i] >= dist


@library.controller("drive_to_mouth")
def drive_to_mouth(
    pico: Pico,
    speed_mps: float = 0.25,
    approach_m: float = 0.6,
    clearance_m: float = 0.35,
    look_m: float = 6.0,
    reach_m: float = 0.4,
    beta: float = 2.0,
    max_heading_deg: float = 60.0,
    gain: float = 2.0,
    max_angular_rps: float = 0.8,
    turn_above_deg: float = 40.0,
    line_turn_deg: float = 15.0,
    turn_rps: float = 0.6,
    slow_down: float = 0.6,
    raw_window_deg: float = 5.0,
    corner_margin_m: float = 0.08,
    later_look_m: float = 6.0,
    later_margin_deg: float = 15.0,
    ray_step_m: float = 0.25,
    ray_margin_m: float = 0.3,
) -> Twist:
    """ToMouth: across the room along exploring's track, corners cut (the module docstring)."""
    p = pico.percept
    if p is not None and isinstance(pico.mapper, ReplayPlan) and later_look_m > 0.0:
        view = (clearance_m, raw_window_deg, corner_margin_m)
        ray = (ray_step_m, ray_margin_m)
        look = _cut_to_later_room(pico.mapper, p, later_look_m, later_margin_deg, view, ray)
        if look is not None:
            return Twist(angular_z=math.copysign(turn_rps, look))
    target = pico.mapper.room_target if pico.mapper is not None else None
    if target is None or p is None:
        return STOP
    # back from Safety: aim afresh (the aim only moves on while PICO turns towards it, and the
    # point it held may be out of sight now: EMC pick 2 s298491 drove at it into Safety four
    # times, then ShortcutFailed)
    if target.safeties != pico.memory.shortcut_safety:
        target.safeties, target.aim = pico.memory.shortcut_safety, target.reached
    xy, yaw = (p.odometry.x, p.odometry.y), p.odometry.yaw
    out_axis = _axis(target.out, pico)
    mouth = target.xy
    approach_m = approach_m if target.mouth else 0.0  # a crossing: turn there
    front = (mouth[0] - approach_m * math.cos(out_axis), mouth[1] - approach_m * math.sin(out_axis))
    track = np.array([*target.track[:-1], front, mouth], dtype=float)
    last = len(track) - 1
    d = np.hypot(track[:, 0] - xy[0], track[:, 1] - xy[1])
    ahead = d[target.reached :]
    k = int(np.argmin(ahead))
    if ahead[k] < reach_m:
        target.reached += k
    along, across = line_offsets(xy, mouth, out_axis)
    on_line = -approach_m <= along <= reach_m and abs(across) <= reach_m
    limit = math.radians(turn_above_deg)
    if target.reached >= last - 1 or on_line:  # in front of the mouth: along its line, and in
        cap = math.radians(max_heading_deg)
        want = out_axis - max(-cap, min(cap, math.atan(beta * across)))
        limit = math.radians(line_turn_deg)  # square to the corridor before going in
    else:
        candidates = np.arange(target.reached + 1, last)  # up to the point before the mouth
        near = candidates[d[candidates] <= look_m]
        view = (clearance_m, raw_window_deg, corner_margin_m)  # Safety's view of wall ends
        seen = near[visible(p, track[near], *view)] if near.size else near
        # the aim only moves on (a point seen free stays the aim while PICO turns towards it)
        target.aim = max(target.aim, target.reached + 1, int(seen.max()) if seen.size else 0)
        j = min(target.aim, last - 1)
        want = math.atan2(track[j, 1] - xy[1], track[j, 0] - xy[0])
    err = wrap_angle(want - yaw)
    if abs(err) > limit:
        return Twist(angular_z=math.copysign(turn_rps, err))
    speed = speed_mps * (1.0 - slow_down * abs(err) / limit)
    return Twist(linear_x=speed, angular_z=max(-max_angular_rps, min(max_angular_rps, gain * err)))


def _cut_to_later_room(
    plan: ReplayPlan,
    p: Percept,
    look_m: float,
    margin_deg: float,
    view: tuple[float, float, float],
    ray: tuple[float, float] = (0.0, 0.0),
) -> float | None:
    # A point of a later room of the way that the laser shows free straight from here (within
    # look_m; the start room of EMC pick 3 s842675 lies beside the room the way leaves the
    # maze by, which exploring reached round a loop: 2.2 x): across to it, the way between cut.
    # Or a crossing of the way after this room, or a point of what exploring saw free from it
    # down an opening (``ray``: ReplayPlan.later_rays' step and margin; EMC pick 5 s263237's
    # start room opens onto a crossing's side that exploring only looked into: 1.38 x), then
    # to the crossing: whichever is farther along the way. Such points behind PICO (outside
    # its field of view less margin_deg) are turned to first, once per room crossed (on the
    # spot: no way driven): the bearing to turn by, else None.
    target, later = plan.room_target, plan.later_points()
    if target is None:
        return None
    k = _seen_free(p, later, look_m, view)
    rays = plan.later_rays(*ray) if ray[0] > 0.0 else []
    seen = _all_seen_free(p, rays, look_m, view)
    # the crossing farthest along the way, by the point of its view nearest to it, or the
    # later room's point, whichever is farther along the way
    r = max(seen, key=lambda j: (rays[j][0], -rays[j][1]), default=None)
    if r is not None and (k is None or plan.step_order(rays[r][0]) > plan.rooms[later[k][0]].order):
        plan.jump_to_node(rays[r][0], rays[r][2], (p.odometry.x, p.odometry.y))
        return None
    if k is not None:
        plan.jump_to(later[k][0], later[k][1])
        return None
    if not later and not rays:
        return None
    points = np.array([xy for _, _, xy in later] + [xy for _, _, xy in rays], dtype=float)
    rel = points - np.array([p.odometry.x, p.odometry.y])
    near = np.flatnonzero(np.hypot(rel[:, 0], rel[:, 1]) <= look_m)
    if not near.size or target.looked or not len(p.angles):
        return None
    bearing = np.arctan2(rel[near, 1], rel[near, 0]) - p.odometry.yaw
    bearing = (bearing + math.pi) % (2.0 * math.pi) - math.pi
    half = min(-float(p.angles[0]), float(p.angles[-1])) - math.radians(margin_deg)
    behind = np.flatnonzero(np.abs(bearing) > half)
    if not behind.size:
        target.looked = True  # all in view now: not seen free from here
        return None
    return float(bearing[behind.max()])


def _all_seen_free(
    p: Percept, points: list[tuple[int, int, XY]], look_m: float, view: tuple[float, float, float]
) -> list[int]:
    # Which of ``points`` (a, b, xy) within look_m the laser shows free straight from PICO
    # (``visible``), by index.
    if not points:
        return []
    xy = np.array([pt for _, _, pt in points], dtype=float)
    near = np.flatnonzero(np.hypot(xy[:, 0] - p.odometry.x, xy[:, 1] - p.odometry.y) <= look_m)
    if not near.size:
        return []
    return [int(i) for i in near[visible(p, xy[near], *view)]]


def _seen_free(
    p: Percept, points: list[tuple[int, int, XY]], look_m: float, view: tuple[float, float, float]
) -> int | None:
    # The last of ``points`` (room, index, xy) within look_m that the laser shows free straight
    # from PICO, None: none.
    return max(_all_seen_free(p, points, look_m, view), default=None)


@library.condition("room_in_view")
def room_in_view(
    pico: Pico,
    look_m: float = 6.0,
    clearance_m: float = 0.35,
    raw_window_deg: float = 5.0,
    corner_margin_m: float = 0.08,
) -> bool:
    """Replaying, on the way to the way's next room (no crossing to turn at before it): a
    point of what exploring drove in it, within ``look_m``, that the laser shows free straight
    from here, nothing nearer than ``clearance_m`` to the line (in Safety's view of wall ends,
    ``raw_window_deg`` / ``corner_margin_m``) — across to it now, not first to where exploring
    came into the room (which may lie beyond: a crossing on the room's track the way arrives
    at past it, EMC pick 3 s943883, 1.43 x)."""
    p, plan = pico.percept, pico.mapper
    if p is None or not isinstance(plan, ReplayPlan):
        remember_found(pico, "room_in_view", None)
        return False
    ahead = plan.room_ahead()
    k = _seen_free(p, ahead, look_m, (clearance_m, raw_window_deg, corner_margin_m))
    found = None if k is None else (plan, ahead[k][0], ahead[k][1])
    remember_found(pico, "room_in_view", found)
    return found is not None


@library.action("take_room_in_view")
def take_room_in_view(pico: Pico) -> None:
    """The room ``room_in_view`` found this tick: the plan crosses it, from the point seen."""
    found = found_now(pico, "room_in_view")
    if found is not None:
        plan, room, point = found
        plan.cross_room_from(room, point)


@library.action("trace_room")
def trace_room(pico: Pico, sample_m: float = 0.25, join_m: float = 0.3) -> None:
    """Every tick in a room: the map records where PICO drives (a point every ``sample_m``),
    the room passage a replay drives again; where two passages' tracks come within ``join_m``
    of each other, a replay can switch from one to the other there."""
    if pico.mapper is not None and pico.percept is not None:
        xy = (pico.percept.odometry.x, pico.percept.odometry.y)
        pico.mapper.trace(xy, sample_m, join_m)


@library.condition("room_shortcut")
def room_shortcut(pico: Pico) -> bool:
    """The map names a mouth to make for straight across this room (a replay)."""
    return pico.mapper is not None and pico.mapper.room_target is not None


def _mouth_offsets(pico: Pico, max_heading_deg: float) -> tuple[float, float] | None:
    # (along, across) of PICO on the replay's mouth's line, once the track is driven up to the
    # point in front of the mouth and PICO heads within max_heading_deg of its corridor (None:
    # not yet, or no mouth to make for).
    target = pico.mapper.room_target if pico.mapper is not None else None
    p = pico.percept
    if target is None or p is None or target.reached < len(target.track) - 1:
        return None
    axis = _axis(target.out, pico)
    if abs(wrap_angle(p.odometry.yaw - axis)) > math.radians(max_heading_deg):
        return None
    return line_offsets((p.odometry.x, p.odometry.y), target.xy, axis)


@library.condition("at_mouth")
def at_mouth(
    pico: Pico, past_m: float = -0.3, max_off_m: float = 0.4, max_heading_deg: float = 45.0
) -> bool:
    """PICO is at the replay's mouth: the track driven up to it, at least ``past_m`` past it
    along its corridor (negative: before it), within ``max_off_m`` of its centre line and
    ``max_heading_deg`` of its heading — near where exploring left the room into the corridor."""
    at = _mouth_offsets(pico, max_heading_deg)
    return at is not None and at[0] >= past_m and abs(at[1]) <= max_off_m


@library.condition("past_mouth")
def past_mouth(
    pico: Pico, past_m: float = 0.1, max_off_m: float = 0.5, max_heading_deg: float = 45.0
) -> bool:
    """PICO is ``past_m`` or more beyond the replay's mouth (the track driven up to it), within
    ``max_off_m`` of its centre line and ``max_heading_deg`` of its heading: in its corridor
    (a crossing passed on the room's track: leaving it the way the plan goes)."""
    at = _mouth_offsets(pico, max_heading_deg)
    return at is not None and at[0] >= past_m and abs(at[1]) <= max_off_m


@library.action("start_shortcut")
def start_shortcut(pico: Pico) -> None:
    """The replay begins crossing the room to its mouth now (``crossing_overdue`` counts from
    here, through any Safety or Blind on the way, and Safety's interruptions from none)."""
    pico.memory.shortcut_since_t = pico.t
    pico.memory.shortcut_safety = 0
    pico.memory.shortcut_order = None


@library.action("count_shortcut_safety")
def count_shortcut_safety(pico: Pico) -> None:
    """Into Safety: one more interruption of the replay's way across a room, if it is on one
    (``crossing_overdue``'s ``max_safety``)."""
    if pico.mapper is not None and pico.mapper.room_target is not None:
        pico.memory.shortcut_safety += 1


@library.action("bend_mouth")
def bend_mouth(pico: Pico, within_m: float = 0.5, slack_m: float = 0.5) -> None:
    """Into ToMouth: where the mouth's corridor turns within ``within_m`` of it on the way
    (the passage to the next node at most ``slack_m`` longer than that L), make for where it
    turns and leave the way it goes on from there (``ReplayPlan.bend_mouth``)."""
    if isinstance(pico.mapper, ReplayPlan):
        pico.mapper.bend_mouth(within_m, slack_m)


@library.condition("crossing_overdue")
def crossing_overdue(
    pico: Pico,
    seconds: float = 60.0,
    max_safety: int = 4,
    seconds_per_m: float = 6.0,
    restart_on_cut: bool = True,
) -> bool:
    """Crossing the room (since ``start_shortcut``, else since ToMouth was entered) has taken
    longer than ``seconds`` — or than ``seconds_per_m`` per metre of the track to the mouth,
    where that is longer (ToMouth drives 0.25 m/s) —, or Safety has interrupted it
    ``max_safety`` times (0: no limit): Safety's returns to ToMouth do not restart the clock,
    so a shortcut that keeps meeting a wall still gives up — and without waiting out the clock,
    backing off again and again. With ``restart_on_cut`` a cut across to a later room or
    crossing of the way (the target's hop moved on) restarts the clock: a new crossing."""
    if max_safety > 0 and pico.memory.shortcut_safety >= max_safety:
        return True
    limit = seconds
    target = pico.mapper.room_target if pico.mapper is not None else None
    if target is not None:
        # Cut across from the start room to a later room's point at 37 s, ToMouth was 1.6 m
        # from it at 60 s when ShortcutFailed gave up, and the replay, lost, explored (EMC
        # pick 8 s987276 s0: 1.27 x).
        known = pico.memory.shortcut_order
        if known is None or (restart_on_cut and target.order > known):
            if known is not None:
                pico.memory.shortcut_since_t = pico.t
            pico.memory.shortcut_order = target.order
    if target is not None and len(target.track) > 1:
        # a track round the walls of a room that hide its mouth (no corner to cut): 17 m took
        # ToMouth 60 s, 0.35 m short of the mouth, and the replay, lost, explored (EMC pick 1
        # s724789 s1: 3.87 x)
        track = np.asarray(target.track, dtype=float)
        length = float(np.hypot(*np.diff(track, axis=0).T).sum())
        limit = max(seconds, seconds_per_m * length)
    since = pico.memory.shortcut_since_t
    return pico.t - (pico.state_entered_t if since is None else since) > limit


def _turn_due(
    pico: Pico, reach_m: float, ahead_m: float, only_seen: bool
) -> tuple[ReplayPlan, int, str] | None:
    p, plan = pico.percept, pico.mapper
    if p is None or not isinstance(plan, ReplayPlan):
        return None
    xy = (p.odometry.x, p.odometry.y)
    due = plan.turn_due(xy, p.odometry.yaw, reach_m, ahead_m, only_seen)
    return None if due is None else (plan, *due)


@library.condition("planned_turn")
def planned_turn(pico: Pico, reach_m: float = 0.25, ahead_m: float = 0.02) -> bool:
    """Replaying: PICO is at a node the way turns at that exploring only saw (a crossing it
    drove through uncounted, or a corner two views met at) — at most ``ahead_m`` short of it,
    at most ``reach_m`` past or aside: turn there by odometry, whether or not a crossing centre
    is found."""
    due = _turn_due(pico, reach_m, ahead_m, only_seen=True)
    remember_found(pico, "planned_turn", due)
    return due is not None


@library.condition("planned_turn_at_any_node")
def planned_turn_at_any_node(pico: Pico, reach_m: float = 0.5, ahead_m: float = 0.5) -> bool:
    """Replaying: PICO is within ``ahead_m`` short of (``reach_m`` past or aside) any node the
    way turns at, driven or only seen — for Enter Crossing unresolved there
    (PlannedTurnUnresolved): the plan's turn, not a room. ``take_planned_turn`` takes it."""
    due = _turn_due(pico, reach_m, ahead_m, only_seen=False)
    remember_found(pico, "planned_turn", due)
    return due is not None


@library.action("take_planned_turn")
def take_planned_turn(pico: Pico) -> None:
    """The turn ``planned_turn`` found this tick: the direction to turn (Turning reads it), the
    plan's step done. The crossing's type is ``planned_turn`` (the summary's crossings list it
    so), which has no turn rules: the turn ends by odometry and the maze axis."""
    due = found_now(pico, "planned_turn")
    if due is None:
        return
    plan, step, direction = due
    plan.take_turn(step)
    pico.memory.crossing = PLANNED_TURN
    pico.memory.turn_choice = direction


def _room_due(
    pico: Pico,
    past_m: float,
    max_along_m: float,
    max_off_m: float,
    max_heading_deg: float,
    near_m: float,
) -> tuple[ReplayPlan, int] | None:
    p, plan = pico.percept, pico.mapper
    if p is None or not isinstance(plan, ReplayPlan):
        return None
    xy, yaw = (p.odometry.x, p.odometry.y), p.odometry.yaw
    due = plan.room_due(xy, yaw, past_m, max_along_m, max_off_m, max_heading_deg, near_m)
    return None if due is None else (plan, due)


@library.condition("planned_room")
def planned_room(
    pico: Pico,
    past_m: float = 0.2,
    max_along_m: float = 1.2,
    max_off_m: float = 0.5,
    max_heading_deg: float = 45.0,
    near_m: float = 0.3,
) -> bool:
    """Replaying: PICO is ``past_m`` to ``max_along_m`` into the way's next room, past the
    mouth exploring came into it by (within ``max_off_m`` of its line and ``max_heading_deg`` of
    its heading), or within ``near_m`` of that mouth heading any way (a bend there), whether or
    not it sees a room there this time."""
    due = _room_due(pico, past_m, max_along_m, max_off_m, max_heading_deg, near_m)
    remember_found(pico, "planned_room", due)
    return due is not None


@library.action("take_planned_room")
def take_planned_room(pico: Pico) -> None:
    """The room ``planned_room`` found this tick: the plan crosses it to its mouth (``ToMouth``
    reads the target)."""
    due = found_now(pico, "planned_room")
    if due is not None:
        plan, room = due
        plan.cross_room(room)
