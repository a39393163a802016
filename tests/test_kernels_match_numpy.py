"""The compiled kernels (laser cast, smoothing, extrema) give exactly the numpy references' values.

Bit for bit, not within a tolerance: a run with the kernels is the same run as without them.
"""

from __future__ import annotations

import numpy as np
import pytest

from pico_fsm.behaviour.geometry import safety_ranges, safety_ranges_numpy
from pico_fsm.messages import LaserScan
from pico_fsm.paths import MAZES_DIR
from pico_fsm.perception._kernels import extrema_kernel, sliding_min_kernel
from pico_fsm.perception.extrema import extremum_indices, sliding_min
from pico_fsm.perception.params import (
    AveragingParams,
    ExtremaParams,
    PerceptionParams,
    SmoothingParams,
)
from pico_fsm.perception.pipeline import Pipeline
from pico_fsm.sim.laser import RayCaster, beam_angles
from pico_fsm.sim.maze import load_maze
from pico_fsm.sim.simconfig import LaserParams

HOKUYO = LaserParams()
ANGLES = beam_angles(HOKUYO)


@pytest.mark.parametrize("maze", ["emc2013", "emc_rooms", "corridor_left"])
def test_kernel_cast_equals_the_numpy_cast_from_any_pose(maze: str) -> None:
    m = load_maze(MAZES_DIR / f"{maze}.yaml")
    caster = RayCaster(m.walls)
    xs = [v for w in m.walls for v in (w.x0, w.x1)]
    ys = [v for w in m.walls for v in (w.y0, w.y1)]
    rng = np.random.default_rng(7)
    for _ in range(300):  # anywhere in the walls' box, inside blocks too
        origin = (rng.uniform(min(xs), max(xs)), rng.uniform(min(ys), max(ys)))
        yaw = rng.uniform(-4.0, 4.0)
        fast = caster.cast(origin, yaw, ANGLES)
        reference = caster.cast_numpy(origin, yaw, ANGLES)
        assert np.array_equal(fast, reference, equal_nan=True), (origin, yaw)


def test_kernel_cast_of_an_empty_scan_or_maze_is_empty_or_inf() -> None:
    assert RayCaster([]).cast((0.0, 0.0), 0.0, ANGLES).tolist() == [np.inf] * ANGLES.size
    assert RayCaster([]).cast((0.0, 0.0), 0.0, ANGLES[:0]).size == 0


@pytest.mark.parametrize("h", [0, 1, 3, 40, 600, 2000])
def test_sliding_min_kernel_equals_numpy(h: int) -> None:
    a = np.random.default_rng(h).uniform(0.0, 5.0, 1081)
    a[::37] = np.inf
    out = np.empty_like(a)
    sliding_min_kernel(a, h, out)
    assert np.array_equal(out, sliding_min(a, h))


@pytest.mark.parametrize("h,tolerance,margin", [(1, 0.0, 1), (10, 0.001, 8), (40, 0.001, 8)])
def test_extrema_kernel_equals_numpy_on_plateaus_and_masks(
    h: int, tolerance: float, margin: int
) -> None:
    rng = np.random.default_rng(h)
    for _ in range(50):
        a = np.round(rng.uniform(0.0, 3.0, 1081), 1)  # coarse steps: many plateaus
        a = np.repeat(a[::20], 20)[:1081] if rng.uniform() < 0.5 else a
        valid = rng.uniform(size=a.size) > 0.1
        valid[:20] = valid[-20:] = False
        fast = extrema_kernel(a, valid, h, tolerance, margin)
        reference = extremum_indices(a, valid, h, tolerance, 0.0, margin)
        assert fast[0].tolist() == reference[0].tolist()
        assert fast[1].tolist() == reference[1].tolist()


def _scans() -> list[LaserScan]:
    """Corridor-like scans with noise, band-edge values, NaN, ±inf, negatives and body hits."""
    rng = np.random.default_rng(11)
    smoothing = SmoothingParams()
    theta = ANGLES
    base = np.minimum(0.5 / np.maximum(np.abs(np.sin(theta)), 1e-3), 4.0)
    scans = []
    for k in range(80):
        r = base * rng.uniform(0.5, 1.5) + rng.normal(0.0, 0.01, base.size)
        idx = rng.integers(0, r.size, 70)
        r[idx[:10]] = np.nan
        r[idx[10:20]] = np.inf
        r[idx[20:25]] = -np.inf
        r[idx[25:30]] = -1.0
        r[idx[30:35]] = 0.05
        r[idx[35:45]] = smoothing.band_near_m
        r[idx[45:55]] = smoothing.band_far_m
        r[idx[55:70]] = rng.uniform(0.2, 1.6, 15)
        scans.append(
            LaserScan(
                r, HOKUYO.angle_min, HOKUYO.angle_increment, 0.01, HOKUYO.range_max_m, k * 0.025
            )
        )
    return scans


