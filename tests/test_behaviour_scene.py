"""Synthetic percepts by exact geometry, shared by the behaviour tests (and tested here).

A crossing of corridor width w is centred at the origin; PICO arrives from -x heading +x. Walls
are line segments; ranges are cast at the Hokuyo's angles and run through the real perception
pipeline (smoothing, averaging, extrema), so the minima are the ones the robot would see.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence

import numpy as np

from pico_fsm.messages import LaserScan, Percept, Pose
from pico_fsm.perception.params import PerceptionParams
from pico_fsm.perception.pipeline import Pipeline

Segment = tuple[float, float, float, float]  # x0, y0, x1, y1

BEAMS = 1081
ANGLE_MIN = math.radians(-135.0)
INCREMENT = math.radians(0.25)
ANGLES = ANGLE_MIN + INCREMENT * np.arange(BEAMS)
RANGE_MAX = 30.0


def cast(segments: Sequence[Segment], x: float, y: float, yaw: float) -> np.ndarray:
    """Exact range along every beam from (x, y, yaw) to the nearest segment (RANGE_MAX if none)."""
    seg = np.asarray(segments, dtype=float).reshape(-1, 4)
    dx, dy = np.cos(ANGLES + yaw)[:, None], np.sin(ANGLES + yaw)[:, None]
    ax, ay = seg[:, 0][None, :] - x, seg[:, 1][None, :] - y
    ex, ey = (seg[:, 2] - seg[:, 0])[None, :], (seg[:, 3] - seg[:, 1])[None, :]
    denom = dx * ey - dy * ex
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (ax * ey - ay * ex) / denom  # along the beam
        u = (ax * dy - ay * dx) / denom  # along the segment
    hit = (np.abs(denom) > 1e-12) & (t > 0.0) & (u >= 0.0) & (u <= 1.0)
    return np.where(hit, t, np.inf).min(axis=1).clip(max=RANGE_MAX)


def crossing_walls(
    openings: Iterable[str], width_m: float = 1.0, arm_m: float = 3.0
) -> list[Segment]:
    """The walls of a crossing cell with the arriving corridor and an arm per open side.

    ``openings`` is a subset of {"ahead", "left", "right"}; arms are closed at ``arm_m``.
    """
    h, a = 0.5 * width_m, arm_m
    opened = set(openings)
    walls: list[Segment] = [(-a, h, -h, h), (-a, -h, -h, -h), (-a, -h, -a, h)]  # arriving arm
    if "left" in opened:
        walls += [(-h, h, -h, a), (h, h, h, a), (-h, a, h, a)]
    else:
        walls.append((-h, h, h, h))
    if "right" in opened:
        walls += [(-h, -h, -h, -a), (h, -h, h, -a), (-h, -a, h, -a)]
    else:
        walls.append((-h, -h, h, -h))
    if "ahead" in opened:
        walls += [(h, h, a, h), (h, -h, a, -h), (a, -h, a, h)]
    else:
        walls.append((h, -h, h, h))
    return walls


def corridor_walls(
    width_m: float = 1.0, length_m: float = 6.0, offset_y: float = 0.0
) -> list[Segment]:
    """Two parallel walls along x, from -length to +length, centred on y = offset_y."""
    h = 0.5 * width_m
    return [
        (-length_m, offset_y + h, length_m, offset_y + h),
        (-length_m, offset_y - h, length_m, offset_y - h),
    ]


def exit_walls(width_m: float = 1.0, length_m: float = 3.0) -> list[Segment]:
    """A corridor along -x that ends at x = 0 in open space."""
    h = 0.5 * width_m
    return [(-length_m, h, 0.0, h), (-length_m, -h, 0.0, -h), (-length_m, -h, -length_m, h)]


class Eye:
    """The laser plus the real perception pipeline, fed pose after pose like the robot."""

    def __init__(self, segments: Sequence[Segment], noise_sigma_m: float = 0.0, seed: int = 0):
        self.segments = list(segments)
        self.noise = noise_sigma_m
        self.rng = np.random.default_rng(seed)
        self.pipeline = Pipeline(PerceptionParams())
        self.t = 0.0

    def see(self, x: float, y: float, yaw: float) -> Percept:
        ranges = cast(self.segments, x, y, yaw)
        if self.noise > 0.0:
            ranges = ranges + self.rng.normal(0.0, self.noise, ranges.shape)
        scan = LaserScan(ranges, ANGLE_MIN, INCREMENT, 0.1, RANGE_MAX, stamp=self.t)
        result = self.pipeline.process(scan)
        percept = Percept(self.t, result.extrema, result.averaged, result.angles, Pose(x, y, yaw))
        self.t += 1.0 / 40.0
        return percept

    def settle(self, x: float, y: float, yaw: float, ticks: int = 6) -> Percept:
        """Stand still for a few ticks so the averaging buffer holds only this pose."""
        for _ in range(ticks - 1):
            self.see(x, y, yaw)
        return self.see(x, y, yaw)


def percept_at(
    segments: Sequence[Segment],
    x: float,
    y: float = 0.0,
    yaw: float = 0.0,
    noise_sigma_m: float = 0.0,
) -> Percept:
    return Eye(segments, noise_sigma_m).settle(x, y, yaw)


def minima_deg(percept: Percept, max_distance_m: float = 2.0) -> list[tuple[float, float]]:
    return [
        (round(m.angle_deg, 1), round(m.distance, 3))
        for m in percept.extrema.minima
        if m.distance < max_distance_m
    ]


# --- tests of the helper itself ---------------------------------------------------------------


def test_cast_sees_the_perpendicular_distance_to_a_wall_ahead() -> None:
    ranges = cast([(1.0, -5.0, 1.0, 5.0)], 0.0, 0.0, 0.0)
    assert ranges[540] == np.float64(1.0)
    assert math.isclose(ranges[540 + 180], 1.0 / math.cos(math.radians(45.0)), rel_tol=1e-9)
    assert ranges[0] == RANGE_MAX  # pointing back-right: nothing there


def test_corridor_minima_are_the_wall_feet_at_plus_minus_90() -> None:
    p = percept_at(corridor_walls(1.0), 0.0, 0.2)
    near = minima_deg(p, 1.0)
    assert any(abs(a - 90.0) < 2.0 and abs(d - 0.3) < 0.01 for a, d in near), near
    assert any(abs(a + 90.0) < 2.0 and abs(d - 0.7) < 0.01 for a, d in near), near


def test_t_crossing_centre_shows_the_wall_ahead_at_half_a_width() -> None:
    p = percept_at(crossing_walls({"left", "right"}, 1.0), 0.0)
    near = minima_deg(p, 0.8)
    assert any(abs(a) < 2.0 and abs(d - 0.5) < 0.01 for a, d in near), near
