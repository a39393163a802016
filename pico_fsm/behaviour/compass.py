"""A heading reference from the corridor walls: how far odometry's yaw has drifted off the maze.

Maze corridors are axis-aligned (the Mapper already counts headings in quarter turns). Between
two walls the seed's Normal Driving measures PICO's heading relative to the corridor; odometry
yaw minus that heading is the corridor's direction in the odometry frame, which lies on a quarter
turn except for odometry's drift. Averaging that offset while PICO drives corridors gives the
drift, so anywhere — in the middle of a crossing, in an open room — PICO knows how far it is
turned off the nearest maze axis.

    drift = update_drift(None, sample_drift(yaw, heading_rel), gain)   # first sample: taken as is
    err = axis_error(yaw, drift)                                        # rad off the nearest axis
"""

from __future__ import annotations

import math

from pico_fsm.behaviour.geometry import wrap_angle

QUARTER = 0.5 * math.pi


def off_quarter(a: float) -> float:
    """How far ``a`` lies from the nearest quarter turn, in [-π/4, π/4)."""
    return (a + 0.5 * QUARTER) % QUARTER - 0.5 * QUARTER


def sample_drift(yaw_rad: float, heading_rel_rad: float) -> float:
    """One drift measurement: odometry yaw minus the heading measured relative to the corridor,
    off the nearest quarter turn."""
    return off_quarter(yaw_rad - heading_rel_rad)


def update_drift(drift: float | None, sample: float, gain: float) -> float:
    """Exponential average of the drift samples (``gain`` per sample; the first is taken as is)."""
    if drift is None:
        return sample
    return drift + gain * off_quarter(sample - drift)


def axis_error(yaw_rad: float, drift: float) -> float:
    """How far PICO is turned off the nearest maze axis (rad, + left)."""
    return off_quarter(yaw_rad - drift)


def axis_of(yaw_rad: float, drift: float) -> float:
    """The nearest maze axis to PICO's heading, as a drift-corrected yaw (a multiple of π/2)."""
    return QUARTER * round((yaw_rad - drift) / QUARTER)


def error_to(yaw_rad: float, drift: float, target_axis_rad: float) -> float:
    """How far PICO's drift-corrected heading is from ``target_axis_rad`` (rad, + left of it)."""
    return wrap_angle(yaw_rad - drift - target_axis_rad)


def axis_within(yaw_rad: float, drift: float, axis_rad: float, within_deg: float) -> float | None:
    """``axis_rad`` if PICO's heading is within ``within_deg`` of it, else None (turned that far
    off, e.g. by a Safety escape, which axis is meant is not clear)."""
    return None if abs(error_to(yaw_rad, drift, axis_rad)) > math.radians(within_deg) else axis_rad
