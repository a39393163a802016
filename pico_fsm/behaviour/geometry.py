"""Geometry on the Determine Position node's minima and the averaged ranges.

Everything works in angles (``Extremum.angle``, rad, 0 ahead, + left), never in beam indices, so
the same code serves the 1081-beam Hokuyo and a 1000-beam ±2 rad scanner.

Conventions used by the controllers (the seed's Normal Driving figure):

- ``offset`` p: how far PICO is to the RIGHT of the path's middle (the seed's posFromMiddle =
  width/2 − d_right; left of the middle is negative).
- ``heading`` ψ: PICO's yaw relative to the path's direction, + = turned left. The seed's
  nettoAngle (θ_left + θ_right)/2, with θ_left − 90° and θ_right + 90° so that it is 0 when
  parallel, equals −ψ.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence

import numpy as np

from pico_fsm.messages import Extremum, Percept
from pico_fsm.perception.extrema import sliding_min

HALF_PI = 0.5 * math.pi
FOOT_TOLERANCE = 0.1  # a wall foot's neighbours read at most 10 % beyond d/cos(span)


def wrap_angle(a: float) -> float:
    """``a`` wrapped into (−π, π]."""
    w = math.remainder(a, 2.0 * math.pi)
    return math.pi if w == -math.pi else w


def readable_ranges(percept: Percept, ranges: np.ndarray | None = None) -> np.ndarray:
    """The averaged ranges (or ``ranges``, one per beam of ``percept``) with what reads nothing
    as 0: beams masked as invalid, NaN (no return, +inf, stays: it reads beyond anything)."""
    values = percept.ranges if ranges is None else ranges
    out = np.nan_to_num(np.asarray(values, dtype=float), nan=0.0, posinf=np.inf)
    if percept.valid is not None and len(percept.valid) == len(percept.angles):
        out = np.where(np.asarray(percept.valid), out, 0.0)
    return out


def line_offsets(
    xy: tuple[float, float], at: tuple[float, float], axis_rad: float
) -> tuple[float, float]:
    """(along, across) of ``xy`` on the line through ``at`` along ``axis_rad``: metres past
    ``at`` (negative: before it), and left of the line."""
    dx, dy = xy[0] - at[0], xy[1] - at[1]
    c, s = math.cos(axis_rad), math.sin(axis_rad)
    return dx * c + dy * s, -dx * s + dy * c


def points_of(ranges: np.ndarray, angles: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Readable ranges (:func:`readable_ranges`) as points in PICO's frame: (along its heading,
    to its left), m, of the finite positive ones."""
    usable = np.isfinite(ranges) & (ranges > 0)
    r, a = ranges[usable], np.asarray(angles)[usable]
    return r * np.cos(a), r * np.sin(a)


def scan_points(percept: Percept | None) -> tuple[np.ndarray, np.ndarray]:
    """The usable averaged ranges as points in PICO's frame: (along its heading, to its left), m
    (finite, positive and not masked as invalid beams)."""
    if percept is None or not len(percept.angles):
        return np.empty(0), np.empty(0)
    memo = _POINTS_MEMO
    if memo.percept is not percept or memo.points is None:
        x, y = points_of(readable_ranges(percept), percept.angles)
        x.setflags(write=False)  # shared by every reader of this percept
        y.setflags(write=False)
        memo.percept, memo.points = percept, (x, y)
    return memo.points


# The scan points of the latest percept: the exit lanes, the shortcut's line of sight and
# BackOff's rear check ask for them, several times a tick.
class _PointsMemo:
    def __init__(self) -> None:
        self.percept: Percept | None = None
        self.points: tuple[np.ndarray, np.ndarray] | None = None


_POINTS_MEMO = _PointsMemo()


def near_minima(minima: Iterable[Extremum], max_distance_m: float) -> tuple[Extremum, ...]:
    """The minima the Drive Safe node considers: finite and closer than ``max_distance_m``.

    Far walls seen through an opening also give minima; the seed keeps only those below a
    threshold.
    """
    return tuple(m for m in minima if math.isfinite(m.distance) and m.distance < max_distance_m)


