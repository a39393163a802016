"""Smoothing and Determine Position as compiled kernels (numba, cached on disk).

Each kernel does what the numpy functions of ``smoothing`` and ``extrema`` do, with the same
arithmetic in the same order (sequential prefix sums as ``np.cumsum``, ``np.interp``'s formula,
exact minima; no fast-math), so the pipeline's output is bit-identical to the numpy reference;
``tests/test_perception_kernels.py`` checks it scan by scan. One call per stage instead of a
dozen numpy calls: the stage's cost is the work, not the calls. Imported on the first
``Pipeline.process`` only, so short commands never import numba.

The behaviour's per-tick scans of a percept live here too (the safety ranges, the crossing
rules, the nearest range of a sector, the widest far run, a wall foot's interpolations, an exit
lane's points): each against its numpy reference in ``tests/test_kernels_match_numpy.py``.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(cache=True, nogil=True)
def smooth_kernel(
    ranges: np.ndarray,
    range_min: float,
    range_max: float,
    body_threshold_m: float,
    ignored: np.ndarray,
    room: np.ndarray,
    band_near_m: float,
    band_far_m: float,
    h_near: float,
    h_far: float,
    values: np.ndarray,
    valid: np.ndarray,
    smoothed: np.ndarray,
) -> None:
    """``sanitize`` (into ``values``, ``valid`` — the ignored beams masked too) and ``smooth``
    (into ``smoothed``) of one scan."""
    n = ranges.shape[0]
    floor = max(range_min, body_threshold_m)
    sums = np.empty(n + 1)
    counts = np.empty(n + 1, dtype=np.int64)
    sums[0] = 0.0
    counts[0] = 0
    acc = 0.0
    cnt = 0
    for i in range(n):
        r = ranges[i]
        broken = r != r or r < 0.0
        v = range_max if broken else min(r, range_max)
        ok = (not broken) and v >= floor and not ignored[i]
        values[i] = v
        valid[i] = ok
        if ok:
            acc += v
            cnt += 1
        else:
            acc += 0.0  # np.cumsum adds the masked beam's 0.0 too
        sums[i + 1] = acc
        counts[i + 1] = cnt
    slope = (h_far - h_near) / (band_far_m - band_near_m)
    for i in range(n):
        x = values[i]
        # np.interp(x, (near, far), (h_near, h_far)) as numpy computes it, then np.rint.
        if x < band_near_m:
            hw = h_near
        elif x >= band_far_m:
            hw = h_far
        elif x == band_near_m:
            hw = h_near
        else:
            hw = slope * (x - band_near_m) + h_near
        h = min(int(np.rint(hw)), room[i])
        lo = i - h
        hi = i + h + 1
        c = counts[hi] - counts[lo]
        if c > 0:
            smoothed[i] = (sums[hi] - sums[lo]) / c
        else:
            smoothed[i] = x


@njit(cache=True, nogil=True)
def sliding_min_kernel(a: np.ndarray, h: int, out: np.ndarray) -> None:
    """``out[i] = min(a[max(i-h, 0) : i+h+1])`` (van Herk / Gil-Werman: block-wise running
    minima forward and backward, O(n) whatever the window)."""
    n = a.shape[0]
    if h <= 0:
        for i in range(n):
            out[i] = a[i]
        return
    w = 2 * h + 1
    length = -(-(n + 2 * h) // w) * w
    padded = np.full(length, np.inf)
    padded[h : h + n] = a
    forward = np.empty(length)
    backward = np.empty(length)
    for b0 in range(0, length, w):
        m = np.inf
        for j in range(b0, b0 + w):
            v = padded[j]
            if v < m:
                m = v
            forward[j] = m
        m = np.inf
        for j in range(b0 + w - 1, b0 - 1, -1):
            v = padded[j]
            if v < m:
                m = v
            backward[j] = m
    for i in range(n):
        x, y = backward[i], forward[i + w - 1]
        out[i] = x if x < y else y


@njit(cache=True, nogil=True)
def sliding_min_max_kernel(
    a: np.ndarray, valid: np.ndarray, h: int, lo: np.ndarray, hi: np.ndarray
) -> None:
    """:func:`sliding_min_kernel` of ``a`` where ``valid`` (inf elsewhere) into ``lo``, and in
    the same passes the sliding maximum (-inf elsewhere) into ``hi``: the values of
    ``-sliding_min(-a)`` exactly (negation is exact and reverses every comparison, NaN fails
    both)."""
    n = a.shape[0]
    if h <= 0:
        for i in range(n):
            lo[i] = a[i] if valid[i] else np.inf
            hi[i] = a[i] if valid[i] else -np.inf
        return
    w = 2 * h + 1
    length = -(-(n + 2 * h) // w) * w  # h of padding before, the rest after
    fmin = np.empty(length)
    bmin = np.empty(length)
    fmax = np.empty(length)
    bmax = np.empty(length)
    for b0 in range(0, length, w):
        m = np.inf
        big = -np.inf
        for j in range(b0, b0 + w):
            k = j - h
            if 0 <= k < n and valid[k]:
                v = a[k]
                if v < m:
                    m = v
                if v > big:
                    big = v
            fmin[j] = m
            fmax[j] = big
        m = np.inf
        big = -np.inf
        for j in range(b0 + w - 1, b0 - 1, -1):
            k = j - h
            if 0 <= k < n and valid[k]:
                v = a[k]
                if v < m:
                    m = v
                if v > big:
                    big = v
            bmin[j] = m
            bmax[j] = big
    for i in range(n):
        x, y = bmin[i], fmin[i + w - 1]
        lo[i] = x if x < y else y
        x, y = bmax[i], fmax[i + w - 1]
        hi[i] = x if x > y else y


@njit(cache=True, nogil=True)
def _one_per_plateau(
    cand: np.ndarray, k: int, lo: np.ndarray, hi: np.ndarray, h: int, tolerance: float
) -> np.ndarray:
    """``extrema._one_per_plateau`` of the first ``k`` entries of ``cand``."""
    out = np.empty(k, dtype=np.int64)
    m = 0
    s = 0
    while s < k:
        e = s + 1
        while e < k and cand[e] - cand[e - 1] <= h:
            e += 1
        top = -np.inf
        bottom = np.inf
        for j in range(s, e):
            if hi[cand[j]] > top:
                top = hi[cand[j]]
            if lo[cand[j]] < bottom:
                bottom = lo[cand[j]]
        if top - bottom > tolerance:
            out[m] = cand[(s + e - 1) // 2]
            m += 1
        s = e
    return out[:m]


@njit(cache=True, nogil=True)
def extrema_kernel(
    a: np.ndarray, valid: np.ndarray, h: int, tolerance: float, margin: int
) -> tuple[np.ndarray, np.ndarray]:
    """``extrema.extremum_indices`` without the prominence cut: (minima, maxima) indices."""
    n = a.shape[0]
    lo = np.empty(n)
    hi = np.empty(n)
    sliding_min_max_kernel(a, valid, h, lo, hi)
    counts = np.empty(n + 1, dtype=np.int64)
    counts[0] = 0
    for i in range(n):
        counts[i + 1] = counts[i] + (1 if valid[i] else 0)
    hh = max(h, 1)
    k = min(max(margin, 1), hh)
    cmin = np.empty(n, dtype=np.int64)
    cmax = np.empty(n, dtype=np.int64)
    nmin = 0
    nmax = 0
    for i in range(n):
        if not valid[i]:
            continue
        l0 = min(max(i - hh, 0), n)
        l1 = min(max(i - k + 1, 0), n)
        r0 = min(max(i + k, 0), n)
        r1 = min(max(i + hh + 1, 0), n)
        if not (counts[l1] > counts[l0] and counts[r1] > counts[r0]):
            continue
        if a[i] <= lo[i] + tolerance:
            cmin[nmin] = i
            nmin += 1
        if a[i] >= hi[i] - tolerance:
            cmax[nmax] = i
            nmax += 1
    return (
        _one_per_plateau(cmin, nmin, lo, hi, h, tolerance),
        _one_per_plateau(cmax, nmax, lo, hi, h, tolerance),
    )


def _unused() -> float:  # keeps ``math`` imported for numba's type inference of constants
    return math.inf


@njit(cache=True, nogil=True)
def safety_kernel(
    averaged: np.ndarray,
    raw: np.ndarray,
    valid: np.ndarray,
    half: int,
    corner_margin_m: float,
    near_m: float,
    out: np.ndarray,
) -> int:
    """``behaviour.geometry.safety_ranges`` into ``out`` (a copy of ``averaged``): where the
    running median of the valid finite raw beams over 2·half+1 beams lies more than
    ``corner_margin_m`` below the averaged range, it replaces it. Returns how many it replaced."""
    return _safety_into(averaged, raw, valid, half, corner_margin_m, near_m, out)


@njit(cache=True, nogil=True)
def safety_nearest_kernel(
    averaged: np.ndarray,
    raw: np.ndarray,
    valid: np.ndarray,
    half: int,
    corner_margin_m: float,
    near_m: float,
    out: np.ndarray,
    start: int,
    stop: int,
) -> tuple[int, int]:
    """:func:`safety_kernel` and then :func:`nearest_kernel` of ``out`` over ``[start, stop)``
    (no mask) in one call: (how many replaced, the index of the smallest finite range or -1).
    Safety's ``wall_too_close`` every tick (``behaviour.geometry.percept_nearest_m``)."""
    replaced = _safety_into(averaged, raw, valid, half, corner_margin_m, near_m, out)
    best = np.inf
    at = -1
    for i in range(start, stop):
        v = out[i]
        if v < best and math.isfinite(v):
            best = v
            at = i
    return replaced, at


