"""Ray casting: exact against analytic distances, the slab reference and pymunk's own queries."""

from __future__ import annotations

import math

import numpy as np
import pymunk
import pytest

from pico_fsm.sim.laser import RayCaster, beam_angles, cast, cast_slab
from pico_fsm.sim.maze import Rect
from pico_fsm.sim.simconfig import LaserParams

# A 4 x 2 m room (inside [0, 4] x [0, 2]) with 0.1 m walls.
BOX = (
    Rect(-0.1, -0.1, 4.1, 0.0),
    Rect(-0.1, 2.0, 4.1, 2.1),
    Rect(-0.1, 0.0, 0.0, 2.0),
    Rect(4.0, 0.0, 4.1, 2.0),
)
HOKUYO = beam_angles(LaserParams())


def box_distance(x: float, y: float, theta: float) -> float:
    """Distance from inside the room to its wall along direction theta (independent oracle)."""
    c, s = math.cos(theta), math.sin(theta)
    ts = []
    if c > 0:
        ts.append((4.0 - x) / c)
    if c < 0:
        ts.append(-x / c)
    if s > 0:
        ts.append((2.0 - y) / s)
    if s < 0:
        ts.append(-y / s)
    return min(ts)


@pytest.mark.parametrize(
    "x,y,yaw",
    [(1.0, 1.0, 0.0), (0.3, 0.25, 2.0), (3.7, 1.8, -2.5), (2.0, 1.0, math.pi), (3.1, 0.6, 1.1)],
)
def test_noise_free_ranges_equal_analytic_distances_in_a_box(
    x: float, y: float, yaw: float
) -> None:
    got = cast((x, y), yaw, HOKUYO, BOX)
    want = np.array([box_distance(x, y, yaw + a) for a in HOKUYO])
    assert np.max(np.abs(got - want)) <= 1e-9


def test_straight_ahead_and_sideways_beams_read_the_wall_distances() -> None:
    r = cast((1.0, 0.5), 0.0, HOKUYO, BOX)
    assert r[540] == pytest.approx(3.0, abs=1e-12)  # ahead
    assert r[180] == pytest.approx(0.5, abs=1e-12)  # right (-90°)
    assert r[900] == pytest.approx(1.5, abs=1e-12)  # left (+90°)


def _random_walls(rng: np.random.Generator, n: int) -> tuple[Rect, ...]:
    walls = list(BOX)
    for _ in range(n):
        x, y = rng.uniform(0, 4), rng.uniform(0, 2)
        walls.append(Rect(x, y, x + rng.uniform(0.05, 0.6), y + rng.uniform(0.05, 0.6)))
    return tuple(walls)


def _free_point(walls: tuple[Rect, ...], rng: np.random.Generator) -> tuple[float, float]:
    while True:
        x, y = rng.uniform(0.05, 3.95), rng.uniform(0.05, 1.95)
        if not any(
            r.x0 - 0.01 <= x <= r.x1 + 0.01 and r.y0 - 0.01 <= y <= r.y1 + 0.01 for r in walls
        ):
            return x, y


def test_fast_cast_matches_the_slab_reference_among_many_blocks() -> None:
    rng = np.random.default_rng(3)
    walls = _random_walls(rng, 25)
    caster = RayCaster(walls)
    for _ in range(20):
        p = _free_point(walls, rng)
        yaw = rng.uniform(-4, 4)
        np.testing.assert_allclose(
            caster.cast(p, yaw, HOKUYO), cast_slab(p, yaw, HOKUYO, walls), atol=1e-9
        )


def test_ranges_match_pymunk_segment_queries_within_a_millimetre() -> None:
    rng = np.random.default_rng(4)
    walls = _random_walls(rng, 15)
    space = pymunk.Space()
    for r in walls:
        space.add(
            pymunk.Poly(space.static_body, [(r.x0, r.y0), (r.x1, r.y0), (r.x1, r.y1), (r.x0, r.y1)])
        )
    caster = RayCaster(walls)
    reach = 30.0
    for _ in range(5):
        (x, y), yaw = _free_point(walls, rng), rng.uniform(-math.pi, math.pi)
        ours = caster.cast((x, y), yaw, HOKUYO)
        for i in range(0, HOKUYO.size, 7):
            end = (x + reach * math.cos(yaw + HOKUYO[i]), y + reach * math.sin(yaw + HOKUYO[i]))
            hit = space.segment_query_first((x, y), end, 0.0, pymunk.ShapeFilter())
            assert hit is not None
            assert abs(ours[i] - hit.alpha * reach) <= 1e-3


def test_thousand_beam_two_radian_scanner_works() -> None:
    laser = LaserParams(
        beams=1000, angle_min_deg=math.degrees(-2.0), angle_increment_deg=math.degrees(4.0 / 999)
    )
    angles = beam_angles(laser)
    assert angles[0] == pytest.approx(-2.0) and angles[-1] == pytest.approx(2.0)
    got = cast((1.5, 0.7), 0.4, angles, BOX)
    want = np.array([box_distance(1.5, 0.7, 0.4 + a) for a in angles])
    assert np.max(np.abs(got - want)) <= 1e-9


def test_beams_that_leave_through_an_opening_hit_nothing() -> None:
    walls = (Rect(0.0, 0.0, 10.0, 0.1), Rect(0.0, 1.0, 10.0, 1.1))  # a corridor open at both ends
    r = cast((5.0, 0.5), 0.0, HOKUYO, walls)
    assert np.isinf(r[540]) and np.isinf(r[0]) is np.False_  # ahead is open, -135° sees a wall
    assert r[180] == pytest.approx(0.4, abs=1e-12)


def test_a_wall_spanning_both_ends_of_the_scan_is_seen_at_both_ends() -> None:
    walls = (Rect(-1.0, -3.0, -0.5, 3.0),)  # a wall behind the laser, across the 90° blind gap
    r = cast((0.0, 0.0), 0.0, HOKUYO, walls)
    assert np.isfinite(r[0]) and np.isfinite(r[-1])
    assert r[0] == pytest.approx(0.5 / math.cos(math.radians(45)), abs=1e-9)


def test_edges_buried_between_touching_blocks_are_dropped_without_changing_ranges() -> None:
    split = (Rect(-0.1, -0.1, 2.0, 0.0), Rect(2.0, -0.1, 4.1, 0.0), *BOX[1:])
    assert RayCaster(split).edge_count == RayCaster(BOX).edge_count + 2  # only the outer faces stay
    np.testing.assert_allclose(
        cast((1.0, 1.0), 0.3, HOKUYO, split), cast((1.0, 1.0), 0.3, HOKUYO, BOX), atol=1e-12
    )
