"""The live view, headless: its keys (pause, step, reload) driven by calling its key handler on an
Agg figure, the state diagram's highlight, reloading YAML mid-run, and the no-display message."""

from __future__ import annotations

import shutil

import matplotlib

matplotlib.use("Agg")

import pytest  # noqa: E402
from matplotlib.backends.backend_agg import FigureCanvasAgg  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from pico_fsm.behaviour.runtime import Behaviour  # noqa: E402
from pico_fsm.cli import main  # noqa: E402
from pico_fsm.errors import InputError  # noqa: E402
from pico_fsm.fsm.layout import diagram_layout  # noqa: E402
from pico_fsm.paths import MACHINES_DIR, MAZES_DIR  # noqa: E402
from pico_fsm.run import Session, run_episode  # noqa: E402
from pico_fsm.sim.maze import load_maze  # noqa: E402
from pico_fsm.viz.live import (  # noqa: E402
    LiveView,
    adopt,
    highlighted,
    reload_session,
)

CORRIDOR = MAZES_DIR / "corridor_left.yaml"


def _session() -> Session:
    return Session.build(load_maze(CORRIDOR), seed=0)


def _figure() -> Figure:
    fig = Figure(figsize=(10, 5))
    FigureCanvasAgg(fig)
    return fig


class Keys:
    """A pump that plays keys into the view, one per GUI event pump, and counts the pumps."""

    def __init__(self, keys: str = "") -> None:
        self.keys = list(keys)
        self.view: LiveView | None = None
        self.calls = 0

    def __call__(self) -> None:
        self.calls += 1
        if self.keys and self.view is not None:
            self.view.on_key(self.keys.pop(0))
        elif self.calls > 1000:
            raise AssertionError("the view waits for a key that never comes")


def _view(session: Session, keys: str = "", **kw) -> tuple[LiveView, Keys]:
    pump = Keys(keys)
    view = LiveView(session, _figure(), pump=pump, every_ticks=1, **kw)
    pump.view = view
    return view, pump


def test_running_view_highlights_the_active_state_as_it_changes() -> None:
    session = _session()
    pump = Keys()
    view = LiveView(session, _figure(), pump=pump, every_ticks=40)
    shown: list[tuple[str, list[str]]] = []

    def tick(s, percept, twist) -> None:
        view.on_tick(s, percept, twist)
        if view.ticks % 40 == 0:  # a redraw tick
            shown.append((s.behaviour.state, highlighted(view.diagram)))

    episode = run_episode(session, max_time_s=18.0, on_tick=tick)
    assert episode.error is None
    assert all(h == [state] for state, h in shown)
    assert len({state for state, _ in shown}) >= 3, "Normal, EnterCrossing, then the crossing"
    assert view.top.body.center == pytest.approx(
        (session.world.pose.x, session.world.pose.y), abs=0.05
    )


def test_space_pauses_until_pressed_again_without_advancing_time() -> None:
    session = _session()
    view, pump = _view(session, keys="xx ")  # two unrelated keys, then space resumes
    view.on_key(" ")
    assert view.paused
    run_episode(session, max_time_s=0.05, on_tick=view.on_tick)
    assert not view.paused
    assert pump.calls >= 3, "the first paused tick waited for the space key"
    assert "running" in view.status.get_text()


def test_dot_steps_one_tick_and_stays_paused() -> None:
    session = _session()
    view, pump = _view(session)
    view.on_key(".")  # pause and allow one tick
    assert view.paused and view.steps == 1
    tick = []
    pump.keys = list("..")  # each wait gets one more step: three ticks in all, then stuck
    percept = None

    def record(s, p, t) -> None:
        nonlocal percept
        percept = p
        tick.append(s.world.time)
        if len(tick) == 3:
            pump.keys = [" "]  # resume so the episode can finish
        view.on_tick(s, p, t)

    run_episode(session, max_time_s=0.2, on_tick=record)
    assert view.steps == 0 and pump.keys == []
    assert len(tick) > 3 and "PAUSED" not in view.status.get_text()
    assert percept is not None


