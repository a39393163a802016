"""The Hokuyo's imperfections: Gaussian noise, the body artefact, dust, clamping."""

from __future__ import annotations

import dataclasses

import numpy as np

from pico_fsm.sim.laser import add_noise, add_noise_numpy
from pico_fsm.sim.simconfig import LaserParams, NoiseParams

LASER = LaserParams()
N = LASER.beams
QUIET = NoiseParams(range_sigma_m=0.0, body_artefact=False, dust_probability=0.0)


def _true(value: float = 1.5) -> np.ndarray:
    return np.linspace(value, value + 0.5, N)


def test_noise_off_returns_the_true_ranges_clamped_and_no_hit_reads_range_max() -> None:
    true = _true()
    true[10], true[500], true[600] = np.inf, 0.05, 45.0
    r = add_noise(true, LASER, NoiseParams(enabled=False), np.random.default_rng(0))
    assert r[10] == LASER.range_max_m and r[600] == LASER.range_max_m
    assert r[500] == LASER.range_min_m
    mask = np.ones(N, bool)
    mask[[10, 500, 600]] = False
    np.testing.assert_array_equal(r[mask], true[mask])


def test_range_noise_has_the_configured_sigma_and_no_bias() -> None:
    noise = dataclasses.replace(QUIET, range_sigma_m=0.01)
    rng = np.random.default_rng(1)
    true = _true()
    residuals = np.concatenate([add_noise(true, LASER, noise, rng) - true for _ in range(40)])
    assert abs(residuals.std() - 0.01) < 0.0003  # ~43k samples: std error of std ~0.03 mm
    assert abs(residuals.mean()) < 0.0003


def test_body_artefact_at_close_range_reads_between_zero_and_the_true_distance() -> None:
    noise = dataclasses.replace(QUIET, body_artefact=True, body_beams=20, body_close_m=0.5)
    true = np.full(N, 0.4)  # close to everything
    r = add_noise(true, LASER, noise, np.random.default_rng(2))
    ends = np.r_[r[:20], r[-20:]]
    assert np.all(ends <= 0.4) and np.all(ends >= LASER.range_min_m)
    assert np.unique(ends).size > 10  # spread out, not one value
    np.testing.assert_array_equal(r[20:-20], true[20:-20])


def test_body_artefact_far_from_walls_reads_the_body_below_015_m() -> None:
    noise = dataclasses.replace(QUIET, body_artefact=True, body_beams=20)
    r = add_noise(np.full(N, 3.0), LASER, noise, np.random.default_rng(3))
    assert np.all(r[:20] <= 0.15) and np.all(r[-20:] <= 0.15)
    assert np.all(r[20:-20] == 3.0)


def test_body_artefact_absent_when_disabled() -> None:
    r = add_noise(np.full(N, 3.0), LASER, QUIET, np.random.default_rng(3))
    assert np.all(r == 3.0)


def test_dust_burst_blocks_a_few_adjacent_beams_at_short_range() -> None:
    noise = dataclasses.replace(QUIET, dust_probability=1.0, dust_beams=6)
    rng = np.random.default_rng(4)
    for _ in range(20):
        r = add_noise(np.full(N, 3.0), LASER, noise, rng)
        hit = np.nonzero(r < 3.0)[0]
        assert 1 <= hit.size <= 6 and np.all(np.diff(hit) == 1)  # one burst (clipped at the end)
        assert np.all((r[hit] >= noise.dust_min_m) & (r[hit] <= noise.dust_max_m))


def test_dust_absent_when_its_probability_is_zero() -> None:
    rng = np.random.default_rng(5)
    assert all(np.all(add_noise(np.full(N, 3.0), LASER, QUIET, rng) == 3.0) for _ in range(50))


def test_dust_appears_in_roughly_the_configured_share_of_scans() -> None:
    noise = dataclasses.replace(QUIET, dust_probability=0.2)
    rng = np.random.default_rng(6)
    dusty = sum(
        bool(np.any(add_noise(np.full(N, 3.0), LASER, noise, rng) < 3.0)) for _ in range(1000)
    )
    assert 150 < dusty < 250


