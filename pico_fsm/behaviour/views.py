"""What the laser shows down a crossing's openings, for the mapped graph (``record_view``).

Exploring drives one opening of a crossing and may never drive the others; the laser at the
crossing centre still shows how far each is free. The mapped graph keeps that per opening and
links two crossings the views show a way between — straight down one opening into another
facing it, or round a corner where two openings' views meet — as seen edges a replay's shortest
way may take (``pico_fsm.behaviour.mapgraph.MapGraph.see``).
"""

from __future__ import annotations

import math

import numpy as np

from pico_fsm.behaviour.geometry import wrap_angle
from pico_fsm.behaviour.model import Pico
from pico_fsm.behaviour.registry import library

QUARTER = 0.5 * math.pi


def axis_depths(pico: Pico, window_deg: float = 2.0) -> dict[int, float]:
    """Per absolute direction (quarter turns of the odometry frame, drift-corrected) in the
    laser's view: the nearest valid reading within ±``window_deg`` of it, m."""
    p = pico.percept
    if p is None or not len(p.angles):
        return {}
    ranges = np.asarray(p.raw if p.raw is not None else p.ranges, dtype=float)
    valid = np.asarray(p.valid) if p.valid is not None else np.isfinite(ranges)
    angles = np.asarray(p.angles)
    window = math.radians(window_deg)
    drift = pico.memory.yaw_drift_rad or 0.0
    out: dict[int, float] = {}
    for d in range(4):
        bearing = wrap_angle(d * QUARTER + drift - p.odometry.yaw)
        if not angles[0] + window <= bearing <= angles[-1] - window:
            continue  # behind: the way PICO came
        beams = (np.abs(angles - bearing) <= window) & valid
        if beams.any():
            out[d] = float(ranges[beams].min())
    return out


@library.action("record_view")
def record_view(
    pico: Pico,
    window_deg: float = 2.0,
    lateral_m: float = 0.35,
    short_m: float = 0.15,
    max_link_m: float = 8.0,
) -> None:
    """At a crossing centre (after ``choose_direction`` arrived there): how far each opening's
    maze axis reads free (``axis_depths``) goes to the mapped graph, which links crossings the
    views show a way between (``MapGraph.see``: ``lateral_m``, ``short_m``, ``max_link_m``)."""
    mapper, p = pico.mapper, pico.percept
    if mapper is None or p is None:
        return
    depths = axis_depths(pico, window_deg)
    if depths:
        xy = (p.odometry.x, p.odometry.y)
        mapper.see(depths, xy, lateral_m=lateral_m, short_m=short_m, max_link_m=max_link_m)