def minima_in(
    minima: Iterable[Extremum],
    lo_rad: float,
    hi_rad: float,
    min_distance_m: float = 0.0,
    max_distance_m: float = math.inf,
) -> tuple[Extremum, ...]:
    """The minima whose angle lies in [lo, hi] and distance in [min, max]."""
    return tuple(
        m
        for m in minima
        if lo_rad <= m.angle <= hi_rad and min_distance_m <= m.distance <= max_distance_m
    )


def nearest_to_angle(
    minima: Iterable[Extremum], angle_rad: float, window_rad: float
) -> Extremum | None:
    """The minimum closest in angle to ``angle_rad``, if one lies within ``window_rad`` of it."""
    best: Extremum | None = None
    for m in minima:
        err = abs(wrap_angle(m.angle - angle_rad))
        if err <= window_rad and (best is None or err < abs(wrap_angle(best.angle - angle_rad))):
            best = m
    return best


def closest(minima: Iterable[Extremum]) -> Extremum | None:
    """The nearest minimum (smallest distance), or None."""
    return min(minima, key=lambda m: m.distance, default=None)


def opposite_pair(
    minima: Sequence[Extremum],
    tolerance_rad: float,
    width_m: float | None = None,
    width_tolerance: float = 0.0,
) -> tuple[Extremum, Extremum] | None:
    """A left and a right minimum whose angles differ by 180° ± tolerance (the seed's "between
    walls" test), the pair closest to 180° apart; None if there is none.

    With a remembered corridor ``width_m`` and ``width_tolerance`` > 0, the pair must also span
    that width within the tolerance (a fraction): the convex corner of an opening passes ±90°
    too, but farther away than the wall it replaces.
    """
    best: tuple[Extremum, Extremum] | None = None
    best_err = math.inf
    check = width_m is not None and width_m > 0.0 and width_tolerance > 0.0
    expected = width_m if width_m is not None else 0.0
    slack = width_tolerance * expected
    for left in minima:
        if left.angle <= 0.0:
            continue
        for right in minima:
            if right.angle >= 0.0:
                continue
            err = abs((left.angle - right.angle) - math.pi)
            if err > tolerance_rad or err >= best_err:
                continue
            if check and abs(left.distance + right.distance - expected) > slack:
                continue
            best, best_err = (left, right), err
    return best


def is_wall_foot(
    m: Extremum,
    ranges: np.ndarray,
    angles: np.ndarray,
    span_rad: float,
    tolerance: float = FOOT_TOLERANCE,
) -> bool:
    """Whether the minimum is the foot of a straight wall, not the end of one.

    Beside a foot the wall goes on both ways, so the averaged range ``span`` either side is
    about d/cos(span); beside a wall's end (the corner of an opening) one side looks into the
    opening and reads much farther. ``span_rad`` = 0 accepts every minimum.
    """
    if span_rad <= 0.0:
        return True
    limit = m.distance / math.cos(span_rad) * (1.0 + tolerance)
    n = len(angles)
    if n >= 2 and _is_scan_array(ranges, n) and _is_scan_array(angles, n):
        from pico_fsm.perception._kernels import foot_kernel

        # the same test with np.interp's formula in one compiled call
        return bool(foot_kernel(angles, ranges, float(m.angle), float(span_rad), limit))
    lo, hi = float(angles[0]), float(angles[-1])
    for a in (m.angle - span_rad, m.angle + span_rad):
        if not lo <= a <= hi:
            return False
        if float(np.interp(a, angles, ranges)) > limit:
            return False
    return True


def wall_feet(
    minima: Iterable[Extremum],
    ranges: np.ndarray,
    angles: np.ndarray,
    span_rad: float,
    tolerance: float = FOOT_TOLERANCE,
) -> tuple[Extremum, ...]:
    """The minima that are feet of straight walls (see :func:`is_wall_foot`)."""
    return tuple(m for m in minima if is_wall_foot(m, ranges, angles, span_rad, tolerance))