def test_every_reading_stays_within_the_laser_limits_with_all_noise_on() -> None:
    noise = dataclasses.replace(NoiseParams(), dust_probability=1.0)
    true = _true(0.05)
    true[::7] = np.inf
    r = add_noise(true, LASER, noise, np.random.default_rng(7))
    assert np.all(np.isfinite(r))
    assert r.min() >= LASER.range_min_m and r.max() <= LASER.range_max_m


def test_same_seed_same_noise_other_seed_other_noise() -> None:
    true, noise = _true(), NoiseParams()
    a = add_noise(true, LASER, noise, np.random.default_rng(8))
    b = add_noise(true, LASER, noise, np.random.default_rng(8))
    c = add_noise(true, LASER, noise, np.random.default_rng(9))
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, c)


def test_the_noise_kernel_equals_the_numpy_reference_draw_for_draw() -> None:
    """``add_noise`` (its arithmetic compiled) and ``add_noise_numpy`` give the same ranges
    and leave the generator in the same state, for scans of any size with no-hit beams, close
    end beams, with and without range noise, body artefact and dust."""
    pick = np.random.default_rng(7)
    dusty = 0
    for _ in range(400):
        n = int(pick.integers(1, 1200))
        true = pick.uniform(0.0, 40.0, n)
        true[pick.uniform(size=n) < 0.1] = np.inf
        true[: min(n, 25)] = pick.uniform(0.0, 0.6, min(n, 25))
        noise = dataclasses.replace(
            NoiseParams(),
            dust_probability=float(pick.choice([0.0, 0.3, 1.0])),
            range_sigma_m=float(pick.choice([0.0, 0.01])),
            body_artefact=bool(pick.integers(0, 2)),
            body_beams=int(pick.integers(0, 30)),
        )
        seed = int(pick.integers(0, 2**32))
        fast, reference = np.random.default_rng(seed), np.random.default_rng(seed)
        a = add_noise(true, LASER, noise, fast)
        b = add_noise_numpy(true, LASER, noise, reference)
        assert np.array_equal(a, b, equal_nan=True)
        assert fast.bit_generator.state == reference.bit_generator.state
        dusty += noise.dust_probability == 1.0
    assert dusty > 50


def test_the_fused_cast_and_noise_equal_the_numpy_cast_then_noise_draw_for_draw() -> None:
    """``RayCaster.noisy_cast`` (one kernel: cast, then noise) gives the ranges of
    ``add_noise_numpy(cast_numpy(...))`` and leaves the generator in the same state, from poses
    all over a maze, with and without dust, range noise and the body artefact."""
    from pico_fsm.paths import MAZES_DIR
    from pico_fsm.sim.laser import RayCaster, beam_angles
    from pico_fsm.sim.maze import load_maze

    maze = load_maze(MAZES_DIR / "emc2013.yaml")
    caster = RayCaster(maze.walls)
    angles = beam_angles(LASER)
    pick = np.random.default_rng(11)
    dusty = 0
    for _ in range(150):
        x0, y0, x1, y1 = maze.bounds
        xy = (float(pick.uniform(x0, x1)), float(pick.uniform(y0, y1)))
        yaw = float(pick.uniform(-np.pi, np.pi))
        noise = dataclasses.replace(
            NoiseParams(),
            dust_probability=float(pick.choice([0.0, 0.3, 1.0])),
            range_sigma_m=float(pick.choice([0.0, 0.01])),
            body_artefact=bool(pick.integers(0, 2)),
        )
        seed = int(pick.integers(0, 2**32))
        fast, reference = np.random.default_rng(seed), np.random.default_rng(seed)
        a = caster.noisy_cast(xy, yaw, angles, LASER, noise, fast)
        b = caster.noisy_cast_numpy(xy, yaw, angles, LASER, noise, reference)
        assert np.array_equal(a, b, equal_nan=True)
        assert fast.bit_generator.state == reference.bit_generator.state
        dusty += noise.dust_probability == 1.0
    assert dusty > 20
