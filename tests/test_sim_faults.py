"""Sensor and actuator faults (robot.yaml's faults): seeded, off by default, and PICO safe."""

from __future__ import annotations

import dataclasses

import numpy as np

from pico_fsm.behaviour.conditions import view_unusable
from pico_fsm.behaviour.model import Pico
from pico_fsm.messages import Extrema, LaserScan, Percept
from pico_fsm.sim.faults import (
    DropoutParams,
    FaultParams,
    FaultStage,
    FrozenParams,
    MissingParams,
    SlipParams,
    dropout_fraction,
)


def _scan(t: float, n: int = 200) -> LaserScan:
    return LaserScan(np.full(n, 1.0 + t), -2.0, 4.0 / n, 0.1, 30.0, stamp=t)


def _feed(stage: FaultStage, ticks: int = 400) -> list[LaserScan]:
    return [stage.scan(_scan(i / 40)) for i in range(ticks)]


def test_faults_off_draw_nothing_and_pass_scans_through() -> None:
    rng = np.random.default_rng(3)
    before = rng.bit_generator.state
    stage = FaultStage(FaultParams(), rng)
    scans = [_scan(i / 40) for i in range(50)]
    assert all(stage.scan(s) is s for s in scans)
    assert stage.odometry_slip(1.0) == 0.0
    assert rng.bit_generator.state == before and not FaultParams().any_on


def test_dropout_bursts_read_zero_inf_or_nan() -> None:
    stage = FaultStage(
        FaultParams(dropouts=DropoutParams(probability=1.0)), np.random.default_rng(0)
    )
    out = _feed(stage, 60)
    fractions = [dropout_fraction(s.ranges) for s in out]
    assert all(0 < f <= 3 * 60 / 200 for f in fractions)
    seen = np.concatenate([s.ranges for s in out])
    assert np.isnan(seen).any() and np.isinf(seen).any() and (seen == 0).any()


def test_frozen_laser_repeats_the_old_scan_for_at_most_half_a_second() -> None:
    stage = FaultStage(FaultParams(frozen=FrozenParams(probability=0.05)), np.random.default_rng(1))
    out = _feed(stage)
    ages = [i / 40 - s.stamp for i, s in enumerate(out)]
    assert max(ages) > 0.1 and max(ages) <= 0.5 + 1 / 40 + 1e-9
    assert stage.counts["frozen"] > 0


def test_missing_scans_leave_the_last_one() -> None:
    stage = FaultStage(
        FaultParams(missing=MissingParams(probability=0.1)), np.random.default_rng(2)
    )
    out = _feed(stage)
    ages = [round(i / 40 - s.stamp, 6) for i, s in enumerate(out)]
    assert 0 < max(ages) <= 4 / 40 + 1e-9 and stage.counts["missing"] > 0


def test_wheel_slip_stays_within_its_fraction_and_changes_per_period() -> None:
    stage = FaultStage(
        FaultParams(wheel_slip=SlipParams(max_fraction=0.1, period_s=2.0)), np.random.default_rng(4)
    )
    slips = [stage.odometry_slip(t / 10) for t in range(200)]
    assert all(abs(s) <= 0.1 for s in slips) and len(set(slips)) == 10


def _percept(t: float, stamp: float, bad: float = 0.0) -> Percept:
    return Percept(
        t, Extrema((), ()), np.ones(3), np.zeros(3), scan_stamp=stamp, dropout_fraction=bad
    )


def test_view_unusable_for_old_or_dropped_scans_and_held_while_averaging_holds_them() -> None:
    pico = Pico()
    pico.percept = _percept(1.0, 1.0)
    assert not view_unusable(pico)
    pico.percept = _percept(1.025, 1.025, bad=0.1)  # dropouts
    assert view_unusable(pico)
    pico.percept = _percept(1.1, 1.1)  # clean, but the averaging buffer still holds it
    assert view_unusable(pico)
    pico.percept = _percept(1.15, 1.15)
    assert not view_unusable(pico)
    pico.percept = _percept(2.0, 1.9)  # frozen: 0.1 s old
    assert view_unusable(pico)


def test_fault_params_are_bounded_as_the_issue_says() -> None:
    meta = {f.name: f.metadata for f in dataclasses.fields(FrozenParams)}
    assert meta["max_s"]["max"] == 0.5
    assert {f.name: f.metadata for f in dataclasses.fields(SlipParams)}["max_fraction"][
        "max"
    ] == 0.1


def test_laser_blind_never_interrupts_safety_so_safety_returns_to_what_it_interrupted() -> None:
    # Leaving Drive Safe for Blind overwrites Drive Safe's history: Safety's SafeBack would then
    # resume in Normal mid-crossing (a phantom crossing under dropouts) instead of Exit Crossing.
    from pico_fsm.fsm.loader import load_machine
    from pico_fsm.paths import MACHINES_DIR

    spec = load_machine(MACHINES_DIR / "decision_making.yaml")

    def goes_blind(leaf: tuple[str, ...]) -> bool:
        return any(t.dest == ("Blind",) for t in spec.transitions_for_leaf(leaf))

    assert goes_blind(("DriveSafe", "ExitCrossing")) and goes_blind(("Exit",))
    assert not goes_blind(("DriveSafe", "Safety"))


def test_every_drive_safe_state_but_safety_stops_blind_and_resumes_by_history() -> None:
    # A state added to Drive Safe without LaserBlind would drive on what it cannot see; Blind
    # goes back by Drive Safe's history, so no per-state return can be missing either.
    from pico_fsm.fsm.loader import load_machine
    from pico_fsm.paths import MACHINES_DIR

    spec = load_machine(MACHINES_DIR / "decision_making.yaml")
    leaves = [c.path for c in spec.children_of(("DriveSafe",)) if c.name != "Safety"]
    assert len(leaves) >= 11
    for leaf in leaves:
        assert any(t.dest == ("Blind",) for t in spec.transitions_for_leaf(leaf)), leaf
    back = [t for t in spec.transitions_for_leaf(("Blind",)) if t.dest == ("DriveSafe",)]
    assert [t.history for t in back] == [True]


def test_dropout_fraction_counts_as_its_numpy_formula() -> None:
    """The compiled count (a scan) equals ~isfinite | <= 0 over random scans with NaN, ±inf,
    zeros and negatives, strided too."""
    rng = np.random.default_rng(3)
    for _ in range(200):
        r = rng.uniform(-1.0, 5.0, int(rng.integers(1, 1100)))
        u = rng.uniform(size=r.size)
        r[u < 0.05], r[u > 0.95], r[(u > 0.5) & (u < 0.55)] = np.nan, np.inf, 0.0
        r[(u > 0.6) & (u < 0.62)] = -np.inf
        for scan in (r, r[::3]):
            with np.errstate(invalid="ignore"):
                bad = ~np.isfinite(scan) | (scan <= 0.0)
            assert dropout_fraction(scan) == np.count_nonzero(bad) / scan.size