# The wall pair of the latest percept, by its parameters: Normal's guards, its controller and
# its during-action all ask for the same pair every tick.
# The wall feet too, by the two parameters they depend on: ``between_walls`` and
# ``corridor_of_any_width`` differ only in the width they pair them against.
class _PairMemo:
    def __init__(self) -> None:
        self.percept: Percept | None = None
        self.pairs: dict[tuple[float | None, ...], tuple[Extremum, Extremum] | None] = {}
        self.feet: dict[tuple[float, float], tuple[Extremum, ...]] = {}


_PAIR_MEMO = _PairMemo()


def wall_pair(
    percept: Percept,
    angle_tolerance_deg: float,
    max_distance_m: float,
    width_m: float | None,
    width_tolerance: float,
    foot_span_deg: float,
) -> tuple[Extremum, Extremum] | None:
    """The seed's "between walls" pair: the feet of two straight walls within
    ``max_distance_m``, one left and one right, 180° ± ``angle_tolerance_deg`` apart (spanning
    the remembered ``width_m`` within ``width_tolerance``, see :func:`opposite_pair`)."""
    key = (angle_tolerance_deg, max_distance_m, width_m, width_tolerance, foot_span_deg)
    memo = _PAIR_MEMO
    if memo.percept is not percept:
        memo.percept, memo.pairs, memo.feet = percept, {}, {}
    pairs = memo.pairs
    if key not in pairs:
        feet = memo.feet.get((max_distance_m, foot_span_deg))
        if feet is None:
            minima = near_minima(percept.extrema.minima, max_distance_m)
            feet = wall_feet(minima, percept.ranges, percept.angles, math.radians(foot_span_deg))
            memo.feet[(max_distance_m, foot_span_deg)] = feet
        tol = math.radians(angle_tolerance_deg)
        pairs[key] = opposite_pair(feet, tol, width_m, width_tolerance)
    return pairs[key]


def corridor_state(left: Extremum, right: Extremum) -> tuple[float, float, float]:
    """(width, offset, heading) from the two wall minima of a corridor (seed's Normal Driving)."""
    width = left.distance + right.distance
    offset = 0.5 * width - right.distance
    netto = 0.5 * ((left.angle - HALF_PI) + (right.angle + HALF_PI))
    return width, offset, -netto


def one_wall_state(wall: Extremum, side: str, width_m: float) -> tuple[float, float]:
    """(offset, heading) from one side wall's minimum and a remembered path width."""
    if side == "right":
        return 0.5 * width_m - wall.distance, -(wall.angle + HALF_PI)
    return wall.distance - 0.5 * width_m, -(wall.angle - HALF_PI)


def point(m: Extremum) -> tuple[float, float]:
    """The minimum as a point in PICO's frame (x ahead, y left), m."""
    return m.distance * math.cos(m.angle), m.distance * math.sin(m.angle)


def pair_state(left: Extremum, right: Extremum) -> tuple[float, float]:
    """(offset, heading) from two corner minima that face each other across a path.

    The two convex corners of an opening (the seed's "two front minima") lie on a line square to
    the path: that line's direction gives the heading, and its midpoint lies on the path's
    centre line, so its lateral position gives the offset. Equalising the two distances (the
    seed) is the special case heading = 0.
    """
    lx, ly = point(left)
    rx, ry = point(right)
    heading = HALF_PI - math.atan2(ly - ry, lx - rx)
    mx, my = 0.5 * (lx + rx), 0.5 * (ly + ry)
    # The midpoint's lateral coordinate in the path's frame: + = the middle is to PICO's left.
    lateral = mx * math.sin(heading) + my * math.cos(heading)
    return lateral, wrap_angle(heading)


def desired_heading(offset_m: float, beta_per_m: float, max_heading_rad: float) -> float:
    """The seed's exponential-decay heading: the angle whose sine is βp/√(1+β²p²), capped."""
    bp = beta_per_m * offset_m
    return max(-max_heading_rad, min(max_heading_rad, math.asin(bp / math.sqrt(1.0 + bp * bp))))


