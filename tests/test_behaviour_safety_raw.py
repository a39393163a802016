"""Safety sees a wall end the averaging smears: the raw-scan running median (safety_ranges)."""

from __future__ import annotations

import math

import numpy as np

from pico_fsm.behaviour import conditions as c
from pico_fsm.behaviour import controllers as ctl
from pico_fsm.behaviour.geometry import safety_ranges
from pico_fsm.behaviour.model import Pico
from pico_fsm.messages import Extrema, Percept, Pose

ANGLES = np.deg2rad(np.arange(1081) * 0.25 - 135.0)


def post_scan(at_deg: float = 40.0, width_deg: float = 20.0, near_m: float = 0.22) -> np.ndarray:
    """A wall end ``near_m`` away filling ``width_deg`` at ``at_deg``; everything else far."""
    raw = np.full(ANGLES.size, 1.2)
    raw[np.abs(np.rad2deg(ANGLES) - at_deg) <= width_deg / 2] = near_m
    return raw


def smeared(raw: np.ndarray, window: int = 101) -> np.ndarray:
    """What a wide close-range moving average makes of it."""
    return np.convolve(np.pad(raw, window // 2, mode="edge"), np.ones(window) / window, "valid")


def pico_of(raw: np.ndarray, averaged: np.ndarray, valid: np.ndarray | None = None) -> Pico:
    p = Percept(0.0, Extrema((), ()), averaged, ANGLES, Pose(0.0, 0.0, 0.0), raw=raw, valid=valid)
    return Pico(percept=p)


def test_a_smeared_wall_end_is_seen_in_the_raw_scan() -> None:
    raw = post_scan()
    avg = smeared(raw)
    assert avg.min() > 0.30  # the averaging alone would not trigger Safety ...
    out = safety_ranges(avg, ANGLES, raw, None, 5.0, 0.03)
    assert math.isclose(float(out.min()), 0.22)  # ... the raw median does
    assert c.wall_too_close(pico_of(raw, avg))
    assert not c.clear_of_walls(pico_of(raw, avg))
    assert not c.wall_too_close(pico_of(None, avg))  # type: ignore[arg-type]


def test_flat_walls_and_dust_keep_the_averaged_ranges() -> None:
    rng = np.random.default_rng(3)
    raw = 0.5 + rng.normal(0.0, 0.01, ANGLES.size)
    raw[600:606] = 0.2  # one dust burst: 6 beams, narrower than half the 21-beam median
    avg = np.full(ANGLES.size, 0.5)
    out = safety_ranges(avg, ANGLES, raw, None, 5.0, 0.03)
    assert np.array_equal(out, avg)
    assert not c.wall_too_close(pico_of(raw, avg))


def test_invalid_beams_are_never_near() -> None:
    raw = post_scan()
    valid = np.abs(np.rad2deg(ANGLES) - 40.0) > 15.0  # the post's beams masked
    out = safety_ranges(smeared(raw), ANGLES, raw, valid, 5.0, 0.03)
    assert out.min() > 0.30


def test_safety_escape_turns_away_from_the_wall_end() -> None:
    raw = post_scan(at_deg=40.0)
    twist = ctl.safety_escape(pico_of(raw, smeared(raw)))
    # The post is ahead-left: back off (cos 40° > 0) and turn right, bringing it towards 120°.
    assert twist.linear_x < 0.0 and twist.angular_z < 0.0


def test_safety_ranges_equal_the_full_running_median_rule() -> None:
    """The shortcut (medians only where the window minimum is nearer, and near) changes no value
    below ``near_m``, where every safety decision is made."""
    import math

    from pico_fsm.behaviour.geometry import safety_ranges

    rng = np.random.default_rng(7)
    angles = np.linspace(-3 * math.pi / 4, 3 * math.pi / 4, 1081)
    for _ in range(20):
        averaged = 0.3 + rng.random(1081) * 2.0
        raw = averaged + rng.normal(0.0, 0.05, 1081)
        raw[rng.integers(0, 1081, 30)] -= 0.5  # narrow dips and a few wide ones
        raw[400:440] = 0.2
        valid = rng.random(1081) > 0.05
        half = round(math.radians(5.0) / 2.0 / (angles[1] - angles[0]))
        values = np.where(valid & np.isfinite(raw), raw, np.inf)
        windows = np.lib.stride_tricks.sliding_window_view(
            np.pad(values, half, constant_values=np.inf), 2 * half + 1
        )
        median = np.partition(windows, half, axis=1)[:, half]
        expected = np.where(averaged - median > 0.08, median, averaged)
        got = safety_ranges(averaged, angles, raw, valid, 5.0, 0.08, near_m=1.0)
        near = expected < 1.0
        np.testing.assert_array_equal(got[near], expected[near])
        assert np.all(got[~near] >= 1.0)
