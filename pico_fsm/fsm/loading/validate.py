"""Step 4: whole-machine checks on a built spec (run only when the parts were sound)."""

from __future__ import annotations

from pico_fsm.errors import InputError
from pico_fsm.fsm.spec import MachineSpec, full_name


def missing_controllers(spec: MachineSpec) -> list[InputError]:
    """Every leaf that runs must have a controller, its own or a parent's."""
    return [
        InputError(st.where, f"state '{st.name}' has no controller (give it one, or its parent)")
        for st in spec.leaves()
        if not st.final and spec.controller_of(st.path) is None
    ]


def unreachable_states(spec: MachineSpec) -> list[InputError]:
    """States no chain of transitions enters from the initial state (the topmost of each such
    subtree only)."""
    start = spec.initial_leaf()
    seen = {start}
    todo = [start]
    while todo:
        leaf = todo.pop()
        for t in spec.transitions_for_leaf(leaf):
            dests = [c.path for c in spec.children_of(t.dest)] if t.history else [t.dest]
            for nxt in map(spec.initial_leaf, dests):
                if nxt not in seen:
                    seen.add(nxt)
                    todo.append(nxt)
    reached = {p[:n] for p in seen for n in range(1, len(p) + 1)}
    return [
        InputError(
            st.where,
            f"state '{st.name}' is unreachable from the initial state '{full_name(start)}'",
        )
        for st in spec.iter_states()
        if st.path not in reached and st.path[:-1] in reached | {()}
    ]