@njit(cache=True, nogil=True)
def _safety_into(
    averaged: np.ndarray,
    raw: np.ndarray,
    valid: np.ndarray,
    half: int,
    corner_margin_m: float,
    near_m: float,
    out: np.ndarray,
) -> int:
    n = raw.shape[0]
    values = np.empty(n)
    for i in range(n):
        r = raw[i]
        values[i] = r if (math.isfinite(r) and valid[i]) else np.inf
    lowest = np.empty(n)
    sliding_min_kernel(values, half, lowest)
    w = 2 * half + 1
    window = np.empty(w)  # the current candidate's window, kept sorted
    replaced = 0
    for i in range(n):
        out[i] = averaged[i]
    previous = -2
    for i in range(n):
        if not (averaged[i] - lowest[i] > corner_margin_m and lowest[i] < near_m):
            continue
        if i == previous + 1:
            # The window slid by one beam: drop the beam that left, insert the one that came.
            k = i - half - 1
            gone = values[k] if 0 <= k < n else np.inf
            k = i + half
            came = values[k] if 0 <= k < n else np.inf
            j = 0
            while window[j] != gone:
                j += 1
            while j < w - 1:
                window[j] = window[j + 1]
                j += 1
            j = w - 1
            while j > 0 and window[j - 1] > came:
                window[j] = window[j - 1]
                j -= 1
            window[j] = came
        else:
            for j in range(w):  # insertion sort of the whole window
                k = i - half + j
                v = values[k] if 0 <= k < n else np.inf
                m = j
                while m > 0 and window[m - 1] > v:
                    window[m] = window[m - 1]
                    m -= 1
                window[m] = v
        previous = i
        median = window[half]  # np.partition's k-th value: the same order statistic
        if averaged[i] - median > corner_margin_m:
            out[i] = median
            replaced += 1
    return replaced