@pytest.mark.parametrize(
    "params",
    [
        PerceptionParams(),
        PerceptionParams(averaging=AveragingParams(method="median")),
        PerceptionParams(extrema=ExtremaParams(min_prominence_m=0.02, window_deg=5.0)),
        PerceptionParams(smoothing=SmoothingParams(window_near_deg=5.0, window_far_deg=25.0)),
    ],
    ids=["bundled", "median", "prominence", "swapped-windows"],
)
def test_pipeline_kernels_equal_the_numpy_stages_bit_for_bit(params: PerceptionParams) -> None:
    fast, reference = Pipeline(params), Pipeline(params)
    for scan in _scans():
        a, b = fast.process(scan), reference.process_numpy(scan)
        for name in ("raw", "smoothed", "averaged", "valid"):
            assert np.array_equal(getattr(a, name), getattr(b, name)), name
        assert a.extrema.minima == b.extrema.minima
        assert a.extrema.maxima == b.extrema.maxima
        assert a.extrema.minima or a.extrema.maxima  # the scans do have extrema


def test_safety_ranges_kernel_equals_numpy_near_wall_ends_and_dust() -> None:
    rng = np.random.default_rng(5)
    angles = ANGLES
    replaced = 0
    for _ in range(200):
        averaged = rng.uniform(0.3, 2.0, angles.size)
        raw = averaged + rng.normal(0.0, 0.02, angles.size)
        first = int(rng.integers(0, angles.size - 40))
        raw[first : first + int(rng.integers(1, 40))] = rng.uniform(0.05, 0.6)  # a thin wall end
        raw[rng.integers(0, angles.size, 5)] = rng.choice([np.nan, np.inf, -np.inf])
        valid = rng.uniform(size=angles.size) > 0.05
        for window, margin in ((2.0, 0.03), (5.0, 0.05), (0.1, 0.0)):
            fast = safety_ranges(averaged, angles, raw, valid, window, margin)
            reference = safety_ranges_numpy(averaged, angles, raw, valid, window, margin)
            assert np.array_equal(fast, reference)
            replaced += int(not np.array_equal(fast, averaged))
        assert np.array_equal(
            safety_ranges(averaged, angles, raw, None, 2.0, 0.03),
            safety_ranges_numpy(averaged, angles, raw, None, 2.0, 0.03),
        )
    assert replaced > 100  # the cases do exercise the replacement


def _open_bearing_numpy(p, beyond_m: float, min_deg: float, ranges) -> float | None:  # type: ignore[no-untyped-def]
    """``controllers.open_bearing`` as it was in numpy (the reference of its kernel)."""
    values = np.asarray(ranges, dtype=float)
    far = np.nan_to_num(values, nan=0.0) > beyond_m
    if p.valid is not None and len(p.valid) == len(far):
        far &= np.asarray(p.valid)
    if not far.any():
        return None
    edges = np.flatnonzero(np.diff(np.concatenate(([0], far.astype(np.int8), [0]))))
    starts, ends = edges[::2], edges[1::2]
    k = int(np.argmax(ends - starts))
    step = abs(float(p.angles[1] - p.angles[0]))
    if (ends[k] - starts[k]) * step < np.radians(min_deg):
        return None
    return float(0.5 * (p.angles[starts[k]] + p.angles[ends[k] - 1]))