def test_r_reloads_the_yaml_keeping_world_mapper_and_state() -> None:
    session = _session()
    run_episode(session, max_time_s=1.0)
    behaviour = session.behaviour
    mapper, state, t = behaviour.pico.mapper, behaviour.state, session.world.time
    view, _ = _view(session, reload=lambda: reload_session(session))
    old_spec = behaviour.spec
    view.on_key("r")
    assert view.message == f"reloaded #1: resumed in {state}"
    assert session.behaviour is behaviour and behaviour.state == state
    assert behaviour.spec is not old_spec and behaviour.pico.mapper is mapper
    assert session.world.time == t
    assert highlighted(view.diagram) == [state]
    # The reloaded machine drives on: the tick loop still holds the same objects.
    episode = run_episode(session, max_time_s=6.0)
    assert episode.error is None and session.world.time > t


def test_a_bad_yaml_on_reload_is_shown_and_the_old_machine_keeps_running(tmp_path) -> None:
    machines = tmp_path / "machines"
    shutil.copytree(MACHINES_DIR, machines)
    ds = machines / "drive_safe.yaml"
    ds.write_text(ds.read_text().replace("wall_too_close", "wall_too_clsoe"))
    session = _session()
    old_spec = session.behaviour.spec
    view, _ = _view(session, reload=lambda: reload_session(session, machines_dir=machines))
    view.on_key("r")
    assert view.message.startswith("reload failed, the old machine keeps running: ")
    assert "drive_safe.yaml:" in view.message and "wall_too_close" in view.message
    assert view.status.get_color() == "tab:red"
    assert session.behaviour.spec is old_spec
    assert run_episode(session, max_time_s=1.0).error is None


def test_reload_resumes_in_the_initial_state_when_the_state_is_gone(tmp_path) -> None:
    machines = tmp_path / "machines"
    shutil.copytree(MACHINES_DIR, machines)
    ds = machines / "drive_safe.yaml"
    ds.write_text(ds.read_text().replace("Safety", "Careful"))
    session = _session()
    behaviour = session.behaviour
    behaviour.built.machine.set_state("DriveSafe_Safety", model=behaviour.pico)
    fresh = Behaviour.load(machines_dir=machines, laser_geometry=session.world.config.laser)
    assert adopt(behaviour, fresh) == "DriveSafe_Normal"
    assert "DriveSafe_Careful" in {s.full_name for s in behaviour.spec.iter_states()}
    assert behaviour.states_visited[-1] == "DriveSafe_Normal"


def test_diagram_layout_nests_substates_inside_drive_safe() -> None:
    spec = _session().behaviour.spec
    boxes = diagram_layout(spec)
    assert set(boxes) == {s.path for s in spec.iter_states()}
    outer = boxes[("DriveSafe",)]
    for name in ("Normal", "EnterCrossing", "ExitCrossing", "Safety"):
        b = boxes[("DriveSafe", name)]
        assert outer.x < b.x and b.x + b.w < outer.x + outer.w
        assert outer.y < b.y and b.y + b.h < outer.y + outer.h
    tops = [boxes[(s.name,)] for s in spec.states]
    for i, a in enumerate(tops):  # top-level boxes do not overlap
        for b in tops[i + 1 :]:
            assert a.x + a.w <= b.x or b.x + b.w <= a.x or a.y + a.h <= b.y or b.y + b.h <= a.y


def test_view_without_a_display_is_one_line_and_exit_2(tmp_path, capsys, monkeypatch) -> None:
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    monkeypatch.setattr("sys.platform", "linux")
    code = main(["run", str(CORRIDOR), "--view", "--max-time", "1", "--out", str(tmp_path)])
    err = capsys.readouterr().err
    assert code == 2
    assert err.count("\n") == 1 and "--view" in err and "needs a display" in err
    assert not (tmp_path / "summary.json").exists(), "no episode ran"


def test_open_window_raises_input_error_when_no_backend_can_open(monkeypatch) -> None:
    import pico_fsm.viz.live as live

    monkeypatch.setenv("DISPLAY", ":99")
    monkeypatch.setattr(live, "GUI_BACKENDS", ("NoSuchBackend",))
    with pytest.raises(InputError, match="needs a display"):
        live.open_window()
