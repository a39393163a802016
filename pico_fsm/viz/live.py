"""The live view of ``pico-fsm run --view``: the run from above and the state diagram, as it runs.

Left: maze, PICO, laser points, minima, path (:class:`~pico_fsm.viz.animation.TopDownView`).
Right: the machine drawn from its spec in a layered layout (no graphviz), the active state
highlighted. Keys: space pauses and resumes, ``.`` steps one tick (and pauses), ``r`` reloads the
YAML machines, crossing patterns and perception parameters without restarting the episode: the
world keeps running; the behaviour resumes in the same state when it still exists, else in the
initial state; a load error is shown in the window and the old machine keeps running.

The view is an ``on_tick`` callback of :func:`pico_fsm.run.run_episode`; while paused it pumps
the GUI's events instead of returning, so simulated time simply does not advance. All of its
logic runs on any figure (tests use the Agg canvas and call ``on_key`` directly).
"""

from __future__ import annotations

import os
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.patches import FancyArrowPatch, FancyBboxPatch

from pico_fsm.config import Override
from pico_fsm.errors import InputError, Location
from pico_fsm.fsm.layout import clip, diagram_layout
from pico_fsm.fsm.spec import MachineSpec, StatePath
from pico_fsm.paths import MACHINES_DIR
from pico_fsm.viz.animation import TopDownView, snapshot_of

ACTIVE_FILL = "#ffd54f"
ACTIVE_STROKE = "#e65100"
LEAF_FILL = "#e3f2fd"
FINAL_FILL = "#eeeeee"
HELP = "space: pause/resume   .: one tick   r: reload YAML"
GUI_BACKENDS = ("TkAgg", "QtAgg", "GTK4Agg", "GTK3Agg", "WXAgg", "MacOSX")
NO_DISPLAY = (
    "needs a display: no $DISPLAY/$WAYLAND_DISPLAY and no usable interactive matplotlib "
    "backend (run without --view, or with --gif for run.gif)"
)

class StateDiagramView:
    """The machine's states as boxes and its transitions as arrows; ``highlight`` recolours."""

    def __init__(self, ax: Axes, spec: MachineSpec) -> None:
        self.ax = ax
        self.spec = spec
        self.active: str | None = None
        ax.clear()
        ax.set_axis_off()
        ax.set_aspect("equal")
        self.boxes = diagram_layout(spec)
        self.patches: dict[StatePath, FancyBboxPatch] = {}
        self.base: dict[StatePath, tuple[Any, Any, float]] = {}
        for st in spec.iter_states():
            b = self.boxes[st.path]
            fill = "none" if st.children else (FINAL_FILL if st.final else LEAF_FILL)
            style = (fill, "0.3", 1.0)
            patch = FancyBboxPatch(
                (b.x, b.y), b.w, b.h, boxstyle="round,pad=0.02,rounding_size=0.15",
                facecolor=style[0], edgecolor=style[1], lw=style[2], zorder=1,
            )  # fmt: skip
            ax.add_patch(patch)
            self.patches[st.path] = patch
            self.base[st.path] = style
            if st.children:
                ax.text(b.x + 0.1, b.y + b.h - 0.1, st.name, va="top", fontsize=8, weight="bold")
            else:
                keys = " ".join(spec.key_labels(st.path))
                sub = f"final: {st.outcome}" if st.final else keys
                ax.text(*b.centre, f"{st.name}\n{sub}", ha="center", va="center", fontsize=7)
        for t in spec.transitions:
            if t.wildcard or not t.source or t.source not in self.boxes or t.dest not in self.boxes:
                continue
            a, b = self.boxes[t.source], self.boxes[t.dest]
            if t.source == t.dest:
                continue
            start, end = clip(a, b.centre), clip(b, a.centre)
            ax.add_patch(
                FancyArrowPatch(
                    start,
                    end,
                    arrowstyle="-|>",
                    mutation_scale=8,
                    lw=0.7,
                    color="0.45",
                    connectionstyle="arc3,rad=0.12",
                    zorder=2,
                )  # fmt: skip
            )
        wild = sorted({t.dest[-1] for t in spec.transitions if t.wildcard})
        xs = [b.x for b in self.boxes.values()] + [b.x + b.w for b in self.boxes.values()]
        ys = [b.y for b in self.boxes.values()] + [b.y + b.h for b in self.boxes.values()]
        ax.set_xlim(min(xs) - 0.3, max(xs) + 0.3)
        ax.set_ylim(min(ys) - 0.6, max(ys) + 0.3)
        if wild:
            ax.text(
                min(xs), min(ys) - 0.3, "from every state: → " + ", ".join(wild), fontsize=7,
                color="0.4", va="center",
            )  # fmt: skip
        ax.set_title(f"{spec.name} (active state highlighted)", fontsize=9)

    def highlight(self, state: str) -> None:
        """Highlight the active leaf (full nested name) and frame its ancestors."""
        if state == self.active:
            return
        self.active = state
        path = next((s.path for s in self.spec.iter_states() if s.full_name == state), None)
        for p, patch in self.patches.items():
            fill, edge, lw = self.base[p]
            if path is not None and path[: len(p)] == p:
                patch.set_edgecolor(ACTIVE_STROKE)
                patch.set_linewidth(2.0)
                patch.set_facecolor(ACTIVE_FILL if p == path else fill)
            else:
                patch.set_edgecolor(edge)
                patch.set_linewidth(lw)
                patch.set_facecolor(fill)