@njit(cache=True, nogil=True)
def rules_kernel(
    rows: np.ndarray,
    limits: np.ndarray,
    ranges: np.ndarray,
    minima: np.ndarray,
) -> np.ndarray:
    """Every crossing rule at once (``behaviour.crossings.CrossingPatterns.holds``): one bool
    per row. ``rows[i]`` = (kind, start, stop), ``limits[i]`` = (lo, hi, low, high, fraction);
    ``minima`` = (angles, distances) of the scan's minima. Kind 0 ``minimum`` / 1
    ``no_minimum``: some minimum with lo <= angle <= hi and low <= distance <= high; 2 ``free``:
    the share of ``ranges[start:stop]`` above ``low`` is at least ``fraction``; 3 ``blocked``:
    the share at most ``low``. As ``holds_one``: NaN is neither open nor a wall, a negative
    range no wall (``low`` >= 0, as the file's checks make it)."""
    n = rows.shape[0]
    out = np.empty(n, dtype=np.bool_)
    for i in range(n):
        k = rows[i, 0]
        if k <= 1:
            lo = limits[i, 0]
            hi = limits[i, 1]
            low = limits[i, 2]
            high = limits[i, 3]
            found = False
            for j in range(minima.shape[1]):
                a = minima[0, j]
                d = minima[1, j]
                if lo <= a <= hi and low <= d <= high:
                    found = True
                    break
            out[i] = found == (k == 0)
            continue
        s = rows[i, 1]
        e = rows[i, 2]
        limit = limits[i, 2]
        count = 0
        if k == 2:  # (NaN > limit is false, as holds_one's -1; branch-free: it vectorises)
            for j in range(s, e):
                count += ranges[j] > limit
        elif limit == np.inf:  # holds_one reads NaN and negatives as inf: all count
            count = e - s
        else:
            for j in range(s, e):
                v = ranges[j]
                count += (v >= 0.0) & (v <= limit)
        share = count / (e - s) if e > s else 0.0
        out[i] = share >= limits[i, 4]
    return out


