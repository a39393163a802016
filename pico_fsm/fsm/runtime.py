"""The behaviour at run time: one ``step`` per laser scan.

    behaviour = Behaviour.load()            # machines/decision_making.yaml (+ drive_safe.yaml)
    behaviour.reset()
    twist = behaviour.step(percept)         # match crossings, fire `tick`, run the controller

Each step: ``pico.percept`` is set; ``pico.situation`` comes from the crossing patterns; the
``tick`` trigger tries the active state's transitions in the order documented in
:mod:`pico_fsm.fsm.builder` (outermost source first, then file order; at most one fires); then the
active leaf state's ``during`` actions run (its ancestors' first); then its controller computes
``pico.command``.

Bookkeeping the runtime does for every state change, so no YAML has to ask for it:
``pico.memory.state_entered_t`` (the simulated time the active state was entered; read by
``time_in_state_over``) and ``pico.memory.extra["previous_state"]`` (read by ``came_from``).
A *crossing decision* is logged each time the Drive message changes to 0 (stop and turn) from
another value: ``{"t", "type": memory.crossing, "choice": memory.turn_choice}``.
"""

from __future__ import annotations

import importlib
import logging
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from pico_fsm.behaviour.model import Pico
from pico_fsm.config import Override
from pico_fsm.fsm.builder import BuiltMachine, build_machine
from pico_fsm.fsm.loader import load_machine
from pico_fsm.fsm.spec import MachineSpec, StatePath
from pico_fsm.messages import STOP, Percept, Twist
from pico_fsm.paths import MACHINES_DIR

log = logging.getLogger(__name__)

ROOT_MACHINE = "decision_making.yaml"
CROSSINGS_FILE = "crossings.yaml"


class Behaviour:
    """Decision Making ⊃ Drive Safe on a :class:`Pico`, driven by percepts."""

    def __init__(
        self,
        spec: MachineSpec,
        crossings: Any = None,
        mapper_factory: Callable[[], Any] | None = None,
        rng: np.random.Generator | None = None,
    ) -> None:
        self.spec = spec
        self.crossings = crossings
        self.mapper_factory = mapper_factory
        self.rng = rng if rng is not None else np.random.default_rng(0)
        self._paths = {s.full_name: s.path for s in spec.iter_states()}
        self.reset()

    @classmethod
    def load(
        cls,
        machines_dir: Path = MACHINES_DIR,
        overrides: Sequence[Override] = (),
        rng: np.random.Generator | None = None,
        laser_geometry: Any = None,
        mapper_factory: Callable[[], Any] | None = None,
    ) -> Behaviour:
        """Load ``decision_making.yaml`` (and what it includes) and ``crossings.yaml`` from
        ``machines_dir``. Raises :class:`InputError` on the first problem in any file."""
        machines_dir = Path(machines_dir)
        spec = load_machine(machines_dir / ROOT_MACHINE, overrides)
        crossings = load_crossings(machines_dir / CROSSINGS_FILE, overrides, laser_geometry)
        if mapper_factory is None:
            mapper_factory = default_mapper_factory(rng)
        return cls(spec, crossings, mapper_factory, rng)

    # -- running ----------------------------------------------------------------------------

    def reset(self) -> None:
        """A fresh Pico (memory, mapper) in the initial state; counts and logs cleared."""
        mapper = self.mapper_factory() if self.mapper_factory is not None else None
        self.pico = Pico(mapper=mapper, crossings=self.crossings)
        self.pico.memory.extra["rng"] = self.rng
        self.built: BuiltMachine = build_machine(self.spec, self.pico)
        self.states_visited: list[str] = [self.state]
        self.crossings_log: list[dict[str, Any]] = []
        self.finished: str | None = self._outcome()

    def step(self, percept: Percept) -> Twist:
        """One laser tick: situation, ``tick``, controller. Returns the velocity command."""
        pico = self.pico
        pico.percept = percept
        if self.crossings is not None:
            pico.situation = self.crossings.match(
                percept, corridor_width_m=getattr(pico.memory, "pattern_width_m", None)
            )
        if self.finished is None:
            drive_before = self.drive
            fired = self.built.tick("tick")
            if fired is not None:
                self._after_transition(drive_before)
            self.built.run_during()
        pico.command = self._control()
        return pico.command

    def adopt(self, fresh: Behaviour) -> str:
        """Take ``fresh``'s machine and crossing patterns (just loaded from edited YAML) while
        keeping PICO's memory, mapper, counts and logs — the live view's reload. Returns the state
        it resumes in: the same one when the new machine still has it, else the initial."""
        old, state = self.pico, self.state
        new_states = {s.full_name: s for s in fresh.spec.iter_states()}
        keep = state in new_states and not new_states[state].children
        pico = fresh.pico  # the new machine's callables are bound to this model
        pico.memory, pico.mapper = old.memory, old.mapper
        pico.percept, pico.situation, pico.command = old.percept, old.situation, old.command
        if keep:
            fresh.built.machine.set_state(state, model=pico)  # resume: no on_enter runs again
        else:
            pico.memory.state_entered_t = pico.t
        fresh.built.counts.update({k: self.built.counts.get(k, 0) for k in fresh.built.counts})
        self.spec, self.crossings = fresh.spec, fresh.crossings
        self._paths = {s.full_name: s.path for s in fresh.spec.iter_states()}
        self.pico, self.built = pico, fresh.built
        self.finished = self._outcome()
        if self.states_visited[-1] != self.state:
            self.states_visited.append(self.state)
        return self.state

    def trigger(self, name: str) -> bool:
        """Fire another declared trigger by hand (tests, teleop). True when a transition fired."""
        drive_before = self.drive
        fired = self.built.tick(name)
        if fired is not None:
            self._after_transition(drive_before)
        return fired is not None

    def _after_transition(self, drive_before: int) -> None:
        state = self.state
        if self.states_visited[-1] != state:
            self.states_visited.append(state)
        self.finished = self._outcome()
        if self.drive == 0 and drive_before != 0 and self.finished is None:
            mem = self.pico.memory
            self.crossings_log.append(
                {"t": self.pico.t, "type": mem.crossing, "choice": mem.turn_choice}
            )

    def _control(self) -> Twist:
        ctrl = self.built.controllers.get(self.state)
        if ctrl is None:  # final states need none: PICO stops
            return STOP
        twist = ctrl()
        if not isinstance(twist, Twist):
            raise TypeError(
                f"controller of {self.state} returned {type(twist).__name__}, not Twist"
            )
        return twist

    def _outcome(self) -> str | None:
        st = self.spec.state(self.path)
        return st.outcome

    # -- what the run loop and reports read --------------------------------------------------

    @property
    def state(self) -> str:
        """Full nested name of the active leaf state, e.g. ``DriveSafe_Normal``."""
        return self.built.state

    @property
    def path(self) -> StatePath:
        return self._paths[self.state]

    @property
    def drive(self) -> int:
        """The Drive message of the active state: 1 drive, 0 stop and turn, 2 exit crossing."""
        return self.spec.drive_of(self.path)

    @property
    def transition_counts(self) -> dict[str, int]:
        return dict(self.built.counts)

    def declared_transitions(self) -> list[str]:
        return self.built.declared_transitions()


