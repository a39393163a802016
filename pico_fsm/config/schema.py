"""Validate plain YAML data into frozen dataclasses, with file:line:col errors.

A config section is a frozen dataclass; its fields say the keys, their types and defaults. Field
metadata may add bounds: ``field(default=0.1, metadata={"min": 0.0})``, or mark a field
``{"internal": True}`` that the loader fills and YAML may not set. Unknown keys are errors
with a did-you-mean; so are wrong types.
"""

from __future__ import annotations

import dataclasses
import difflib
import types
import typing
from collections.abc import Iterable
from typing import Any, TypeVar

from pico_fsm.config import limits
from pico_fsm.config.yamldoc import Doc, PathKey

T = TypeVar("T")


def did_you_mean(word: str, choices: Iterable[str]) -> str:
    """`` (did you mean 'x'?)`` when a close match exists, else an empty string."""
    close = difflib.get_close_matches(str(word), [str(c) for c in choices], n=1, cutoff=0.6)
    return f" (did you mean '{close[0]}'?)" if close else ""


def _type_name(tp: Any) -> str:
    origin = typing.get_origin(tp)
    if origin is typing.Literal:
        return " or ".join(repr(a) for a in typing.get_args(tp))
    if origin in (tuple, list):
        return "a list"
    if origin is dict:
        return "a mapping"
    if dataclasses.is_dataclass(tp):
        return "a mapping"
    return {int: "an integer", float: "a number", bool: "true or false", str: "a string"}.get(
        tp, getattr(tp, "__name__", str(tp))
    )


def _convert(tp: Any, value: Any, doc: Doc, path: PathKey) -> Any:
    origin = typing.get_origin(tp)
    args = typing.get_args(tp)
    if origin in (typing.Union, types.UnionType):
        if value is None and type(None) in args:
            return None
        last: Exception | None = None
        for arg in (a for a in args if a is not type(None)):
            try:
                return _convert(arg, value, doc, path)
            except Exception as exc:  # try the next alternative
                last = exc
        assert last is not None
        raise last
    if origin is typing.Literal:
        if value not in args:
            raise doc.error(
                path, f"expected {_type_name(tp)}, got {_short(value)}{did_you_mean(value, args)}"
            )
        return value
    if tp is Any:
        return value
    if dataclasses.is_dataclass(tp):
        return build(tp, doc, path)  # type: ignore[arg-type]
    if origin is tuple:
        if not isinstance(value, list):
            raise doc.error(path, f"expected a list, got {_short(value)}")
        if len(args) == 2 and args[1] is Ellipsis:
            return tuple(_convert(args[0], v, doc, (*path, i)) for i, v in enumerate(value))
        if len(value) != len(args):
            raise doc.error(path, f"expected a list of {len(args)} values, got {len(value)}")
        return tuple(
            _convert(a, v, doc, (*path, i))
            for i, (a, v) in enumerate(zip(args, value, strict=True))
        )
    if origin is list:
        if not isinstance(value, list):
            raise doc.error(path, f"expected a list, got {_short(value)}")
        return [_convert(args[0], v, doc, (*path, i)) for i, v in enumerate(value)]
    if origin is dict:
        if not isinstance(value, dict):
            raise doc.error(path, f"expected a mapping, got {_short(value)}")
        return {k: _convert(args[1], v, doc, (*path, k)) for k, v in value.items()}
    if tp is bool:
        if not isinstance(value, bool):
            raise doc.error(path, f"expected true or false, got {_short(value)}")
        return value
    if tp is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise doc.error(path, f"expected an integer, got {_short(value)}")
        if abs(value) > limits.MAX_INT:
            raise doc.error(
                path, f"integer out of range (|n| <= {limits.MAX_INT}), got {_short(value)}"
            )
        return value
    if tp is float:
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise doc.error(path, f"expected a number, got {_short(value)}")
        if not limits.is_finite_number(value) or abs(value) > limits.MAX_FLOAT:
            raise doc.error(path, f"expected a finite number, got {_short(value)}")
        return float(value)
    if tp is str:
        if not isinstance(value, str):
            raise doc.error(path, f"expected a string, got {_short(value)}")
        return value
    raise TypeError(f"unsupported config type {tp!r}")


def _short(value: Any, n: int = 60) -> str:
    """``repr(value)``, cut to ``n`` characters: an error line stays one short line."""
    text = repr(value)
    return text if len(text) <= n else text[: n - 1] + "…"


def _check_bounds(meta: Any, value: Any, doc: Doc, path: PathKey) -> None:
    lo, hi = meta.get("min"), meta.get("max")
    if isinstance(value, int | float) and not isinstance(value, bool):
        if lo is not None and value < lo:
            raise doc.error(path, f"must be >= {lo}, got {value}")
        if hi is not None and value > hi:
            raise doc.error(path, f"must be <= {hi}, got {value}")
        if meta.get("odd") and int(value) % 2 == 0:
            raise doc.error(path, f"must be odd, got {value}")


_HINTS: dict[type, dict[str, Any]] = {}


def _type_hints(cls: type) -> dict[str, Any]:
    """``typing.get_type_hints`` of a config dataclass, resolved once per process (it evaluates
    every annotation string each call: most of loading a run's files was this)."""
    hints = _HINTS.get(cls)
    if hints is None:
        hints = _HINTS[cls] = typing.get_type_hints(cls)
    return hints


def build(cls: type[T], doc: Doc, path: PathKey = ()) -> T:
    """Build the frozen dataclass ``cls`` from the mapping at ``path`` of ``doc``."""
    data = doc.get(path, None)
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise doc.error(path, f"expected a mapping, got {_short(data)}")
    hints = _type_hints(cls)
    # Fields marked {"internal": True} are filled by the loader (e.g. the file name), never by YAML.
    fields = {
        f.name: f
        for f in dataclasses.fields(cls)  # type: ignore[arg-type]
        if not f.metadata.get("internal")
    }
    for key in data:
        if key not in fields:
            raise doc.error((*path, key), f"unknown key '{key}'{did_you_mean(key, fields)}")
    kwargs: dict[str, Any] = {}
    for name, f in fields.items():
        if name in data:
            value = _convert(hints[name], data[name], doc, (*path, name))
            _check_bounds(f.metadata, value, doc, (*path, name))
            kwargs[name] = value
        elif f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING:
            raise doc.error(path, f"missing key '{name}'")
    return cls(**kwargs)