@njit(cache=True, nogil=True)
def mean_rows_kernel(held: np.ndarray) -> np.ndarray:
    """``held.mean(axis=0)`` with numpy's arithmetic: each column summed row by row in order,
    then divided by the row count (the Averaging node's mean)."""
    k, n = held.shape
    out = np.empty(n)
    for j in range(n):
        out[j] = held[0, j]
    for i in range(1, k):  # row by row: each column's sum in the same order, vectorised
        for j in range(n):
            out[j] += held[i, j]
    for j in range(n):
        out[j] /= k
    return out


@njit(cache=True, nogil=True)
def nearest_kernel(
    values: np.ndarray, valid: np.ndarray, use_valid: bool, start: int, stop: int
) -> int:
    """The index in ``[start, stop)`` of the smallest finite value (and ``valid`` there, when
    ``use_valid``), the first of equal ones; -1 if there is none. The same index as
    ``np.argmin(np.where(usable, values[start:stop], np.inf))`` followed by its finite check
    (``behaviour.controllers.nearest_in``, ``behaviour.geometry.nearest_obstacle``)."""
    best = np.inf
    at = -1
    for i in range(start, stop):
        v = values[i]
        if v < best and math.isfinite(v) and (not use_valid or valid[i]):
            best = v
            at = i
    return at


@njit(cache=True, nogil=True)
def widest_run_kernel(
    values: np.ndarray, valid: np.ndarray, use_valid: bool, beyond: float
) -> tuple[int, int]:
    """(start, end) of the first longest run of beams whose ``np.nan_to_num`` value exceeds
    ``beyond`` (and ``valid`` when ``use_valid``); (-1, -1) if no beam does
    (``behaviour.controllers.open_bearing``)."""
    big = 1.7976931348623157e308  # np.nan_to_num's +inf and -inf
    best_s = -1
    best_e = -1
    run_s = -1
    n = values.shape[0]
    for i in range(n + 1):
        far = False
        if i < n:
            v = values[i]
            if v != v:
                v = 0.0
            elif v == np.inf:
                v = big
            elif v == -np.inf:
                v = -big
            far = v > beyond and (not use_valid or valid[i])
        if far:
            if run_s < 0:
                run_s = i
        elif run_s >= 0:
            if best_s < 0 or i - run_s > best_e - best_s:
                best_s = run_s
                best_e = i
            run_s = -1
    return best_s, best_e


@njit(cache=True, nogil=True)
def lane_kernel(
    x: np.ndarray, y: np.ndarray, c: float, s: float, half_width: float, length: float
) -> float:
    """``behaviour.controllers.lane_blocked`` over the scan points (x, y): 0.0 when no point
    has 0 < along < length and |across| < half_width (along = x c + y s, across = -x s + y c),
    else 1.0 when the signs of their ``across`` sum to >= 0, -1.0 otherwise."""
    found = False
    total = 0
    for i in range(x.shape[0]):
        along = x[i] * c + y[i] * s
        across = -x[i] * s + y[i] * c
        if along > 0.0 and along < length and abs(across) < half_width:
            found = True
            if across > 0.0:
                total += 1
            elif across < 0.0:
                total -= 1
    if not found:
        return 0.0
    return 1.0 if total >= 0 else -1.0


@njit(cache=True, nogil=True)
def interp_kernel(x: float, xp: np.ndarray, fp: np.ndarray) -> float:
    """``np.interp(x, xp, fp)`` for one ``x`` in ``[xp[0], xp[-1]]`` (ascending ``xp``), with
    numpy's formula: the interval by binary search, ``fp[j]`` on a sample, else
    slope·(x − xp[j]) + fp[j], from the other end when that is NaN."""
    n = xp.shape[0]
    lo, hi = 0, n
    while lo < hi:  # the first index with xp[i] > x
        mid = (lo + hi) >> 1
        if xp[mid] <= x:
            lo = mid + 1
        else:
            hi = mid
    j = lo - 1
    if j >= n - 1 or xp[j] == x:
        return fp[j]
    slope = (fp[j + 1] - fp[j]) / (xp[j + 1] - xp[j])
    res = slope * (x - xp[j]) + fp[j]
    if math.isnan(res):
        res = slope * (x - xp[j + 1]) + fp[j + 1]
        if math.isnan(res) and fp[j] == fp[j + 1]:
            res = fp[j]
    return res


