"""Conditions, actions and controllers: each name looked up in the file's libraries, each
parameter checked against the callable's signature (a file's ``defaults:`` first)."""

from __future__ import annotations

from typing import Any

from pico_fsm.config import Doc, did_you_mean
from pico_fsm.config.schema import _convert
from pico_fsm.errors import InputError
from pico_fsm.fsm.libraries import LookupProblem
from pico_fsm.fsm.library import EMPTY, Entry, StateName
from pico_fsm.fsm.loading.context import Context, Scope, StateRef, Where
from pico_fsm.fsm.spec import CallSpec, StatePath

CALL_KEYS = ("name", "params")


def calls(
    ctx: Context, scope: Scope, doc: Doc, path: Where, kind: str, owner: StatePath
) -> tuple[CallSpec, ...]:
    """A list of calls (or one call, or nothing) at ``path``."""
    value = doc.get(path)
    if value is None:
        return ()
    if not isinstance(value, list):
        one = call(ctx, scope, doc, path, kind, owner)
        return (one,) if one else ()
    found = [call(ctx, scope, doc, (*path, i), kind, owner) for i in range(len(value))]
    return tuple(c for c in found if c is not None)


def call(
    ctx: Context,
    scope: Scope,
    doc: Doc,
    path: Where,
    kind: str,
    owner: StatePath,
    params_path: Where | None = None,
) -> CallSpec | None:
    """One call: a name, or ``{name, params}``; a controller's params are beside it
    (``params_path``)."""
    value = doc.get(path)
    if isinstance(value, dict):
        ctx.check_keys(doc, path, CALL_KEYS)
        if "name" not in value:
            ctx.err(doc, path, f"{kind} without a 'name'")
            return None
        name_path, params_path = (*path, "name"), (*path, "params")
    else:
        name_path = path
    name = ctx.name_value(doc, name_path, f"{kind} name")
    if name is None:
        return None
    try:
        entry = scope.catalog.lookup(kind, name)
    except LookupProblem as exc:
        ctx.err(doc, name_path, str(exc))
        return None
    raw = doc.get(params_path) if params_path else None
    if raw is None:
        raw = {}
    if not isinstance(raw, dict):
        assert params_path is not None
        ctx.err(doc, params_path, f"params must be a mapping, got {raw!r}")
        return None
    params: dict[str, Any] = {}
    given = scope.defaults.get(name) or scope.defaults.get(entry.qualified)
    if given is not None:  # the file's defaults first; the call's own params override them
        ddoc, dpath = given
        dflt = {k: v for k, v in ddoc.get(dpath).items() if k not in raw}
        params = _params(ctx, ddoc, dpath, entry, dflt, owner, check_required=False)
    params = _params(ctx, doc, params_path or path, entry, raw, owner, into=params)
    shown = tuple(k for k, (hint, _) in entry.params.items() if hint is StateName)
    return CallSpec(kind, name, params, doc.where(name_path), shown, entry)


def _params(
    ctx: Context,
    doc: Doc,
    path: Where,
    entry: Entry,
    raw: dict[str, Any],
    owner: StatePath,
    check_required: bool = True,
    into: dict[str, Any] | None = None,
) -> dict[str, Any]:
    # ``into``: the parameters the file's defaults gave (filled in place: state references are
    # resolved into it later, by resolve.state_refs).
    out: dict[str, Any] = {} if into is None else into
    have = set(out)
    for key, value in raw.items():
        if key not in entry.params:
            known = ", ".join(entry.params) or "none"
            ctx.err(
                doc,
                (*path, key),
                f"unknown parameter '{key}' of {entry.kind} "
                f"'{entry.name}'{did_you_mean(key, entry.params)} (it takes: {known})",
            )
            continue
        hint, _default = entry.params[key]
        try:
            if hint is StateName:
                name = ctx.name_value(doc, (*path, key), "state name")
                if name is not None:
                    ctx.state_refs.append(StateRef(doc, (*path, key), name, owner, out, key))
            else:
                out[key] = _convert(hint, value, doc, (*path, key))
        except InputError as exc:
            ctx.errors.append(
                InputError(
                    exc.location, f"parameter '{key}' of {entry.kind} '{entry.name}': {exc.message}"
                )
            )
        except TypeError:  # a hint the schema cannot check (e.g. a class): pass the value as is
            out[key] = value
    for key, (_hint, default) in entry.params.items():
        if not check_required or key in have:
            continue
        if default is EMPTY and key not in raw:
            ctx.err(doc, path, f"{entry.kind} '{entry.name}' needs parameter '{key}'")
    return out
