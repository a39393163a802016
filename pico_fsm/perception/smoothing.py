"""The seed's Smoothing node: a per-scan moving average with a distance-dependent window.

Window size. At close range one metre of wall covers many beams and the noise moves the minima
from scan to scan, so the seed uses *large* windows close by; far away a beam covers a lot of wall
and a large window would smear corners, so windows are small there. The window (full width, odd,
centred) is ``window_near`` for d <= ``band_near_m``, ``window_far`` for d >= ``band_far_m`` and
linear in between (d = the sanitised reading at the window's centre). Both sizes and both band
edges come from YAML, so the direction of growth is the user's choice.

Masking. The first/last ``ignore_*`` beams (the real Hokuyo reads nonsense there at close range),
readings below the body threshold (PICO's own body), NaN, -inf and negative values are *masked*:
they feed no window sum and never become extrema. +inf and readings beyond ``range_max`` mean "no
return" and read as ``range_max``. Nothing non-finite leaves this stage.

Cost. The seed could not use a running sum because the window varies; a prefix sum over the values
and one over the valid counts make every window two subtractions, so the stage is O(n) in numpy
whatever the window sizes.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pico_fsm.perception.params import SmoothingParams, half_window


@dataclass(frozen=True, eq=False)
class SmoothingGeometry:
    """What depends only on the scan geometry and the parameters (computed once per scanner)."""

    n: int  # beams
    h_near: int  # half-width in samples at d <= band_near_m
    h_far: int  # half-width in samples at d >= band_far_m
    ignored: np.ndarray  # bool (n,): the first/last ignored beams
    room: np.ndarray  # int (n,): the largest half-width that keeps index i's window centred
    index: np.ndarray  # int (n,): 0..n-1


def smoothing_geometry(
    n: int, angle_increment: float, params: SmoothingParams
) -> SmoothingGeometry:
    """Precompute the index arrays for an ``n``-beam scan (``angle_increment`` in rad)."""
    index = np.arange(n)
    first, last = params.ignore_first, n - 1 - params.ignore_last
    ignored = (index < first) | (index > last)
    # Inside the used part a window may not reach into the ignored beams (it shrinks
    # symmetrically instead, so the average stays centred); outside it, the scan's ends bound it.
    room = np.where(
        ignored, np.minimum(index, n - 1 - index), np.minimum(index - first, last - index)
    )
    return SmoothingGeometry(
        n=n,
        h_near=half_window(params.window_near_deg, angle_increment),
        h_far=half_window(params.window_far_deg, angle_increment),
        ignored=ignored,
        room=np.maximum(room, 0),
        index=index,
    )


def sanitize(
    ranges: np.ndarray, range_min: float, range_max: float, body_threshold_m: float
) -> tuple[np.ndarray, np.ndarray]:
    """Finite ranges and a validity mask.

    NaN, -inf and negative readings are masked and read as ``range_max`` (never NaN downstream);
    +inf and readings beyond ``range_max`` are valid "no return" readings clipped to ``range_max``;
    readings below ``max(range_min, body_threshold_m)`` are kept as they are but masked.
    """
    r = np.asarray(ranges, dtype=np.float64)
    with np.errstate(invalid="ignore"):
        broken = np.isnan(r) | (r < 0.0)
        values = np.where(broken, range_max, np.minimum(r, range_max))
    valid = ~broken & (values >= max(range_min, body_threshold_m))
    return values, valid


def half_widths(
    values: np.ndarray, params: SmoothingParams, geometry: SmoothingGeometry
) -> np.ndarray:
    """Half-width in samples of each index's window (before shrinking at the ends)."""
    h = np.interp(
        values, (params.band_near_m, params.band_far_m), (geometry.h_near, geometry.h_far)
    )
    return np.rint(h).astype(np.intp)


def window_sizes(
    values: np.ndarray, params: SmoothingParams, geometry: SmoothingGeometry
) -> np.ndarray:
    """Window size in samples (odd) of each index, after shrinking near the ends."""
    return 2 * np.minimum(half_widths(values, params, geometry), geometry.room) + 1


def smooth(
    values: np.ndarray, valid: np.ndarray, params: SmoothingParams, geometry: SmoothingGeometry
) -> np.ndarray:
    """The moving average of the valid readings in each index's centred window.

    ``valid`` is :func:`sanitize`'s mask; the ignored beams are masked here too. An index whose
    window holds no valid reading keeps its own (sanitised) value.
    """
    valid = valid & ~geometry.ignored
    v = np.where(valid, values, 0.0)
    sums = np.zeros(geometry.n + 1)
    np.cumsum(v, out=sums[1:])
    counts = np.zeros(geometry.n + 1, dtype=np.intp)
    np.cumsum(valid, out=counts[1:])
    h = np.minimum(half_widths(values, params, geometry), geometry.room)
    lo = geometry.index - h
    hi = geometry.index + h + 1
    c = counts[hi] - counts[lo]
    s = sums[hi] - sums[lo]
    return np.where(c > 0, s / np.maximum(c, 1), values)
