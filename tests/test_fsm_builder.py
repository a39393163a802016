"""Building machines on transitions and ticking them: the guard order rule, counts, logging."""

from __future__ import annotations

import logging
import textwrap
from pathlib import Path

import numpy as np
import pytest

from pico_fsm.behaviour.library import library as PICO
from pico_fsm.behaviour.model import Pico
from pico_fsm.behaviour.runtime import Behaviour
from pico_fsm.fsm import Library
from pico_fsm.fsm.builder import build_machine
from pico_fsm.fsm.loader import load_machine
from pico_fsm.messages import Extrema, Percept, Twist

LIB = Library("tb")  # this module's own library: nothing global
LIBS = [LIB, PICO]  # PICO\'s library gives the `drive` state key
action = LIB.action
condition = LIB.condition
controller = LIB.controller


@condition("tb_flag")
def tb_flag(pico: Pico, key: str = "a") -> bool:
    """Test-only: a flag in memory.extra."""
    return bool(pico.memory.extra.get(key))


@action("tb_log")
def tb_log(pico: Pico, text: str = "x") -> None:
    """Test-only: append to memory.extra['log']."""
    pico.memory.extra.setdefault("log", []).append(text)


@action("tb_choose")
def tb_choose(pico: Pico, choice: str = "left") -> None:
    """Test-only: a crossing decision."""
    pico.memory.crossing = "t_crossing"
    pico.memory.turn_choice = choice


@controller("tb_speed")
def tb_speed(pico: Pico, speed_mps: float = 0.5) -> Twist:
    """Test-only: drive at a speed."""
    return Twist(speed_mps)


CHILD = """\
name: Child
initial: A
states:
  - {name: A, drive: 1, controller: tb_speed, params: {speed_mps: 0.1}}
  - {name: B, drive: 2, controller: tb_speed, params: {speed_mps: 0.2}}
  - {name: Safe, drive: 1, controller: tb_speed, params: {speed_mps: 0.05}}
transitions:
  - {source: [A, B], dest: Safe, conditions: [{name: tb_flag, params: {key: close}}]}
  - {source: A, dest: B, conditions: [{name: tb_flag, params: {key: ab}}]}
  - {source: Safe, dest: A, conditions: [{name: came_from, params: {state: A}}],
     unless: [{name: tb_flag, params: {key: close}}]}
  - {source: Safe, dest: B, conditions: [{name: came_from, params: {state: B}}],
     unless: [{name: tb_flag, params: {key: close}}]}
"""

TOP = """\
name: Top
initial: Kid
states:
  - {name: Kid, include: child.yaml}
  - name: Turn
    drive: 0
    controller: tb_speed
    params: {speed_mps: 0.0}
    on_enter: [{name: tb_choose, params: {choice: left}}]
  - {name: Done, outcome: exit}
  - {name: Stuck, outcome: stuck}
transitions:
  - {source: Kid_A, dest: Turn, conditions: [{name: tb_flag, params: {key: centre}}],
     after: [{name: tb_log, params: {text: to-turn}}]}
  - {source: Turn, dest: Kid_B, conditions: [{name: tb_flag, params: {key: turned}}]}
  - {source: Kid, dest: Done, conditions: [{name: tb_flag, params: {key: exit}}]}
  - {source: '*', dest: Stuck, conditions: [{name: tb_flag, params: {key: stuck}}]}
"""


@pytest.fixture()
def top(tmp_path: Path) -> Path:
    (tmp_path / "child.yaml").write_text(textwrap.dedent(CHILD), encoding="utf-8")
    p = tmp_path / "top.yaml"
    p.write_text(textwrap.dedent(TOP), encoding="utf-8")
    return p


def percept(t: float) -> Percept:
    return Percept(t, Extrema((), ()), np.zeros(3), np.zeros(3))


