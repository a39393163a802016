"""``pico-fsm check`` for behaviour files: every error in the machines and crossing patterns.

    errors = check_machines([Path("machines")])   # [] when valid

A directory is checked file by file: each ``*.yaml`` with top-level ``states`` is a machine
(checked on its own, includes and all), ``crossings.yaml`` goes to the crossing-pattern loader;
other YAML files (robot, perception, …) are left to their own checkers.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from pathlib import Path

from pico_fsm.config import Override, load_yaml
from pico_fsm.errors import InputError, InputErrors, Location
from pico_fsm.fsm.loader import check_machine, is_machine_file
from pico_fsm.fsm.runtime import CROSSINGS_FILE, load_crossings


def machine_files(paths: Iterable[Path]) -> list[Path]:
    """The YAML files under ``paths`` (directories expanded, sorted)."""
    out: list[Path] = []
    for p in map(Path, paths):
        out.extend(sorted(p.glob("*.yaml")) if p.is_dir() else [p])
    return out


def check_machines(paths: Sequence[Path], overrides: Sequence[Override] = ()) -> list[InputError]:
    """One-line errors (``file:line:col: message``) for the machine and crossing files."""
    errors: list[InputError] = []
    for path in machine_files(paths):
        if not path.exists():
            errors.append(InputError(Location(str(path)), "no such file or directory"))
        elif path.name == CROSSINGS_FILE:
            errors.extend(_check_crossings(path, overrides))
        else:
            try:
                doc = load_yaml(path)
            except InputError as exc:
                errors.append(exc)
                continue
            if is_machine_file(doc):
                errors.extend(check_machine(path, overrides))
    return errors


def _laser_next_to(path: Path, overrides: Sequence[Override]) -> object | None:
    # Regions must lie in the scanner's field of view: the laser of robot.yaml in the same
    # directory when there is a valid one (its own errors are robot.yaml's checker's business).
    robot = path.parent / "robot.yaml"
    if not robot.is_file():
        return None
    from pico_fsm.sim.simconfig import load_sim_config

    try:
        return load_sim_config(robot, list(overrides)).laser
    except InputError:
        return None


def _check_crossings(path: Path, overrides: Sequence[Override]) -> list[InputError]:
    try:
        load_crossings(path, overrides, _laser_next_to(path, overrides))
    except InputErrors as exc:
        return list(exc.errors)
    except InputError as exc:
        return [exc]
    return []
