"""Whether the laser at a crossing centre shows one of its arms closed: a dead end in view.

The seed's Mapper learns a dead end by driving into it (code 4 on the way back). An arm whose
far wall is near and whose side walls run unbroken up to it can be seen to be one from the
crossing: every beam that reaches into the arm ends on its side walls or on its far wall, none
leaves it by a gap a corridor could go on through. ``choose_direction`` records such an arm
with code 4 at once (``Mapper.dead_seen``), and PICO never drives it.

In the arm's frame (``along`` from the crossing centre down the arm's maze axis, ``lateral``
across it), the beams within ``±sector_deg`` of the axis that end ``from_m`` or more along it
must all end at most ``beyond_m`` past the far wall (the nearest reading on the axis, at most
``max_depth_m`` away) and, to either side, within ``half_width_m`` of the axis and within
``wall_margin_m`` of the side wall's line (its nearest reading across the axis, of the beams
ending ``corner_m`` or more short of the far wall; no such beam on a side, or the line nearer
the axis than ``min_line_m`` — not an arm PICO could drive down its axis —: open): a beam
through a gap in a side wall ends behind that line, on the walls of the corridor going on.
Up to ``view_slack_deg`` of the sector's edge may lie outside the laser's view (a side arm,
PICO a few degrees off axis).
And the far wall must be near enough that a gap of ``min_gap_m`` (the narrowest corridor) in a
side wall would show: a beam through it ends behind the wall's line by at most
``min_gap_m · line / along``, which must exceed the margin. Nearer than ``from_m`` the
beams are in the crossing itself (or in its other arms, whose walls lie within their half
width of the centre). Any beam that does not read (a dropout) leaves the arm unknown: open —
but within ``edge_deg`` of the laser's view's ends, where the robot's body blocks the
outermost beams, those are left out.
Mistaking an open arm for a dead end would lose the way out, so every doubt reads open.

    closed_arm(angles, ranges, valid, bearing_rad=-math.pi / 2)  # the right arm
"""

from __future__ import annotations

import logging
import math

import numpy as np

from pico_fsm.behaviour.geometry import wrap_angle

QUARTER = 0.5 * math.pi
log = logging.getLogger(__name__)
SIDE_BEARINGS = {"right": -QUARTER, "ahead": 0.0, "left": QUARTER}


def closed_arm(
    angles: np.ndarray,
    ranges: np.ndarray,
    valid: np.ndarray | None,
    bearing_rad: float,
    max_depth_m: float = 6.0,
    from_m: float = 0.85,
    half_width_m: float = 1.0,
    sector_deg: float = 45.0,
    axis_window_deg: float = 2.0,
    beyond_m: float = 0.3,
    corner_m: float = 0.2,
    wall_margin_m: float = 0.1,
    view_slack_deg: float = 15.0,
    min_gap_m: float = 0.7,
    edge_deg: float = 6.0,
    min_line_m: float = 0.25,
) -> bool:
    """True when the scan (``angles`` rad, ``ranges`` m, ``valid``) shows the arm along
    ``bearing_rad`` (robot frame) closed within ``max_depth_m`` (see the module docstring)."""
    angles = np.asarray(angles, dtype=float)
    ranges = np.asarray(ranges, dtype=float)
    ok = (
        np.isfinite(ranges)
        if valid is None
        else np.asarray(valid, dtype=bool) & np.isfinite(ranges)
    )
    if not len(angles):
        return False
    sector = math.radians(sector_deg)
    seen = sector - math.radians(view_slack_deg)  # the sector's edge may lie out of view
    if bearing_rad - seen < angles[0] - 1e-9 or bearing_rad + seen > angles[-1] + 1e-9:
        return False  # part of the arm out of view
    rel = np.asarray([wrap_angle(float(a) - bearing_rad) for a in angles])
    edge = math.radians(edge_deg)
    inner = (angles >= angles[0] + edge) & (angles <= angles[-1] - edge)
    if not ok[(np.abs(rel) <= sector) & inner].all():
        log.debug("arm %.0f deg: a beam does not read", math.degrees(bearing_rad))
        return False  # a beam that does not read: unknown
    in_sector = (np.abs(rel) <= sector) & ok  # (at the view's edge the body blocks beams)
    axis = np.abs(rel) <= math.radians(axis_window_deg)
    if not axis.any():
        return False
    depth = float(ranges[axis].min())
    if depth > max_depth_m:
        return False
    r, a = ranges[in_sector], rel[in_sector]
    along, lateral = r * np.cos(a), r * np.sin(a)
    inside = along >= from_m
    if (inside & (along > depth + beyond_m)).any():
        log.debug(
            "arm %.0f deg: a beam past the far wall at %.2f m", math.degrees(bearing_rad), depth
        )
        return False  # past the far wall: a gap in it, or the arm bends there
    lines = []
    for sign in (1.0, -1.0):
        side = inside & (sign * lateral > 0.0)
        wall = side & (along <= depth - corner_m)  # the side wall, clear of the far wall
        if not wall.any():
            log.debug("arm %.0f deg: no side wall seen", math.degrees(bearing_rad))
            return False  # no wall on this side: not an arm with walls to tell by
        line = float((sign * lateral[wall]).min())  # the side wall's line: nearest across
        if line < min_line_m:
            log.debug("arm %.0f deg: a wall %.2f m off its axis", math.degrees(bearing_rad), line)
            return False  # nearer the axis than PICO's half-width: not an arm in line with it
        lines.append(line)
        limit = min(half_width_m, line + wall_margin_m)
        if (side & (sign * lateral > limit)).any():
            log.debug(
                "arm %.0f deg: a beam behind the side wall's line %.2f m",
                math.degrees(bearing_rad),
                limit,
            )
            return False  # behind the side wall's line: a gap a corridor leaves by
    # A beam through a gap of min_gap_m in a side wall ``line`` off the axis ends at most
    # min_gap_m * line / along behind it: beyond along = min_gap_m * line / wall_margin_m a gap
    # could hide within the margin, so the far wall must lie nearer.
    half = min(lines)
    seen_far = depth <= min_gap_m * half / wall_margin_m + corner_m
    log.debug("arm %.0f deg: far wall %.2f m, side lines %s: %s", math.degrees(bearing_rad), depth,
              lines, "closed" if seen_far else "too far to tell")  # fmt: skip
    return seen_far


def axis_offset_rad(yaw_rad: float, drift_rad: float = 0.0) -> float:
    """How far the nearest maze axis lies from the robot's heading (robot frame, rad): the
    odometry yaw corrected by the compass drift, rounded to a quarter turn."""
    maze_yaw = yaw_rad - drift_rad
    return wrap_angle(round(maze_yaw / QUARTER) * QUARTER - maze_yaw)
