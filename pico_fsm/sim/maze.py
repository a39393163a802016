"""The ``Maze`` value every loader produces and the world is built from.

Loaders: ``pico_fsm.sim.mapfile`` (ROS map_server YAML + PGM/PNG) and ``pico_fsm.sim.textgrid``
(micromouse-style text grids). ``load_maze(path)`` picks one by the file's contents.
"""

from __future__ import annotations

from dataclasses import dataclass

from pico_fsm.messages import Pose


@dataclass(frozen=True)
class Rect:
    """An axis-aligned solid wall block, metres in the map frame."""

    x0: float
    y0: float
    x1: float
    y1: float


@dataclass(frozen=True)
class Disc:
    """A disc that counts as "out of the maze" when the robot's centre is inside it."""

    x: float
    y: float
    radius: float


@dataclass(frozen=True)
class Maze:
    """Walls, spawn and exit of one maze; ground truth for the simulator only."""

    name: str
    walls: tuple[Rect, ...]
    spawn: Pose
    exits: tuple[Disc, ...] = ()  # empty: solved when outside ``bounds``
    source: str = ""  # the file it came from, for messages

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        """(xmin, ymin, xmax, ymax) of the walls."""
        return (
            min(w.x0 for w in self.walls),
            min(w.y0 for w in self.walls),
            max(w.x1 for w in self.walls),
            max(w.y1 for w in self.walls),
        )

    def is_out(self, x: float, y: float) -> bool:
        """True when a robot centred at (x, y) has left the maze (the episode is solved)."""
        if self.exits:
            return any((x - d.x) ** 2 + (y - d.y) ** 2 <= d.radius**2 for d in self.exits)
        xmin, ymin, xmax, ymax = self.bounds
        return not (xmin <= x <= xmax and ymin <= y <= ymax)
