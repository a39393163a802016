"""Read a machine YAML file (and the files it includes) into a validated :class:`MachineSpec`.

The file is in the shape transitions' ``HierarchicalMachine`` takes, plus a few keys it lacks::

    name: DriveSafe                  # machine name, used in logs
    description: ...
    library: [pico_fsm.behaviour.library, my_lib.py]   # where the names below come from
    defaults:                        # parameters of a callable for every use in this file
      clear_of_walls: {margin_m: 0.1}
    initial: Normal
    states:
      - name: Normal                 # CamelCase: transitions joins nested names with '_'
        drive: 1                     # a state key of PICO's library: the Drive message
        controller: follow_corridor  # registered controller producing the Twist
        params: {beta: 2.0}          # its parameters
        on_enter: [remember_width]   # actions: a name, or {name, params}
        on_exit: []
        during: [calibrate_heading]  # actions run every tick while the state is active
      - name: DriveSafe
        include: drive_safe.yaml     # the included file's states become the children
      - name: Inline
        initial: A
        children: [...]              # or 'states'; may carry their own 'transitions'
      - name: Exit
        outcome: exit                # a final state; what Behaviour.finished reports
    transitions:
      - name: ToSafety               # optional; lets --set address the element
        trigger: tick                # default tick
        source: [Normal, EnterCrossing]   # a name, a list, or '*' (every non-final state in scope)
        dest: Safety                 # or X.history / history: the child of X exited last
        conditions: [{name: wall_too_close, params: {safety_distance_m: 0.25}}]
        unless: [...]
        before: [...]
        after: [...]

Everything is checked here, before anything runs: unknown keys, state names in transitions, the
names and parameters of conditions/actions/controllers against the file's libraries
(:mod:`pico_fsm.fsm.libraries`; an included file also sees its includer's), duplicate and
unreachable states. State references in a file are relative to the state that includes (or
contains) it, or absolute full names (``DriveSafe_EnterCrossing``).

The steps (read, parse, resolve, validate) are the modules of :mod:`pico_fsm.fsm.loading`; this
module runs them and builds the :class:`MachineSpec` once, from their results.
"""

from __future__ import annotations

import os
from collections.abc import Iterable, Sequence
from pathlib import Path

from pico_fsm.config import Doc, Override
from pico_fsm.errors import InputError
from pico_fsm.fsm.libraries import Catalog
from pico_fsm.fsm.loading import resolve, validate
from pico_fsm.fsm.loading.context import Context
from pico_fsm.fsm.loading.parse import Parser
from pico_fsm.fsm.loading.read import LibraryRef, command_line_scope, read_file
from pico_fsm.fsm.spec import MachineSpec

__all__ = ["LibraryRef", "check_machine", "forget_loaded", "is_machine_file", "load_machine"]


def load_machine(
    path: str | Path, overrides: Iterable[Override] = (), libraries: Sequence[LibraryRef] = ()
) -> MachineSpec:
    """Load and validate a machine file. Raises the first :class:`InputError` found.

    ``libraries`` are used besides those the file names (``--library``; strings are resolved
    against the working directory)."""
    given = list(overrides)
    key = _cache_key(Path(path), given, libraries)
    hit = _LOADED.get(key) if key is not None else None
    if hit is not None and _unchanged(hit[1]):
        return hit[0]
    spec, errors = _load(Path(path), given, libraries)
    if errors:
        raise errors[0]
    assert spec is not None
    if key is not None:
        if len(_LOADED) >= _LOADED_MAX:
            _LOADED.clear()
        _LOADED[key] = (spec, _contents(spec.files))
    return spec


# Machines loaded in this process, by (file, overrides, libraries, working directory), each with
# the contents of every file it was read from: an episode loads the same machine as the last
# one (a scenario's seeds and widths, a replay after exploring), and a spec is an immutable
# value, so it is reused while its files read the same. (Library modules are imported once per
# process anyway, ``libraries._FILE_MODULES``.)
_LOADED: dict[tuple[str, ...], tuple[MachineSpec, tuple[tuple[str, bytes | None], ...]]] = {}
_LOADED_MAX = 64


def forget_loaded() -> None:
    """Forget the machines loaded so far: the next :func:`load_machine` reads its files again
    (the live view's reload asks for that, whether or not they changed)."""
    _LOADED.clear()


def _cache_key(
    path: Path, overrides: list[Override], libraries: Sequence[LibraryRef]
) -> tuple[str, ...] | None:
    if not all(isinstance(lib, str) for lib in libraries):
        return None  # a Library object: no stable key
    try:
        where = (str(path.resolve()), os.getcwd())
    except OSError:
        return None
    return (*where, repr(overrides), repr(list(libraries)))


def _contents(files: Iterable[str]) -> tuple[tuple[str, bytes | None], ...]:
    def read(file: str) -> bytes | None:
        try:
            return Path(file).read_bytes()
        except OSError:
            return None

    return tuple((f, read(f)) for f in files)


def _unchanged(snapshot: tuple[tuple[str, bytes | None], ...]) -> bool:
    return (
        all(data is not None for _, data in snapshot)
        and _contents(f for f, _ in snapshot) == snapshot
    )


def check_machine(
    path: str | Path, overrides: Iterable[Override] = (), libraries: Sequence[LibraryRef] = ()
) -> list[InputError]:
    """Every error in a machine file (and its includes), in file order; [] when valid."""
    return _load(Path(path), list(overrides), libraries)[1]


def is_machine_file(doc: Doc) -> bool:
    """Whether a YAML document looks like a machine (it has top-level ``states``)."""
    return isinstance(doc.data, dict) and "states" in doc.data


def _load(
    path: Path, overrides: list[Override], libraries: Sequence[LibraryRef]
) -> tuple[MachineSpec | None, list[InputError]]:
    ctx = Context(overrides)
    spec = _spec(ctx, path, libraries)
    if spec is not None and not ctx.errors:  # whole-machine checks only on a sound machine
        ctx.errors += validate.missing_controllers(spec)
        ctx.errors += validate.unreachable_states(spec)
    ctx.errors.sort(key=lambda e: (e.location.file, e.location.line, e.location.col))
    return (None if ctx.errors else spec), ctx.errors


def _spec(ctx: Context, path: Path, libraries: Sequence[LibraryRef]) -> MachineSpec | None:
    doc = read_file(ctx, path)
    if doc is None:
        return None
    name = doc.data.get("name", path.stem)
    if not isinstance(name, str):
        ctx.err(doc, ("name",), f"machine name must be a string, got {name!r}")
        name = path.stem
    states, initial = Parser(ctx).file(doc, command_line_scope(ctx, libraries), ())
    if not states:
        return None
    index = resolve.StateIndex(states)
    transitions = resolve.transitions(ctx, index)
    resolve.state_refs(ctx, index)
    return MachineSpec(
        name=name,
        file=str(path),
        initial=initial or states[0].name,
        states=states,
        transitions=transitions,
        description=str(doc.data.get("description", "")),
        files=tuple(ctx.files),
        libraries=tuple(ctx.libraries),
        state_keys=Catalog.of(ctx.libraries).state_keys(),
    )
