"""Perception on synthetic scans of known geometry: corridor, corner, T, a 1000-beam scanner.

The scenes are line segments; ``scan_of`` casts exact rays from a pose (numpy, no simulator) and
adds seeded Gaussian noise. Other perception test modules import these helpers.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from pico_fsm.messages import Extrema, LaserScan
from pico_fsm.perception.params import AveragingParams, PerceptionParams
from pico_fsm.perception.pipeline import Pipeline

HOKUYO = {"beams": 1081, "angle_min": math.radians(-135.0), "angle_increment": math.radians(0.25)}
EMC_SIM = {"beams": 1000, "angle_min": -2.0, "angle_increment": 4.0 / 999}
RANGE_MAX = 30.0

Segment = tuple[float, float, float, float]


def corridor(left_m: float = 0.6, right_m: float = 0.4, length_m: float = 20.0) -> list[Segment]:
    """A straight corridor along +x: the robot at the origin facing +x sees both walls."""
    half = length_m / 2
    return [(-half, left_m, half, left_m), (-half, -right_m, half, -right_m)]


def right_corner(half_width_m: float = 0.5) -> list[Segment]:
    """A corridor along +x turning right at x in [0, 2w]; the robot at (w, 0) is at its centre."""
    w = half_width_m
    return [
        (-10.0, w, 2 * w, w),  # left wall, ends in the corner
        (2 * w, w, 2 * w, -10.0),  # wall ahead, continues as the branch's far side
        (-10.0, -w, 0.0, -w),  # right wall, ends where the branch opens
        (0.0, -w, 0.0, -10.0),  # the branch's near side
        (0.0, -10.0, 2 * w, -10.0),  # the branch's end
    ]


def t_junction(half_width_m: float = 0.5) -> list[Segment]:
    """A stem along +x ending at x = 0 in a crossbar along y; the far crossbar wall at x = 2w."""
    w = half_width_m
    return [
        (-10.0, w, 0.0, w),
        (-10.0, -w, 0.0, -w),
        (0.0, w, 0.0, 10.0),
        (0.0, -w, 0.0, -10.0),
        (2 * w, -10.0, 2 * w, 10.0),
    ]


def exact_ranges(
    segments: list[Segment],
    x: float,
    y: float,
    yaw: float,
    beams: int,
    angle_min: float,
    angle_increment: float,
    range_max: float = RANGE_MAX,
) -> np.ndarray:
    """Distance along every beam to the nearest segment (``range_max`` when none is hit)."""
    theta = yaw + angle_min + angle_increment * np.arange(beams)
    dx, dy = np.cos(theta)[:, None], np.sin(theta)[:, None]
    seg = np.asarray(segments, dtype=float)
    ax, ay = seg[:, 0] - x, seg[:, 1] - y
    ex, ey = seg[:, 2] - seg[:, 0], seg[:, 3] - seg[:, 1]
    denom = dx * ey - dy * ex
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (ax * ey - ay * ex) / denom
        u = (ax * dy - ay * dx) / denom
    hit = (np.abs(denom) > 1e-12) & (t > 0) & (u >= 0) & (u <= 1)
    return np.minimum(np.where(hit, t, np.inf).min(axis=1), range_max)


def scan_of(
    segments: list[Segment],
    pose: tuple[float, float, float] = (0.0, 0.0, 0.0),
    sigma: float = 0.0,
    rng: np.random.Generator | None = None,
    geometry: dict | None = None,
    stamp: float = 0.0,
) -> LaserScan:
    g = geometry or HOKUYO
    r = exact_ranges(segments, *pose, g["beams"], g["angle_min"], g["angle_increment"])
    if sigma:
        r = r + (rng or np.random.default_rng(0)).normal(0.0, sigma, r.shape)
    return LaserScan(r, g["angle_min"], g["angle_increment"], 0.1, RANGE_MAX, stamp)


def run_scans(pipeline: Pipeline, scans: list[LaserScan]) -> Extrema:
    result = None
    for scan in scans:
        result = pipeline.process(scan)
    assert result is not None
    return result.extrema


def noisy_scans(segments: list[Segment], count: int = 5, seed: int = 1, **kw) -> list[LaserScan]:
    rng = np.random.default_rng(seed)
    return [scan_of(segments, sigma=0.01, rng=rng, stamp=k / 40, **kw) for k in range(count)]


def near(extrema_list, angle_deg: float, tol_deg: float = 3.0):
    """The extrema within ``tol_deg`` of ``angle_deg``."""
    return [e for e in extrema_list if abs(e.angle_deg - angle_deg) <= tol_deg]


# --- the helpers themselves -------------------------------------------------------------------


def test_exact_ranges_of_a_corridor_are_the_perpendicular_distances() -> None:
    r = exact_ranges(
        corridor(0.6, 0.4),
        0.0,
        0.0,
        0.0,
        **{
            "beams": HOKUYO["beams"],
            "angle_min": HOKUYO["angle_min"],
            "angle_increment": HOKUYO["angle_increment"],
        },
    )
    assert r[900] == pytest.approx(0.6)  # +90°
    assert r[180] == pytest.approx(0.4)  # -90°
    assert r[540] == RANGE_MAX  # straight down the corridor: no return


# --- scenes -----------------------------------------------------------------------------------


def test_straight_corridor_gives_two_minima_180_degrees_apart_at_the_wall_distances() -> None:
    extrema = run_scans(Pipeline(), noisy_scans(corridor(0.6, 0.4)))
    assert len(extrema.minima) == 2
    right, left = extrema.minima
    assert right.angle_deg == pytest.approx(-90.0, abs=3.0)
    assert left.angle_deg == pytest.approx(90.0, abs=3.0)
    assert left.angle_deg - right.angle_deg == pytest.approx(180.0, abs=4.0)
    assert right.distance == pytest.approx(0.4, abs=0.02)
    assert left.distance == pytest.approx(0.6, abs=0.02)


def test_corridor_seen_at_an_angle_moves_both_minima_by_the_yaw() -> None:
    extrema = run_scans(Pipeline(), noisy_scans(corridor(0.5, 0.5), pose=(0.0, 0.0, 0.2)))
    assert len(extrema.minima) == 2
    assert [round(m.angle_deg) for m in extrema.minima] == pytest.approx(
        [-90 - math.degrees(0.2), 90 - math.degrees(0.2)], abs=3.0
    )


def test_right_corner_gives_minima_ahead_and_left_and_a_maximum_into_the_branch() -> None:
    extrema = run_scans(Pipeline(), noisy_scans(right_corner(0.5), pose=(0.5, 0.0, 0.0)))
    assert len(extrema.minima) == 2
    ahead, left = extrema.minima
    assert ahead.angle_deg == pytest.approx(0.0, abs=3.0)
    assert ahead.distance == pytest.approx(0.5, abs=0.02)
    assert left.angle_deg == pytest.approx(90.0, abs=3.0)
    assert left.distance == pytest.approx(0.5, abs=0.02)
    assert near(extrema.maxima, -90.0, tol_deg=10.0), "the open branch reads far to the right"
    assert not near(extrema.minima, -90.0, tol_deg=45.0)


def test_t_junction_seen_from_its_stem_gives_minima_right_ahead_and_left() -> None:
    extrema = run_scans(Pipeline(), noisy_scans(t_junction(0.5), pose=(-1.0, 0.0, 0.0)))
    angles = [m.angle_deg for m in extrema.minima]
    assert len(angles) == 3, angles
    right, ahead, left = extrema.minima
    assert right.angle_deg == pytest.approx(-90.0, abs=3.0)
    assert ahead.angle_deg == pytest.approx(0.0, abs=3.0)
    assert left.angle_deg == pytest.approx(90.0, abs=3.0)
    assert ahead.distance == pytest.approx(2.0, abs=0.02)
    assert right.distance == pytest.approx(0.5, abs=0.02)
    # the crossbar's openings: the far ends of the crossbar read long, beyond the stem's corners
    assert len(near(extrema.maxima, 26.6, tol_deg=8.0)) == 1
    assert len(near(extrema.maxima, -26.6, tol_deg=8.0)) == 1


def test_minimum_index_stays_within_a_few_indices_over_20_noisy_scans_of_one_pose() -> None:
    pipeline = Pipeline()
    right_idx, left_idx = [], []
    for scan in noisy_scans(corridor(0.5, 0.5), count=20, seed=7):
        minima = pipeline.process(scan).extrema.minima
        assert len(minima) == 2
        right_idx.append(minima[0].index)
        left_idx.append(minima[1].index)
    assert max(right_idx) - min(right_idx) <= 8
    assert max(left_idx) - min(left_idx) <= 8
    assert abs(np.mean(right_idx) - 180) <= 4
    assert abs(np.mean(left_idx) - 900) <= 4


def test_a_1000_beam_two_radian_scanner_finds_the_same_corridor() -> None:
    extrema = run_scans(Pipeline(), noisy_scans(corridor(0.6, 0.4), geometry=EMC_SIM))
    assert len(extrema.minima) == 2
    right, left = extrema.minima
    assert right.angle_deg == pytest.approx(-90.0, abs=3.0)
    assert left.angle_deg == pytest.approx(90.0, abs=3.0)
    assert right.index == pytest.approx((-math.pi / 2 + 2.0) / (4.0 / 999), abs=12)
    assert left.distance == pytest.approx(0.6, abs=0.02)


DEAD_END = [*corridor(0.6, 0.6), (3.0, -0.6, 3.0, 0.6)]  # a wall 3 m ahead


def with_dust(scans: list[LaserScan], k: int) -> list[LaserScan]:
    """Scan ``k`` gets a dust particle 0.3 m away covering 3° (beams 575-586, ~10° left)."""
    dusty = scans[k].ranges.copy()
    dusty[575:587] = 0.3
    s = scans[k]
    return [
        *scans[:k],
        LaserScan(dusty, s.angle_min, s.angle_increment, 0.1, RANGE_MAX),
        *scans[k + 1 :],
    ]


def test_a_dust_burst_in_one_scan_adds_or_moves_no_minimum_with_the_median() -> None:
    params = PerceptionParams(averaging=AveragingParams(scans=5, method="median"))
    scans = noisy_scans(DEAD_END, count=5, seed=3)
    clean = run_scans(Pipeline(params), scans)
    dusty = run_scans(Pipeline(params), with_dust(scans, 4))
    assert len(clean.minima) == 3
    assert [m.index for m in dusty.minima] == [m.index for m in clean.minima]


def test_the_same_dust_burst_with_the_mean_does_change_the_minima_ahead() -> None:
    # The counterpart: the test above would fail if the averaging method did not matter.
    params = PerceptionParams(averaging=AveragingParams(scans=5, method="mean"))
    scans = noisy_scans(DEAD_END, count=5, seed=3)
    clean = run_scans(Pipeline(params), scans).minima
    dusty = run_scans(Pipeline(params), with_dust(scans, 4)).minima
    ahead = near(clean, 0.0, tol_deg=8.0)
    assert len(ahead) == 1 and ahead[0].distance == pytest.approx(3.0, abs=0.02)
    assert [m.index for m in dusty] != [m.index for m in clean]


def test_noise_on_the_last_barely_smoothed_beams_makes_no_extremum_at_the_edges() -> None:
    pipeline = Pipeline()
    edge = set(range(20, 28)) | set(range(1053, 1061))  # within 2° of the used beams' ends
    for scan in noisy_scans(corridor(0.45, 0.45), count=20, seed=11):
        ex = pipeline.process(scan).extrema
        assert not edge & {e.index for e in ex.minima + ex.maxima}


def test_a_wall_whose_nearest_point_is_at_the_edge_of_view_still_shows_a_minimum() -> None:
    # Turned 37° left 0.3 m off centre: the right wall's foot is at -127°, 2° inside the used
    # beams (which end at -130°), well inside the extremum half-window of 10°.
    extrema = run_scans(Pipeline(), noisy_scans(corridor(0.5, 0.5), pose=(0.0, 0.3, 0.65)))
    right = near(extrema.minima, -127.0, tol_deg=2.0)
    assert len(right) == 1 and right[0].distance == pytest.approx(0.8, abs=0.02)
