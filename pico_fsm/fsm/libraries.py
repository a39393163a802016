"""Finding the libraries a machine file names, and looking names up in them.

A machine file's top-level ``library:`` lists what it uses; each entry is

- a ``.py`` file, relative to the YAML file (``my_lib.py``, ``lib/walk.py``),
- a dotted module path (``mypkg.walk``), or
- the name of an entry point in the group ``pico_fsm.libraries`` that an installed package
  offers (``[project.entry-points."pico_fsm.libraries"] walk = "mypkg.walk:library"``).

The module must define ``library = Library("name")``. The libraries of a file apply to it and to
the files it includes; ``--library`` adds more for one invocation. The core library ``fsm``
(:mod:`pico_fsm.fsm.builtins`) is always there. A name found in two libraries is ambiguous:
write it qualified, ``walk.stop``.
"""

from __future__ import annotations

import functools
import hashlib
import importlib
import importlib.metadata
import importlib.util
import sys
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from types import ModuleType

from pico_fsm.config import did_you_mean
from pico_fsm.fsm.library import Entry, Library, StateKey

ENTRY_POINT_GROUP = "pico_fsm.libraries"
_FILE_MODULES: dict[Path, ModuleType] = {}  # a library file is imported once per process


class LibraryError(Exception):
    """A library reference that cannot be loaded (the caller adds file:line:col)."""


def load_library(ref: str | Library, base_dir: Path = Path()) -> Library:
    """The :class:`Library` behind ``ref``: a library itself, a ``.py`` file relative to
    ``base_dir``, an entry point of ``pico_fsm.libraries``, or a dotted module path."""
    if isinstance(ref, Library):
        return ref
    if not isinstance(ref, str) or not ref.strip():
        raise LibraryError(f"a library is a module path or a .py file, got {ref!r}")
    if ref.endswith(".py") or "/" in ref or "\\" in ref:
        return _library_of(_import_file(base_dir / ref, ref), ref)
    points = _entry_points(tuple(sys.path))
    if ref in points:
        try:
            obj = points[ref].load()
        except Exception as exc:  # the package's own bug: say which and why, in one line
            raise LibraryError(
                f"library '{ref}' (entry point) failed to load: {_one_line(exc)}"
            ) from None
        return obj if isinstance(obj, Library) else _library_of(obj, ref)
    try:
        module = importlib.import_module(ref)
    except ModuleNotFoundError as exc:
        if exc.name is not None and ref.startswith(exc.name):
            raise LibraryError(
                f"no library module '{ref}'{did_you_mean(ref, points)}"
                " (a dotted module path, a .py file, or an installed entry point)"
            ) from None
        raise LibraryError(f"library '{ref}' failed to import: {_one_line(exc)}") from None
    except Exception as exc:
        raise LibraryError(f"library '{ref}' failed to import: {_one_line(exc)}") from None
    return _library_of(module, ref)


@functools.lru_cache(maxsize=8)
def _entry_points(path: tuple[str, ...]) -> dict[str, importlib.metadata.EntryPoint]:
    """The group's entry points by name, looked up once per ``sys.path`` (the lookup reads
    every installed distribution's metadata: most of loading a machine was this)."""
    return {ep.name: ep for ep in importlib.metadata.entry_points(group=ENTRY_POINT_GROUP)}


def _import_file(path: Path, ref: str) -> ModuleType:
    path = path.resolve()
    if path in _FILE_MODULES:
        return _FILE_MODULES[path]
    if not path.is_file():
        raise LibraryError(f"library file '{ref}' not found (looked at {path})")
    # A unique module name per file, so two users' lib.py never shadow each other.
    name = "pico_fsm_user_" + hashlib.sha1(str(path).encode()).hexdigest()[:12] + "_" + path.stem
    spec = importlib.util.spec_from_file_location(name, path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module  # dataclasses and typing look the module up while it executes
    try:
        spec.loader.exec_module(module)
    except Exception as exc:
        del sys.modules[name]
        raise LibraryError(f"library file '{ref}' failed to import: {_one_line(exc)}") from None
    _FILE_MODULES[path] = module
    return module


def _library_of(module: object, ref: str) -> Library:
    lib = getattr(module, "library", None)
    if not isinstance(lib, Library):
        raise LibraryError(
            f"'{ref}' defines no 'library = Library(\"name\")' (from pico_fsm.fsm import Library)"
        )
    return lib


def _one_line(exc: BaseException) -> str:
    return f"{type(exc).__name__}: {' '.join(str(exc).split())}"


class LookupProblem(Exception):
    """A name that is unknown or ambiguous in a catalog (the caller adds file:line:col).

    The message may be given as a function, composed when the message is read: a caller that
    only asks whether a name resolves (the loader tries every kind for a ``defaults:`` name)
    pays for no did-you-mean search."""

    def __init__(self, message: str | Callable[[], str]) -> None:
        super().__init__()
        self._message = message

    def __str__(self) -> str:
        if not isinstance(self._message, str):
            self._message = self._message()
        return self._message

    def __repr__(self) -> str:
        return f"LookupProblem({str(self)!r})"


@dataclass(frozen=True)
class Catalog:
    """The libraries in scope for one file: the core library first, then the file's own."""

    libraries: tuple[Library, ...]

    @classmethod
    def of(cls, libraries: Iterable[Library]) -> Catalog:
        from pico_fsm.fsm.builtins import library as core

        out: list[Library] = [core]
        for lib in libraries:
            if all(lib is not have for have in out):
                out.append(lib)
        return cls(tuple(out))

    def plus(self, libraries: Sequence[Library]) -> Catalog:
        return Catalog.of((*self.libraries, *libraries))

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(lib.name for lib in self.libraries)

    def lookup(self, kind: str, name: str) -> Entry:
        """The entry ``name`` (or ``library.name``) names; :class:`LookupProblem` otherwise."""
        lib_name, _, short = name.rpartition(".")
        if lib_name:
            libs = [lib for lib in self.libraries if lib.name == lib_name]
            if not libs:
                raise LookupProblem(
                    f"no library '{lib_name}' in this file's libraries"
                    f"{did_you_mean(lib_name, self.names)} (it has: {', '.join(self.names)})"
                )
            found = [e for lib in libs if (e := lib.lookup(kind, short)) is not None]
        else:
            found = [e for lib in self.libraries if (e := lib.lookup(kind, name)) is not None]
        if not found:
            raise LookupProblem(
                lambda: f"unknown {kind} '{name}'{did_you_mean(name, self.known(kind))}"
            )
        if len(found) > 1:
            options = " or ".join(f"'{e.qualified}'" for e in found)
            raise LookupProblem(f"{kind} '{name}' is in several libraries: write {options}")
        return found[0]

    def known(self, kind: str) -> list[str]:
        return [n for lib in self.libraries for n in lib.entries[kind]] + [
            e.qualified for lib in self.libraries for e in lib.entries[kind].values()
        ]

    def state_keys(self) -> dict[str, StateKey]:
        keys: dict[str, StateKey] = {}
        for lib in self.libraries:
            for key in lib.state_keys.values():
                keys.setdefault(key.name, key)
        return keys
