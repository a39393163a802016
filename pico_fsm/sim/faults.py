"""Sensor and actuator faults, applied after the laser's cast and noise (``robot.yaml: faults``).

A real PICO's Hokuyo drops beams (bursts reading 0, ``inf`` or NaN), its driver freezes and
re-sends the last scan, scans go missing, and the wheels slip. :class:`FaultStage` makes those
happen in the simulator, every draw from the run's one Generator and only when a fault is on: with
all faults off (the default) it draws nothing, so runs without faults are bit for bit the same.

A frozen laser and a missing scan both deliver the last scan again, its stamp unchanged: the
behaviour sees how old the scan it has is (``Percept.scan_stamp``). A dropout burst keeps the
stamp; ``Percept.dropout_fraction`` is the share of beams reading 0, ``inf`` or NaN.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from pico_fsm.messages import LaserScan

DropoutValue = Literal["zero", "inf", "nan", "any"]
_VALUES = (0.0, np.inf, np.nan)


@dataclass(frozen=True)
class DropoutParams:
    probability: float = field(default=0.0, metadata={"min": 0.0, "max": 1.0})  # per scan
    max_beams: int = field(default=60, metadata={"min": 1})  # a burst is 1..max_beams wide
    bursts: int = field(default=3, metadata={"min": 1})  # at most this many bursts in a scan
    value: DropoutValue = "any"  # what the dropped beams read; any: one of 0, inf, NaN per burst


@dataclass(frozen=True)
class FrozenParams:
    probability: float = field(default=0.0, metadata={"min": 0.0, "max": 1.0})  # per scan
    max_s: float = field(default=0.5, metadata={"min": 0.0, "max": 0.5})  # repeats for <= this


@dataclass(frozen=True)
class MissingParams:
    probability: float = field(default=0.0, metadata={"min": 0.0, "max": 1.0})  # per scan
    max_scans: int = field(default=3, metadata={"min": 1, "max": 40})  # missing in a row


@dataclass(frozen=True)
class SlipParams:
    # Odometry over- or under-reads the distance driven by a factor drawn uniformly within
    # ±max_fraction, a new one every period_s (0 = off).
    max_fraction: float = field(default=0.0, metadata={"min": 0.0, "max": 0.1})
    period_s: float = field(default=2.0, metadata={"min": 0.025})


@dataclass(frozen=True)
class FaultParams:
    dropouts: DropoutParams = DropoutParams()
    frozen: FrozenParams = FrozenParams()
    missing: MissingParams = MissingParams()
    wheel_slip: SlipParams = SlipParams()

    @property
    def any_on(self) -> bool:
        return (
            self.dropouts.probability > 0
            or self.frozen.probability > 0
            or self.missing.probability > 0
            or self.wheel_slip.max_fraction > 0
        )


class FaultStage:
    """The faults of one episode: feed it every scan in time order (:meth:`scan`)."""

    def __init__(self, params: FaultParams, rng: np.random.Generator) -> None:
        self.params = params
        self.rng = rng
        self._last: LaserScan | None = None
        self._frozen_until = -1.0
        self._missing_left = 0
        self._slip = 0.0
        self._slip_until = -1.0
        self.counts = {"dropouts": 0, "frozen": 0, "missing": 0}

    def scan(self, scan: LaserScan) -> LaserScan:
        """What the behaviour receives for the laser's ``scan`` (the same object when no fault)."""
        p = self.params
        last = self._last
        if last is not None:
            if scan.stamp < self._frozen_until:
                self.counts["frozen"] += 1
                return last
            if self._missing_left > 0:
                self._missing_left -= 1
                self.counts["missing"] += 1
                return last
            if p.frozen.probability > 0 and self.rng.uniform() < p.frozen.probability:
                self._frozen_until = scan.stamp + self.rng.uniform(0.0, p.frozen.max_s)
                self.counts["frozen"] += 1
                return last
            if p.missing.probability > 0 and self.rng.uniform() < p.missing.probability:
                self._missing_left = int(self.rng.integers(0, p.missing.max_scans))
                self.counts["missing"] += 1
                return last
        if p.dropouts.probability > 0 and self.rng.uniform() < p.dropouts.probability:
            scan = self._dropouts(scan)
        self._last = scan
        return scan

    def _dropouts(self, scan: LaserScan) -> LaserScan:
        d = self.params.dropouts
        ranges = np.array(scan.ranges, dtype=float)
        n = ranges.shape[0]
        for _ in range(int(self.rng.integers(1, d.bursts + 1))):
            width = int(self.rng.integers(1, d.max_beams + 1))
            first = int(self.rng.integers(0, max(n - width, 0) + 1))
            if d.value == "any":
                value = _VALUES[int(self.rng.integers(0, 3))]
            else:
                value = {"zero": 0.0, "inf": np.inf, "nan": np.nan}[d.value]
            ranges[first : first + width] = value
        self.counts["dropouts"] += 1
        return LaserScan(
            ranges=ranges,
            angle_min=scan.angle_min,
            angle_increment=scan.angle_increment,
            range_min=scan.range_min,
            range_max=scan.range_max,
            stamp=scan.stamp,
        )

    def odometry_slip(self, t: float) -> float:
        """The relative odometry error of wheel slip at simulated time ``t`` (0 when off)."""
        s = self.params.wheel_slip
        if s.max_fraction <= 0:
            return 0.0
        if t >= self._slip_until:
            self._slip = float(self.rng.uniform(-s.max_fraction, s.max_fraction))
            self._slip_until = t + s.period_s
        return self._slip


def dropout_fraction(ranges: np.ndarray) -> float:
    """The share of beams reading 0, ``inf`` or NaN (what a dropout burst leaves)."""
    r = np.asarray(ranges, dtype=float)
    if r.size == 0:
        return 1.0
    if r.ndim == 1:  # a scan: one compiled count instead of four numpy calls a tick
        from pico_fsm.sim._laser_kernel import bad_beams_kernel

        return float(bad_beams_kernel(r)) / r.size
    with np.errstate(invalid="ignore"):
        bad = ~np.isfinite(r) | (r <= 0.0)
    return float(np.count_nonzero(bad)) / r.size
