"""The ray caster's per-scan loop as one compiled kernel (numba, cached on disk).

The same arithmetic as the numpy reference ``RayCaster.cast_numpy`` in the same order (no
fast-math, so no reassociation or fused multiply-adds): for each edge facing the laser, the beams
its angular interval spans (binary search, as ``searchsorted``) and the distance to its line along
each of them, the closest per beam kept. Imported by ``RayCaster.cast`` on its first call only, so
short commands never pay for numba's import; the compiled code is cached in ``__pycache__``.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

TWO_PI = 2.0 * math.pi


@njit(cache=True, nogil=True)
def _left(angles: np.ndarray, v: float) -> int:
    """``searchsorted(angles, v, side="left")``: the first index with angles[i] >= v."""
    lo, hi = 0, angles.shape[0]
    while lo < hi:
        mid = (lo + hi) >> 1
        if angles[mid] < v:
            lo = mid + 1
        else:
            hi = mid
    return lo


@njit(cache=True, nogil=True)
def _right(angles: np.ndarray, v: float) -> int:
    """``searchsorted(angles, v, side="right")``: the first index with angles[i] > v."""
    lo, hi = 0, angles.shape[0]
    while lo < hi:
        mid = (lo + hi) >> 1
        if angles[mid] <= v:
            lo = mid + 1
        else:
            hi = mid
    return lo


@njit(cache=True, nogil=True)
def cast_kernel(
    out: np.ndarray,
    angles: np.ndarray,
    cos_a: np.ndarray,
    sin_a: np.ndarray,
    ox: float,
    oy: float,
    yaw: float,
    cy: float,
    sy: float,
    axis: np.ndarray,
    c: np.ndarray,
    side: np.ndarray,
    p0: np.ndarray,
    p1: np.ndarray,
    eps: float,
) -> None:
    """Lower ``out`` (one entry per beam, start at inf) to the nearest edge hit along each beam."""
    first = angles[0]
    for e in range(c.shape[0]):
        o_axis = ox if axis[e] == 0 else oy
        if not side[e] * (o_axis - c[e]) > 0:
            continue  # the laser is behind (or on) this edge's line
        a0 = math.atan2(p0[1, e] - oy, p0[0, e] - ox) - yaw
        a1 = math.atan2(p1[1, e] - oy, p1[0, e] - ox) - yaw
        d = ((a1 - a0 + math.pi) % TWO_PI) - math.pi
        start = a0 if d >= 0 else a1
        lo = first + ((start - first) % TWO_PI)
        hi = lo + abs(d)
        for shift in range(2):  # the interval, and the same one turn down (the scan's two ends)
            if shift == 0:
                lo2, hi2 = lo - eps, hi + eps
            else:
                lo2, hi2 = (lo - TWO_PI) - eps, (hi - TWO_PI) + eps
            i0 = _left(angles, lo2)
            i1 = _right(angles, hi2)
            dist = c[e] - o_axis
            for b in range(i0, i1):
                if axis[e] == 0:
                    across = cy * cos_a[b] - sy * sin_a[b]
                else:
                    across = sy * cos_a[b] + cy * sin_a[b]
                t = dist / across
                if t < out[b] or t != t:  # np.minimum: NaN wins
                    out[b] = t


@njit(cache=True, nogil=True)
def bad_beams_kernel(ranges: np.ndarray) -> int:
    """How many beams read 0 or less, ``inf`` or NaN (``faults.dropout_fraction``'s count)."""
    bad = 0
    for i in range(ranges.shape[0]):
        r = ranges[i]
        bad += not (r > 0.0 and r < np.inf)
    return bad


@njit(cache=True, nogil=True)
def noise_kernel(
    true_ranges: np.ndarray,
    gauss: np.ndarray,
    sigma: float,
    body_u: np.ndarray,
    body_close_m: float,
    body_reading_m: float,
    dust_first: int,
    dust_stop: int,
    dust_m: float,
    range_min: float,
    range_max: float,
) -> np.ndarray:
    """``laser.add_noise_numpy``'s arithmetic on draws made beforehand, in its order: the
    range noise (``gauss``: a standard normal per beam, or none; as numpy's ``normal`` makes
    it, 0 + ``sigma`` × it), the body artefact on the first and last
    ``len(body_u) // 2`` beams, a dust burst over ``[dust_first, dust_stop)`` at ``dust_m``
    (none when ``dust_first`` < 0), then the clamp to the laser's range (NaN stays NaN, as
    ``np.maximum``/``np.minimum`` keep it)."""
    n = true_ranges.shape[0]
    r = np.empty(n)
    if gauss.shape[0] == n:
        for i in range(n):
            r[i] = (0.0 + sigma * gauss[i]) + true_ranges[i]
    else:
        for i in range(n):
            r[i] = true_ranges[i]
    k = body_u.shape[0] // 2
    for j in range(2 * k):
        i = j if j < k else n - 2 * k + j
        t = true_ranges[i]
        r[i] = body_u[j] * t if t < body_close_m else body_u[j] * body_reading_m
    if dust_first >= 0:
        for i in range(dust_first, dust_stop):
            if r[i] > dust_m:  # np.minimum: NaN stays
                r[i] = dust_m
    for i in range(n):
        v = r[i]
        if v < range_min:
            v = range_min
        if v > range_max:
            v = range_max
        r[i] = v
    return r


@njit(cache=True, nogil=True)
def noisy_cast_kernel(
    angles: np.ndarray,
    cos_a: np.ndarray,
    sin_a: np.ndarray,
    ox: float,
    oy: float,
    yaw: float,
    cy: float,
    sy: float,
    axis: np.ndarray,
    c: np.ndarray,
    side: np.ndarray,
    p0: np.ndarray,
    p1: np.ndarray,
    eps: float,
    gauss: np.ndarray,
    sigma: float,
    body_u: np.ndarray,
    body_close_m: float,
    body_reading_m: float,
    dust_first: int,
    dust_stop: int,
    dust_m: float,
    range_min: float,
    range_max: float,
) -> np.ndarray:
    """:func:`cast_kernel` then :func:`noise_kernel` in one call (one dispatch a scan, not
    two): the same true ranges, then the same arithmetic on the same draws."""
    true = np.full(angles.shape[0], np.inf)
    cast_kernel(true, angles, cos_a, sin_a, ox, oy, yaw, cy, sy, axis, c, side, p0, p1, eps)
    return noise_kernel(
        true,
        gauss,
        sigma,
        body_u,
        body_close_m,
        body_reading_m,
        dust_first,
        dust_stop,
        dust_m,
        range_min,
        range_max,
    )