def highlighted(view: StateDiagramView) -> list[str]:
    """Full names of the states drawn with the active fill (for tests and checks)."""
    from matplotlib.colors import to_rgba

    fill = to_rgba(ACTIVE_FILL)
    names = {s.path: s.full_name for s in view.spec.iter_states()}
    return [names[p] for p, patch in view.patches.items() if patch.get_facecolor() == fill]


# -- reloading the behaviour in place ---------------------------------------------------------


def adopt(behaviour: Any, fresh: Any) -> str:
    """Swap ``fresh``'s machine into the running ``behaviour`` (see ``Behaviour.adopt``)."""
    return str(behaviour.adopt(fresh))


def reload_session(
    session: Any, machines_dir: Path = MACHINES_DIR, overrides: Sequence[Override] = ()
) -> str:
    """Load the YAML again (machines, crossings, perception) and swap it into the running
    session. Raises InputError and changes nothing when any file is bad."""
    from pico_fsm.behaviour.runtime import Behaviour, forget_loaded
    from pico_fsm.perception.params import load_perception_params
    from pico_fsm.perception.pipeline import Pipeline

    forget_loaded()  # read the files again, changed or not
    old = session.behaviour
    fresh = Behaviour.load(
        machines_dir=Path(machines_dir),
        overrides=list(overrides),
        rng=old.rng,
        laser_geometry=session.world.config.laser,
        mapper_factory=old.mapper_factory,
    )
    perception = load_perception_params(Path(machines_dir) / "perception.yaml", list(overrides))
    state = adopt(old, fresh)
    # The tick loop holds this pipeline object: refill it (the averaging buffer starts again).
    vars(session.pipeline).update(vars(Pipeline(perception)))
    return state


# -- the window --------------------------------------------------------------------------------


def display_available() -> bool:
    return sys.platform in ("darwin", "win32") or bool(
        os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")
    )


def open_window(figsize: tuple[float, float] = (13.0, 6.5)) -> Figure:
    """A figure in a GUI window, or InputError (one line, exit 2) when there is no display."""
    if not display_available():
        raise InputError(Location("--view"), NO_DISPLAY)
    import matplotlib
    import matplotlib.pyplot as plt

    for backend in GUI_BACKENDS:
        try:
            plt.switch_backend(backend)
            # 'r' is ours (reload), not matplotlib's "home" view.
            matplotlib.rcParams["keymap.home"] = [
                k for k in matplotlib.rcParams["keymap.home"] if k != "r"
            ]
            fig = plt.figure(figsize=figsize)
            plt.show(block=False)
            return fig
        except Exception:  # this toolkit is missing or cannot reach the display: try the next
            continue
    raise InputError(Location("--view"), NO_DISPLAY)


def close_window(fig: Figure) -> None:
    import matplotlib.pyplot as plt

    plt.close(fig)
    plt.switch_backend("Agg")  # the pictures written after the run need no GUI


