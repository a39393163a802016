"""The seed's "laser data visualised": one scan in map coordinates and over beam index.

Left: the maze walls, PICO (disc and heading) and the laser points transformed from polar to
cartesian map coordinates. Right: range over index, the ignored first/last beams shaded.
Drawn on a bare ``Figure`` with the Agg canvas, so no GUI backend is touched.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.patches import Circle
from matplotlib.patches import Rectangle as RectPatch

from pico_fsm.messages import LaserScan, Pose
from pico_fsm.sim.maze import Maze


def scan_points(scan: LaserScan, pose: Pose, mount_offset_m: float = 0.0) -> np.ndarray:
    """The scan's end points in map coordinates, shape (n, 2)."""
    ox = pose.x + mount_offset_m * np.cos(pose.yaw)
    oy = pose.y + mount_offset_m * np.sin(pose.yaw)
    theta = pose.yaw + scan.angles
    return np.column_stack([ox + scan.ranges * np.cos(theta), oy + scan.ranges * np.sin(theta)])


def draw_maze(ax: Axes, maze: Maze) -> None:
    for r in maze.walls:
        ax.add_patch(RectPatch((r.x0, r.y0), r.x1 - r.x0, r.y1 - r.y0, color="0.25", lw=0))
    for d in maze.exits:
        ax.add_patch(Circle((d.x, d.y), d.radius, fill=False, ls="--", color="tab:green"))


def draw_robot(ax: Axes, pose: Pose, radius_m: float) -> None:
    ax.add_patch(Circle((pose.x, pose.y), radius_m, fill=False, color="tab:blue", lw=1.5))
    ax.plot(
        [pose.x, pose.x + radius_m * np.cos(pose.yaw)],
        [pose.y, pose.y + radius_m * np.sin(pose.yaw)],
        color="tab:blue",
        lw=1.5,
    )


def scan_figure(
    maze: Maze,
    pose: Pose,
    scan: LaserScan,
    radius_m: float,
    ignored_beams: int = 0,
    mount_offset_m: float = 0.0,
) -> Figure:
    fig = Figure(figsize=(12, 5.5), layout="constrained")
    FigureCanvasAgg(fig)
    left, right = fig.subplots(1, 2, width_ratios=[1.1, 1])
    draw_maze(left, maze)
    pts = scan_points(scan, pose, mount_offset_m)
    hit = scan.ranges < scan.range_max
    left.scatter(pts[hit, 0], pts[hit, 1], s=2, color="tab:red", label="laser points")
    draw_robot(left, pose, radius_m)
    xmin, ymin, xmax, ymax = maze.bounds
    left.set_xlim(xmin - 0.3, xmax + 0.3)
    left.set_ylim(ymin - 0.3, ymax + 0.3)
    left.set_aspect("equal")
    left.set_xlabel("x [m]")
    left.set_ylabel("y [m]")
    left.set_title(f"{maze.name}: pose ({pose.x:.2f}, {pose.y:.2f}, {np.degrees(pose.yaw):.0f}°)")
    left.legend(loc="upper right", fontsize="small")

    idx = np.arange(scan.size)
    right.plot(idx, scan.ranges, lw=0.8, color="tab:red")
    if ignored_beams > 0:
        k = min(ignored_beams, scan.size // 2)
        right.axvspan(-0.5, k - 0.5, color="0.85", label=f"ignored ({k} each end)")
        right.axvspan(scan.size - k - 0.5, scan.size - 0.5, color="0.85")
    for angle, name in ((-np.pi / 2, "right"), (0.0, "ahead"), (np.pi / 2, "left")):
        if scan.angle_min <= angle <= scan.angle_of(scan.size - 1):
            i = scan.index_of(angle)
            right.axvline(i, color="0.6", lw=0.6, ls=":")
            right.annotate(
                f"{name} ({i})",
                (i, 0.02),
                xycoords=("data", "axes fraction"),
                ha="center",
                fontsize="small",
                color="0.4",
            )
    right.set_xlim(-0.5, scan.size - 0.5)
    # Beams that see nothing read range_max (30 m); scale to the walls, not to them.
    top = float(scan.ranges[hit].max()) if hit.any() else scan.range_max
    right.set_ylim(0.0, min(max(top, scan.range_min) * 1.15, scan.range_max * 1.02))
    right.set_xlabel("beam index")
    right.set_ylabel("range [m]")
    open_beams = int((~hit).sum())
    title = f"{scan.size} beams, t = {scan.stamp:.3f} s"
    right.set_title(title + (f", {open_beams} see nothing" if open_beams else ""))
    if ignored_beams > 0:
        right.legend(loc="upper right", fontsize="small")
    return fig


def save_scan_plot(path: str | Path, *args: Any, **kwargs: Any) -> Path:
    """Draw ``scan_figure(*args, **kwargs)`` to ``path`` (parent folders are created)."""
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    scan_figure(*args, **kwargs).savefig(out, dpi=110)
    return out