def load_crossings(
    path: Path, overrides: Sequence[Override] = (), laser_geometry: Any = None
) -> Any:
    """The crossing patterns (``pico_fsm.behaviour.crossings.CrossingPatterns``), or None when
    that module or the file is absent (a machine can then run on situations set by hand).

    ``laser_geometry`` is the usable field of view ``(lo_rad, hi_rad)``, or a scan-like object
    (``angle_min``, ``angle_increment``, ``size`` or ``beams``); None: the Hokuyo's ±135°.
    """
    try:
        module = importlib.import_module("pico_fsm.behaviour.crossings")
    except ModuleNotFoundError as exc:
        if exc.name != "pico_fsm.behaviour.crossings":
            raise
        return None
    if not Path(path).is_file():
        return None
    fov = fov_of(laser_geometry, module)
    if fov is None:
        return module.CrossingPatterns.load(path, list(overrides))
    return module.CrossingPatterns.load(path, list(overrides), fov_rad=fov)


def fov_of(laser_geometry: Any, module: Any) -> tuple[float, float] | None:
    if laser_geometry is None:
        return None
    if isinstance(laser_geometry, tuple | list):
        lo, hi = laser_geometry
        return float(lo), float(hi)
    n = getattr(laser_geometry, "size", None) or getattr(laser_geometry, "beams", None)
    return tuple(
        module.usable_fov_rad(
            laser_geometry.angle_min,
            laser_geometry.angle_increment,
            int(n or 0),
            int(getattr(laser_geometry, "ignore_first", 0)),
            int(getattr(laser_geometry, "ignore_last", 0)),
        )
    )


def default_mapper_factory(rng: np.random.Generator | None) -> Callable[[], Any] | None:
    """A factory of fresh ``pico_fsm.behaviour.mapper.Mapper`` objects, or None when absent."""
    try:
        module = importlib.import_module("pico_fsm.behaviour.mapper")
    except ModuleNotFoundError as exc:
        if exc.name != "pico_fsm.behaviour.mapper":
            raise
        return None
    mapper_cls = module.Mapper
    return lambda: mapper_cls(rng=rng)