class CameraPanel:
    """The camera's latest frame with the Vision node's detections, over the top-down view's
    corner (the run's camera on: ``--set robot.camera.enabled=true``)."""

    def __init__(self, fig: Figure) -> None:
        self.ax = fig.add_axes((0.005, 0.66, 0.2, 0.3))
        self.ax.set_axis_off()
        self.image: Any = None
        self.frames = 0

    def update(self, signs: Any) -> None:
        if signs is None or signs.frame is None:
            return
        from pico_fsm.viz.vision_frames import annotate, as_array

        picture = as_array(annotate(signs.frame, signs, scale=1))
        if self.image is None:
            self.image = self.ax.imshow(picture)
        else:
            self.image.set_data(picture)
        self.frames += 1


class LiveView:
    """``on_tick`` for :func:`pico_fsm.run.run_episode` that shows the run and takes keys."""

    def __init__(
        self,
        session: Any,
        fig: Figure,
        reload: Callable[[], str] | None = None,
        every_ticks: int | None = None,
        pump: Callable[[], None] | None = None,
    ) -> None:
        self.session = session
        self.fig = fig
        self.reload_fn = reload
        viz = getattr(getattr(session, "params", None), "viz", None)
        self.every_ticks = every_ticks or (viz.view_every_ticks if viz is not None else 4)
        self.pump = pump or self._gui_pump
        self.paused = False
        self.steps = 0  # ticks allowed to run while paused
        self.closed = False
        self.ticks = 0
        self.message = ""
        self.reloads = 0
        left, right = fig.subplots(1, 2, width_ratios=[1, 1.15])
        self.top = TopDownView(left, session.maze, session.world.config.robot.radius_m)
        for artist in self.top.artists:
            artist.set_animated(False)  # a window redraws everything; no blitting here
        self.diagram_ax = right
        self.diagram = StateDiagramView(right, session.behaviour.spec)
        self.camera = CameraPanel(fig) if getattr(session, "camera", None) is not None else None
        if self.camera is not None:
            session.every_frame = True  # the panel shows every frame
        self.status = fig.text(0.01, 0.01, HELP, fontsize=8, family="monospace", va="bottom")
        fig.canvas.mpl_connect("key_press_event", lambda e: self.on_key(e.key))
        fig.canvas.mpl_connect("close_event", lambda e: self._closed())

    def _closed(self) -> None:
        self.closed = True  # the run goes on to its end without a window

    def on_key(self, key: str | None) -> None:
        if key == " ":
            self.paused = not self.paused
            self.steps = 0
        elif key == ".":
            self.paused = True
            self.steps += 1
        elif key == "r":
            self.reload()
        self._show_status()
        self.redraw()

    def reload(self) -> bool:
        """Reload the YAML into the running session; on a load error keep the old machine."""
        if self.reload_fn is None:
            self.message = "reload: not available here"
            return False
        try:
            state = self.reload_fn()
        except InputError as exc:
            self.message = f"reload failed, the old machine keeps running: {exc}"
            return False
        self.reloads += 1
        self.diagram = StateDiagramView(self.diagram_ax, self.session.behaviour.spec)
        self.diagram.highlight(self.session.behaviour.state)
        self.message = f"reloaded #{self.reloads}: resumed in {state}"
        return True

    def on_tick(self, session: Any, percept: Any, twist: Any) -> None:
        self.ticks += 1
        if self.closed:
            return
        stepping = self.paused
        if stepping or self.ticks % self.every_ticks == 0:
            self.top.update(snapshot_of(session, percept))
            if self.camera is not None:
                self.camera.update(getattr(session, "last_signs", None))
            self.diagram.highlight(session.behaviour.state)
            self._show_status()
            self.redraw()
        self.pump()
        while self.paused and self.steps == 0 and not self.closed:
            self.pump()  # GUI events only: simulated time stands still
        if self.paused and self.steps > 0:
            self.steps -= 1

    def _show_status(self) -> None:
        mode = "PAUSED" if self.paused else "running"
        self.status.set_text(f"{mode}   {HELP}" + (f"\n{self.message}" if self.message else ""))
        self.status.set_color("tab:red" if self.message.startswith("reload failed") else "black")

    def redraw(self) -> None:
        if not self.closed:
            self.fig.canvas.draw_idle()

    def _gui_pump(self) -> None:
        canvas = self.fig.canvas
        if self.paused and self.steps == 0:
            canvas.start_event_loop(0.05)  # wait for a key without spinning the CPU
        else:
            canvas.flush_events()

    def close(self) -> None:
        if not self.closed:
            self.closed = True
            close_window(self.fig)
