"""The substeps of a contact-free physics tick as one compiled kernel (numba, cached on disk).

``World._step_free``'s loop: per substep the drive's acceleration ramp, chipmunk's position
phase for a body touching nothing (``cpBodyUpdatePosition``: ``p += v·dt``, ``a += w·dt``), the
drive's velocity at the new angle (``World._drive_velocity``) and the wheel odometry — the same
arithmetic in the same order as the Python it replaces (no fast-math: no reassociation, no fused
multiply-adds; ``math.cos``/``sin`` are libm's in both), so the same numbers. Python's
``min``/``max`` are spelled out with their tie rules (the first of equal values). Imported on a
free tick's first use only; the compiled code is cached in ``__pycache__``.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

# state: the body's x, y, angle, velocity x, y, spin; the drive's vx, vy, wz; odometry x, y, yaw
STATE_SIZE = 12


@njit(cache=True, nogil=True)
def _ramp(current: float, target: float, step: float) -> float:
    """``current + max(-step, min(step, target - current))`` with Python's tie rules."""
    d = target - current
    m = step if step <= d else d  # min(step, d): step unless d is smaller
    return current + (-step if -step >= m else m)  # max(-step, m): -step unless m is larger


@njit(cache=True, nogil=True)
def free_substeps_kernel(
    err: np.ndarray,
    state: np.ndarray,
    tx: float,
    ty: float,
    tw: float,
    dv: float,
    dw: float,
    h: float,
    moves: np.ndarray,
) -> None:
    """``err.shape[0]`` substeps from ``state`` (updated in place); ``moves[k]`` = the body's
    x, y after substep k and its dx, dy (the caller adds up the distance and queries the
    clearance there)."""
    px, py, a, bvx, bvy, bw = state[0], state[1], state[2], state[3], state[4], state[5]
    vx, vy, wz, ox, oy, oyaw = state[6], state[7], state[8], state[9], state[10], state[11]
    for k in range(err.shape[0]):
        lin_err = err[k, 0]
        ang_err = err[k, 1]
        vx = _ramp(vx, tx, dv)
        vy = _ramp(vy, ty, dv)
        wz = _ramp(wz, tw, dw)
        c = math.cos(a)
        s = math.sin(a)
        x1 = px + bvx * h
        y1 = py + bvy * h
        angle = a + bw * h
        ca = math.cos(angle)
        sa = math.sin(angle)
        bvx = vx * ca - vy * sa
        bvy = vx * sa + vy * ca
        bw = wz
        dx = x1 - px
        dy = y1 - py
        dyaw = angle - a
        forward = dx * c + dy * s
        lateral = -dx * s + dy * c
        forward *= 1.0 + lin_err
        lateral *= 1.0 + lin_err
        dyaw *= 1.0 + ang_err
        oc = math.cos(oyaw)
        os_ = math.sin(oyaw)
        ox, oy, oyaw = (
            ox + forward * oc - lateral * os_,
            oy + forward * os_ + lateral * oc,
            oyaw + dyaw,
        )
        moves[k, 0] = x1
        moves[k, 1] = y1
        moves[k, 2] = dx
        moves[k, 3] = dy
        px, py, a = x1, y1, angle
    state[0], state[1], state[2], state[3], state[4], state[5] = px, py, a, bvx, bvy, bw
    state[6], state[7], state[8], state[9], state[10], state[11] = vx, vy, wz, ox, oy, oyaw
