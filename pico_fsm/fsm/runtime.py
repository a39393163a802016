"""A machine at run time, on any model: one ``step`` per input.

    runner = Runner.load("walk.yaml")           # the machine, its includes and libraries
    runner.reset()
    command = runner.step(percept)               # fire `tick`, run `during`, the controller

Each step: ``model.percept`` is set; :meth:`Runner.before_tick` (an application's hook: PICO
matches its crossing patterns there); the ``tick`` trigger tries the active state's transitions
in the order documented in :mod:`pico_fsm.fsm.builder` (at most one fires); then the active
leaf's ``during`` actions run (its ancestors' first); then its controller computes
``model.command``.

Bookkeeping for every state change, so no YAML has to ask for it: ``model.state_entered_t``
(read by ``time_in_state_over``) and ``model.previous_state`` (read by ``came_from``).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from pico_fsm.config import Override
from pico_fsm.fsm.builder import BuiltMachine, build_machine
from pico_fsm.fsm.loader import LibraryRef, load_machine
from pico_fsm.fsm.model import Model
from pico_fsm.fsm.spec import MachineSpec, StatePath, TransitionSpec
from pico_fsm.messages import STOP, Twist


class Runner:
    """A machine built on a fresh model, driven by inputs; counts and logs what it did."""

    carried: tuple[str, ...] = ("memory", "percept", "command")  # kept by a live reload

    def __init__(self, spec: MachineSpec, model_factory: Callable[[], Any] = Model) -> None:
        self.spec = spec
        self.model_factory = model_factory
        self._paths = {s.full_name: s.path for s in spec.iter_states()}
        self.reset()

    @classmethod
    def load(
        cls,
        path: Path,
        overrides: Sequence[Override] = (),
        libraries: Sequence[LibraryRef] = (),
        model_factory: Callable[[], Any] = Model,
    ) -> Runner:
        """Load ``path`` (raises :class:`InputError` on the first problem) and build it."""
        return cls(load_machine(path, overrides, libraries), model_factory)

    # -- hooks an application overrides -------------------------------------------------------

    def new_model(self) -> Any:
        return self.model_factory()

    def before_tick(self) -> None:
        """Runs every step after the percept is set, before the tick (nothing by default)."""

    def on_transition(self, fired: TransitionSpec, state_before: str) -> None:
        """Runs after a transition fired (nothing by default)."""

    # -- running ----------------------------------------------------------------------------

    def reset(self) -> None:
        """A fresh model in the initial state; counts and logs cleared."""
        self.model = self.new_model()
        self.built: BuiltMachine = build_machine(self.spec, self.model)
        self.states_visited: list[str] = [self.state]
        self.finished: str | None = self._outcome()
        self.pristine = True

    def reset_unless_pristine(self) -> None:
        """:meth:`reset`, unless nothing was stepped, triggered or adopted since the last one
        (an episode resets the runner it was just built with: building the machine again,
        ~3 ms, would give the same fresh model)."""
        if not getattr(self, "pristine", False):
            self.reset()

    def step(self, percept: Any) -> Twist:
        """One tick: hook, ``tick``, ``during``, controller. Returns the velocity command."""
        self.pristine = False
        model = self.model
        model.percept = percept
        self.before_tick()
        if self.finished is None:
            self._fire("tick")
            self.built.run_during()
        model.command = self._control()
        return model.command

    def trigger(self, name: str) -> bool:
        """Fire another declared trigger by hand (tests, teleop). True when a transition fired."""
        self.pristine = False
        return self._fire(name)

    def adopt(self, fresh: Runner) -> str:
        """Take ``fresh``'s machine (just loaded from edited YAML) while keeping the model's
        memory (``carried``), counts and logs — the live view's reload. Returns the state it
        resumes in: the same one when the new machine still has it, else the initial."""
        self.pristine = False
        old, state = self.model, self.state
        new_states = {s.full_name: s for s in fresh.spec.iter_states()}
        keep = state in new_states and not new_states[state].children
        model = fresh.model  # the new machine's callables are bound to this model
        for name in self.carried:
            setattr(model, name, getattr(old, name))
        if keep:
            fresh.built.machine.set_state(state, model=model)  # resume: no on_enter runs again
        else:
            model.state_entered_t = model.t
        fresh.built.counts.update({k: self.built.counts.get(k, 0) for k in fresh.built.counts})
        self.adopt_parts(fresh)
        self.spec = fresh.spec
        self._paths = {s.full_name: s.path for s in fresh.spec.iter_states()}
        self.model, self.built = model, fresh.built
        self.finished = self._outcome()
        if self.states_visited[-1] != self.state:
            self.states_visited.append(self.state)
        return self.state

    def adopt_parts(self, fresh: Runner) -> None:
        """What else an application takes from a freshly loaded runner (nothing by default)."""

    def _fire(self, trigger: str) -> bool:
        before = self.state
        fired = self.built.tick(trigger)
        if fired is None:
            return False
        if self.states_visited[-1] != self.state:
            self.states_visited.append(self.state)
        self.finished = self._outcome()
        self.on_transition(fired, before)
        return True

    def _control(self) -> Twist:
        ctrl = self.built.controllers.get(self.state)
        if ctrl is None:  # final states need none: the robot stops
            return STOP
        twist = ctrl()
        if not isinstance(twist, Twist):
            raise TypeError(
                f"controller of {self.state} returned {type(twist).__name__}, not Twist"
            )
        return twist

    def _outcome(self) -> str | None:
        return self.spec.state(self.path).outcome

    # -- what the run loop and reports read --------------------------------------------------

    @property
    def state(self) -> str:
        """Full nested name of the active leaf state, e.g. ``DriveSafe_Normal``."""
        return self.built.state

    @property
    def path(self) -> StatePath:
        return self._paths[self.state]

    @property
    def transition_counts(self) -> dict[str, int]:
        return dict(self.built.counts)

    def declared_transitions(self) -> list[str]:
        return self.built.declared_transitions()
