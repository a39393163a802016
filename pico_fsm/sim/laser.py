"""The simulated Hokuyo: exact ray casting against the maze walls, then the sensor's noise.

Ray casting is vectorised over beams and walls. ``RayCaster`` turns the wall rectangles into
axis-aligned edges once per maze (dropping edges buried inside a neighbouring block); per scan it
keeps the edges facing the laser, finds the contiguous run of beams each edge spans by its angular
interval (``searchsorted``), and takes the closest hit per beam with one ``np.minimum.at``. The
work per scan is proportional to the beams × edges actually crossed, not beams × all walls.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from functools import lru_cache

import numpy as np

from pico_fsm.messages import LaserScan
from pico_fsm.sim.maze import Rect
from pico_fsm.sim.simconfig import LaserParams, NoiseParams

TWO_PI = 2.0 * math.pi
_EDGE_EPS = 1e-12  # rad: a beam through an edge's end point still hits it


def beam_angles(laser: LaserParams) -> np.ndarray:
    """Beam angles in the laser frame (rad, 0 ahead, + left), in index order."""
    return laser.angle_min + laser.angle_increment * np.arange(laser.beams)


def _edges(rects: Sequence[Rect]) -> np.ndarray:
    """Edges of the rectangles as rows (axis, c, lo, hi, side).

    axis 0: the line x = c spanning y in [lo, hi]; axis 1: y = c spanning x in [lo, hi].
    side is the outward normal's sign (-1 left/bottom, +1 right/top).
    """
    rows = []
    for r in rects:
        rows += [
            (0, r.x0, r.y0, r.y1, -1),
            (0, r.x1, r.y0, r.y1, +1),
            (1, r.y0, r.x0, r.x1, -1),
            (1, r.y1, r.x0, r.x1, +1),
        ]
    return np.array(rows, dtype=float).reshape(-1, 5)


def _buried(edges: np.ndarray, rects: Sequence[Rect]) -> np.ndarray:
    """True for edges whose outer side lies inside another block (no ray from free space hits
    them): the seams between the many touching blocks a map image turns into."""
    if len(rects) == 0:
        return np.zeros(0, dtype=bool)
    b = np.array([(r.x0, r.y0, r.x1, r.y1) for r in rects], dtype=float)
    axis, c, lo, hi, side = (edges[:, i : i + 1] for i in range(5))
    vertical = axis == 0
    # The block's extent across the edge (perp) and along it (par).
    p0 = np.where(vertical, b[:, 0], b[:, 1])
    p1 = np.where(vertical, b[:, 2], b[:, 3])
    q0 = np.where(vertical, b[:, 1], b[:, 0])
    q1 = np.where(vertical, b[:, 3], b[:, 2])
    across = np.where(side > 0, (p0 <= c) & (c < p1), (p0 < c) & (c <= p1))
    along = (q0 <= lo) & (hi <= q1)
    return np.any(across & along, axis=1)


class RayCaster:
    """Exact ranges from a point to a fixed set of axis-aligned wall blocks."""

    def __init__(self, walls: Sequence[Rect]) -> None:
        edges = _edges(walls)
        keep = ~_buried(edges, walls) & (edges[:, 3] > edges[:, 2])
        edges = edges[keep]
        self.axis = edges[:, 0].astype(np.intp)
        cols = np.ascontiguousarray(edges.T)  # one contiguous row per column (the kernel's input)
        self.c, self.lo, self.hi, self.side = cols[1], cols[2], cols[3], cols[4]
        # End points of each edge in map coordinates.
        vertical = self.axis == 0
        self.p0 = np.stack(
            [np.where(vertical, self.c, self.lo), np.where(vertical, self.lo, self.c)]
        )
        self.p1 = np.stack(
            [np.where(vertical, self.c, self.hi), np.where(vertical, self.hi, self.c)]
        )
        self._angles: np.ndarray | None = None
        self._cos = self._sin = np.zeros(0)

    @property
    def edge_count(self) -> int:
        return int(self.c.shape[0])

    def _trig(self, angles: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        if self._angles is not angles:  # the laser passes the same array every scan
            self._angles, self._cos, self._sin = angles, np.cos(angles), np.sin(angles)
        return self._cos, self._sin

    def cast(self, origin_xy: tuple[float, float], yaw: float, angles: np.ndarray) -> np.ndarray:
        """Distance along each beam to the first wall (``inf`` where none).

        ``angles`` (rad, laser frame) must increase and span less than a full turn. One compiled
        kernel (``_laser_kernel``) does what :meth:`cast_numpy` does, with the same arithmetic.
        """
        from pico_fsm.sim._laser_kernel import cast_kernel

        angles = np.ascontiguousarray(angles, dtype=float)
        out = np.full(angles.shape[0], np.inf)
        if out.shape[0] == 0 or self.edge_count == 0:
            return out
        cos_a, sin_a = self._trig(angles)
        cast_kernel(
            out,
            angles,
            cos_a,
            sin_a,
            float(origin_xy[0]),
            float(origin_xy[1]),
            float(yaw),
            math.cos(yaw),
            math.sin(yaw),
            self.axis,
            self.c,
            self.side,
            self.p0,
            self.p1,
            _EDGE_EPS,
        )
        return out

    def noisy_cast(
        self,
        origin_xy: tuple[float, float],
        yaw: float,
        angles: np.ndarray,
        laser: LaserParams,
        noise: NoiseParams,
        rng: np.random.Generator,
    ) -> np.ndarray:
        """``add_noise(self.cast(origin_xy, yaw, angles), laser, noise, rng)`` in one compiled
        call (``_laser_kernel.noisy_cast_kernel``): the same ranges, the same draws from
        ``rng`` in the same order (casting draws none). The laser's scan every tick."""
        angles = np.ascontiguousarray(angles, dtype=float)
        n = angles.shape[0]
        if not (noise.enabled and n and self.edge_count):
            return add_noise(self.cast(origin_xy, yaw, angles), laser, noise, rng)
        from pico_fsm.sim._laser_kernel import noisy_cast_kernel

        cos_a, sin_a = self._trig(angles)
        gauss, body_u, first, stop, d = _noise_draws(n, noise, rng)
        return noisy_cast_kernel(
            angles,
            cos_a,
            sin_a,
            float(origin_xy[0]),
            float(origin_xy[1]),
            float(yaw),
            math.cos(yaw),
            math.sin(yaw),
            self.axis,
            self.c,
            self.side,
            self.p0,
            self.p1,
            _EDGE_EPS,
            gauss,
            noise.range_sigma_m,
            body_u,
            noise.body_close_m,
            noise.body_reading_m,
            first,
            stop,
            d,
            laser.range_min_m,
            laser.range_max_m,
        )

    def noisy_cast_numpy(
        self,
        origin_xy: tuple[float, float],
        yaw: float,
        angles: np.ndarray,
        laser: LaserParams,
        noise: NoiseParams,
        rng: np.random.Generator,
    ) -> np.ndarray:
        """:meth:`noisy_cast` in plain numpy (the reference its kernel is tested against)."""
        return add_noise_numpy(self.cast_numpy(origin_xy, yaw, angles), laser, noise, rng)

    def cast_numpy(
        self, origin_xy: tuple[float, float], yaw: float, angles: np.ndarray
    ) -> np.ndarray:
        """:meth:`cast` in plain numpy (the reference the kernel is tested against)."""
        angles = np.asarray(angles, dtype=float)
        n = angles.shape[0]
        out = np.full(n, np.inf)
        if n == 0 or self.edge_count == 0:
            return out
        ox, oy = float(origin_xy[0]), float(origin_xy[1])
        o_axis = np.where(self.axis == 0, ox, oy)
        facing = np.nonzero(self.side * (o_axis - self.c) > 0)[0]
        if facing.size == 0:
            return out
        a0 = np.arctan2(self.p0[1, facing] - oy, self.p0[0, facing] - ox) - yaw
        a1 = np.arctan2(self.p1[1, facing] - oy, self.p1[0, facing] - ox) - yaw
        d = np.mod(a1 - a0 + math.pi, TWO_PI) - math.pi  # < pi: the laser is off the edge's line
        start = np.where(d >= 0, a0, a1)
        lo = angles[0] + np.mod(start - angles[0], TWO_PI)
        hi = lo + np.abs(d)
        # Each edge's beams: its interval, and the same shifted one turn down (a scan's two ends).
        lo2 = np.concatenate([lo, lo - TWO_PI]) - _EDGE_EPS
        hi2 = np.concatenate([hi, hi - TWO_PI]) + _EDGE_EPS
        i0 = np.searchsorted(angles, lo2, side="left")
        i1 = np.searchsorted(angles, hi2, side="right")
        counts = np.maximum(i1 - i0, 0)
        total = int(counts.sum())
        if total == 0:
            return out
        edge = np.repeat(np.concatenate([facing, facing]), counts)
        offsets = np.cumsum(counts) - counts
        beam = np.arange(total) + np.repeat(i0 - offsets, counts)
        cos_a, sin_a = self._trig(angles)
        cy, sy = math.cos(yaw), math.sin(yaw)
        # Direction of each beam in the map frame, the component across the edge's line.
        across = np.where(
            self.axis[edge] == 0,
            cy * cos_a[beam] - sy * sin_a[beam],
            sy * cos_a[beam] + cy * sin_a[beam],
        )
        t = (self.c[edge] - o_axis[edge]) / across
        np.minimum.at(out, beam, t)
        return out


