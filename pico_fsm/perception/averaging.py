"""The seed's Averaging node: combines the smoothed scans of the last N time steps.

A disturbance in a single scan (the seed's dust particle) must not create a wall. The seed takes
the mean; the median is offered too, because with it one bad scan out of three or more cannot
create or move a minimum at all, where the mean only dilutes it by N.

The node's memory is explicit: a small ring buffer, emptied by :meth:`ScanAverager.reset` at the
start of an episode (and whenever the scan size changes).
"""

from __future__ import annotations

from typing import Literal

import numpy as np

from pico_fsm.perception.params import AveragingParams


class ScanAverager:
    """A ring buffer of the last ``scans`` smoothed scans and their index-wise mean or median."""

    def __init__(self, scans: int, method: Literal["mean", "median"] = "median") -> None:
        if scans < 1:
            raise ValueError(f"scans must be >= 1, got {scans}")
        if method not in ("mean", "median"):
            raise ValueError(f"method must be 'mean' or 'median', got {method!r}")
        self.scans = scans
        self.method = method
        self._buffer: np.ndarray | None = None
        self._count = 0  # rows filled
        self._next = 0  # row to overwrite next

    @classmethod
    def from_params(cls, params: AveragingParams) -> ScanAverager:
        return cls(params.scans, params.method)

    def __len__(self) -> int:
        return self._count

    def reset(self) -> None:
        """Forget every scan (start of an episode)."""
        self._count = 0
        self._next = 0

    def push(self, smoothed: np.ndarray) -> np.ndarray:
        """Add one smoothed scan; return the average over the scans held (a new array)."""
        held = self._hold(smoothed)
        if held.shape[0] == 1:
            return held[0].copy()
        if self.method == "median":
            return np.median(held, axis=0)
        return held.mean(axis=0)

    def push_compiled(self, smoothed: np.ndarray) -> np.ndarray:
        """:meth:`push` with the mean from one compiled kernel (the same values, bit for bit;
        ``Pipeline.process`` uses it, ``Pipeline.process_numpy`` the numpy ``push``)."""
        held = self._hold(smoothed)
        if held.shape[0] == 1:
            return held[0].copy()
        if self.method == "median":
            return np.median(held, axis=0)
        from pico_fsm.perception._kernels import mean_rows_kernel

        return mean_rows_kernel(held)

    def reserve(self, n: int) -> tuple[np.ndarray, int, int]:
        """:meth:`_hold` for a scan of ``n`` beams that the caller writes itself: the buffer,
        the row to write it to, and how many rows are held once it is written."""
        if self._buffer is None or self._buffer.shape[1] != n:
            self._buffer = np.empty((self.scans, n))
            self.reset()
        row = self._next
        self._next = (self._next + 1) % self.scans
        self._count = min(self._count + 1, self.scans)
        return self._buffer, row, self._count

    def _hold(self, smoothed: np.ndarray) -> np.ndarray:
        """Put ``smoothed`` in the ring buffer; the rows held now."""
        n = smoothed.shape[0]
        if self._buffer is None or self._buffer.shape[1] != n:
            self._buffer = np.empty((self.scans, n))
            self.reset()
        self._buffer[self._next] = smoothed
        self._next = (self._next + 1) % self.scans
        self._count = min(self._count + 1, self.scans)
        return self._buffer[: self._count]