@njit(cache=True, nogil=True)
def foot_kernel(
    angles: np.ndarray, ranges: np.ndarray, angle: float, span: float, limit: float
) -> bool:
    """``behaviour.geometry.is_wall_foot`` past its span check: both ``angle ± span`` inside
    the scan and the ranges interpolated there (``np.interp``) at most ``limit``."""
    lo = angles[0]
    hi = angles[angles.shape[0] - 1]
    for k in range(2):
        a = angle - span if k == 0 else angle + span
        if not (lo <= a <= hi):
            return False
        if interp_kernel(a, angles, ranges) > limit:
            return False
    return True


@njit(cache=True, nogil=True)
def blocked_kernel(
    ox: np.ndarray,
    oy: np.ndarray,
    ux: np.ndarray,
    uy: np.ndarray,
    dist: np.ndarray,
    clearance: float,
) -> np.ndarray:
    """Per line i (unit direction ``ux[i], uy[i]``, length ``dist[i]``): whether a scan point j
    lies ahead on it (``0 < along < dist + clearance``) and nearer to it than ``clearance``.
    The same arithmetic as ``blocked_numpy`` (``behaviour.shortcut.visible``'s line of sight)
    on each pair, a line's scan stopping at its first blocking point instead of filling the
    lines × points matrices."""
    n = ux.shape[0]
    m = ox.shape[0]
    out = np.zeros(n, dtype=np.bool_)
    for i in range(n):
        reach = dist[i] + clearance
        for j in range(m):
            along = ox[j] * ux[i] + oy[j] * uy[i]
            if along > 0.0 and along < reach and abs(-ox[j] * uy[i] + oy[j] * ux[i]) < clearance:
                out[i] = True
                break
    return out


def blocked_numpy(
    ox: np.ndarray,
    oy: np.ndarray,
    ux: np.ndarray,
    uy: np.ndarray,
    dist: np.ndarray,
    clearance: float,
) -> np.ndarray:
    """The numpy reference of :func:`blocked_kernel` (what ``visible`` computed before it)."""
    along = ox[None, :] * ux[:, None] + oy[None, :] * uy[:, None]
    across = np.abs(-ox[None, :] * uy[:, None] + oy[None, :] * ux[:, None])
    blocked = (along > 0.0) & (along < dist[:, None] + clearance) & (across < clearance)
    return blocked.any(axis=1)


@njit(cache=True, nogil=True)
def perceive_kernel(
    ranges: np.ndarray,
    range_min: float,
    range_max: float,
    body_threshold_m: float,
    ignored: np.ndarray,
    room: np.ndarray,
    band_near_m: float,
    band_far_m: float,
    h_near: float,
    h_far: float,
    values: np.ndarray,
    valid: np.ndarray,
    smoothed: np.ndarray,
    buffer: np.ndarray,
    row: int,
    held: int,
    h: int,
    tolerance: float,
    margin: int,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """One tick of the three perception nodes in one call (``Pipeline.process``, the mean
    without a prominence cut): :func:`smooth_kernel`; the smoothed scan into the averaging ring
    buffer's ``row`` and the mean of its first ``held`` rows (:func:`mean_rows_kernel`, a copy
    for one row, as ``ScanAverager.push_compiled``); :func:`extrema_kernel` of that mean.
    Returns (averaged, minima, maxima)."""
    smooth_kernel(
        ranges,
        range_min,
        range_max,
        body_threshold_m,
        ignored,
        room,
        band_near_m,
        band_far_m,
        h_near,
        h_far,
        values,
        valid,
        smoothed,
    )
    buffer[row, :] = smoothed
    averaged = buffer[0].copy() if held == 1 else mean_rows_kernel(buffer[:held])
    minima, maxima = extrema_kernel(averaged, valid, h, tolerance, margin)
    return averaged, minima, maxima