def cast(
    origin_xy: tuple[float, float], yaw: float, angles: np.ndarray, walls: Sequence[Rect]
) -> np.ndarray:
    """One-off cast (builds a ``RayCaster``; keep one per maze for repeated scans)."""
    return RayCaster(walls).cast(origin_xy, yaw, angles)


def cast_slab(
    origin_xy: tuple[float, float], yaw: float, angles: np.ndarray, walls: Sequence[Rect]
) -> np.ndarray:
    """Reference cast: the slab method over all beams × all rectangles (any angle order)."""
    ox, oy = float(origin_xy[0]), float(origin_xy[1])
    theta = yaw + np.asarray(angles, dtype=float)[:, None]
    dx, dy = np.cos(theta), np.sin(theta)
    b = np.array([(r.x0, r.y0, r.x1, r.y1) for r in walls], dtype=float).reshape(-1, 4)
    with np.errstate(divide="ignore", invalid="ignore"):
        tx0, tx1 = (b[:, 0] - ox) / dx, (b[:, 2] - ox) / dx
        ty0, ty1 = (b[:, 1] - oy) / dy, (b[:, 3] - oy) / dy
    near = np.maximum(np.minimum(tx0, tx1), np.minimum(ty0, ty1))
    far = np.minimum(np.maximum(tx0, tx1), np.maximum(ty0, ty1))
    hit = (near <= far) & (far > 0)
    t = np.where(hit, np.maximum(near, 0.0), np.inf)
    return t.min(axis=1) if b.shape[0] else np.full(theta.shape[0], np.inf)


