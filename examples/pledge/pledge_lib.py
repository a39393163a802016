"""The Pledge algorithm's library: a behaviour that is not PICO's seed design, built only from
``pledge.yaml`` and this module on pico_fsm's core.

Pledge: drive in one fixed direction; at a wall, turn left and follow the wall on the right,
adding up every turn (left +, right −); leave the wall when the sum is back to zero. Unlike plain
wall following it never circles an island for ever, and it gets out of any maze whose exit is
on the outside.

The model is the core's :class:`pico_fsm.fsm.Model`: ``percept`` (the laser, odometry), ``t``
and ``memory`` (a namespace this library keeps its heading and turn sum in).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from pico_fsm.fsm import Library
from pico_fsm.messages import Twist

library = Library("pledge", "the Pledge algorithm: one heading, wall following with a turn sum")


def _wrap(angle: float) -> float:
    return (angle + math.pi) % (2 * math.pi) - math.pi


def nearest(model: Any, lo_deg: float, hi_deg: float) -> float:
    """The nearest valid range between two bearings (degrees, 0 ahead, + left), m."""
    p = model.percept
    ranges = p.raw if p.raw is not None else p.ranges
    bearing = np.degrees(p.angles)
    keep = (bearing >= lo_deg) & (bearing <= hi_deg) & np.isfinite(ranges) & (ranges > 0)
    if p.valid is not None:
        keep &= p.valid
    return float(ranges[keep].min()) if keep.any() else math.inf


@library.action("keep_heading")
def keep_heading(model: Any) -> None:
    """Remember the heading to hold (the start's) and clear the turn sum."""
    yaw = model.percept.odometry.yaw if model.percept is not None else 0.0
    model.memory.heading = yaw
    model.memory.last_yaw = yaw
    model.memory.turned = 0.0
    model.memory.most_turned = 0.0


@library.action("count_turning")
def count_turning(model: Any) -> None:
    """Add this tick's change of heading to the turn sum (left +, right −)."""
    yaw = model.percept.odometry.yaw
    mem = model.memory
    if not hasattr(mem, "last_yaw"):
        keep_heading(model)
    mem.turned += _wrap(yaw - mem.last_yaw)
    mem.last_yaw = yaw
    mem.most_turned = max(mem.most_turned, abs(mem.turned))


@library.action("start_following")
def start_following(model: Any) -> None:
    """Entering the wall: the turn sum starts again from here (it is zero when we left)."""
    mem = model.memory
    mem.last_yaw = model.percept.odometry.yaw
    mem.most_turned = abs(getattr(mem, "turned", 0.0))


@library.condition("wall_ahead")
def wall_ahead(model: Any, distance_m: float = 0.5, half_width_deg: float = 30.0) -> bool:
    """A wall nearer than ``distance_m`` within ``half_width_deg`` of straight ahead."""
    return nearest(model, -half_width_deg, half_width_deg) < distance_m


@library.condition("turn_sum_zero")
def turn_sum_zero(model: Any, tolerance_deg: float = 10.0, away_deg: float = 45.0) -> bool:
    """The turns since the wall began add up to zero again (after turning at least
    ``away_deg``): facing the held heading, so the wall may be left."""
    mem = model.memory
    tol = math.radians(tolerance_deg)
    return abs(mem.turned) < tol and mem.most_turned >= math.radians(away_deg)


@library.controller("hold_heading")
def hold_heading(
    model: Any, speed_mps: float = 0.4, gain: float = 2.0, max_turn_rps: float = 1.0
) -> Twist:
    """Drive the held heading (odometry), turning towards it in proportion to the error."""
    err = _wrap(model.memory.heading - model.percept.odometry.yaw)
    turn = float(np.clip(gain * err, -max_turn_rps, max_turn_rps))
    return Twist(speed_mps * max(0.0, math.cos(err)), turn)


@library.controller("follow_right_wall")
def follow_right_wall(
    model: Any,
    clearance_m: float = 0.35,
    tight_clearance_m: float = 0.25,
    look_m: float = 0.8,
    step_deg: float = 5.0,
    right_deg: float = -100.0,
    left_deg: float = 130.0,
    speed_mps: float = 0.3,
    gain: float = 1.5,
    max_turn_rps: float = 1.2,
    body_radius_m: float = 0.2,
    stop_margin_m: float = 0.05,
    slow_gain: float = 2.0,
) -> Twist:
    """The right-hand rule, steered: head for the rightmost bearing (from ``right_deg`` round
    to ``left_deg``) along which a lane ``2 × clearance_m`` wide (else ``2 × tight_clearance_m``)
    is free for ``look_m``. Beside a
    wall that keeps PICO about ``clearance_m`` from it; where it ends, PICO turns round its end;
    where nothing is free (a dead end), it turns left on the spot.

    PICO drives along its heading while it turns towards the lane, so its speed is also capped by
    what lies in its own path (a lane as wide as its body plus ``stop_margin_m``): ``slow_gain``
    per metre of room left before the body would come within ``stop_margin_m``."""
    p = model.percept
    ranges = p.raw if p.raw is not None else p.ranges
    keep = np.isfinite(ranges) & (ranges > 0)
    if p.valid is not None:
        keep &= p.valid
    r, a = ranges[keep], p.angles[keep]
    bearings = np.radians(np.arange(right_deg, left_deg + step_deg / 2, step_deg))
    # Only a point nearer than the lane's far corners can be in a lane (along² + lateral² = r²;
    # the factor leaves room for rounding): the same test on far fewer points, the same answer.
    near = r < math.hypot(look_m, max(clearance_m, tight_clearance_m)) * (1.0 + 1e-9)
    rn, an = r[near], a[near]
    for half in (clearance_m, tight_clearance_m):  # a narrower lane where no wide one is free
        for bearing in bearings:
            along, lateral = rn * np.cos(an - bearing), rn * np.sin(an - bearing)
            if not np.any((along > 0) & (along < look_m) & (np.abs(lateral) < half)):
                turn = float(np.clip(gain * bearing, -max_turn_rps, max_turn_rps))
                room = _room_ahead(r, a, body_radius_m + stop_margin_m) - body_radius_m
                cap = max(0.0, slow_gain * (room - stop_margin_m))
                return Twist(min(speed_mps * max(0.0, math.cos(bearing)), cap), turn)
    return Twist(0.0, max_turn_rps)


def _room_ahead(ranges: np.ndarray, angles: np.ndarray, half_width_m: float) -> float:
    """How far ahead the nearest point in a lane ``2 × half_width_m`` wide along the heading
    is, m (inf: nothing)."""
    along, lateral = ranges * np.cos(angles), ranges * np.sin(angles)
    inside = (along > 0) & (np.abs(lateral) < half_width_m)
    return float(along[inside].min()) if inside.any() else math.inf


def range_at(model: Any, bearing_deg: float, half_deg: float = 3.0) -> float:
    """The median valid range within ``half_deg`` of one bearing, m (inf: none)."""
    p = model.percept
    ranges = p.raw if p.raw is not None else p.ranges
    bearing = np.degrees(p.angles)
    keep = (np.abs(bearing - bearing_deg) <= half_deg) & np.isfinite(ranges) & (ranges > 0)
    if p.valid is not None:
        keep &= p.valid
    return float(np.median(ranges[keep])) if keep.any() else math.inf
