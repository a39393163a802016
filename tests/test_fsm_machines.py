"""The bundled machines (decision_making.yaml ⊃ drive_safe.yaml) on hand-made percepts.

Each percept is placed by hand: the minima as (angle°, distance) and the averaged ranges as
constant sectors, just enough for the behaviour library's conditions and the crossing patterns
of machines/crossings.yaml. No simulator, no perception pipeline.
"""

from __future__ import annotations

import math
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from pico_fsm.behaviour.check import check_behaviour as check_machines
from pico_fsm.behaviour.runtime import Behaviour
from pico_fsm.config import parse_override
from pico_fsm.errors import InputError
from pico_fsm.messages import Extrema, Extremum, Percept, Pose
from pico_fsm.paths import MACHINES_DIR, ROOT

ANGLES = np.radians(-135.0 + 0.25 * np.arange(1081))
FAR = 5.0  # m: a sector that looks into an opening
WALL = 0.5  # m: a sector that sees a wall half a corridor width away
DT = 0.025  # s: one scan at 40 Hz
# The transition id of Drive Safe's ToSafety ("file:line"), as the runtime counts it.
TO_SAFETY = "drive_safe.yaml:" + str(
    next(
        i
        for i, line in enumerate((MACHINES_DIR / "drive_safe.yaml").read_text().splitlines(), 1)
        if line.strip() == "- name: ToSafety"
    )
)


class Scenes:
    """Percepts at increasing simulated time, with odometry creeping forward (no 'stuck')."""

    def __init__(self) -> None:
        self.t = 0.0
        self.x = 0.0

    def percept(
        self,
        minima: list[tuple[float, float]],
        sectors: list[tuple[float, float, float]],
        yaw_deg: float = 0.0,
        dt: float = DT,
    ) -> Percept:
        ranges = np.full(ANGLES.shape, FAR)
        deg = np.degrees(ANGLES)
        for lo, hi, r in sectors:
            ranges[(deg >= lo) & (deg <= hi)] = r
        mins = tuple(
            Extremum(round((a + 135.0) / 0.25), math.radians(a), d) for a, d in sorted(minima)
        )
        self.t += dt
        self.x += 0.005
        return Percept(
            self.t, Extrema(mins, ()), ranges, ANGLES, Pose(self.x, 0.0, math.radians(yaw_deg))
        )

    # Corridor: walls left and right at 0.5 m, open ahead.
    def corridor(self, left: float = WALL, right: float = WALL, yaw_deg: float = 0.0) -> Percept:
        return self.percept(
            [(90.0, left), (-90.0, right)], [(-135, -30, right), (30, 135, left)], yaw_deg
        )

    # A T-crossing ahead: its far wall at `ahead` m, both side arms open, the corners behind.
    def t_ahead(self, ahead: float) -> Percept:
        return self.percept(
            [(0.0, ahead), (135.0, 0.7), (-135.0, 0.7)],
            [(-45, 45, ahead), (-135, -125, 0.7), (125, 135, 0.7)],
        )

    # The T after turning right: the old far wall on the left, the near-right corner at -45°.
    def t_turned_right(self, yaw_deg: float) -> Percept:
        return self.percept(
            [(90.0, 0.5), (-45.0, 0.7)], [(30, 135, 0.5), (-135, -60, 0.5)], yaw_deg
        )

    # A dead end: walls left, right and ahead at `ahead` m.
    def dead_end(self, ahead: float) -> Percept:
        return self.percept(
            [(90.0, WALL), (-90.0, WALL), (0.0, ahead)],
            [(-135, -30, WALL), (30, 135, WALL), (-30, 30, ahead)],
        )

    # Open space: nothing near anywhere in front or beside.
    def open_space(self) -> Percept:  # out of the maze: the Hokuyo's 30 m everywhere
        return self.percept([], [(-135, 135, 30.0)])


def run(b: Behaviour, percepts: list[Percept]) -> list[str]:
    for p in percepts:
        b.step(p)
    return b.states_visited


@pytest.fixture()
def behaviour() -> Behaviour:
    return Behaviour.load(rng=np.random.default_rng(1))


