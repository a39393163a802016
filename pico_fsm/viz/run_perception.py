"""``perception.gif``: the seed's raw / smoothed / averaged ranges with the minima, over a run.

The drawing is :class:`pico_fsm.viz.perception_plot.PerceptionAxes` (the ``perceive`` command's);
here it is fed the pipeline's result every few ticks of an episode (``session.last_perception``)
and each frame is streamed into the GIF, so a long run holds no frames in memory. The range axis
is fixed (``viz.perception_gif_y_max_m``): a streamed GIF cannot rescale earlier frames.
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from pico_fsm.viz.animation import Blitter
from pico_fsm.viz.gif_stream import GifStream
from pico_fsm.viz.perception_plot import PerceptionAxes


def view_title(view: PerceptionAxes) -> Any:
    """The left title ``PerceptionAxes.update`` writes (matplotlib keeps it private)."""
    return view.ax._left_title  # type: ignore[attr-defined]


class PerceptionGif:
    """``on_tick`` for :func:`pico_fsm.run.run_episode` that writes ``perception.gif``."""

    def __init__(
        self,
        path: str | Path,
        every_ticks: int = 20,
        fps: float = 10.0,
        dpi: int = 60,
        y_max_m: float = 4.0,
    ) -> None:
        self.path = Path(path)
        self.every_ticks = max(1, int(every_ticks))
        self.dpi = dpi
        self.y_max_m = y_max_m
        self.gif = GifStream(self.path, fps)
        self.fig: Figure | None = None
        self.view: PerceptionAxes | None = None
        self.ticks = 0
        self.render_s = 0.0
        self._title_y = 1.0

    @classmethod
    def for_session(cls, path: str | Path, session: Any) -> PerceptionGif:
        v = session.params.viz
        return cls(
            path,
            v.perception_gif_every_ticks,
            v.perception_gif_fps,
            v.perception_gif_dpi,
            v.perception_gif_y_max_m,
        )

    @property
    def frames(self) -> int:
        return self.gif.frames

    def on_tick(self, session: Any, percept: Any, twist: Any) -> None:
        result = getattr(session, "last_perception", None)
        if self.ticks % self.every_ticks == 0 and result is not None:
            behaviour = session.behaviour
            self.add(
                result, f"t = {percept.t:6.2f} s   {behaviour.state}   drive {behaviour.drive}"
            )
        self.ticks += 1

    def add(self, result: Any, title: str | None = None) -> None:
        t0 = time.perf_counter()
        if self.view is None:
            # A fixed size: the first frame's tight layout would differ from later ones.
            self.fig = Figure(figsize=(10, 4.5), dpi=self.dpi, layout="constrained")
            FigureCanvasAgg(self.fig)
            self.view = PerceptionAxes(self.fig.subplots(), result, self.y_max_m)
            self.view.update(result, title)
            self.fig.canvas.draw()
            self.fig.set_layout_engine("none")  # freeze the layout: the axes must not jitter
            self.blitter = Blitter(self.fig)
            # set_title puts the title back at y=1 and only a full draw lifts it above the top
            # axis; blitted frames reuse the lifted position.
            self._title_y = view_title(self.view).get_position()[1]
        view = self.view
        view.update(result, title)
        view_title(view).set_y(self._title_y)
        moving = view.dynamic_artists()
        legend = view.ax.get_legend()
        for artist in moving:
            artist.set_animated(True)  # the background is drawn without them
        if legend is not None:
            legend.set_animated(True)  # it stays on top of the moving lines
            moving.append(legend)

        def draw() -> None:
            for artist in moving:
                view.ax.draw_artist(artist)

        self.gif.add(self.blitter.frame(draw))
        self.render_s += time.perf_counter() - t0

    def close(self) -> Path:
        self.gif.close()
        return self.path

    @property
    def ms_per_frame(self) -> float:
        return 1000.0 * self.render_s / self.frames if self.frames else 0.0