def test_parent_transition_preempts_child_and_order_is_documented(top: Path) -> None:
    spec = load_machine(top, libraries=LIBS)
    order = [t.id for t in spec.transitions_for_leaf(("Kid", "A"))]
    # '*' (source depth 0) first, then source Kid, then the leaf's own: parent file before child.
    assert order == [
        "top.yaml:17 *→Stuck",
        "top.yaml:16 Kid→Done",
        "top.yaml:13 Kid_A→Turn",
        "child.yaml:8 A→Safe",
        "child.yaml:9 A→B",
    ]
    pico = Pico()
    built = build_machine(spec, pico)
    assert built.state == "Kid_A"
    pico.memory.extra.update(close=True, exit=True, ab=True)
    assert built.tick() is not None
    assert built.state == "Done"  # Kid→Done preempts the child's A→Safe and A→B


def test_first_matching_in_file_order_and_one_transition_per_tick(top: Path) -> None:
    pico = Pico()
    built = build_machine(load_machine(top, libraries=LIBS), pico)
    pico.memory.extra.update(close=True, ab=True)
    built.tick()
    assert built.state == "Kid_Safe"  # A→Safe is written before A→B
    built.tick()
    assert built.state == "Kid_Safe"  # unless: still too close
    pico.memory.extra["close"] = False
    built.tick()
    assert built.state == "Kid_A"  # came_from A; only one transition, though A→B also holds
    built.tick()
    assert built.state == "Kid_B"
    pico.memory.extra["close"] = True
    built.tick()
    pico.memory.extra["close"] = False
    built.tick()
    assert built.state == "Kid_B"  # back to where it came from
    assert built.counts["child.yaml:8 A→Safe"] == 1
    assert built.counts["child.yaml:8 B→Safe"] == 1
    assert built.counts["child.yaml:10 Safe→A"] == 1
    assert built.counts["child.yaml:12 Safe→B"] == 1
    assert built.counts["top.yaml:16 Kid→Done"] == 0


def test_wildcard_skips_final_states(top: Path) -> None:
    pico = Pico()
    built = build_machine(load_machine(top, libraries=LIBS), pico)
    pico.memory.extra.update(exit=True)
    built.tick()
    assert built.state == "Done"
    pico.memory.extra.update(stuck=True)
    assert built.tick() is None and built.state == "Done"


def test_behaviour_runs_controllers_logs_decisions_and_states(top: Path) -> None:
    b = Behaviour(load_machine(top, libraries=LIBS), crossings=None, mapper_factory=None)
    assert b.state == "Kid_A" and b.drive == 1 and b.finished is None
    assert b.step(percept(0.0)) == Twist(0.1)
    b.pico.memory.extra["centre"] = True
    assert b.step(percept(0.025)) == Twist(0.0)
    assert b.state == "Turn" and b.drive == 0
    assert b.pico.state_entered_t == pytest.approx(0.025)
    assert b.pico.memory.extra["log"] == ["to-turn"]
    assert b.crossings_log == [{"t": 0.025, "type": "t_crossing", "choice": "left"}]
    b.pico.memory.extra.update(centre=False, turned=True)
    assert b.step(percept(0.05)) == Twist(0.2)
    assert b.state == "Kid_B" and b.drive == 2
    b.step(percept(0.075))
    b.pico.memory.extra["exit"] = True
    assert b.step(percept(0.1)) == Twist()
    assert b.finished == "exit"
    assert b.states_visited == ["Kid_A", "Turn", "Kid_B", "Done"]
    assert sum(b.transition_counts.values()) == 3
    assert set(b.transition_counts) == set(b.declared_transitions())
    b.reset()
    assert b.state == "Kid_A" and b.states_visited == ["Kid_A"] and b.crossings_log == []
    assert sum(b.transition_counts.values()) == 0


def test_every_fired_transition_is_logged_at_debug(
    top: Path, caplog: pytest.LogCaptureFixture
) -> None:
    b = Behaviour(load_machine(top, libraries=LIBS))
    b.pico.memory.extra["ab"] = True
    with caplog.at_level(logging.DEBUG, logger="pico_fsm.fsm.builder"):
        b.step(percept(1.5))
    msgs = [r.getMessage() for r in caplog.records if r.name == "pico_fsm.fsm.builder"]
    assert msgs == ["t=1.500 Kid: Kid_A --tick--> Kid_B (child.yaml:9 A→B)"]