def test_bundled_machines_are_valid_and_drive_safe_is_included() -> None:
    assert check_machines([MACHINES_DIR]) == []
    b = Behaviour.load()
    assert b.state == "DriveSafe_Normal" and b.drive == 1 and b.finished is None
    names = {s.full_name for s in b.spec.iter_states()}
    assert {
        "DriveSafe_Normal",
        "DriveSafe_EnterCrossing",
        "DriveSafe_ExitCrossing",
        "DriveSafe_Safety",
        "AtCrossing",
        "Turning",
        "TurnBack",
        "Exit",
        "Stuck",
        "TimedOut",
    } <= names
    assert b.spec.value_of(("DriveSafe", "ExitCrossing"), "drive") == 2
    assert f"{TO_SAFETY} Normal→Safety" in b.declared_transitions()
    assert set(b.transition_counts) == set(b.declared_transitions())


def fired(counts: dict[str, int], file: str, edge: str) -> int:
    """The count of a transition by file and edge (its id also holds the YAML line)."""
    keys = [k for k in counts if k.startswith(f"{file}:") and k.endswith(f" {edge}")]
    assert len(keys) == 1, (file, edge, sorted(counts))
    return counts[keys[0]]


def test_corridor_t_crossing_turn_right_exit_corridor(behaviour: Behaviour) -> None:
    s = Scenes()
    b = behaviour
    run(b, [s.corridor(), s.corridor(0.45, 0.55)])
    assert b.state == "DriveSafe_Normal" and b.drive == 1
    b.step(s.t_ahead(0.9))
    assert b.state == "DriveSafe_EnterCrossing" and b.drive == 1
    assert b.pico.memory.corridor_width_m == pytest.approx(0.99, abs=0.01)
    assert b.pico.situation.crossing == "t_crossing" and not b.pico.situation.at_centre
    b.step(s.t_ahead(0.7))
    assert b.state == "DriveSafe_EnterCrossing"
    b.step(s.t_ahead(0.5))
    assert b.state == "AtCrossing" and b.drive == 0
    assert b.crossings_log == [{"t": pytest.approx(s.t), "type": "t_crossing", "choice": "right"}]
    b.step(s.t_ahead(0.5))
    assert b.state == "Turning" and b.pico.command.angular_z < 0.0  # turning right, on the spot
    assert b.pico.command.linear_x == 0.0
    run(b, [s.t_turned_right(-30.0), s.t_turned_right(-50.0)])  # < 60 % of the turn
    assert b.state == "Turning"
    b.step(s.t_turned_right(-88.0))
    assert b.state == "DriveSafe_ExitCrossing" and b.drive == 2
    b.step(s.t_turned_right(-89.0))
    assert b.state == "DriveSafe_ExitCrossing"
    b.step(s.corridor(yaw_deg=-90.0))
    assert b.states_visited == [
        "DriveSafe_Normal",
        "DriveSafe_EnterCrossing",
        "AtCrossing",
        "Turning",
        "DriveSafe_ExitCrossing",
        "DriveSafe_Normal",
    ]
    assert b.pico.mapper is not None and len(b.crossings_log) == 1
    counts = b.transition_counts
    assert fired(counts, "decision_making.yaml", "DriveSafe_EnterCrossing→AtCrossing") == 1
    assert fired(counts, "decision_making.yaml", "Turning→DriveSafe_ExitCrossing") == 1
    assert fired(counts, "drive_safe.yaml", "ExitCrossing→Normal") == 1


@pytest.mark.parametrize("state", ["Normal", "EnterCrossing", "ExitCrossing"])
def test_wall_too_close_from_each_drive_safe_state_goes_to_safety_and_back(
    behaviour: Behaviour, state: str
) -> None:
    s, b = Scenes(), behaviour
    b.step(s.corridor())
    if state != "Normal":
        b.step(s.t_ahead(0.9))
    if state == "ExitCrossing":
        run(b, [s.t_ahead(0.5), s.t_ahead(0.5), s.t_turned_right(-88.0)])
    assert b.state == f"DriveSafe_{state}"
    b.step(s.corridor(left=0.2, right=0.8))
    assert b.state == "DriveSafe_Safety"
    assert b.pico.command.angular_z < 0.0  # turns its nose away from the wall on the left
    b.step(s.corridor(left=0.32, right=0.68))
    assert b.state == "DriveSafe_Safety"  # hysteresis: not yet beyond the release distance
    close = (
        s.t_turned_right(-88.0)
        if state == "ExitCrossing"
        else (s.t_ahead(0.9) if state == "EnterCrossing" else s.corridor(0.38, 0.62))
    )
    b.step(close)
    assert b.state == f"DriveSafe_{state}"  # back to the state Safety interrupted
    assert b.states_visited[-2:] == ["DriveSafe_Safety", f"DriveSafe_{state}"]
    assert b.transition_counts[f"{TO_SAFETY} {state}→Safety"] == 1


