"""Step 3: state references, once every state is known: transitions' sources and destinations
(relative to the state whose file or block declares them, else absolute full names; ``'*'``;
``X.history``) and state-valued parameters."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from pico_fsm.config import Doc, did_you_mean
from pico_fsm.fsm.loading.calls import calls
from pico_fsm.fsm.loading.context import Context, RawTransition, Where
from pico_fsm.fsm.spec import StatePath, StateSpec, TransitionSpec, full_name

TRANSITION_KEYS = (
    "name",
    "trigger",
    "source",
    "dest",
    "conditions",
    "unless",
    "before",
    "after",
    "description",
)
WILDCARD = "*"
HISTORY = "history"  # dest: history / dest: DriveSafe.history (shallow history, see builder)


@dataclass
class StateIndex:
    """Every state of the machine by its path."""

    states: tuple[StateSpec, ...]
    by_path: dict[StatePath, StateSpec] = field(init=False)

    def __post_init__(self) -> None:
        self.by_path = {}
        todo = list(self.states)
        while todo:
            st = todo.pop(0)
            self.by_path[st.path] = st
            todo[:0] = st.children  # parents before children, in file order

    def resolve(
        self, ctx: Context, doc: Doc, path: Where, name: str, owner: StatePath, what: str
    ) -> StatePath | None:
        """A state reference: relative to ``owner``, else an absolute full name."""
        for base in (owner, ()):
            candidate = (*base, *name.split("_"))
            if candidate in self.by_path:
                return candidate
        visible = [full_name(p[len(owner) :]) for p in self.by_path if p[: len(owner)] == owner]
        visible += [full_name(p) for p in self.by_path]
        ctx.err(doc, path, f"unknown {what} state '{name}'{did_you_mean(name, visible)}")
        return None

    def history_of(
        self, ctx: Context, doc: Doc, path: Where, name: str, owner: StatePath
    ) -> StatePath | None:
        """``X.history``: the compound X's shallow history; ``history``: this file's compound."""
        if name == HISTORY:
            return owner
        compound = self.resolve(ctx, doc, path, name[: -len(HISTORY) - 1], owner, "dest")
        if compound is not None and not self.by_path[compound].children:
            ctx.err(doc, path, f"'{full_name(compound)}' has no children: it has no history")
            return None
        return compound


def transitions(ctx: Context, index: StateIndex) -> tuple[TransitionSpec, ...]:
    """Every collected transition; a file's before those of the files (and blocks) it includes
    (the builder's priority order)."""
    out: list[TransitionSpec] = []
    for i, raw in enumerate(sorted(ctx.transitions, key=lambda r: (len(r.owner), r.order))):
        raw.order = i
        out.extend(transition(ctx, index, raw))
    return tuple(out)


def transition(ctx: Context, index: StateIndex, raw: RawTransition) -> list[TransitionSpec]:
    doc, path, owner = raw.doc, raw.path, raw.owner
    data = doc.get(path)
    if not isinstance(data, dict):
        ctx.err(doc, path, f"a transition must be a mapping, got {data!r}")
        return []
    ctx.check_keys(doc, path, TRANSITION_KEYS)
    trigger = (
        "tick" if "trigger" not in data else ctx.name_value(doc, (*path, "trigger"), "trigger")
    )
    for required in ("dest", "source"):
        if required not in data:
            ctx.err(doc, path, f"transition without a '{required}'")
            return []
    dest_name = ctx.name_value(doc, (*path, "dest"), "dest")
    dest, history = None, False
    if dest_name is not None and (dest_name == HISTORY or dest_name.endswith("." + HISTORY)):
        dest, history = index.history_of(ctx, doc, (*path, "dest"), dest_name, owner), True
    elif dest_name:
        dest = index.resolve(ctx, doc, (*path, "dest"), dest_name, owner, "dest")
    sources = _sources(ctx, index, doc, path, data["source"], owner)
    kw = {
        k: calls(
            ctx,
            raw.scope,
            doc,
            (*path, k),
            "condition" if k in ("conditions", "unless") else "action",
            owner,
        )
        for k in ("conditions", "unless", "before", "after")
    }
    if dest is None or trigger is None:
        return []
    name = data.get("name")
    line = doc.where(path).line
    base = Path(doc.file).name
    out = []
    for label, src, wild in sources:
        if not wild and index.by_path[src].final:
            ctx.err(doc, path, f"'{label}' is a final state: no transition can leave it")
            continue
        out.append(
            TransitionSpec(
                id=f"{base}:{line} {label}→{dest_name}",
                trigger=trigger,
                source=src,
                dest=dest,
                where=doc.where(path),
                scope=owner,
                description=str(data.get("description", "")),
                name=str(name) if name is not None else None,
                wildcard=wild,
                history=history,
                order=raw.order,
                **kw,
            )
        )
    return out


def _sources(
    ctx: Context, index: StateIndex, doc: Doc, path: Where, value: object, owner: StatePath
) -> list[tuple[str, StatePath, bool]]:
    """(as written, resolved path, wildcard) for a ``source``: a name, a list, or ``'*'``."""
    if isinstance(value, list):
        paths: list[Where] = [(*path, "source", i) for i in range(len(value))]
    else:
        paths = [(*path, "source")]
    out: list[tuple[str, StatePath, bool]] = []
    for sp in paths:
        s = ctx.name_value(doc, sp, "source")
        if s == WILDCARD:
            out.append((s, owner, True))
        elif s is not None:
            r = index.resolve(ctx, doc, sp, s, owner, "source")
            if r is not None:
                out.append((s, r, False))
    return out


def state_refs(ctx: Context, index: StateIndex) -> None:
    """State-valued parameters, as full names."""
    for ref in ctx.state_refs:
        found = index.resolve(ctx, ref.doc, ref.path, ref.name, ref.owner, "parameter")
        if found is not None:
            ref.out[ref.key] = full_name(found)
