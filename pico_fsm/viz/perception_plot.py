"""The seed's smoothing/averaging pictures: ranges over beam index with the extrema marked.

Raw, smoothed and averaged ranges over index (the angle on the top axis); the ignored and masked
beams shaded; each minimum a circle with a vertical line (as in the seed's GIFs), each maximum a
triangle. ``save_perception_gif`` animates a sequence of results (a streamed GIF, no ffmpeg).
Drawn on bare ``Figure`` objects with the Agg canvas, so no GUI backend is touched.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from pico_fsm.perception.pipeline import PerceptionResult

MIN_COLOR = "tab:red"
MAX_COLOR = "tab:green"


def y_limit(results: Sequence[PerceptionResult], range_max: float) -> float:
    """A range axis that shows the walls: open space at ``range_max`` would flatten them."""
    tops = [1.0]
    for r in results:
        seen = r.averaged[r.valid & (r.averaged < 0.98 * range_max)]
        if seen.size:
            tops.append(float(np.percentile(seen, 98)))
    return min(range_max, 1.15 * max(tops))


def _masked_spans(valid: np.ndarray) -> list[tuple[int, int]]:
    """(first, last) index of each run of invalid beams."""
    edges = np.diff(np.concatenate(([0], (~valid).astype(np.int8), [0])))
    return list(zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1) - 1, strict=True))


class PerceptionAxes:
    """One axes with the perception lines; ``update`` redraws them for another result."""

    def __init__(self, ax: Axes, first: PerceptionResult, y_max_m: float) -> None:
        self.ax = ax
        n = first.raw.shape[0]
        idx = np.arange(n)
        (self.raw,) = ax.plot(idx, first.raw, ".", ms=1.5, color="0.6", label="raw")
        (self.smoothed,) = ax.plot(
            idx, first.smoothed, lw=1.0, color="tab:orange", label="smoothed"
        )
        (self.averaged,) = ax.plot(idx, first.averaged, lw=1.6, color="tab:blue", label="averaged")
        (self.minima,) = ax.plot(
            [], [], "o", ms=7, mfc="none", mew=1.5, color=MIN_COLOR, label="minima"
        )
        (self.maxima,) = ax.plot([], [], "^", ms=6, color=MAX_COLOR, label="maxima")
        self._lines: list = []
        self._shades: list = []
        ax.set_xlim(0, n - 1)
        ax.set_ylim(0.0, y_max_m)
        ax.set_xlabel("beam index")
        ax.set_ylabel("range [m]")
        ax.grid(alpha=0.3)
        a0, inc = float(first.angles[0]), float(first.angles[1] - first.angles[0])

        def to_deg(i: Any) -> Any:
            return np.degrees(a0 + inc * np.asarray(i))

        def to_index(d: Any) -> Any:
            return (np.radians(d) - a0) / inc

        top = ax.secondary_xaxis("top", functions=(to_deg, to_index))
        top.set_xlabel("angle [°] (0 ahead, + left)")
        ax.legend(loc="upper right", fontsize="small", ncols=5)
        self.update(first)

    def dynamic_artists(self) -> list[Any]:
        """What ``update`` changes, lowest first (to blit them over a drawn background)."""
        moving = [self.raw, self.smoothed, self.averaged, self.minima, self.maxima]
        moving += self._lines + self._shades + [self.ax._left_title]  # type: ignore[attr-defined]
        return sorted(moving, key=lambda a: a.get_zorder())

    def update(self, result: PerceptionResult, title: str | None = None) -> None:
        self.raw.set_ydata(result.raw)
        self.smoothed.set_ydata(result.smoothed)
        self.averaged.set_ydata(result.averaged)
        for artist in self._lines + self._shades:
            artist.remove()
        self._shades = [
            self.ax.axvspan(a - 0.5, b + 0.5, color="0.85", lw=0, zorder=0)
            for a, b in _masked_spans(result.valid)
        ]
        mins, maxs = result.extrema.minima, result.extrema.maxima
        self.minima.set_data([m.index for m in mins], [m.distance for m in mins])
        self.maxima.set_data([m.index for m in maxs], [m.distance for m in maxs])
        self._lines = [self.ax.axvline(m.index, color=MIN_COLOR, lw=0.8, alpha=0.7) for m in mins]
        text = ", ".join(f"{m.index} ({m.distance:.2f} m)" for m in mins) or "none"
        self.ax.set_title(
            (f"{title}\n" if title else "") + f"minima: {text}", fontsize="small", loc="left"
        )


def perception_figure(
    result: PerceptionResult, range_max: float, title: str | None = None
) -> Figure:
    fig = Figure(figsize=(11, 4.8), layout="constrained")
    FigureCanvasAgg(fig)
    view = PerceptionAxes(fig.subplots(), result, y_limit([result], range_max))
    view.update(result, title)
    return fig


def save_perception_png(
    path: str | Path, result: PerceptionResult, range_max: float, title: str | None = None
) -> Path:
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    perception_figure(result, range_max, title).savefig(out, dpi=110)
    return out


def save_perception_gif(
    path: str | Path,
    results: Sequence[PerceptionResult],
    range_max: float,
    titles: Sequence[str] | None = None,
    fps: float = 20.0,
    dpi: int = 80,
) -> Path:
    """Animate ``results`` (one frame each) into a GIF: the layout is drawn once and only the
    moving lines are blitted per frame (the run's ``perception.gif`` writer), so a frame does not
    pay a constrained-layout pass."""
    from pico_fsm.viz.run_perception import PerceptionGif  # it draws with this module's axes

    if not results:
        raise ValueError("no frames to animate")
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    gif = PerceptionGif(path, fps=fps, dpi=dpi, y_max_m=y_limit(results, range_max))
    for k, result in enumerate(results):
        gif.add(result, titles[k] if titles else None)
    return gif.close()
