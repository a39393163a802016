"""Smoothing ▶ Averaging ▶ Determine Position, wired with one ``PerceptionParams``.

    pipeline = Pipeline(load_perception_params())
    pipeline.reset()                      # start of an episode
    result = pipeline.process(scan)       # every tick: LaserScan -> PerceptionResult
    result.extrema.minima                 # (index, angle, distance) of each minimum

Everything that depends only on the scan geometry (angles, ignored beams, window limits, the
extrema window in samples) is computed once per scanner and cached on (size, angle_min,
angle_increment); a new geometry is validated, and it also empties the averaging buffer.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from pico_fsm.errors import InputError, Location
from pico_fsm.messages import Extrema, LaserScan
from pico_fsm.perception.averaging import ScanAverager
from pico_fsm.perception.extrema import extrema_message, extremum_indices, find_extrema
from pico_fsm.perception.params import PerceptionParams, half_window
from pico_fsm.perception.smoothing import SmoothingGeometry, sanitize, smooth, smoothing_geometry


@dataclass(frozen=True, eq=False)
class PerceptionResult:
    """One tick of perception, every array indexed like the scan."""

    raw: np.ndarray  # sanitised input ranges, m (finite; masked readings as they came or range_max)
    smoothed: np.ndarray  # Smoothing node output, m
    averaged: np.ndarray  # Averaging node output, m
    valid: np.ndarray  # bool: not ignored, not masked in this scan (may hold an extremum)
    angles: np.ndarray  # rad per index, 0 ahead, + left
    extrema: Extrema
    stamp: float = 0.0  # simulated seconds


@dataclass(frozen=True, eq=False)
class ScanGeometry:
    key: tuple[int, float, float]  # (size, angle_min, angle_increment)
    angles: np.ndarray
    smoothing: SmoothingGeometry
    extrema_h: int  # half-window of the extremum check, samples
    extrema_margin: int  # edge margin of the extremum check, samples


def scan_geometry(scan: LaserScan, params: PerceptionParams) -> ScanGeometry:
    """Validate a scan's geometry and precompute what depends on it. Raises InputError."""
    where = Location(f"laser scan at t={scan.stamp:g} s")
    ranges = np.asarray(scan.ranges)
    if ranges.ndim != 1:
        raise InputError(where, f"ranges must be one-dimensional, got shape {ranges.shape}")
    n = ranges.shape[0]
    s = params.smoothing
    if n <= s.ignore_first + s.ignore_last:
        raise InputError(
            where,
            f"{n} beams, but perception ignores the first {s.ignore_first} and the last "
            f"{s.ignore_last}",
        )
    inc, a0 = float(scan.angle_increment), float(scan.angle_min)
    if not (math.isfinite(inc) and inc > 0.0 and math.isfinite(a0)):
        raise InputError(where, f"bad geometry: angle_min {a0}, angle_increment {inc}")
    if (n - 1) * inc >= 2.0 * math.pi:
        raise InputError(
            where,
            f"{n} beams {math.degrees(inc):g}° apart span {math.degrees((n - 1) * inc):g}°, "
            "more than a full turn: the ranges do not match the scan's geometry",
        )
    if not (math.isfinite(scan.range_max) and scan.range_max > 0.0):
        raise InputError(where, f"bad range_max {scan.range_max}")
    return ScanGeometry(
        key=(n, a0, inc),
        angles=a0 + inc * np.arange(n),
        smoothing=smoothing_geometry(n, inc, s),
        extrema_h=max(1, half_window(params.extrema.window_deg, inc)),  # at least 3 samples
        extrema_margin=max(1, round(math.radians(params.extrema.edge_margin_deg) / inc)),
    )


class Pipeline:
    """The three perception nodes with their one piece of state (the averaging buffer)."""

    def __init__(self, params: PerceptionParams | None = None) -> None:
        self.params = params if params is not None else PerceptionParams()
        self.averager = ScanAverager.from_params(self.params.averaging)
        self._geometry: ScanGeometry | None = None

    def reset(self) -> None:
        """Start of an episode: forget the scans held for averaging."""
        self.averager.reset()

    def geometry(self, scan: LaserScan) -> ScanGeometry:
        shape = np.shape(scan.ranges)
        key = (int(shape[0]) if len(shape) == 1 else -1, scan.angle_min, scan.angle_increment)
        if self._geometry is None or self._geometry.key != key:
            self._geometry = scan_geometry(scan, self.params)
            self.averager.reset()
        return self._geometry

    def process(self, scan: LaserScan) -> PerceptionResult:
        """One tick: sanitise and smooth (one kernel), average, find the extrema (one kernel).

        The same values, bit for bit, as :meth:`process_numpy` (the stages' numpy functions).
        """
        from pico_fsm.perception._kernels import perceive_kernel, smooth_kernel

        geo = self.geometry(scan)
        p = self.params
        s, g = p.smoothing, geo.smoothing
        ranges = np.ascontiguousarray(scan.ranges, dtype=np.float64)
        values = np.empty(g.n)
        valid = np.empty(g.n, dtype=bool)
        smoothed = np.empty(g.n)
        # smoothing's inputs and outputs, the same for the fused call and smooth_kernel
        smooth_args = (
            ranges,
            float(scan.range_min),
            float(scan.range_max),
            s.body_threshold_m,
            g.ignored,
            g.room,
            s.band_near_m,
            s.band_far_m,
            float(g.h_near),
            float(g.h_far),
            values,
            valid,
            smoothed,
        )
        if self.averager.method == "mean" and p.extrema.min_prominence_m <= 0.0:
            # the three nodes in one compiled call (the same values as the calls below)
            buffer, row, held = self.averager.reserve(g.n)
            averaged, minima, maxima = perceive_kernel(
                *smooth_args,
                buffer,
                row,
                held,
                int(geo.extrema_h),
                p.extrema.plateau_tolerance_m,
                geo.extrema_margin,
            )
            extrema = extrema_message(averaged, geo.angles, minima, maxima, scan.stamp)
        else:
            smooth_kernel(*smooth_args)
            averaged = self.averager.push_compiled(smoothed)
            extrema = find_extrema(
                averaged,
                valid,
                geo.angles,
                p.extrema,
                geo.extrema_h,
                scan.stamp,
                geo.extrema_margin,
            )
        return PerceptionResult(
            raw=values,
            smoothed=smoothed,
            averaged=averaged,
            valid=valid,
            angles=geo.angles,
            extrema=extrema,
            stamp=scan.stamp,
        )

    def process_numpy(self, scan: LaserScan) -> PerceptionResult:
        """:meth:`process` with the stages' numpy functions (the reference it is tested against)."""
        geo = self.geometry(scan)
        p = self.params
        values, valid = sanitize(
            scan.ranges, scan.range_min, scan.range_max, p.smoothing.body_threshold_m
        )
        valid &= ~geo.smoothing.ignored
        smoothed = smooth(values, valid, p.smoothing, geo.smoothing)
        averaged = self.averager.push(smoothed)
        minima, maxima = extremum_indices(
            averaged,
            valid,
            geo.extrema_h,
            p.extrema.plateau_tolerance_m,
            p.extrema.min_prominence_m,
            geo.extrema_margin,
        )
        extrema = extrema_message(averaged, geo.angles, minima, maxima, scan.stamp)
        return PerceptionResult(
            raw=values,
            smoothed=smoothed,
            averaged=averaged,
            valid=valid,
            angles=geo.angles,
            extrema=extrema,
            stamp=scan.stamp,
        )