def test_dead_end_turns_back(behaviour: Behaviour) -> None:
    s, b = Scenes(), behaviour
    run(b, [s.corridor(), s.dead_end(0.9)])
    assert b.state == "DriveSafe_Normal"  # the end wall seen, not yet at the centre
    b.step(s.dead_end(0.5))
    assert b.state == "TurnBack" and b.drive == 0
    assert b.pico.memory.turn_choice == "back"
    assert b.crossings_log[-1]["type"] == "dead_end" and b.crossings_log[-1]["choice"] == "back"
    b.step(s.dead_end(0.5))
    assert b.pico.command.angular_z > 0.0  # "back" turns counter-clockwise
    run(b, [s.corridor(yaw_deg=90.0), s.corridor(yaw_deg=100.0)])  # < 60 % of 180°
    assert b.state == "TurnBack"
    b.step(s.corridor(yaw_deg=178.0))
    assert b.state == "DriveSafe_ExitCrossing"
    b.step(s.corridor(yaw_deg=179.0))
    assert b.states_visited == [
        "DriveSafe_Normal",
        "TurnBack",
        "DriveSafe_ExitCrossing",
        "DriveSafe_Normal",
    ]


def test_open_space_is_the_exit_until_walls_come_into_view_again(behaviour: Behaviour) -> None:
    s, b = Scenes(), behaviour
    run(b, [s.corridor(), s.open_space()])
    assert b.state == "Exit" and b.drive == 1
    # By PICO's own belief it drives on straight out of the mouth (the simulator says when it
    # is out: the exit disc beyond the gap) ...
    twist = b.step(s.open_space())
    assert twist.linear_x > 0.0 and twist.angular_z == 0.0
    assert b.state == "Exit" and b.finished is None
    # ... but walls ahead again: it was a room or a wide crossing: explore on.
    b.step(s.corridor())
    assert b.state.startswith("DriveSafe")


def test_no_progress_is_stuck_and_the_time_limit_times_out(behaviour: Behaviour) -> None:
    s, b = Scenes(), behaviour
    b.step(s.corridor())
    for _ in range(7):  # the same odometry for > window_s (5 s)
        s.x -= 0.005
        b.step(
            s.percept([(90.0, WALL), (-90.0, WALL)], [(-135, -30, WALL), (30, 135, WALL)], dt=1.0)
        )
    assert b.state == "BackOff" and b.pico.command.linear_x < 0.0  # decide again, first
    assert b.pico.memory.counts["back_offs"] == 1
    b.reset()
    s = Scenes()
    b.pico.memory.time_limit_s = 30.0  # the run's limit, as run_episode sets it
    b.step(s.corridor())
    s.t = 30.0
    b.step(s.corridor())
    assert b.finished == "timeout" and b.state == "TimedOut"


def test_no_progress_backs_off_a_bounded_number_of_times_then_is_stuck() -> None:
    key = "decision_making.transitions.GiveUp.unless.retries_left.params.max_count"
    b = Behaviour.load(overrides=[parse_override(f"{key}=1")])
    s = Scenes()
    b.step(s.corridor())
    seen = []
    for _ in range(30):  # the same odometry, 1 s a tick: never any progress
        s.x -= 0.005
        b.step(
            s.percept([(90.0, WALL), (-90.0, WALL)], [(-135, -30, WALL), (30, 135, WALL)], dt=1.0)
        )
        seen.append(b.state)
    assert b.states_visited.count("BackOff") == 2 and "BackOff" in seen
    assert b.finished == "stuck" and b.state == "Stuck"
    assert b.pico.memory.counts["back_offs"] == 2


def test_retune_with_set_moves_the_transition_to_another_observation() -> None:
    key = "drive_safe.transitions.ToSafety.conditions.wall_too_close.params.safety_distance_m"
    default, tuned = Behaviour.load(), Behaviour.load(overrides=[parse_override(f"{key}=0.36")])
    s = Scenes()
    near = s.corridor(left=0.32, right=0.7)
    default.step(near)
    tuned.step(near)
    assert default.state == "DriveSafe_Normal"
    assert tuned.state == "DriveSafe_Safety"
    beta = Behaviour.load(overrides=[parse_override("drive_safe.states.Normal.params.beta=3")])
    assert beta.spec.state(("DriveSafe", "Normal")).controller.params["beta"] == 3.0  # type: ignore[union-attr]
    with pytest.raises(InputError, match="expected a number"):
        Behaviour.load(overrides=[parse_override(f"{key}=near")])


