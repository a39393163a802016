"""The three perception stages one by one, against plain per-index loops and hand-made arrays."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pico_fsm.errors import InputError
from pico_fsm.messages import LaserScan
from pico_fsm.perception.averaging import ScanAverager
from pico_fsm.perception.extrema import (
    extremum_indices,
    find_extrema,
    prominence,
    sliding_max,
    sliding_min,
)
from pico_fsm.perception.params import (
    AveragingParams,
    ExtremaParams,
    PerceptionParams,
    SmoothingParams,
    half_window,
    load_perception_params,
)
from pico_fsm.perception.pipeline import Pipeline
from pico_fsm.perception.smoothing import (
    sanitize,
    smooth,
    smoothing_geometry,
    window_sizes,
)

INC = math.radians(0.25)
A0 = math.radians(-135.0)


def scan(ranges, angle_min: float = A0, inc: float = INC, stamp: float = 0.0) -> LaserScan:
    return LaserScan(np.asarray(ranges, dtype=float), angle_min, inc, 0.1, 30.0, stamp)


# --- Smoothing ---------------------------------------------------------------------------------


def test_window_size_follows_the_distance_band_of_the_bundled_yaml() -> None:
    s = load_perception_params().smoothing
    geo = smoothing_geometry(1081, INC, s)
    near_w = 2 * half_window(s.window_near_deg, INC) + 1
    far_w = 2 * half_window(s.window_far_deg, INC) + 1
    assert (near_w, far_w) == (101, 21)  # the seed's 21..101 at 0.25° per beam
    mid_d = (s.band_near_m + s.band_far_m) / 2
    d = np.full(1081, mid_d)
    d[500:510] = s.band_near_m - 0.1
    d[510:520] = s.band_far_m + 1.0
    w = window_sizes(d, s, geo)
    assert set(w[500:510]) == {near_w}
    assert set(w[510:520]) == {far_w}
    assert w[540] == (near_w + far_w) // 2  # halfway through the band: halfway in size (61)
    assert np.all(w % 2 == 1)
    between = window_sizes(np.linspace(s.band_near_m, s.band_far_m, 1081), s, geo)[200:800]
    assert np.all(np.diff(between) <= 0), "the window shrinks as the distance grows"


def test_window_grows_with_distance_when_the_yaml_swaps_the_sizes() -> None:
    s = SmoothingParams(window_near_deg=5.0, window_far_deg=25.0)
    geo = smoothing_geometry(1081, INC, s)
    w = window_sizes(np.array([0.1] * 540 + [5.0] * 541), s, geo)
    assert w[300] == 21 and w[700] == 101


def test_windows_shrink_symmetrically_at_the_ends_of_the_used_beams() -> None:
    s = SmoothingParams()
    geo = smoothing_geometry(1081, INC, s)
    w = window_sizes(np.full(1081, 0.2), s, geo)  # close: the largest window everywhere
    assert w[20] == 1 and w[25] == 11 and w[1060] == 1 and w[1055] == 11
    assert w[540] == 101


def naive_smooth(values, valid, sizes):
    out = []
    for i, w in enumerate(sizes):
        h = (w - 1) // 2
        window = [values[j] for j in range(i - h, i + h + 1) if valid[j]]
        out.append(sum(window) / len(window) if window else values[i])
    return np.array(out)


def test_smoothing_equals_a_per_index_loop_over_the_valid_readings() -> None:
    rng = np.random.default_rng(5)
    s = SmoothingParams()
    geo = smoothing_geometry(1081, INC, s)
    ranges = rng.uniform(0.0, 3.0, 1081)
    values, valid = sanitize(ranges, 0.1, 30.0, s.body_threshold_m)
    valid &= ~geo.ignored
    expected = naive_smooth(values, valid, window_sizes(values, s, geo))
    np.testing.assert_allclose(smooth(values, valid, s, geo), expected, rtol=0, atol=1e-9)


def test_body_readings_and_ignored_beams_do_not_pull_the_average_down() -> None:
    s = SmoothingParams()
    geo = smoothing_geometry(1081, INC, s)
    ranges = np.full(1081, 1.0)
    ranges[:30] = 0.05  # the body artefact reaches past the ignored beams
    ranges[400:410] = 0.12  # below the body threshold
    values, valid = sanitize(ranges, 0.1, 30.0, s.body_threshold_m)
    out = smooth(values, valid, s, geo)
    np.testing.assert_allclose(out[30:], 1.0, atol=1e-12)


def test_nan_inf_and_negative_readings_are_masked_or_clipped_never_nan() -> None:
    r = np.array([np.nan, np.inf, -np.inf, -0.5, 0.05, 0.5, 45.0, 2.0])
    values, valid = sanitize(r, 0.1, 30.0, 0.15)
    assert np.all(np.isfinite(values))
    assert valid.tolist() == [False, True, False, False, False, True, True, True]
    assert values[1] == 30.0 and values[6] == 30.0  # no return reads as range_max


def test_pipeline_on_a_scan_full_of_bad_values_stays_finite_and_skips_them() -> None:
    rng = np.random.default_rng(2)
    r = np.full(1081, 0.8) + rng.normal(0, 0.01, 1081)
    bad = rng.choice(np.arange(1081), 150, replace=False)
    r[bad[:50]] = np.nan
    r[bad[50:100]] = -1.0
    r[bad[100:]] = np.inf
    result = Pipeline().process(scan(r))
    for arr in (result.raw, result.smoothed, result.averaged):
        assert np.all(np.isfinite(arr))
    masked = set(bad[:100].tolist())
    assert not masked & {e.index for e in result.extrema.minima + result.extrema.maxima}
    assert not result.valid[bad[:100]].any()


# --- Averaging ---------------------------------------------------------------------------------


def test_averager_means_the_last_n_scans_and_forgets_older_ones() -> None:
    avg = ScanAverager(3, "mean")
    for k in range(1, 6):
        out = avg.push(np.full(4, float(k)))
    np.testing.assert_allclose(out, 4.0)  # mean of 3, 4, 5
    assert len(avg) == 3
    avg.reset()
    np.testing.assert_allclose(avg.push(np.full(4, 10.0)), 10.0)


def test_median_ignores_one_outlier_scan_the_mean_does_not() -> None:
    scans = [np.full(3, 1.0), np.array([1.0, 0.2, 1.0]), np.full(3, 1.0)]
    med, mean = ScanAverager(3, "median"), ScanAverager(3, "mean")
    for s in scans:
        m, a = med.push(s), mean.push(s)
    np.testing.assert_allclose(m, 1.0)
    assert a[1] == pytest.approx((1.0 + 0.2 + 1.0) / 3)


def test_averager_restarts_when_the_scan_size_changes() -> None:
    avg = ScanAverager(5, "mean")
    avg.push(np.zeros(10))
    np.testing.assert_allclose(avg.push(np.ones(12)), 1.0)
    assert len(avg) == 1


def test_averager_rejects_a_bad_configuration() -> None:
    with pytest.raises(ValueError):
        ScanAverager(0)
    with pytest.raises(ValueError):
        ScanAverager(3, "mode")  # type: ignore[arg-type]


# --- Determine Position -------------------------------------------------------------------------


@pytest.mark.parametrize("h", [0, 1, 3, 40, 2000])
def test_sliding_min_and_max_equal_the_clipped_window_extremes(h: int) -> None:
    a = np.random.default_rng(h).normal(size=257)
    lo = [a[max(i - h, 0) : i + h + 1].min() for i in range(a.size)]
    hi = [a[max(i - h, 0) : i + h + 1].max() for i in range(a.size)]
    np.testing.assert_array_equal(sliding_min(a, h), lo)
    np.testing.assert_array_equal(sliding_max(a, h), hi)


def v_shape(n: int = 301, bottom: int = 150, flat: int = 0) -> np.ndarray:
    i = np.arange(n, dtype=float)
    a = 1.0 + 0.01 * np.maximum(np.abs(i - bottom) - flat / 2, 0.0)
    return a


def test_a_plateau_gives_one_minimum_at_its_middle() -> None:
    a = v_shape(flat=30)  # 31 equal values around index 150
    minima, maxima = extremum_indices(a, np.ones(a.size, bool), h=10)
    assert minima.tolist() == [150]
    assert maxima.tolist() == []  # both ends slope up out of view: no maximum


def test_a_plateau_longer_than_the_window_is_still_one_extremum() -> None:
    a = np.full(400, 5.0)
    a[:50] = np.linspace(1.0, 5.0, 50)
    a[350:] = np.linspace(5.0, 1.0, 50)
    minima, maxima = extremum_indices(a, np.ones(a.size, bool), h=10)
    assert maxima.size == 1 and 195 <= maxima[0] <= 205
    assert minima.size == 0


def test_two_equal_minima_far_apart_both_count() -> None:
    a = np.minimum(v_shape(bottom=80), v_shape(bottom=220))
    minima, _ = extremum_indices(a, np.ones(a.size, bool), h=10)
    assert minima.tolist() == [80, 220]


def test_a_slope_into_the_end_of_the_scan_is_not_a_minimum() -> None:
    a = np.linspace(2.0, 1.0, 200)
    minima, maxima = extremum_indices(a, np.ones(a.size, bool), h=10)
    assert minima.size == 0 and maxima.size == 0


def test_masked_indices_are_never_extrema_even_when_lowest() -> None:
    a = v_shape()
    valid = np.ones(a.size, bool)
    valid[140:161] = False  # the true bottom is masked
    a[150] = 0.0
    minima, _ = extremum_indices(a, valid, h=10)
    assert 150 not in minima.tolist()
    assert all(valid[minima])


def test_min_prominence_drops_a_shallow_ripple_and_keeps_the_wall() -> None:
    a = 1.0 + 0.001 * np.abs(np.arange(301) - 150.0)
    a[60:70] -= 0.01 * np.hanning(10)  # a 1 cm dent on the slope
    valid = np.ones(a.size, bool)
    both, _ = extremum_indices(a, valid, h=3)
    assert len(both) == 2 and both[1] == 150
    assert prominence(a, valid, int(both[0])) < 0.01
    assert prominence(a, valid, 150) == pytest.approx(0.15)  # the lower ridge: either end
    kept, _ = extremum_indices(a, valid, h=3, min_prominence=0.02)
    assert kept.tolist() == [150]


def test_prominence_ignores_a_side_with_nothing_on_it() -> None:
    a = np.array([1.0, 2.0, 3.0])
    assert prominence(a, np.ones(3, bool), 0) == pytest.approx(2.0)
    assert prominence(a[:1], np.ones(1, bool), 0) == math.inf


def test_find_extrema_reports_angle_from_the_scan_geometry_and_distance() -> None:
    a = v_shape(n=1081, bottom=900)
    angles = A0 + INC * np.arange(1081)
    ex = find_extrema(a, np.ones(1081, bool), angles, ExtremaParams(), h=40, stamp=1.5)
    (m,) = ex.minima
    assert (m.index, m.distance) == (900, 1.0)
    assert m.angle_deg == pytest.approx(90.0)
    assert ex.stamp == 1.5


# --- Pipeline ------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "ranges, angle_min, inc, words",
    [
        (np.ones((2, 540)), A0, INC, "one-dimensional"),
        (np.ones(30), A0, INC, "ignores the first 20"),
        (np.ones(1081), A0, math.radians(0.5), "more than a full turn"),
        (np.ones(1081), A0, 0.0, "bad geometry"),
        (np.ones(1081), float("nan"), INC, "bad geometry"),
    ],
)
def test_a_scan_that_does_not_match_its_geometry_is_an_input_error(
    ranges, angle_min, inc, words
) -> None:
    with pytest.raises(InputError, match=words) as err:
        Pipeline().process(LaserScan(ranges, angle_min, inc, 0.1, 30.0, 2.0))
    assert str(err.value).startswith("laser scan at t=2 s:")


def test_a_new_scanner_geometry_restarts_the_averaging() -> None:
    pipeline = Pipeline(PerceptionParams(averaging=AveragingParams(scans=5, method="mean")))
    pipeline.process(scan(np.full(1081, 1.0)))
    result = pipeline.process(scan(np.full(1000, 2.0), angle_min=-2.0, inc=4.0 / 999))
    np.testing.assert_allclose(result.averaged[100:900], 2.0)
    assert len(pipeline.averager) == 1
    assert result.angles[0] == -2.0 and result.angles[-1] == pytest.approx(2.0)


def test_reset_empties_the_averaging_buffer() -> None:
    pipeline = Pipeline()
    pipeline.process(scan(np.full(1081, 1.0)))
    pipeline.process(scan(np.full(1081, 1.0)))
    pipeline.reset()
    np.testing.assert_allclose(pipeline.process(scan(np.full(1081, 3.0))).averaged[20:-20], 3.0)


def test_pipeline_result_holds_each_stage_and_the_angles() -> None:
    r = np.full(1081, 2.0)
    r[100] = np.nan
    result = Pipeline().process(scan(r, stamp=0.25))
    assert result.raw.shape == result.smoothed.shape == result.averaged.shape == (1081,)
    assert result.angles[540] == pytest.approx(0.0, abs=1e-12)
    assert not result.valid[100] and not result.valid[:20].any() and result.valid[540]
    assert result.stamp == 0.25 and result.extrema.stamp == 0.25
