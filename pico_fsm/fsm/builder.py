"""Turn a validated :class:`MachineSpec` into a transitions ``HierarchicalMachine`` on a model.

Names were resolved by the loader; here each becomes a ``functools.partial(fn, model, **params)``,
so transitions never looks a name up itself.

**The order in which a tick tries transitions** (one rule, everywhere):

1. Only the transitions that apply to the *active leaf state* are candidates: those whose source
   is that leaf or one of its ancestors (``source: DriveSafe`` applies in every DriveSafe state;
   ``source: '*'`` applies in every non-final state of the file that declares it, except its own
   destination).
2. Candidates are tried **outermost source first**: a transition declared on a parent state (or
   with ``'*'`` in the including file) preempts any transition of its children. So
   ``DriveSafe → Stuck`` is tried before ``Normal → Safety``, and ``Normal → Safety`` (declared
   first in drive_safe.yaml) before ``Normal → EnterCrossing``.
3. Among candidates with the same source depth, a file's transitions are tried before those of
   the files it includes, and within one file in the order they are written.
4. The first candidate whose ``conditions`` all hold and whose ``unless`` all fail fires; nothing
   else is tried that tick (at most one transition per tick). Its ``before`` actions run, then
   the exited states' ``on_exit``, the entered states' ``on_enter`` (outer to inner), then its
   ``after`` actions.
5. A transition to ``<Compound>.history`` (or ``history``: the file's own compound) enters the
   child of that compound that was exited last — shallow history; the compound's initial child
   when none was. From outside the compound that is UML's shallow history (the child active
   when the compound was left); from inside it (Safety in Drive Safe) it is the child that was
   active before the current one: the state Safety interrupted.
6. Then, whether or not one fired, the ``during`` actions of the active leaf and its ancestors
   run (outermost first), before the runtime calls the leaf's controller.

The builder registers, for every leaf, its candidates in exactly this order with transitions
(which tries a source state's transitions in insertion order and stops at the first that fires).

**Per tick, guards first.** :meth:`BuiltMachine.tick` checks the active leaf's candidates' guards
itself (the list built here, in the same order, with transitions' own test ``value == target``)
and only calls transitions' trigger when one holds: most ticks fire nothing, and transitions'
dispatch (state tree, event data, scoped lookups) costs more than the guards. When one holds,
transitions runs the trigger as always — its conditions, callbacks and state change are what
runs. A condition is evaluated at most once per tick for one (callable, parameters): several
transitions share ``between_walls`` or ``stuck``, and transitions' own check of the firing
transition's guards reads the values the pre-check computed. Conditions are reads of the model
(at most idempotent within a tick, as ``stuck``); nothing changes the model between them.
"""

from __future__ import annotations

import functools
import logging
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from transitions.extensions import HierarchicalMachine

from pico_fsm.fsm.spec import (
    CallSpec,
    MachineSpec,
    StatePath,
    StateSpec,
    TransitionSpec,
    full_name,
)

log = logging.getLogger(__name__)


def bind(call: CallSpec, model: Any) -> Callable[[], Any]:
    """The library callable behind ``call`` with the model and the YAML parameters bound."""
    if call.entry is None:  # the loader resolves every call; a hand-made spec may not
        raise KeyError(f"{call.kind} '{call.name}' was not resolved in a library")
    return functools.partial(call.entry.fn, model, **call.params)


@dataclass
class BuiltMachine:
    """A machine ready to tick: the transitions machine, its model and per-leaf controllers."""

    spec: MachineSpec
    machine: HierarchicalMachine
    model: Any
    controllers: dict[str, Callable[[], Any]]  # full leaf name -> bound controller
    during: dict[str, list[Callable[[], Any]]] = field(default_factory=dict)  # leaf -> actions
    counts: dict[str, int] = field(default_factory=dict)  # declared transition id -> times fired
    fired: list[TransitionSpec] = field(default_factory=list)  # this tick's (at most one)
    # Shallow history: compound path -> its child exited last (() is the machine itself).
    history: dict[StatePath, str] = field(default_factory=dict)
    # leaf -> trigger -> the guards of each candidate, in the order transitions tries them:
    # (callable, the value it must equal) for the history guard, conditions, unless.
    candidates: dict[str, dict[str, list[Guards]]] = field(default_factory=dict)
    serial: int = 0  # the tick being checked (memoised conditions' stamp); 0: outside a tick
    _ticks: int = 0

    @property
    def state(self) -> str:
        return str(self.model.state)

    def declared_transitions(self) -> list[str]:
        return list(dict.fromkeys(t.id for t in self.spec.transitions))

    def tick(self, trigger: str = "tick") -> TransitionSpec | None:
        """Fire ``trigger`` once; the declared transition that fired, or None."""
        self.fired.clear()
        candidates = self.candidates.get(str(self.model.state), {}).get(trigger)
        if not candidates:
            return None  # transitions has none for this leaf either: nothing would fire
        self._ticks += 1
        self.serial = self._ticks
        try:
            for guards in candidates:  # (loops, not any/all over generators: a tick's cost)
                for fn, want in guards:
                    if fn() == want:  # (transitions' own test)
                        continue
                    break
                else:
                    break  # this candidate's guards all hold: transitions fires it
            else:
                return None
            self.machine.trigger_event(self.model, trigger)
        finally:
            self.serial = 0
        return self.fired[0] if self.fired else None

    def tick_by_transitions(self, trigger: str = "tick") -> TransitionSpec | None:
        """The reference of :meth:`tick`: transitions' dispatch on every tick, each guard
        evaluated where transitions evaluates it. ``tools/bench_run.py --fsm-baseline`` measures
        against it; a test checks both give the same runs."""
        self.fired.clear()
        self.machine.trigger_event(self.model, trigger)
        return self.fired[0] if self.fired else None

    def run_during(self) -> None:
        """The active leaf's ``during`` actions (and its ancestors', outermost first)."""
        for act in self.during.get(self.state, ()):
            act()


