"""PICO's behaviour at run time: the core's :class:`~pico_fsm.fsm.runtime.Runner` plus what the
seed adds — crossing patterns matched before every tick, the Mapper, the Drive message.

    behaviour = Behaviour.load()            # machines/decision_making.yaml (+ drive_safe.yaml)
    behaviour.reset()
    twist = behaviour.step(percept)         # match crossings, fire `tick`, run the controller

Each step, before the tick, ``pico.situation`` comes from the crossing patterns
(``crossings.yaml`` next to the root machine). A *crossing decision* is logged each time the
Drive message changes to 0 (stop and turn) from another value:
``{"t", "type": memory.crossing, "choice": memory.turn_choice}``.

A root machine that does not use PICO's library (a user's own behaviour) runs on the core's
:class:`~pico_fsm.fsm.model.Model`, with no crossing patterns and no Mapper.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from pico_fsm.behaviour.model import Pico
from pico_fsm.config import Override
from pico_fsm.fsm.loader import LibraryRef, load_machine
from pico_fsm.fsm.model import Model
from pico_fsm.fsm.runtime import Runner
from pico_fsm.fsm.spec import MachineSpec, TransitionSpec
from pico_fsm.paths import MACHINES_DIR

ROOT_MACHINE = "decision_making.yaml"
CROSSINGS_FILE = "crossings.yaml"
LIBRARY = "pico"  # the name of PICO's library (pico_fsm.behaviour.registry)


class Behaviour(Runner):
    """Decision Making ⊃ Drive Safe on a :class:`Pico`, driven by percepts."""

    carried = (*Runner.carried, "mapper", "situation")

    def __init__(
        self,
        spec: MachineSpec,
        crossings: Any = None,
        mapper_factory: Callable[[], Any] | None = None,
        rng: np.random.Generator | None = None,
    ) -> None:
        self.crossings = crossings
        self.mapper_factory = mapper_factory
        self.rng = rng if rng is not None else np.random.default_rng(0)
        self.is_pico = spec.uses(LIBRARY)
        self._drives: dict[str, int] = {}  # state -> its Drive message (read every tick)
        super().__init__(spec)

    @classmethod
    def load(  # type: ignore[override]
        cls,
        machines_dir: Path = MACHINES_DIR,
        overrides: Sequence[Override] = (),
        rng: np.random.Generator | None = None,
        laser_geometry: Any = None,
        mapper_factory: Callable[[], Any] | None = None,
        machine: Path | None = None,
        libraries: Sequence[LibraryRef] = (),
    ) -> Behaviour:
        """Load the root machine (``machine``, default ``decision_making.yaml`` in
        ``machines_dir``) and what it includes; for PICO's behaviour also ``crossings.yaml``
        next to it and a Mapper. Raises :class:`InputError` on the first problem in any file."""
        root = Path(machine) if machine is not None else Path(machines_dir) / ROOT_MACHINE
        spec = load_machine(root, overrides, libraries)
        crossings = None
        if spec.uses(LIBRARY):
            crossings = load_crossings(root.parent / CROSSINGS_FILE, overrides, laser_geometry)
            if mapper_factory is None:
                mapper_factory = default_mapper_factory(rng)
        else:
            mapper_factory = None
        return cls(spec, crossings, mapper_factory, rng)

    # -- the core's hooks ---------------------------------------------------------------------

    def new_model(self) -> Any:
        if not self.is_pico:
            return Model()
        mapper = self.mapper_factory() if self.mapper_factory is not None else None
        pico = Pico(mapper=mapper, crossings=self.crossings)
        pico.memory.rng = self.rng
        return pico

    def reset(self) -> None:
        self.crossings_log: list[dict[str, Any]] = []
        super().reset()

    def before_tick(self) -> None:
        pico = self.model
        if self.crossings is not None:
            pico.situation = self.crossings.match(
                pico.percept, corridor_width_m=pico.memory.pattern_width_m
            )

    def on_transition(self, fired: TransitionSpec, state_before: str) -> None:
        drive_before = self._drive_of(state_before)
        if self.drive == 0 and drive_before != 0 and self.finished is None:
            mem = self.model.memory
            self.crossings_log.append(
                {"t": self.model.t, "type": mem.crossing, "choice": mem.turn_choice}
            )

    def adopt_parts(self, fresh: Runner) -> None:
        assert isinstance(fresh, Behaviour)
        self.crossings, self.is_pico = fresh.crossings, fresh.is_pico
        self._drives = {}  # the new spec's values

    # -- what the run loop and reports read --------------------------------------------------

    @property
    def pico(self) -> Any:
        """The model (a :class:`Pico` for PICO's behaviour)."""
        return self.model

    @property
    def drive(self) -> int:
        """The Drive message of the active state: 1 drive, 0 stop and turn, 2 exit crossing
        (0 for a machine without PICO's ``drive`` key)."""
        return self._drive_of(self.state)

    def _drive_of(self, state: str) -> int:
        drive = self._drives.get(state)
        if drive is None:
            value = self.spec.value_of(self._paths[state], "drive")
            drive = self._drives[state] = int(value) if value is not None else 0
        return drive


def load_crossings(
    path: Path, overrides: Sequence[Override] = (), laser_geometry: Any = None
) -> Any:
    """The crossing patterns (``pico_fsm.behaviour.crossings.CrossingPatterns``), or None when
    the file is absent (a machine can then run on situations set by hand).

    ``laser_geometry`` is the usable field of view ``(lo_rad, hi_rad)``, or a scan-like object
    (``angle_min``, ``angle_increment``, ``size`` or ``beams``); None: the Hokuyo's ±135°.
    """
    from pico_fsm.behaviour import crossings as module

    if not Path(path).is_file():
        return None
    fov = fov_of(laser_geometry, module)
    # The validated file, once per contents, overrides and field of view (an episode loads the
    # same one as the last); each caller gets its own matcher on it (it memoises per percept).
    try:
        text = Path(path).read_bytes()
        key = (str(Path(path).resolve()), repr(list(overrides)), repr(fov))
    except OSError:
        text, key = None, None
    hit = _CROSSINGS.get(key) if key is not None else None
    if hit is not None and hit[0] == text:
        return module.CrossingPatterns(hit[1], hit[2])
    if fov is None:
        patterns = module.CrossingPatterns.load(path, list(overrides))
    else:
        patterns = module.CrossingPatterns.load(path, list(overrides), fov_rad=fov)
    if key is not None:
        if len(_CROSSINGS) >= 64:
            _CROSSINGS.clear()
        _CROSSINGS[key] = (text, patterns.spec, patterns.file)
    return patterns


_CROSSINGS: dict[tuple[str, str, str], tuple[bytes | None, Any, str]] = {}


def forget_loaded() -> None:
    """Forget the machines and crossing patterns loaded so far (the live view's reload)."""
    from pico_fsm.fsm.loader import forget_loaded as forget_machines

    forget_machines()
    _CROSSINGS.clear()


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


def default_mapper_factory(rng: np.random.Generator | None) -> Callable[[], Any]:
    """A factory of fresh ``pico_fsm.behaviour.mapper.Mapper`` objects (a ``CrossingMap``)."""
    mapper_cls = importlib.import_module("pico_fsm.behaviour.mapper").Mapper
    return lambda: mapper_cls(rng=rng)
