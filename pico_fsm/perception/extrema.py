"""The seed's Determine Position node: local minima and maxima of the averaged scan.

Index i is a minimum when its value is the smallest (within ``plateau_tolerance_m``) of the valid
values in a constant window centred on it, and the window holds valid values at least
``edge_margin_deg`` away on each side (a slope running into the end of the scan is not a minimum:
the true one is out of view).
Candidates closer together than the half-window are one plateau (the seed: "extrema next to each
other with the same distance are taken into account once"); its middle candidate stands for it,
unless its whole surroundings are flat (then it is neither a minimum nor a maximum).
Maxima are the same on the negated scan. An optional prominence cut removes shallow ripples.

The windowed minimum is the van Herk / Gil-Werman running minimum: two block-wise cumulative
minima over a padded array, O(n) whatever the window.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from pico_fsm.messages import Extrema, Extremum
from pico_fsm.perception.params import ExtremaParams


def sliding_min(a: np.ndarray, h: int) -> np.ndarray:
    """``out[i] = min(a[max(i-h, 0) : i+h+1])`` for every i (windows clipped at the ends)."""
    n = a.shape[0]
    if h <= 0 or n == 0:
        return a.astype(np.float64, copy=True)
    w = 2 * h + 1
    length = -(-(n + 2 * h) // w) * w  # padded to whole blocks of w
    padded = np.full(length, np.inf)
    padded[h : h + n] = a
    blocks = padded.reshape(-1, w)
    forward = np.minimum.accumulate(blocks, axis=1).ravel()
    backward = np.minimum.accumulate(blocks[:, ::-1], axis=1)[:, ::-1].ravel()
    # The window starting at padded index j spans [j, j + w - 1]: a suffix of one block and a
    # prefix of the next.
    return np.minimum(backward[:n], forward[w - 1 : w - 1 + n])


def sliding_max(a: np.ndarray, h: int) -> np.ndarray:
    """``out[i] = max(a[max(i-h, 0) : i+h+1])``."""
    return -sliding_min(-a, h)


@lru_cache(maxsize=8)
def _side_bounds(n: int, h: int, k: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Per index, [start, end) of the part of its window at least ``k`` away, on each side."""
    index = np.arange(n)
    bounds = (index - h, index - k + 1, index + k, index + h + 1)
    return tuple(np.clip(b, 0, n) for b in bounds)  # type: ignore[return-value]


def _seen_both_sides(valid: np.ndarray, h: int, k: int = 1) -> np.ndarray:
    """True where index i has a valid index at a distance in [k, h] on each side.

    The last beams before the ignored ones are barely smoothed (their windows shrink to nothing),
    so noise there would make extrema of a slope running out of view; ``k`` > 1 asks for valid
    beams a little beyond them first.
    """
    n = valid.shape[0]
    counts = np.zeros(n + 1, dtype=np.intp)  # counts[j]: valid indices below j
    np.cumsum(valid, out=counts[1:])
    h = max(h, 1)
    l0, l1, r0, r1 = _side_bounds(n, h, min(max(k, 1), h))
    return (counts[l1] > counts[l0]) & (counts[r1] > counts[r0])


