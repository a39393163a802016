"""``run.gif``: the run seen from above, a frame every few ticks.

Each frame shows the maze, PICO (disc and heading), the laser points (the percept's averaged
ranges placed at the true pose), the minima, the path so far and a label with the active
Decision Making / Drive Safe states, the Drive message and the Mapper's current node.

Frames are rendered incrementally: the maze is drawn once and kept as a bitmap; per frame only
the moving artists are updated and blitted over it (:class:`TopDownView`, shared with the live
view), then streamed into the GIF (:class:`~pico_fsm.viz.gif_stream.GifStream`).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.collections import PatchCollection
from matplotlib.figure import Figure
from matplotlib.patches import Circle, Rectangle

from pico_fsm.sim.maze import Maze
from pico_fsm.viz.gif_stream import GifStream, figure_rgb

ROBOT_COLOR = "tab:blue"
POINT_COLOR = "tab:red"
MIN_COLOR = "#e65100"
PATH_COLOR = "tab:purple"
OPEN_FRACTION = 0.98  # ranges this close to range_max saw nothing: not drawn as points


@dataclass(frozen=True)
class Snapshot:
    """What one frame shows (map coordinates)."""

    t: float
    x: float
    y: float
    yaw: float
    points: np.ndarray  # (n, 2) laser end points
    minima: np.ndarray  # (m, 2) end points of the minima
    state: str  # full nested name, e.g. DriveSafe_Normal
    drive: int
    node: list[int] | None  # the Mapper's current (last) node


def split_state(state: str) -> tuple[str, str]:
    """``DriveSafe_Normal`` → (``DriveSafe``, ``Normal``); a top-level state has no sub-state."""
    top, _, sub = state.partition("_")
    return top, sub


def label_of(snap: Snapshot) -> str:
    top, sub = split_state(snap.state)
    node = "".join(str(v) for v in snap.node) if snap.node else "-"
    return (
        f"t = {snap.t:6.1f} s   Decision Making: {top}   Drive Safe: {sub or '-'}\n"
        f"drive {snap.drive}   mapper node [{node}]"
    )


def end_points(
    x: float,
    y: float,
    yaw: float,
    ranges: np.ndarray,
    angles: np.ndarray,
    mount_offset_m: float = 0.0,
) -> np.ndarray:
    """Polar laser readings at pose (x, y, yaw) in map coordinates, shape (n, 2)."""
    ox, oy = x + mount_offset_m * math.cos(yaw), y + mount_offset_m * math.sin(yaw)
    theta = yaw + np.asarray(angles)
    r = np.asarray(ranges)
    return np.column_stack([ox + r * np.cos(theta), oy + r * np.sin(theta)])


def snapshot_of(session: Any, percept: Any) -> Snapshot:
    """The frame content at this tick of ``run_episode`` (its ``on_tick`` arguments)."""
    world, behaviour = session.world, session.behaviour
    pose = world.pose
    laser = world.config.laser
    ranges, angles = np.asarray(percept.ranges), np.asarray(percept.angles)
    seen = ranges < OPEN_FRACTION * laser.range_max_m
    perceived = getattr(session, "last_perception", None)
    if perceived is not None and np.shape(perceived.valid) == ranges.shape:
        seen &= perceived.valid  # not the ignored first/last beams, not the body
    mins = percept.extrema.minima
    points = end_points(pose.x, pose.y, pose.yaw, ranges[seen], angles[seen], laser.mount_offset_m)
    minima = end_points(
        pose.x,
        pose.y,
        pose.yaw,
        np.array([m.distance for m in mins]),
        np.array([m.angle for m in mins]),
        laser.mount_offset_m,
    )
    mapper = getattr(getattr(behaviour, "pico", None), "mapper", None)
    nodes = mapper.nodes if mapper is not None else []
    return Snapshot(
        t=float(percept.t),
        x=pose.x,
        y=pose.y,
        yaw=pose.yaw,
        points=points,
        minima=minima,
        state=str(behaviour.state),
        drive=int(behaviour.drive),
        node=list(nodes[-1]) if nodes else None,
    )


def draw_static_maze(ax: Axes, maze: Maze, pad_m: float = 0.3) -> None:
    """Walls as one collection (one draw call however many walls), exits as dashed circles."""
    walls = [Rectangle((w.x0, w.y0), w.x1 - w.x0, w.y1 - w.y0) for w in maze.walls]
    ax.add_collection(PatchCollection(walls, facecolor="0.25", edgecolor="none"))
    for d in maze.exits:
        ax.add_patch(Circle((d.x, d.y), d.radius, fill=False, ls="--", color="tab:green"))
    xmin, ymin, xmax, ymax = maze.bounds
    ax.set_xlim(xmin - pad_m, xmax + pad_m)
    ax.set_ylim(ymin - pad_m, ymax + pad_m)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])


class TopDownView:
    """The moving part of the top-down picture on one axes; ``update`` moves the artists."""

    def __init__(self, ax: Axes, maze: Maze, radius_m: float, trail: bool = True) -> None:
        self.ax = ax
        self.radius_m = radius_m
        draw_static_maze(ax, maze)
        self.trail_xy: list[tuple[float, float]] = []
        self.trail = ax.plot([], [], color=PATH_COLOR, lw=1.0, alpha=0.6, animated=True)[0]
        self.trail.set_visible(trail)
        self.points = ax.plot([], [], ".", ms=1.5, color=POINT_COLOR, animated=True)[0]
        self.minima = ax.plot(
            [], [], "o", ms=6, mfc="none", mew=1.5, color=MIN_COLOR, animated=True
        )[0]
        self.body = Circle((0, 0), radius_m, fill=False, color=ROBOT_COLOR, lw=1.5, animated=True)
        ax.add_patch(self.body)
        self.heading = ax.plot([], [], color=ROBOT_COLOR, lw=1.5, animated=True)[0]
        self.label = ax.text(
            0.01,
            0.99,
            "",
            transform=ax.figure.transFigure,  # above the maze, however the aspect fits it
            va="top",
            ha="left",
            fontsize=7,
            family="monospace",
            bbox={"facecolor": "white", "alpha": 0.8, "edgecolor": "0.7"},
            animated=True,
        )

    @property
    def artists(self) -> list[Any]:
        return [self.trail, self.points, self.minima, self.body, self.heading, self.label]

    def update(self, snap: Snapshot) -> None:
        self.trail_xy.append((snap.x, snap.y))
        xy = np.asarray(self.trail_xy)
        self.trail.set_data(xy[:, 0], xy[:, 1])
        self.points.set_data(snap.points[:, 0], snap.points[:, 1])
        self.minima.set_data(snap.minima[:, 0], snap.minima[:, 1])
        self.body.center = (snap.x, snap.y)
        r = self.radius_m
        self.heading.set_data(
            [snap.x, snap.x + r * math.cos(snap.yaw)], [snap.y, snap.y + r * math.sin(snap.yaw)]
        )
        self.label.set_text(label_of(snap))

    def draw_artists(self) -> None:
        for artist in self.artists:
            self.ax.draw_artist(artist)


class Blitter:
    """Draw a figure's static content once; later frames restore it and draw the animated
    artists only (matplotlib's blitting, on the Agg canvas)."""

    def __init__(self, fig: Figure) -> None:
        self.fig = fig
        self._background: Any = None

    def frame(self, draw_animated: Any) -> np.ndarray:
        canvas = self.fig.canvas
        if self._background is None:
            canvas.draw()  # animated artists are left out of this draw
            self._background = canvas.copy_from_bbox(self.fig.bbox)  # type: ignore[attr-defined]
        else:
            canvas.restore_region(self._background)  # type: ignore[attr-defined]
        draw_animated()
        return figure_rgb(self.fig)


class RunGif:
    """``on_tick`` for :func:`pico_fsm.run.run_episode` that writes ``run.gif``.

    A frame every ``every_ticks`` ticks; ``close()`` writes the last frame and the trailer.
    ``render_s`` / ``frames`` give the rendering cost per frame.
    """

    def __init__(
        self,
        path: str | Path,
        maze: Maze,
        radius_m: float,
        every_ticks: int = 8,
        fps: float = 10.0,
        dpi: int = 50,
        size_in: float = 6.0,
    ) -> None:
        self.path = Path(path)
        self.every_ticks = max(1, int(every_ticks))
        self.fig = Figure(figsize=(size_in, size_in), dpi=dpi)
        FigureCanvasAgg(self.fig)
        ax = self.fig.add_axes((0.0, 0.0, 1.0, 0.9))  # the top tenth holds the label
        ax.set_frame_on(False)
        self.view = TopDownView(ax, maze, radius_m)
        self.blitter = Blitter(self.fig)
        self.gif = GifStream(self.path, fps)
        self.ticks = 0
        self.render_s = 0.0

    @classmethod
    def for_session(cls, path: str | Path, session: Any) -> RunGif:
        v = session.params.viz
        return cls(
            path,
            session.maze,
            session.world.config.robot.radius_m,
            v.gif_every_ticks,
            v.gif_fps,
            v.gif_dpi,
            v.gif_size_in,
        )

    @property
    def frames(self) -> int:
        return self.gif.frames

    def on_tick(self, session: Any, percept: Any, twist: Any) -> None:
        if self.ticks % self.every_ticks == 0:
            self.add(snapshot_of(session, percept))
        self.ticks += 1

    def add(self, snap: Snapshot) -> None:
        t0 = time.perf_counter()
        self.view.update(snap)
        self.gif.add(self.blitter.frame(self.view.draw_artists))
        self.render_s += time.perf_counter() - t0

    def close(self) -> Path:
        self.gif.close()
        return self.path

    @property
    def ms_per_frame(self) -> float:
        return 1000.0 * self.render_s / self.frames if self.frames else 0.0