def sector(angles: np.ndarray, lo_rad: float, hi_rad: float) -> slice:
    """The beams with lo <= angle <= hi, as a slice of the (ascending, as a scan's) angles."""
    memo = _SECTOR_MEMO
    if memo.angles is not angles or len(memo.slices) > 64:
        memo.angles, memo.slices = angles, {}
    key = (lo_rad, hi_rad)
    beams = memo.slices.get(key)
    if beams is None:
        start = int(np.searchsorted(angles, lo_rad, side="left"))
        stop = max(start, int(np.searchsorted(angles, hi_rad, side="right")))
        beams = memo.slices[key] = slice(start, stop)
    return beams


# The sectors of the latest angles array (a scan's, the same object every tick) by their
# bounds: the controllers ask for the same few every tick.
class _SectorMemo:
    def __init__(self) -> None:
        self.angles: np.ndarray | None = None
        self.slices: dict[tuple[float, float], slice] = {}


_SECTOR_MEMO = _SectorMemo()


def fraction_beyond(
    ranges: np.ndarray, angles: np.ndarray, lo_rad: float, hi_rad: float, distance_m: float
) -> float:
    """The fraction of the beams in [lo, hi] whose averaged range exceeds ``distance_m``."""
    values = ranges[sector(angles, lo_rad, hi_rad)]
    return float(np.count_nonzero(values > distance_m)) / values.size if values.size else 0.0


def fraction_within(
    ranges: np.ndarray, angles: np.ndarray, lo_rad: float, hi_rad: float, distance_m: float
) -> float:
    """The fraction of the beams in [lo, hi] whose averaged range is at most ``distance_m``."""
    values = ranges[sector(angles, lo_rad, hi_rad)]
    return float(np.count_nonzero(values <= distance_m)) / values.size if values.size else 0.0


def nearest_obstacle(
    minima: Iterable[Extremum], ranges: np.ndarray, angles: np.ndarray, view_rad: float
) -> tuple[float, float] | None:
    """(angle, distance) of the closest thing seen: a minimum, or any averaged range within
    ±``view_rad`` (a wall at the edge of view has no minimum yet is there)."""
    best = closest(minima)
    out = (best.angle, best.distance) if best is not None else None
    view = _view_beams(angles, view_rad)
    if view.size:
        start = int(view[0])
        contiguous = view.size == int(view[-1]) - start + 1  # ascending angles: a slice
        if contiguous and _is_scan_array(ranges, len(angles)):
            from pico_fsm.perception._kernels import nearest_kernel

            # one compiled pass: np.argmin's first smallest finite range of the view
            i = nearest_kernel(ranges, _NO_MASK, False, start, start + view.size)
            if i >= 0 and (out is None or ranges[i] < out[1]):
                out = (float(angles[i]), float(ranges[i]))
            return out
        values = ranges[start : start + view.size] if contiguous else ranges[view]
        finite = np.isfinite(values)
        if not finite.all():
            values = np.where(finite, values, np.inf)
        i = int(np.argmin(values))
        if np.isfinite(values[i]) and (out is None or values[i] < out[1]):
            out = (float(angles[view[i]]), float(values[i]))
    return out


_NO_MASK = np.ones(0, dtype=bool)


def _is_scan_array(values: np.ndarray, n: int) -> bool:
    """Whether a compiled kernel takes ``values`` as they are: n contiguous float64s."""
    return (
        isinstance(values, np.ndarray)
        and values.dtype == np.float64
        and values.ndim == 1
        and values.shape[0] == n
        and values.flags.c_contiguous
    )


# The beams within ±view of ahead, per scanner geometry (the same angles array every tick).
class _ViewMemo:
    def __init__(self) -> None:
        self.angles: np.ndarray | None = None
        self.beams: dict[float, np.ndarray] = {}


_VIEW_MEMO = _ViewMemo()


