"""Step 2: the states of a file (and of the files it includes) as :class:`StateSpec` trees;
transitions and state-valued parameters are collected in the context for step 3."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from pico_fsm.config import Doc, did_you_mean
from pico_fsm.fsm.library import StateKey
from pico_fsm.fsm.loading.calls import call, calls
from pico_fsm.fsm.loading.context import Context, RawTransition, Scope, Where
from pico_fsm.fsm.loading.read import file_scope, include_target, read_file
from pico_fsm.fsm.spec import StatePath, StateSpec

MACHINE_KEYS = ("name", "description", "library", "defaults", "initial", "states", "transitions")
STATE_KEYS = (
    "name",
    "description",
    "children",
    "states",
    "initial",
    "transitions",
    "include",
    "controller",
    "params",
    "on_enter",
    "on_exit",
    "during",
    "outcome",
)

Block = tuple[tuple[StateSpec, ...], str | None]  # the states of a block and its initial one


@dataclass
class Parser:
    ctx: Context
    _stack: list[Path] = field(default_factory=list)  # resolved files being read, outermost first

    def file(self, doc: Doc, outer: Scope, owner: StatePath) -> Block:
        """The states of a whole file: the root, or an included one (its states become
        ``owner``'s children)."""
        self.ctx.check_keys(doc, (), MACHINE_KEYS)
        scope = file_scope(self.ctx, doc, outer)
        self._stack.append(Path(doc.file).resolve())
        try:
            return self.block(doc, (), owner, scope)
        finally:
            self._stack.pop()

    def block(self, doc: Doc, path: Where, owner: StatePath, scope: Scope) -> Block:
        """``states``/``initial``/``transitions`` of the mapping at ``path``."""
        ctx = self.ctx
        data = doc.get(path)
        key = "children" if "children" in data else "states"
        items = data.get(key)
        if not isinstance(items, list) or not items:
            where = (*path, key) if key in data else path
            ctx.err(doc, where, "expected a non-empty list of states")
            return (), None
        states: list[StateSpec] = []
        seen: dict[str, int] = {}
        for i, _ in enumerate(items):
            st = self.state(doc, (*path, key, i), owner, scope)
            if st is None:
                continue
            if st.name in seen:
                message = f"duplicate state '{st.name}' (first at line {seen[st.name]})"
                ctx.err(doc, (*path, key, i), message)
                continue
            seen[st.name] = st.where.line
            states.append(st)
        initial = None
        if "initial" in data:
            initial = ctx.name_value(doc, (*path, "initial"), "initial state")
            if initial is not None and initial not in seen:
                message = f"unknown initial state '{initial}'{did_you_mean(initial, seen)}"
                ctx.err(doc, (*path, "initial"), message)
                initial = None
        transitions = data.get("transitions", [])
        if not isinstance(transitions, list):
            ctx.err(doc, (*path, "transitions"), "expected a list of transitions")
        else:
            for i, _ in enumerate(transitions):
                at = (*path, "transitions", i)
                ctx.transitions.append(RawTransition(doc, at, owner, len(ctx.transitions), scope))
        return tuple(states), initial

    def state(self, doc: Doc, path: Where, parent: StatePath, scope: Scope) -> StateSpec | None:
        ctx = self.ctx
        data = doc.get(path)
        if isinstance(data, str | bool):
            name = ctx.state_name(doc, path)
            return None if name is None else StateSpec(name, (*parent, name), doc.where(path))
        if not isinstance(data, dict):
            ctx.err(doc, path, f"a state must be a name or a mapping, got {data!r}")
            return None
        app_keys = scope.catalog.state_keys()
        ctx.check_keys(doc, path, (*STATE_KEYS, *app_keys))
        if "name" not in data:
            ctx.err(doc, path, "state without a 'name'")
            return None
        name = ctx.state_name(doc, (*path, "name"))
        if name is None:
            return None
        me = (*parent, name)
        keys = {
            k: v
            for k, v in data.items()
            if k in app_keys and self.state_key_ok(doc, (*path, k), app_keys[k], v)
        }
        controller = None
        if "controller" in data:
            controller = call(
                ctx, scope, doc, (*path, "controller"), "controller", me, (*path, "params")
            )
        elif "params" in data:
            ctx.err(doc, (*path, "params"), "'params' without a 'controller' to give them to")
        outcome = data.get("outcome")
        if outcome is not None and not isinstance(outcome, str):
            message = f"outcome must be a word like exit/stuck/timeout, got {outcome!r}"
            ctx.err(doc, (*path, "outcome"), message)
            outcome = None
        children: tuple[StateSpec, ...] = ()
        initial = None
        include = None
        if "include" in data:
            if "children" in data or "states" in data:
                message = "a state has either 'include' or 'children', not both"
                ctx.err(doc, (*path, "include"), message)
            else:
                include = data["include"]
                children, initial = self.include(doc, (*path, "include"), me, scope)
        elif "children" in data or "states" in data:
            children, initial = self.block(doc, path, me, scope)
        elif "initial" in data or "transitions" in data:
            key = "initial" if "initial" in data else "transitions"
            ctx.err(doc, (*path, key), f"'{key}' on a state without children")
        if outcome is not None and children:
            ctx.err(doc, (*path, "outcome"), "only a state without children can be final")
        return StateSpec(
            name=name,
            path=me,
            where=doc.where(path),
            description=str(data.get("description", "")),
            keys=keys,
            controller=controller,
            on_enter=calls(ctx, scope, doc, (*path, "on_enter"), "action", me),
            on_exit=calls(ctx, scope, doc, (*path, "on_exit"), "action", me),
            during=calls(ctx, scope, doc, (*path, "during"), "action", me),
            children=children,
            initial=initial,
            outcome=outcome,
            include=str(include) if include is not None else None,
        )

    def state_key_ok(self, doc: Doc, path: Where, key: StateKey, value: Any) -> bool:
        if key.values is None:
            return True
        # issue 14: a list or mapping is no key of values (it is unhashable: no TypeError)
        hashable = isinstance(value, int | float | str) and not isinstance(value, bool)
        if hashable and value in key.values:
            return True
        options = ", ".join(f"{k} {v}" for k, v in key.values.items())
        self.ctx.err(doc, path, f"{key.name} must be one of {options}; got {value!r}")
        return False

    def include(self, doc: Doc, path: Where, me: StatePath, scope: Scope) -> Block:
        target = include_target(self.ctx, doc, path, self._stack)
        sub = None if target is None else read_file(self.ctx, target)
        if sub is None:
            return (), None
        return self.file(sub, scope, me)