def test_docs_machines_md_is_up_to_date() -> None:
    proc = subprocess.run(
        [sys.executable, str(ROOT / "tools" / "gen_diagrams.py"), "--check"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.returncode == 0, proc.stderr + " — run `make diagrams`"


def test_check_reports_a_crossing_region_outside_the_field_of_view(tmp_path: Path) -> None:
    for f in MACHINES_DIR.glob("*.yaml"):
        shutil.copy(f, tmp_path / f.name)
    text = (tmp_path / "crossings.yaml").read_text(encoding="utf-8")
    (tmp_path / "crossings.yaml").write_text(
        text.replace("- free: [-12, 12]", "- free: [-170, 12]", 1), encoding="utf-8"
    )
    errs = [str(e) for e in check_machines([tmp_path])]
    assert len(errs) == 1 and errs[0].startswith(f"{tmp_path}/crossings.yaml:")
    assert "field of view" in errs[0] or "view" in errs[0]


def test_yaml_parameters_equal_the_registered_defaults() -> None:
    # The YAML is the source of truth; the Python defaults must not silently disagree with it.
    spec = Behaviour.load().spec
    calls = [
        c for st in spec.iter_states() for c in (st.controller, *st.on_enter, *st.on_exit) if c
    ]
    for t in spec.transitions:
        calls += [*t.conditions, *t.unless, *t.before, *t.after]
    checked = 0
    for call in calls:
        entry = call.entry
        assert entry is not None
        for key, value in call.params.items():
            if key in call.shown:  # state names have no default
                continue
            assert entry.params[key][1] == value, f"{call.kind} {call.name}.{key}"
            checked += 1
    assert checked > 40


def test_every_tunable_of_the_bundled_machines_is_in_yaml() -> None:
    # YAML is the one source: no call leaves a parameter to its Python default.
    spec = Behaviour.load().spec
    calls = [
        c
        for st in spec.iter_states()
        for c in (st.controller, *st.on_enter, *st.on_exit, *st.during)
        if c
    ]
    for t in spec.transitions:
        calls += [*t.conditions, *t.unless, *t.before, *t.after]
    left = sorted(
        f"{c.where}: {c.name}.{k}"
        for c in calls
        if c.entry is not None
        for k in c.entry.params
        if k not in c.params
    )
    assert left == []


def test_exit_crossing_hands_over_to_enter_crossing_without_a_crossing_depth() -> None:
    # From a short arm (perhaps at the next centre already) the wall ahead is no crossing's
    # depth: the half crossing it measured scaled the patterns to nothing (EMC pick 5 s652369).
    spec = Behaviour.load().spec
    (t,) = [t for t in spec.transitions if t.name == "NextCrossing"]
    names = [c.name for c in t.before]
    assert names.index("forget_crossing_depth") > names.index("mark_entry")


def test_a_replay_turns_by_its_plan_where_enter_crossing_would_take_a_corner_for_a_room() -> None:
    # PlannedTurnUnresolved (decision_making.yaml) is tried before InRoom (drive_safe.yaml, which
    # it includes) and tests Enter Crossing unresolved exactly as InRoom does.
    spec = Behaviour.load().spec
    names = [t.name for t in spec.transitions]
    (turn,) = [t for t in spec.transitions if t.name == "PlannedTurnUnresolved"]
    (room,) = [t for t in spec.transitions if t.name == "InRoom"]
    assert names.index("PlannedTurnUnresolved") < names.index("InRoom")
    assert [c.name for c in turn.conditions] == ["crossing_unresolved", "planned_turn_at_any_node"]
    unresolved = [c for c in room.conditions if c.name == "crossing_unresolved"]
    assert turn.conditions[0].params == unresolved[0].params


def test_a_replay_turns_at_a_node_it_only_saw_from_enter_crossing_never_from_normal() -> None:
    # Normal at a node means a wall pair on both sides there (it hands over to Enter Crossing
    # where the pair ends): a turn by the plan from Normal would go into a wall.
    spec = Behaviour.load().spec
    (turn,) = [t for t in spec.transitions if t.name == "PlannedTurn"]
    assert turn.source == ("DriveSafe", "EnterCrossing")