DURING = """\
name: Busy
initial: Outer
states:
  - name: Outer
    during: [{name: tb_log, params: {text: outer}}]
    initial: A
    children:
      - {name: A, controller: tb_speed, during: [{name: tb_log, params: {text: a}}]}
      - {name: B, controller: tb_speed}
    transitions:
      - {source: A, dest: B, conditions: [{name: tb_flag, params: {key: ab}}]}
"""


def test_during_actions_run_every_tick_outermost_first_after_the_transitions(
    tmp_path: Path,
) -> None:
    p = tmp_path / "busy.yaml"
    p.write_text(DURING, encoding="utf-8")
    b = Behaviour(load_machine(p, libraries=LIBS), crossings=None, mapper_factory=None)
    b.step(percept(0.0))
    b.step(percept(0.025))
    assert b.pico.memory.extra["log"] == ["outer", "a", "outer", "a"]
    b.pico.memory.extra["ab"] = True
    b.step(percept(0.05))  # the transition fires first, then the new leaf B runs (only Outer's)
    assert b.state == "Outer_B"
    assert b.pico.memory.extra["log"][4:] == ["outer"]


CALLS: list[str] = []


@condition("tb_counted")
def tb_counted(pico: Pico, key: str = "a") -> bool:
    """Test-only: a flag in memory.extra, each evaluation recorded in CALLS."""
    CALLS.append(key)
    return bool(pico.memory.extra.get(key))


SHARED = """\
name: Shared
initial: A
states:
  - {name: A, controller: tb_speed}
  - {name: B, controller: tb_speed}
  - {name: C, controller: tb_speed}
transitions:
  - {source: A, dest: B, conditions: [{name: tb_counted, params: {key: near}},
                                      {name: tb_counted, params: {key: ab}}]}
  - {source: A, dest: C, conditions: [{name: tb_counted, params: {key: near}}],
     unless: [{name: tb_counted, params: {key: ab}}]}
  - {source: B, dest: A, conditions: [{name: tb_counted, params: {key: back}}]}
"""


def test_a_condition_is_evaluated_once_per_tick_however_many_transitions_read_it(
    tmp_path: Path,
) -> None:
    p = tmp_path / "shared.yaml"
    p.write_text(SHARED, encoding="utf-8")
    pico = Pico()
    built = build_machine(load_machine(p, libraries=LIBS), pico)
    CALLS.clear()
    pico.memory.extra.update(near=False, ab=False)
    assert built.tick() is None  # A→B and A→C both read `near` first: one evaluation
    assert CALLS == ["near"] and built.state == "A"
    CALLS.clear()
    pico.memory.extra.update(near=True, ab=True)
    assert built.tick() is not None and built.state == "B"
    # the pre-check and transitions' own check of the firing transition: one evaluation each
    assert CALLS == ["near", "ab"]
    CALLS.clear()
    assert built.tick() is None and CALLS == ["back"]  # a new tick evaluates again
    fn = built.candidates["B"]["tick"][0][0][0]
    CALLS.clear()
    fn(), fn()  # outside a tick (a test, a tool) every call evaluates
    assert CALLS == ["back", "back"]


def test_guards_first_and_transitions_dispatch_run_the_same_machine(top: Path) -> None:
    """The pre-check (``tick``) against its reference (``tick_by_transitions``): the same
    states, fired transitions, counts and actions over a sequence of inputs."""
    inputs = [
        {"close": True},
        {"close": True, "ab": True},
        {},
        {"centre": True},
        {"turned": True},
        {"close": True},
        {},
        {"ab": True},
        {"exit": True},
        {"stuck": True},
    ]
    runs = []
    for method in ("tick", "tick_by_transitions"):
        pico = Pico()
        built = build_machine(load_machine(top, libraries=LIBS), pico)
        seen = []
        for flags in inputs:
            pico.memory.extra.update(
                dict.fromkeys(("close", "ab", "centre", "turned", "exit", "stuck"), False)
            )
            pico.memory.extra.update(flags)
            fired = getattr(built, method)()
            seen.append((built.state, fired.id if fired else None))
        runs.append((seen, dict(built.counts), list(pico.memory.extra.get("log", []))))
    assert runs[0] == runs[1]
    assert {s for s, _ in runs[0][0]} >= {"Kid_Safe", "Kid_A", "Turn", "Kid_B", "Done"}
