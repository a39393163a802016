"""Arrow signs in Decision Making: which way a confirmed sign near a crossing says to go.

The Vision node (``pico_fsm.perception.vision``) confirms signs over frames and places them in
the odometry frame with the way each points (along its wall). At a crossing's centre,
``choose_direction`` (``follow_signs``) asks :func:`sign_choice` for the nearest confirmed sign
not used yet that belongs to this crossing: in PICO's frame (heading at arrival) at most
``ahead_widths`` corridor widths ahead (the far wall, or the far wall of the cell beyond), at
most ``behind_widths`` behind (a side wall of the cell before) and ``lateral_widths`` to a side
(the crossing's side walls, not a neighbouring corridor's). The way it points, relative to
PICO's heading and snapped to a quarter turn, is preferred among the Mapper's unexplored
openings — before the strategy, after open space seen through an opening. The Mapper records
the crossing as ever, so a misleading sign into a dead end is recovered from like any dead end.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from pico_fsm.behaviour.geometry import wrap_angle
from pico_fsm.behaviour.model import Pico, found_now, remember_found
from pico_fsm.behaviour.registry import library
from pico_fsm.fsm import StateName
from pico_fsm.messages import STOP, ConfirmedSign, Percept, Twist

QUARTERS = {0: "ahead", 1: "left", -1: "right", 2: "back", -2: "back"}


def relative_way(direction: float, yaw: float, axis_tolerance_deg: float) -> str | None:
    """``ahead`` / ``left`` / ``right`` / ``back`` for a world direction seen from heading
    ``yaw`` (rad), None when it is more than ``axis_tolerance_deg`` off every quarter turn."""
    rel = wrap_angle(direction - yaw)
    quarter = round(rel / (math.pi / 2))
    if abs(rel - quarter * math.pi / 2) > math.radians(axis_tolerance_deg):
        return None
    return QUARTERS[int(quarter)]


def _key(sign: ConfirmedSign) -> tuple[str, float, float]:
    return sign.points, round(sign.first_t, 3), round(sign.x, 1)


def sign_choice(
    pico: Pico,
    ahead_widths: float = 2.0,
    behind_widths: float = 1.2,
    lateral_widths: float = 0.8,
    axis_tolerance_deg: float = 30.0,
) -> tuple[str, ConfirmedSign] | None:
    """The way the nearest unused confirmed sign of this crossing points, and the sign; None:
    there is none (see the module docstring for which signs belong to a crossing)."""
    percept = pico.percept
    if percept is None or percept.signs is None:
        return None
    pose = percept.odometry
    width = pico.memory.corridor_width_m or pico.memory.pattern_width_m or 1.0
    used = pico.memory.signs_used
    c, s = math.cos(pose.yaw), math.sin(pose.yaw)
    best: tuple[float, ConfirmedSign] | None = None
    for sign in percept.signs.confirmed:
        if sign.direction is None or _key(sign) in used:
            continue
        dx, dy = sign.x - pose.x, sign.y - pose.y
        ahead, lateral = dx * c + dy * s, -dx * s + dy * c
        if not (-behind_widths * width <= ahead <= ahead_widths * width):
            continue
        if abs(lateral) > lateral_widths * width:
            continue
        d = math.hypot(dx, dy)
        if best is None or d < best[0]:
            best = (d, sign)
    if best is None:
        return None
    way = relative_way(best[1].direction or 0.0, pose.yaw, axis_tolerance_deg)
    return (way, best[1]) if way is not None else None


def mark_used(pico: Pico, sign: ConfirmedSign, way: str, choice: str) -> dict[str, Any]:
    """Remember that ``sign`` decided at this crossing (it decides no other); when PICO took
    the way it points, it counts as obeyed (the run summary's ``signs.obeyed``)."""
    pico.memory.signs_used.add(_key(sign))
    entry = {
        "t": round(pico.t, 3),
        "points": sign.points,
        "way": way,
        "choice": choice,
        "x": round(sign.x, 3),
        "y": round(sign.y, 3),
        "obeyed": way == choice,
    }
    pico.memory.signs_decided.append(entry)
    return entry


# --- signs in rooms ------------------------------------------------------------------------------
#
# In a room (Drive Safe's Room: an open area, no crossing centre) PICO decides which mouth to
# take. A confirmed sign on a corridor's wall (a wall across from it about a corridor width
# away, not the open room) says there: the lane in front of me, the way I point. The lane is the
# line half a corridor width out from the sign's face, along the way it points; PICO drives to
# a point of that lane before the sign (the sign's own point for a sign on a far wall; before a
# mouth for a sign beside it: the nearest of half a width, a width, ... up to ``approach_widths``
# widths back whose way from PICO the laser sees free), turns the way the sign points and drives
# on along the lane into the corridor (Normal, where the Mapper records the mouth as any
# other). The sign must be in view now and near.


@dataclass(frozen=True)
class RoomSign:
    """Where a sign seen from a room sends PICO: drive to ``goal_xy``, then go ``way_rad``."""

    sign: ConfirmedSign
    goal_xy: tuple[float, float]  # odometry, m
    way_rad: float  # odometry yaw, on a maze axis when the heading reference is known


def _snap_way(direction: float, drift: float | None, axis_tolerance_deg: float) -> float | None:
    """``direction`` on the nearest maze axis (odometry frame, drift-corrected), None when it
    is more than ``axis_tolerance_deg`` off every axis."""
    d = drift or 0.0
    quarter = math.pi / 2
    axis = quarter * round((direction - d) / quarter)
    if abs(wrap_angle(direction - d - axis)) > math.radians(axis_tolerance_deg):
        return None
    return wrap_angle(axis + d)


def seen_free(
    percept: Percept,
    a: tuple[float, float],
    b: tuple[float, float],
    half_width_m: float,
    margin_m: float,
    step_m: float = 0.1,
    near_m: float = 0.3,
) -> bool:
    """Whether the laser sees the strip from ``a`` to ``b`` (odometry), ``half_width_m`` either
    side of its middle line, as free: every sample point's beam reads at least ``margin_m``
    beyond it. Points nearer than ``near_m`` or outside the laser's view are not judged."""
    pose = percept.odometry
    angles, ranges = percept.angles, np.asarray(percept.ranges, dtype=float)
    if not len(angles):
        return False
    length = math.dist(a, b)
    ux, uy = ((b[0] - a[0]) / length, (b[1] - a[1]) / length) if length > 0 else (0.0, 0.0)
    steps = np.linspace(0.0, length, max(2, int(length / step_m) + 1))
    offsets = np.array([-half_width_m, 0.0, half_width_m])
    qx = a[0] + steps[:, None] * ux - offsets[None, :] * uy
    qy = a[1] + steps[:, None] * uy + offsets[None, :] * ux
    dx, dy = (qx - pose.x).ravel(), (qy - pose.y).ravel()
    dist = np.hypot(dx, dy)
    bearing = np.remainder(np.arctan2(dy, dx) - pose.yaw + math.pi, 2.0 * math.pi) - math.pi
    judged = (dist >= near_m) & (bearing >= angles[0]) & (bearing <= angles[-1])
    if not judged.any():
        return True
    idx = np.clip(np.searchsorted(angles, bearing[judged]), 0, len(angles) - 1)
    usable = np.ones(len(angles), dtype=bool)
    if percept.valid is not None and len(percept.valid) == len(angles):
        usable = np.asarray(percept.valid, dtype=bool)
    seen = np.where(usable & ~np.isnan(ranges), ranges, np.inf)[idx]
    return bool(np.all(seen >= dist[judged] + margin_m))


def beam_hit(percept: Percept, point: tuple[float, float]) -> tuple[float, float] | None:
    """Where the laser's beam towards ``point`` (odometry) ends (averaged range), None: out of
    its view or an unusable beam; a beam with no return ends far beyond."""
    pose = percept.odometry
    angles = percept.angles
    dx, dy = point[0] - pose.x, point[1] - pose.y
    bearing = wrap_angle(math.atan2(dy, dx) - pose.yaw)
    if not len(angles) or not angles[0] <= bearing <= angles[-1]:
        return None
    i = min(int(np.searchsorted(angles, bearing)), len(angles) - 1)
    if percept.valid is not None and len(percept.valid) == len(angles) and not percept.valid[i]:
        return None
    r = float(percept.ranges[i])
    if math.isnan(r):
        return None
    r = min(r, 1e3)
    heading = pose.yaw + bearing
    return pose.x + r * math.cos(heading), pose.y + r * math.sin(heading)


def _lane_goal(
    percept: Percept,
    here: tuple[float, float],
    lane: tuple[float, float],
    way: tuple[float, float],
    width: float,
    approach_widths: float,
    half_width_m: float,
    margin_m: float,
) -> tuple[float, float] | None:
    """The lane's point to drive to: PICO's own projection on it (not past the sign's point
    ``lane``), else half a width, a width, ... up to ``approach_widths`` widths before ``lane``
    — the first whose strip from PICO is seen free (an oblique way to a mouth cuts its corner;
    one from farther back does not). None: none is."""
    along = min(0.0, (here[0] - lane[0]) * way[0] + (here[1] - lane[1]) * way[1])
    steps = [k * 0.5 for k in range(1, int(2 * approach_widths) + 1)]
    for back in sorted({min(-along, k * width) for k in steps} or {-along}):
        goal = (lane[0] - back * way[0], lane[1] - back * way[1])
        if seen_free(percept, here, goal, half_width_m, margin_m):
            return goal
    return None


def room_sign_goal(
    pico: Pico,
    max_distance_m: float = 3.5,
    recent_s: float = 1.0,
    approach_widths: float = 1.5,
    opposite_widths: float = 1.3,
    half_width_m: float = 0.32,
    margin_m: float = 0.05,
    axis_tolerance_deg: float = 30.0,
    default_width_m: float = 1.0,
) -> RoomSign | None:
    """The nearest unused confirmed sign seen in the last ``recent_s``, at most
    ``max_distance_m`` away, pointing within ``axis_tolerance_deg`` of a maze axis, whose lane
    PICO can reach (:func:`_lane_goal`: at most ``approach_widths`` corridor widths before the
    sign's point of the lane, the strip to it seen free ``half_width_m`` either side and
    ``margin_m`` short of any wall — the lane on from there is seen from the goal, SignLane
    stops at a wall);
    None: there is none. The corridor width is the remembered one (``default_width_m`` until
    one is)."""
    percept = pico.percept
    if percept is None or percept.signs is None:
        return None
    pose = percept.odometry
    here = (pose.x, pose.y)
    width = pico.memory.corridor_width_m or default_width_m
    best: tuple[float, RoomSign] | None = None
    for sign in percept.signs.confirmed:
        if sign.direction is None or _key(sign) in pico.memory.signs_used:
            continue
        d = math.dist(here, (sign.x, sign.y))
        if pico.t - sign.last_t > recent_s or d > max_distance_m:
            continue
        way = _snap_way(sign.direction, pico.memory.yaw_drift_rad, axis_tolerance_deg)
        if way is None:
            continue
        ax, ay = math.cos(way), math.sin(way)
        nx, ny = -ay, ax  # the face's normal: the side of the wall PICO is on
        if (here[0] - sign.x) * nx + (here[1] - sign.y) * ny < 0:
            nx, ny = -nx, -ny
        across = (sign.x + nx * opposite_widths * width, sign.y + ny * opposite_widths * width)
        hit = beam_hit(percept, across)
        if hit is None or math.dist(here, hit) >= math.dist(here, across) + margin_m:
            continue  # no wall across from it: a sign on a room's own wall, not a corridor's
        lane = (sign.x + nx * width / 2, sign.y + ny * width / 2)
        goal = _lane_goal(
            percept, here, lane, (ax, ay), width, approach_widths, half_width_m, margin_m
        )
        if goal is not None and (best is None or d < best[0]):
            best = (d, RoomSign(sign, goal, way))
    return None if best is None else best[1]


@library.condition("room_sign")
def room_sign(
    pico: Pico,
    follow_signs: bool = True,
    max_distance_m: float = 3.5,
    recent_s: float = 1.0,
    approach_widths: float = 1.5,
    opposite_widths: float = 1.3,
    half_width_m: float = 0.32,
    margin_m: float = 0.05,
    axis_tolerance_deg: float = 30.0,
    default_width_m: float = 1.0,
) -> bool:
    """In a room, a sign in view says which way to leave it (:func:`room_sign_goal`);
    ``follow_signs: false`` ignores signs in rooms. What it found is kept for this tick's
    ``aim_at_sign``."""
    found = None
    if follow_signs:
        found = room_sign_goal(
            pico,
            max_distance_m,
            recent_s,
            approach_widths,
            opposite_widths,
            half_width_m,
            margin_m,
            axis_tolerance_deg,
            default_width_m,
        )
    remember_found(pico, "room_sign", found)
    return found is not None


@library.action("aim_at_sign")
def aim_at_sign(pico: Pico) -> None:
    """Take the sign ``room_sign`` found this tick: remember its goal and way (``to_sign_goal``,
    ``turn_to_sign_way`` steer by them); it decides nowhere else (the summary's
    ``signs.decided``, obeyed: PICO goes the way it points)."""
    found = found_now(pico, "room_sign")
    if found is None or pico.percept is None:
        pico.memory.sign_goal_xy = pico.memory.sign_way_rad = None
        return
    pico.memory.sign_goal_xy, pico.memory.sign_way_rad = found.goal_xy, found.way_rad
    way = relative_way(found.way_rad, pico.percept.odometry.yaw, 45.0) or "ahead"
    mark_used(pico, found.sign, way, way)


def _goal_offset(pico: Pico) -> tuple[float, float] | None:
    """(distance m, bearing rad) of the sign's goal from PICO, None: no goal."""
    goal, p = pico.memory.sign_goal_xy, pico.percept
    if goal is None or p is None:
        return None
    pose = p.odometry
    dx, dy = goal[0] - pose.x, goal[1] - pose.y
    return math.hypot(dx, dy), wrap_angle(math.atan2(dy, dx) - pose.yaw)


@library.condition("at_sign_goal")
def at_sign_goal(pico: Pico, reach_m: float = 0.08) -> bool:
    """PICO is within ``reach_m`` of the sign's goal (or has none: nothing to drive to)."""
    offset = _goal_offset(pico)
    return offset is None or offset[0] <= reach_m


@library.condition("facing_sign_way")
def facing_sign_way(pico: Pico, tolerance_deg: float = 3.0) -> bool:
    """PICO's heading is within ``tolerance_deg`` of the way the sign points (or there is none)."""
    way, p = pico.memory.sign_way_rad, pico.percept
    if way is None or p is None:
        return True
    return abs(wrap_angle(way - p.odometry.yaw)) <= math.radians(tolerance_deg)


@library.controller("to_sign_goal")
def to_sign_goal(
    pico: Pico,
    speed_mps: float = 0.2,
    gain: float = 2.0,
    max_angular_rps: float = 0.8,
    turn_first_deg: float = 30.0,
    slow_within_m: float = 0.3,
    min_speed_mps: float = 0.03,
) -> Twist:
    """Drive to the sign's goal: turn on the spot towards it while it is more than
    ``turn_first_deg`` off ahead, else ω = gain · bearing, slowing over the last
    ``slow_within_m``."""
    offset = _goal_offset(pico)
    if offset is None:
        return STOP
    d, bearing = offset
    w = max(-max_angular_rps, min(max_angular_rps, gain * bearing))
    if abs(bearing) > math.radians(turn_first_deg):
        return Twist(angular_z=w)
    v = max(min_speed_mps, speed_mps * min(1.0, d / slow_within_m)) * math.cos(bearing)
    return Twist(linear_x=v, angular_z=w)


@library.controller("turn_to_sign_way")
def turn_to_sign_way(
    pico: Pico, gain: float = 2.0, max_angular_rps: float = 0.8, min_angular_rps: float = 0.15
) -> Twist:
    """Turn on the spot to the way the sign points: ω = gain · error, at least
    ``min_angular_rps``."""
    way, p = pico.memory.sign_way_rad, pico.percept
    if way is None or p is None:
        return STOP
    err = wrap_angle(way - p.odometry.yaw)
    speed = max(min_angular_rps, min(max_angular_rps, gain * abs(err)))
    return Twist(angular_z=math.copysign(speed, err))


@library.condition("look_round_due")
def look_round_due(pico: Pico, camera: bool = True, min_apart_m: float = 2.0) -> bool:
    """With the camera on (and ``camera``: looking round is wanted), PICO has not looked round
    within ``min_apart_m`` of here (``mark_looked_round``)."""
    p = pico.percept
    if not camera or p is None or p.signs is None:
        return False
    last = pico.memory.looked_round_xy
    return last is None or math.dist(last, (p.odometry.x, p.odometry.y)) > min_apart_m


@library.action("mark_looked_round")
def mark_looked_round(pico: Pico) -> None:
    """Remember where PICO looked round (``look_round_due``), when (``resume_crossing``) and
    from which state (``looked_from``). Back from Blind the look goes on: the time blind does
    not count towards ``looked_round`` (with frequent dropouts it never came round)."""
    mem = pico.memory
    if pico.previous_state == "Blind" and mem.look_t is not None and mem.blind_t is not None:
        mem.look_t += pico.t - mem.blind_t
        return
    mem.look_t = pico.t
    mem.look_from = pico.previous_state
    if pico.percept is not None:
        mem.looked_round_xy = (pico.percept.odometry.x, pico.percept.odometry.y)
        mem.looked_round_t = pico.t


@library.controller("look_round")
def look_round(pico: Pico, angular_speed_rps: float = 0.6, side: str = "right") -> Twist:
    """Turn on the spot towards ``side`` (right: clockwise) so the camera sees all round."""
    return Twist(angular_z=-angular_speed_rps if side == "right" else angular_speed_rps)


@library.condition("room_ahead_to_look")
def room_ahead_to_look(
    pico: Pico,
    widths: float = 0.9,
    min_distance_m: float = 0.7,
    max_time_s: float = 15.0,
    default_width_m: float = 1.0,
) -> bool:
    """``crossing_unresolved`` sooner: Enter Crossing has gone ``widths`` corridor widths (at
    least ``min_distance_m``) past the corridor's end, or ``max_time_s``, with no crossing
    centre — past a crossing's centre, before ``InRoom`` gives up on one: the place to look
    round for a room's sign (seen from inside the room, not from the corridor's end)."""
    from pico_fsm.behaviour.conditions import crossing_unresolved

    return crossing_unresolved(pico, widths, min_distance_m, max_time_s, default_width_m)


@library.condition("looked_round")
def looked_round(pico: Pico, seconds: float = 10.5) -> bool:
    """RoomLook has turned for ``seconds``: once round at ``look_round``'s speed (2π / 0.6
    rad/s is 10.5 s), the time Blind stopped it aside (``mark_looked_round``)."""
    began = pico.memory.look_t
    return pico.t - (pico.state_entered_t if began is None else began) > seconds


@library.condition("looked_from")
def looked_from(pico: Pico, state: StateName) -> bool:
    """The look going on began from ``state`` (or inside it): ``came_from`` for RoomLook, which
    Blind may have interrupted since."""
    prev = pico.memory.look_from
    return prev == state or prev.startswith(state + "_")


@library.action("mark_blind")
def mark_blind(pico: Pico) -> None:
    """Remember when Blind began: the state it interrupted may leave its time out."""
    pico.memory.blind_t = pico.t


@library.condition("sign_goal_lost")
def sign_goal_lost(pico: Pico, seconds: float = 20.0) -> bool:
    """Going by a room's sign (ToSign, SignTurn, SignLane) has taken more than ``seconds`` in
    one state: Safety's detours lost the lane; follow the wall again."""
    return pico.t - pico.state_entered_t > seconds


@library.action("resume_crossing")
def resume_crossing(pico: Pico) -> None:
    """Back to Enter Crossing after looking round: the time spent looking does not count
    towards ``crossing_unresolved``'s ``max_time_s`` (``mark_entry``'s time moves on by it)."""
    mem = pico.memory
    if mem.entry_t is not None and mem.looked_round_t is not None:
        mem.entry_t += pico.t - max(mem.looked_round_t, mem.entry_t)
