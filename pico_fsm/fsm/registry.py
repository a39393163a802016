"""Name-based registries of the callables the YAML machines refer to.

    @condition("wall_too_close")
    def wall_too_close(pico: Pico, safety_distance_m: float = 0.25) -> bool: ...

    @controller("follow_corridor")
    def follow_corridor(pico: Pico, beta: float = 2.0, gain: float = 1.0, ...) -> Twist: ...

    @action("remember_width")
    def remember_width(pico: Pico) -> None: ...

Every callable takes the model (``pico_fsm.behaviour.model.Pico``) first; the rest of its keyword
parameters, with their type hints and defaults, are what YAML ``params`` may set. The loader checks
names and parameters against these signatures when a file is loaded, before anything runs.
"""

from __future__ import annotations

import inspect
import typing
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, NewType

KINDS = ("condition", "action", "controller")


@dataclass(frozen=True)
class Entry:
    kind: str
    name: str
    fn: Callable[..., Any]
    params: dict[str, tuple[Any, Any]]  # name -> (type, default or inspect.Parameter.empty)
    doc: str


# A parameter annotated ``StateName`` names a state of the machine: the loader checks it exists
# (relative to the declaring file, like transition sources) and passes the full nested name.
StateName = NewType("StateName", str)


_REGISTRY: dict[str, dict[str, Entry]] = {k: {} for k in KINDS}


def _register(kind: str, name: str) -> Callable[[Callable[..., Any]], Callable[..., Any]]:
    def deco(fn: Callable[..., Any]) -> Callable[..., Any]:
        if name in _REGISTRY[kind]:
            raise ValueError(f"{kind} '{name}' registered twice")
        hints = typing.get_type_hints(fn)
        sig = inspect.signature(fn)
        params = {
            p.name: (hints.get(p.name, Any), p.default)
            for p in list(sig.parameters.values())[1:]
            if p.kind in (p.KEYWORD_ONLY, p.POSITIONAL_OR_KEYWORD)
        }
        doc = (inspect.getdoc(fn) or "").split("\n\n")[0].replace("\n", " ")
        _REGISTRY[kind][name] = Entry(kind, name, fn, params, doc)
        return fn

    return deco


def condition(name: str) -> Callable[[Callable[..., Any]], Callable[..., Any]]:
    return _register("condition", name)


def action(name: str) -> Callable[[Callable[..., Any]], Callable[..., Any]]:
    return _register("action", name)


def controller(name: str) -> Callable[[Callable[..., Any]], Callable[..., Any]]:
    return _register("controller", name)


def _load_builtin() -> None:
    # Importing these registers the bundled conditions, actions and controllers: the machine-level
    # ones (fsm.builtins) and the behaviour library. A missing library (a stripped-down install)
    # leaves only the builtins; any other import error is a real bug and propagates.
    import pico_fsm.fsm.builtins  # noqa: F401

    try:
        import pico_fsm.behaviour.library  # noqa: F401
    except ModuleNotFoundError as exc:
        if exc.name != "pico_fsm.behaviour.library":
            raise


def entries(kind: str) -> dict[str, Entry]:
    _load_builtin()
    return _REGISTRY[kind]


def lookup(kind: str, name: str) -> Entry | None:
    return entries(kind).get(name)