def _view_beams(angles: np.ndarray, view_rad: float) -> np.ndarray:
    """``np.flatnonzero(np.abs(angles) <= view_rad)``, once per angles array and view."""
    if _VIEW_MEMO.angles is not angles:
        _VIEW_MEMO.angles, _VIEW_MEMO.beams = angles, {}
    view = _VIEW_MEMO.beams.get(view_rad)
    if view is None:
        view = np.flatnonzero(np.abs(angles) <= view_rad) if len(angles) else np.zeros(0, int)
        _VIEW_MEMO.beams[view_rad] = view
    return view


# Beyond this every safety threshold is far exceeded: safety_ranges looks no farther.
SAFETY_NEAR_M = 1.0


def _median_half(angles: np.ndarray, raw_window_deg: float) -> int:
    """Half the raw running median's window, in beams (at least one)."""
    step = abs(float(angles[1] - angles[0])) or 1.0
    return max(1, round(math.radians(raw_window_deg) / 2.0 / step))


def safety_ranges(
    averaged: np.ndarray,
    angles: np.ndarray,
    raw: np.ndarray | None,
    valid: np.ndarray | None,
    raw_window_deg: float,
    corner_margin_m: float,
    near_m: float = SAFETY_NEAR_M,
) -> np.ndarray:
    """The averaged ranges, except where the latest raw scan sees something markedly nearer.

    The wide close-range smoothing window mixes a narrow obstacle (a wall end met diagonally,
    0.08 m across) with the far readings beside it, so it reads several cm too far: PICO touched
    wall ends with every averaged range above the safety distance. A running median of the raw
    beams over ``raw_window_deg`` keeps the wall end but drops a dust burst (narrower than half
    the window) and most noise; it replaces the averaged range only where it is more than
    ``corner_margin_m`` nearer, so flat walls read as before. Only obstacles nearer than
    ``near_m`` are looked for (beyond it every safety threshold is far exceeded): that keeps the
    medians to the few beams that matter.
    """
    if raw is None or raw.shape != averaged.shape or averaged.size < 2:
        return averaged
    from pico_fsm.perception._kernels import safety_kernel

    half = _median_half(angles, raw_window_deg)
    if valid is None or valid.shape != raw.shape:
        valid = np.ones(raw.shape, dtype=bool)  # no mask: every finite beam counts
    out = np.empty(averaged.shape)
    replaced = safety_kernel(
        np.ascontiguousarray(averaged, dtype=np.float64),
        np.ascontiguousarray(raw, dtype=np.float64),
        np.ascontiguousarray(valid, dtype=bool),
        half,
        float(corner_margin_m),
        float(near_m),
        out,
    )
    return out if replaced else averaged


_safety_ranges_compiled = safety_ranges  # (tools/bench_run.py swaps in the numpy reference)


def safety_ranges_numpy(
    averaged: np.ndarray,
    angles: np.ndarray,
    raw: np.ndarray | None,
    valid: np.ndarray | None,
    raw_window_deg: float,
    corner_margin_m: float,
    near_m: float = SAFETY_NEAR_M,
) -> np.ndarray:
    """:func:`safety_ranges` in plain numpy (the reference its kernel is tested against)."""
    if raw is None or raw.shape != averaged.shape or averaged.size < 2:
        return averaged
    half = _median_half(angles, raw_window_deg)
    values = np.where(np.isfinite(raw), raw, np.inf)
    if valid is not None and valid.shape == raw.shape:
        values = np.where(valid, values, np.inf)  # ignored / masked beams: never near
    # The median is never below the window's minimum, so only where that minimum is markedly
    # nearer can the median be: compute it there alone (a few beams a tick, not all 1081).
    lowest = sliding_min(values, half)
    candidates = np.flatnonzero((averaged - lowest > corner_margin_m) & (lowest < near_m))
    if candidates.size == 0:
        return averaged
    # The candidates' windows by index (cheaper than padding the whole scan each tick); beyond
    # either end of the scan a window reads inf, as if padded.
    index = candidates[:, None] + np.arange(-half, half + 1)
    inside = (index >= 0) & (index < values.size)
    windows = np.where(inside, values[np.clip(index, 0, values.size - 1)], np.inf)
    median = np.partition(windows, half, axis=1)[:, half]
    out = averaged.copy()
    nearer = averaged[candidates] - median > corner_margin_m
    out[candidates[nearer]] = median[nearer]
    return out