@pytest.mark.parametrize("seed", range(6))
def test_nearest_and_open_bearing_kernels_equal_numpy_with_inf_nan_and_masks(seed: int) -> None:
    from types import SimpleNamespace

    from pico_fsm.behaviour import controllers, geometry
    from pico_fsm.messages import Extrema, Percept

    rng = np.random.default_rng(seed)
    n = ANGLES.size
    checked = 0
    for _ in range(60):
        r = rng.uniform(0.1, 6.0, n)
        for bad in (np.inf, np.nan, -np.inf, 0.0, 30.0):  # dropouts, outside, ties at the edge
            r[rng.integers(0, n, int(rng.integers(0, 200)))] = bad
        if rng.uniform() < 0.3:
            r[:] = np.inf  # nothing at all
        if rng.uniform() < 0.3:
            r[rng.integers(0, n, 50)] = 1.0  # equal values: the first one wins
        valid = rng.uniform(size=n) > 0.1 if rng.uniform() < 0.7 else None
        p = Percept(t=0.0, extrema=Extrema((), ()), ranges=r, angles=ANGLES, valid=valid)
        pico = SimpleNamespace(percept=p)
        for lo, hi in ((-135.0, 135.0), (15.0, 135.0), (-20.0, 20.0), (-200.0, -150.0)):
            beams = geometry.sector(ANGLES, np.radians(lo), np.radians(hi))
            want = controllers._nearest_in_numpy(p, beams, r)
            assert controllers.nearest_in(pico, lo, hi) == want  # type: ignore[arg-type]
            checked += want is not None
        biggest = float(np.finfo(float).max)
        for beyond, least in ((20.0, 8.0), (3.0, 0.5), (np.inf, 1.0), (biggest, 0.0)):
            want_b = _open_bearing_numpy(p, beyond, least, r)
            assert controllers.open_bearing(pico, beyond, least) == want_b  # type: ignore[arg-type]
        for view in (125.0, 45.0, 180.0):
            strided = np.repeat(r, 2)[::2]  # the same values, not contiguous: numpy's path
            assert not strided.flags.c_contiguous
            fast = geometry.nearest_obstacle((), r, ANGLES, np.radians(view))
            assert fast == geometry.nearest_obstacle((), strided, ANGLES, np.radians(view))
    assert checked > 100


@pytest.mark.parametrize("seed", range(4))
def test_lane_kernel_equals_numpy_and_scan_points_are_shared_read_only(seed: int) -> None:
    from pico_fsm.behaviour import controllers, geometry
    from pico_fsm.messages import Extrema, Percept

    rng = np.random.default_rng(seed)
    n = ANGLES.size
    seen = set()
    for _ in range(40):
        r = rng.uniform(0.1, 3.0, n)
        r[rng.integers(0, n, 100)] = np.inf
        r[rng.integers(0, n, 30)] = np.nan
        valid = rng.uniform(size=n) > 0.05
        p = Percept(t=0.0, extrema=Extrema((), ()), ranges=r, angles=ANGLES, valid=valid)
        x, y = geometry.scan_points(p)
        assert geometry.scan_points(p)[0] is x and not x.flags.writeable
        for bearing in rng.uniform(-2.5, 2.5, 12):
            for half, length in ((0.25, 1.5), (0.05, 0.5), (1.0, 4.0), (0.05, 0.05)):
                want = controllers.lane_blocked_numpy(p, bearing, half, length)
                assert controllers.lane_blocked(p, bearing, half, length) == want
                seen.add(want)
    assert seen == {0.0, 1.0, -1.0}


def test_interp_and_wall_foot_kernels_equal_numpy_with_inf_and_nan() -> None:
    from pico_fsm.behaviour import geometry
    from pico_fsm.messages import Extremum
    from pico_fsm.perception._kernels import interp_kernel

    rng = np.random.default_rng(11)
    n = ANGLES.size
    feet = 0
    for _ in range(200):
        r = rng.uniform(0.2, 4.0, n)
        r[rng.integers(0, n, 60)] = np.inf
        r[rng.integers(0, n, 20)] = np.nan
        xs = np.concatenate([rng.uniform(ANGLES[0], ANGLES[-1], 30), ANGLES[[0, 1, 500, -1]]])
        for x in xs:
            want = float(np.interp(x, ANGLES, r))
            got = interp_kernel(float(x), ANGLES, r)
            assert got == want or (np.isnan(got) and np.isnan(want)), x
        for i in rng.integers(0, n, 20):
            m = Extremum(int(i), float(ANGLES[i]), float(r[i]) if np.isfinite(r[i]) else 1.0)
            for span in (0.0, np.radians(10.0), np.radians(40.0)):
                strided = np.repeat(r, 2)[::2]  # not contiguous: the numpy path
                want_foot = geometry.is_wall_foot(m, strided, ANGLES, span)
                assert geometry.is_wall_foot(m, r, ANGLES, span) == want_foot
                feet += want_foot
    assert feet > 0


