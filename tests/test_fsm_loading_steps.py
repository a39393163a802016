"""The loader's steps one by one (pico_fsm.fsm.loading): each does its own job on its own input."""

from __future__ import annotations

from pathlib import Path

from pico_fsm.config import load_yaml
from pico_fsm.errors import Location
from pico_fsm.fsm import Library
from pico_fsm.fsm.libraries import Catalog
from pico_fsm.fsm.loading import resolve, validate
from pico_fsm.fsm.loading.context import Context, Scope
from pico_fsm.fsm.loading.parse import Parser
from pico_fsm.fsm.loading.read import include_target, read_file
from pico_fsm.fsm.spec import MachineSpec, StateSpec, TransitionSpec
from pico_fsm.messages import Twist

LIB = Library("steps")


@LIB.controller("steps_go")
def steps_go(model: object) -> Twist:
    """Test-only: drive ahead."""
    return Twist(0.1)


AT = Location("m.yaml", 1, 1)


def test_read_file_refuses_a_list_and_records_the_files_it_read(tmp_path: Path) -> None:
    good, bad = tmp_path / "good.yaml", tmp_path / "bad.yaml"
    good.write_text("states: [A]\n", "utf-8")
    bad.write_text("- A\n", "utf-8")
    ctx = Context([])
    assert read_file(ctx, good) is not None
    assert read_file(ctx, bad) is None
    assert ctx.files == [str(good), str(bad)]
    assert [e.message for e in ctx.errors] == [
        "a machine file must be a mapping with 'states' and 'initial'"
    ]


def test_include_target_refuses_a_file_already_being_read(tmp_path: Path) -> None:
    me = tmp_path / "me.yaml"
    me.write_text("states:\n  - {name: A, include: me.yaml}\n", "utf-8")
    doc = load_yaml(me)
    ctx = Context([])
    where = ("states", 0, "include")
    assert include_target(ctx, doc, where, []) == tmp_path / "me.yaml"
    assert include_target(ctx, doc, where, [me.resolve()]) is None
    assert ctx.errors[0].message == "'me.yaml' includes itself"


def test_parse_collects_transitions_unresolved_for_the_next_step(tmp_path: Path) -> None:
    f = tmp_path / "m.yaml"
    f.write_text(
        "library: []\nstates:\n  - {name: A, controller: steps_go}\n  - B\n"
        "transitions:\n  - {source: A, dest: Nowhere}\n",
        "utf-8",
    )
    ctx = Context([])
    states, initial = Parser(ctx).file(load_yaml(f), Scope(Catalog.of([LIB])), ())
    assert [s.name for s in states] == ["A", "B"] and initial is None
    assert states[0].controller is not None and states[0].controller.entry is not None
    assert not ctx.errors  # 'Nowhere' is only looked up by resolve
    assert len(ctx.transitions) == 1
    resolve.transitions(ctx, resolve.StateIndex(states))
    assert "unknown dest state 'Nowhere'" in ctx.errors[0].message


def test_state_index_resolves_relative_names_before_absolute_ones(tmp_path: Path) -> None:
    inner = StateSpec("A", ("Outer", "A"), AT)
    states = (StateSpec("A", ("A",), AT), StateSpec("Outer", ("Outer",), AT, children=(inner,)))
    index = resolve.StateIndex(states)
    ctx = Context([])
    (tmp_path / "x.yaml").write_text("x: 1\n", "utf-8")
    doc = load_yaml(tmp_path / "x.yaml")
    assert index.resolve(ctx, doc, ("x",), "A", ("Outer",), "dest") == ("Outer", "A")
    assert index.resolve(ctx, doc, ("x",), "A", (), "dest") == ("A",)
    assert index.resolve(ctx, doc, ("x",), "Outer_A", ("Outer",), "dest") == ("Outer", "A")
    assert list(index.by_path) == [("A",), ("Outer",), ("Outer", "A")]  # parents first
    assert not ctx.errors


def test_validate_names_the_unreachable_state_and_the_leaf_without_controller() -> None:
    states = (StateSpec("A", ("A",), AT), StateSpec("B", ("B",), Location("m.yaml", 2, 1)))
    spec = MachineSpec("m", "m.yaml", "A", states, transitions=())
    assert [e.message for e in validate.unreachable_states(spec)] == [
        "state 'B' is unreachable from the initial state 'A'"
    ]
    assert len(validate.missing_controllers(spec)) == 2
    linked = MachineSpec(
        "m", "m.yaml", "A", states, (TransitionSpec("t", "tick", ("A",), ("B",), AT),)
    )
    assert validate.unreachable_states(linked) == []