Guards = list[tuple[Callable[[], Any], bool]]


class _PerTick:
    """A bound condition evaluated at most once per tick (see the module doc); outside a tick
    (``serial`` 0: a test or a tool calling it) every call evaluates it."""

    __slots__ = ("built", "fn", "stamp", "value")

    def __init__(self, built: BuiltMachine, fn: Callable[[], Any]) -> None:
        self.built, self.fn, self.stamp, self.value = built, fn, 0, None

    def __call__(self) -> Any:
        serial = self.built.serial
        if serial == 0:
            return self.fn()
        if self.stamp != serial:
            self.value = self.fn()
            self.stamp = serial
        return self.value

    def __repr__(self) -> str:  # transitions' debug log names the callable
        return repr(self.fn)


def build_machine(spec: MachineSpec, model: Any) -> BuiltMachine:
    """Build ``spec`` on ``model`` (a :class:`pico_fsm.fsm.model.Model` or any object with its
    attributes); the model starts in the initial state. Needs no simulator."""
    built = BuiltMachine(spec, None, model, {})  # type: ignore[arg-type]
    built.counts = {tid: 0 for tid in built.declared_transitions()}
    states = [_state_config(s, model) for s in spec.states]
    machine = HierarchicalMachine(
        model=model,
        states=states,
        initial=spec.initial,
        auto_transitions=False,
        ignore_invalid_triggers=True,
        send_event=False,
        name=spec.name,
    )
    built.machine = machine
    shared: dict[tuple[Any, ...], _PerTick] = {}

    def condition(call: CallSpec) -> _PerTick:
        # One memo per (callable, parameters): the same condition written twice shares it.
        key = (call.entry.fn if call.entry is not None else call.name, repr(call.params))
        if key not in shared:
            shared[key] = _PerTick(built, bind(call, model))
        return shared[key]

    for leaf in spec.leaves():
        ctrl = spec.controller_of(leaf.path)
        if ctrl is not None:  # a final state may still drive (Exit: on out of the mouth)
            built.controllers[leaf.full_name] = bind(ctrl, model)
        built.during[leaf.full_name] = [bind(a, model) for a in spec.during_of(leaf.path)]
        if leaf.final:
            continue
        mine = built.candidates.setdefault(leaf.full_name, {})
        for t in spec.transitions_for_leaf(leaf.path):
            conditions: list[Callable[[], Any]] = [condition(c) for c in t.conditions]
            unless: list[Callable[[], Any]] = [condition(c) for c in t.unless]
            for dest, guard in _destinations(spec, built, t):
                guards: Guards = [(fn, True) for fn in (*guard, *conditions)]
                mine.setdefault(t.trigger, []).append(guards + [(fn, False) for fn in unless])
                machine.add_transition(
                    t.trigger,
                    leaf.full_name,
                    full_name(dest),
                    conditions=[*guard, *conditions],
                    unless=[*unless],
                    before=[
                        functools.partial(_entering, built, leaf.path, dest),
                        *(bind(a, model) for a in t.before),
                    ],
                    after=[*(bind(a, model) for a in t.after), functools.partial(_fired, built, t)],
                )
    return built


def _state_config(state: StateSpec, model: Any) -> dict[str, Any]:
    cfg: dict[str, Any] = {
        "name": state.name,
        "on_enter": [bind(a, model) for a in state.on_enter],
        "on_exit": [bind(a, model) for a in state.on_exit],
    }
    if state.children:
        cfg["children"] = [_state_config(c, model) for c in state.children]
        cfg["initial"] = state.initial or state.children[0].name
    if state.final:
        cfg["final"] = True
    return cfg


def _destinations(
    spec: MachineSpec, built: BuiltMachine, t: TransitionSpec
) -> list[tuple[StatePath, list[Callable[[], bool]]]]:
    """Where ``t`` goes, each with its extra guard: its dest; for a history transition one
    candidate per child of the compound (guarded by "this child is the history") and the
    compound's initial child while it has none (transitions itself knows no history)."""
    if not t.history:
        return [(t.dest, [])]
    first = spec.initial_leaf(t.dest)[: len(t.dest) + 1]  # the compound's initial child
    out: list[tuple[StatePath, list[Callable[[], bool]]]] = [
        (c.path, [functools.partial(_history_is, built, t.dest, c.name)])
        for c in spec.children_of(t.dest)
    ]
    out.append((first, [functools.partial(_history_is, built, t.dest, None)]))
    return out


def _history_is(built: BuiltMachine, compound: StatePath, child: str | None) -> bool:
    return built.history.get(compound) == child


def _entering(built: BuiltMachine, leaf: StatePath, dest: StatePath) -> None:
    # Before a transition: what the next state's conditions read (time in state, came from),
    # and the shallow history of every compound whose active child this transition exits.
    model = built.model
    model.previous_state = str(model.state)
    model.state_entered_t = float(getattr(model, "t", 0.0))
    for n in range(len(leaf)):
        if dest[: n + 1] != leaf[: n + 1]:
            built.history[leaf[:n]] = leaf[n]


def _fired(built: BuiltMachine, t: TransitionSpec) -> None:
    built.counts[t.id] = built.counts.get(t.id, 0) + 1
    built.fired.append(t)
    machine = t.scope[-1] if t.scope else built.spec.name
    log.debug(
        "t=%.3f %s: %s --%s--> %s (%s)",
        float(getattr(built.model, "t", 0.0)),
        machine,
        getattr(built.model, "previous_state", "?"),
        t.trigger,
        built.model.state,
        t.id,
    )