@pytest.mark.parametrize("seed", range(4))
def test_line_of_sight_kernel_equals_numpy_and_visible_uses_it(seed: int) -> None:
    from pico_fsm.behaviour import geometry, shortcut
    from pico_fsm.messages import Extrema, Percept, Pose
    from pico_fsm.perception._kernels import blocked_kernel, blocked_numpy

    rng = np.random.default_rng(seed)
    seen = set()
    for _ in range(30):
        m = int(rng.integers(0, 1081))
        ox, oy = rng.uniform(-4, 4, m), rng.uniform(-4, 4, m)
        k = int(rng.integers(0, 40))
        ux, uy = np.cos(a := rng.uniform(-3.2, 3.2, k)), np.sin(a)
        dist = rng.uniform(0.0, 6.0, k)
        if m and k:  # points exactly on a line's edges: the comparisons' ties
            ox[:k], oy[:k] = ux[: min(k, m)] * dist[: min(k, m)], uy[: min(k, m)] * 0.0
        for c in (0.35, 0.05, 0.0):
            want = blocked_numpy(ox, oy, ux, uy, dist, c)
            got = blocked_kernel(ox, oy, ux, uy, dist, c)
            assert got.dtype == np.bool_ and np.array_equal(got, want)
            seen.update(want.tolist())
    assert seen == {True, False}
    # visible (ToMouth's line of sight) gives what its numpy formulas gave
    n = ANGLES.size
    r = np.full(n, 5.0)  # a round room, with a pillar and a few dropped beams
    r[500:560] = rng.uniform(0.8, 1.2, 60)
    r[rng.integers(0, n, 50)] = np.inf
    p = Percept(
        t=0.0, extrema=Extrema((), ()), ranges=r, angles=ANGLES, odometry=Pose(0.4, -0.2, 0.3)
    )
    pts = rng.uniform(-3, 3, (60, 2))
    rel = pts - [0.4, -0.2]
    c, s = np.cos(0.3), np.sin(0.3)
    fx, fy = c * rel[:, 0] + s * rel[:, 1], -s * rel[:, 0] + c * rel[:, 1]
    d = np.hypot(fx, fy)
    ox, oy = geometry.scan_points(p)
    free = ~blocked_numpy(ox, oy, fx / d, fy / d, d, 0.35)
    got = shortcut.visible(p, pts, 0.35)
    assert not (got & ~free).any() and got.any() and not free.all()


@pytest.mark.parametrize("seed", range(3))
def test_percept_nearest_m_equals_safety_ranges_and_nearest_obstacle(seed: int) -> None:
    # wall_too_close's fused call: the distance and the remembered safety ranges are those of
    # the numpy safety ranges and nearest_obstacle, with minima, dust, NaN and masks
    from pico_fsm.behaviour import geometry
    from pico_fsm.messages import Extrema, Extremum, Percept

    rng = np.random.default_rng(seed)
    n = ANGLES.size
    fused = 0
    for k in range(150):
        averaged = rng.uniform(0.3, 3.0, n)
        raw = averaged + rng.normal(0.0, 0.02, n)
        first = int(rng.integers(0, n - 40))
        raw[first : first + int(rng.integers(1, 40))] = rng.uniform(0.05, 0.6)  # a wall end
        raw[rng.integers(0, n, 5)] = rng.choice([np.nan, np.inf, -np.inf])
        if k % 5 == 0:
            averaged[rng.integers(0, n, 30)] = rng.choice([np.inf, np.nan])
        valid = rng.uniform(size=n) > 0.05 if k % 3 else None
        minima = tuple(
            Extremum(int(i), float(ANGLES[i]), float(rng.uniform(0.1, 2.0)))
            for i in rng.integers(0, n, int(rng.integers(0, 4)))
        )
        p = Percept(0.0, Extrema(minima, ()), averaged, ANGLES, raw=raw, valid=valid)
        for view, window, margin in ((125.0, 5.0, 0.08), (45.0, 2.0, 0.03), (180.0, 0.1, 0.0)):
            view_rad = np.radians(view)
            with np.errstate(invalid="ignore"):  # (inf - inf: no beam replaced there)
                ranges = safety_ranges_numpy(averaged, ANGLES, raw, valid, window, margin)
            near = geometry.nearest_obstacle(minima, ranges, ANGLES, view_rad)
            want = near[1] if near is not None else np.inf
            fused += geometry._fuses(p, view_rad)
            geometry._SAFETY_MEMO.percept = None  # as at a new tick
            got = geometry.percept_nearest_m(p, view_rad, window, margin)
            assert got == want or (np.isnan(got) and np.isnan(want))
            remembered = geometry.percept_safety_ranges(p, window, margin)
            assert np.array_equal(remembered, ranges, equal_nan=True)
    assert fused > 300  # the fused call did the work