def _one_per_plateau(
    candidates: np.ndarray, lo: np.ndarray, hi: np.ndarray, h: int, tolerance: float
) -> np.ndarray:
    """The middle index of each run of candidate indices spaced at most ``h`` apart.

    ``lo``/``hi`` are the windowed minimum and maximum. A run whose surroundings (the union of
    its members' windows) are flat within the tolerance is dropped: inside a flat stretch every
    point is a candidate for both kinds of extremum, and it is neither.
    """
    if candidates.size == 0:
        return candidates
    starts = np.flatnonzero(np.diff(candidates, prepend=-(h + 2)) > h)
    ends = np.append(starts[1:], candidates.size)
    relief = np.maximum.reduceat(hi[candidates], starts) - np.minimum.reduceat(
        lo[candidates], starts
    )
    return candidates[((starts + ends - 1) // 2)[relief > tolerance]]


def prominence(a: np.ndarray, valid: np.ndarray, i: int, tolerance: float = 0.0) -> float:
    """How far the minimum at ``i`` lies below the lower of the two ridges that enclose it.

    Each side is searched outward over the valid values until one lower than ``a[i]`` (by more
    than ``tolerance``) is met; the side's ridge is the highest value passed. A side with no valid
    value at all is ignored (a minimum at the edge of view); with neither side, it is infinite.
    """
    positions = np.flatnonzero(valid)
    values = a[positions]
    k = int(np.searchsorted(positions, i))
    level = a[i] - tolerance
    ridges = []
    left = values[:k]
    if left.size:
        lower = np.flatnonzero(left < level)
        ridges.append(left[lower[-1] + 1 :].max(initial=a[i]) if lower.size else left.max())
    right = values[k + 1 :] if k < positions.size and positions[k] == i else values[k:]
    if right.size:
        lower = np.flatnonzero(right < level)
        ridges.append(right[: lower[0]].max(initial=a[i]) if lower.size else right.max())
    return float(min(ridges) - a[i]) if ridges else float("inf")


def extremum_indices(
    a: np.ndarray,
    valid: np.ndarray,
    h: int,
    tolerance: float = 0.0,
    min_prominence: float = 0.0,
    margin: int = 1,
) -> tuple[np.ndarray, np.ndarray]:
    """Indices of the local minima and of the local maxima of ``a`` (ascending).

    ``h``: half-window, ``margin``: how far (samples) valid beams must exist on both sides.
    """
    lo = sliding_min(np.where(valid, a, np.inf), h)
    hi = sliding_max(np.where(valid, a, -np.inf), h)
    both_sides = valid & _seen_both_sides(valid, h, margin)
    minima = _one_per_plateau(
        np.flatnonzero(both_sides & (a <= lo + tolerance)), lo, hi, h, tolerance
    )
    maxima = _one_per_plateau(
        np.flatnonzero(both_sides & (a >= hi - tolerance)), lo, hi, h, tolerance
    )
    if min_prominence > 0.0:
        minima = _prominent(a, valid, minima, tolerance, min_prominence)
        maxima = _prominent(-a, valid, maxima, tolerance, min_prominence)
    return minima, maxima


def _prominent(
    a: np.ndarray, valid: np.ndarray, minima: np.ndarray, tolerance: float, least: float
) -> np.ndarray:
    keep = [prominence(a, valid, i, tolerance) >= least for i in minima.tolist()]
    return minima[np.asarray(keep, dtype=bool)]


def find_extrema(
    averaged: np.ndarray,
    valid: np.ndarray,
    angles: np.ndarray,
    params: ExtremaParams,
    h: int,
    stamp: float = 0.0,
    margin: int = 1,
) -> Extrema:
    """The Determine Position node's message for one averaged scan.

    ``h`` is the half-window in samples (``half_window(params.window_deg, angle_increment)``);
    ``margin`` is ``edge_margin_deg`` in samples; ``valid`` marks the indices that may be
    extrema (not ignored, not masked). The windowed extrema come from one compiled kernel, the
    same indices as :func:`extremum_indices`; the prominence cut (off by default) is numpy's.
    """
    from pico_fsm.perception._kernels import extrema_kernel

    a = np.ascontiguousarray(averaged, dtype=np.float64)
    minima, maxima = extrema_kernel(
        a, np.ascontiguousarray(valid, dtype=bool), int(h), params.plateau_tolerance_m, margin
    )
    if params.min_prominence_m > 0.0:
        minima = _prominent(a, valid, minima, params.plateau_tolerance_m, params.min_prominence_m)
        maxima = _prominent(-a, valid, maxima, params.plateau_tolerance_m, params.min_prominence_m)
    return extrema_message(averaged, angles, minima, maxima, stamp)


def extrema_message(
    averaged: np.ndarray,
    angles: np.ndarray,
    minima: np.ndarray,
    maxima: np.ndarray,
    stamp: float = 0.0,
) -> Extrema:
    """The Extrema message of these minimum and maximum indices."""

    # A scan has a handful of extrema: a Python float per value (``item``, the same float as
    # ``tolist``) costs less than a gather and a tolist per array.
    ang = np.asarray(angles, dtype=float)
    dist = np.asarray(averaged, dtype=float)

    def message(indices: np.ndarray) -> tuple[Extremum, ...]:
        return tuple(
            [Extremum(i, ang.item(i), dist.item(i)) for i in np.asarray(indices).tolist()]
        )

    return Extrema(minima=message(minima), maxima=message(maxima), stamp=stamp)