@lru_cache(maxsize=8)
def _end_beams(n: int, k: int) -> np.ndarray:
    """Indices of the first and the last ``k`` of ``n`` beams (the ones grazing PICO's case)."""
    return np.r_[0:k, n - k : n]


def add_noise(
    true_ranges: np.ndarray, laser: LaserParams, noise: NoiseParams, rng: np.random.Generator
) -> np.ndarray:
    """What the Hokuyo reports for these true ranges: noise, body artefact, dust, clamping.

    No hit (``inf``) reads ``range_max``; every value ends in ``[range_min, range_max]``.
    The same draws from ``rng`` in the same order as :func:`add_noise_numpy` (the tested
    reference), the arithmetic in one compiled kernel (``_laser_kernel.noise_kernel``).
    """
    true_ranges = np.ascontiguousarray(true_ranges, dtype=float)
    n = true_ranges.shape[0]
    if not (noise.enabled and n):
        return add_noise_numpy(true_ranges, laser, noise, rng)
    from pico_fsm.sim._laser_kernel import noise_kernel

    gauss, body_u, first, stop, d = _noise_draws(n, noise, rng)
    return noise_kernel(
        true_ranges,
        gauss,
        noise.range_sigma_m,
        body_u,
        noise.body_close_m,
        noise.body_reading_m,
        first,
        stop,
        d,
        laser.range_min_m,
        laser.range_max_m,
    )


