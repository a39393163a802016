"""Loop detection by odometry: is this crossing one PICO has already visited?

The seed's Mapper assumes a tree. In a maze with loops PICO would circle for ever, so a crossing
whose odometry-estimated position lies within ``tolerance_m`` of a crossing still on the mapper's
path is recognised as that crossing; the passage that closed the loop is then treated as a dead
end. Wheel odometry drifts, so the tolerance must exceed the drift accumulated around a loop and
stay below the spacing of neighbouring crossings.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

XY = tuple[float, float]


@dataclass(frozen=True)
class LoopClosure:
    """A recognised revisit: the crossing at ``node_index`` was reached again at ``position``."""

    node_index: int  # index into the mapper's node array
    position: XY  # odometry estimate at the revisit, m
    distance_m: float  # how far that estimate is from the stored position


def distance_m(a: XY, b: XY) -> float:
    return math.hypot(a[0] - b[0], a[1] - b[1])


def find_revisit(
    position: XY, known: Sequence[XY | None], tolerance_m: float
) -> LoopClosure | None:
    """The nearest known crossing within ``tolerance_m`` of ``position`` (None entries skipped)."""
    best: LoopClosure | None = None
    for i, xy in enumerate(known):
        if xy is None:
            continue
        d = distance_m(position, xy)
        if d <= tolerance_m and (best is None or d < best.distance_m):
            best = LoopClosure(i, (float(position[0]), float(position[1])), d)
    return best