# The safety ranges of the latest percept, by their parameters: Safety's guards, its controller
# and Room's wall follower ask for the same ones every tick.
class _SafetyMemo:
    def __init__(self) -> None:
        self.percept: Percept | None = None
        self.ranges: dict[tuple[float, float], np.ndarray] = {}

    def of(self, percept: Percept) -> dict[tuple[float, float], np.ndarray]:
        """The ranges known of ``percept`` (none yet for a new one)."""
        if self.percept is not percept:
            self.percept, self.ranges = percept, {}
        return self.ranges


_SAFETY_MEMO = _SafetyMemo()


def percept_safety_ranges(
    percept: Percept, raw_window_deg: float, corner_margin_m: float
) -> np.ndarray:
    """:func:`safety_ranges` of ``percept``, computed once per percept and parameters."""
    known = _SAFETY_MEMO.of(percept)
    key = (raw_window_deg, corner_margin_m)
    if key not in known:
        p = percept
        known[key] = safety_ranges(p.ranges, p.angles, p.raw, p.valid, *key)
    return known[key]


def percept_nearest_m(
    percept: Percept, view_rad: float, raw_window_deg: float, corner_margin_m: float
) -> float:
    """The distance of ``nearest_obstacle(percept's minima, percept_safety_ranges(...),
    angles, view_rad)``, inf when there is none: Safety's guards every tick. When the safety
    ranges of this percept are not known yet, one compiled call computes them (remembered as
    :func:`percept_safety_ranges` would) and the nearest range of the view; the same values
    (``tests/test_kernels_match_numpy.py``)."""
    key = (raw_window_deg, corner_margin_m)
    known = _SAFETY_MEMO.of(percept)
    if key in known or not _fuses(percept, view_rad):
        ranges = percept_safety_ranges(percept, raw_window_deg, corner_margin_m)
        near = nearest_obstacle(percept.extrema.minima, ranges, percept.angles, view_rad)
        return near[1] if near is not None else math.inf
    from pico_fsm.perception._kernels import safety_nearest_kernel

    averaged, angles, raw, valid = percept.ranges, percept.angles, percept.raw, percept.valid
    assert raw is not None  # (_fuses)
    half = _median_half(angles, raw_window_deg)
    if valid is None or valid.shape != raw.shape:
        valid = np.ones(raw.shape, dtype=bool)
    view = _view_beams(angles, view_rad)
    start = int(view[0])
    out = np.empty(averaged.shape)
    replaced, i = safety_nearest_kernel(
        averaged,
        np.ascontiguousarray(raw, dtype=np.float64),
        np.ascontiguousarray(valid, dtype=bool),
        half,
        float(corner_margin_m),
        SAFETY_NEAR_M,
        out,
        start,
        start + view.size,
    )
    known[key] = out if replaced else averaged
    best = closest(percept.extrema.minima)
    if i >= 0 and (best is None or out[i] < best.distance):
        return float(out[i])
    return best.distance if best is not None else math.inf


def _fuses(percept: Percept, view_rad: float) -> bool:
    # Whether percept_nearest_m's one call gives what safety_ranges and nearest_obstacle's
    # compiled path give: the compiled safety ranges in use, a scan and raw ranges of one
    # length, and a view of contiguous beams.
    if safety_ranges is not _safety_ranges_compiled:
        return False
    angles, raw = percept.angles, percept.raw
    n = len(angles)
    if raw is None or n < 2 or not _is_scan_array(percept.ranges, n) or raw.shape != (n,):
        return False
    view = _view_beams(angles, view_rad)
    return bool(view.size) and view.size == int(view[-1]) - int(view[0]) + 1