_NONE = np.zeros(0)


def _noise_draws(
    n: int, noise: NoiseParams, rng: np.random.Generator
) -> tuple[np.ndarray, np.ndarray, int, int, float]:
    """The draws of :func:`add_noise_numpy` for ``n`` beams, in its order: the range noise's
    standard normals, the body artefact's uniforms, the dust burst's first beam, end and
    distance (first -1: none)."""
    # rng.normal(0, sigma, n) is 0 + sigma * standard_normal(n), draw for draw: the kernel
    # scales (numpy's Generator draws standard normals faster without a loc and scale)
    gauss = np.asarray(rng.standard_normal(n)) if noise.range_sigma_m > 0 else _NONE
    k = min(noise.body_beams, n // 2)
    # rng.uniform(0, 1, size) is 0 + 1 * rng.random(size), draw for draw (random() skips the
    # bounds' broadcasting)
    body_u = rng.random(2 * k) if noise.body_artefact and k > 0 else _NONE
    first, stop, d = -1, -1, 0.0
    if noise.dust_probability > 0 and rng.random() < noise.dust_probability:
        first = int(rng.integers(0, n))
        d = float(rng.uniform(noise.dust_min_m, noise.dust_max_m))
        stop = min(first + noise.dust_beams, n)
    return gauss, body_u, first, stop, d


def add_noise_numpy(
    true_ranges: np.ndarray, laser: LaserParams, noise: NoiseParams, rng: np.random.Generator
) -> np.ndarray:
    """:func:`add_noise` in numpy (the reference its kernel is tested against)."""
    true_ranges = np.asarray(true_ranges, dtype=float)
    n = true_ranges.shape[0]
    if noise.enabled and n and noise.range_sigma_m > 0:
        r = np.asarray(rng.normal(0.0, noise.range_sigma_m, n))
        r += true_ranges  # the same sum as true + noise
    else:
        r = np.array(true_ranges, dtype=float)
    if noise.enabled and n:
        k = min(noise.body_beams, n // 2)
        if noise.body_artefact and k > 0:
            # The real PICO's first/last beams graze its shiny case: at close range they read
            # somewhere between 0 and the true distance, otherwise the body itself (< 0.15 m).
            ends = _end_beams(n, k)
            true_ends = true_ranges[ends]
            u = rng.uniform(0.0, 1.0, ends.size)
            close = true_ends < noise.body_close_m
            r[ends] = np.where(close, u * np.where(close, true_ends, 0.0), u * noise.body_reading_m)
        if noise.dust_probability > 0 and rng.uniform() < noise.dust_probability:
            first = int(rng.integers(0, n))
            d = rng.uniform(noise.dust_min_m, noise.dust_max_m)
            burst = slice(first, min(first + noise.dust_beams, n))
            r[burst] = np.minimum(r[burst], d)
    # np.clip's result, in place and without its dispatch overhead.
    np.maximum(r, laser.range_min_m, out=r)
    np.minimum(r, laser.range_max_m, out=r)
    return r


def make_scan(ranges: np.ndarray, laser: LaserParams, stamp: float) -> LaserScan:
    return LaserScan(
        ranges=ranges,
        angle_min=laser.angle_min,
        angle_increment=laser.angle_increment,
        range_min=laser.range_min_m,
        range_max=laser.range_max_m,
        stamp=stamp,
    )
