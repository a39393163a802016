"""A layered layout of a machine's states, for drawing them without graphviz (the live view).

Each state is a box; a compound state's box holds its children's. Siblings are laid in rows by
their distance from the initial one over the transitions between their subtrees. Pure geometry in
diagram units: nothing here draws (:mod:`pico_fsm.viz.live` does).
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Sequence
from dataclasses import dataclass

from pico_fsm.fsm.spec import MachineSpec, StatePath, StateSpec

LEAF_W, LEAF_H = 2.6, 0.8  # diagram units
GAP_X, GAP_Y, PAD, TITLE_H = 0.4, 0.7, 0.25, 0.5
MAX_PER_ROW = 3


@dataclass(frozen=True)
class Box:
    x: float  # lower-left corner
    y: float
    w: float
    h: float

    @property
    def centre(self) -> tuple[float, float]:
        return self.x + self.w / 2, self.y + self.h / 2

    def moved(self, dx: float, dy: float) -> Box:
        return Box(self.x + dx, self.y + dy, self.w, self.h)


def _layers(
    states: Sequence[StateSpec], parent: StatePath, edges: Sequence[tuple[StatePath, StatePath]]
) -> list[list[StateSpec]]:
    """Siblings in rows by their distance from the initial one (breadth-first over the edges
    between their subtrees); unreachable ones last; at most MAX_PER_ROW a row."""
    n = len(parent)
    names = [s.name for s in states]
    adj: dict[str, set[str]] = {name: set() for name in names}
    for src, dst in edges:
        if src[:n] == parent and dst[:n] == parent and len(src) > n and len(dst) > n:
            a, b = src[n], dst[n]
            if a != b and a in adj and b in adj:
                adj[a].add(b)
    depth = {names[0]: 0}
    queue = deque([names[0]])
    while queue:
        cur = queue.popleft()
        for nxt in sorted(adj[cur], key=names.index):
            if nxt not in depth:
                depth[nxt] = depth[cur] + 1
                queue.append(nxt)
    last = max(depth.values()) + 1
    rows: dict[int, list[StateSpec]] = {}
    for s in states:
        rows.setdefault(depth.get(s.name, last), []).append(s)
    out: list[list[StateSpec]] = []
    for key in sorted(rows):
        row = rows[key]
        out += [row[i : i + MAX_PER_ROW] for i in range(0, len(row), MAX_PER_ROW)]
    return out


def _place(
    states: Sequence[StateSpec],
    parent: StatePath,
    initial: str | None,
    edges: Sequence[tuple[StatePath, StatePath]],
) -> tuple[float, float, dict[StatePath, Box]]:
    """(width, height, boxes relative to this block's lower-left corner)."""
    first = next((s for s in states if s.name == initial), states[0])
    ordered = [first] + [s for s in states if s is not first]
    sizes: dict[StatePath, tuple[float, float, dict[StatePath, Box]]] = {}
    for s in ordered:
        if s.children:
            w, h, inner = _place(s.children, s.path, s.initial, edges)
            sizes[s.path] = (w + 2 * PAD, h + PAD + TITLE_H, inner)
        else:
            sizes[s.path] = (LEAF_W, LEAF_H, {})
    rows = _layers(ordered, parent, edges)
    row_w = [sum(sizes[s.path][0] for s in r) + GAP_X * (len(r) - 1) for r in rows]
    row_h = [max(sizes[s.path][1] for s in r) for r in rows]
    width = max(row_w)
    height = sum(row_h) + GAP_Y * (len(rows) - 1)
    boxes: dict[StatePath, Box] = {}
    top = height
    for r, rw, rh in zip(rows, row_w, row_h, strict=True):
        x = (width - rw) / 2
        for s in r:
            w, h, inner = sizes[s.path]
            box = Box(x, top - rh + (rh - h) / 2, w, h)
            boxes[s.path] = box
            for path, b in inner.items():
                boxes[path] = b.moved(box.x + PAD, box.y + PAD)
            x += w + GAP_X
        top -= rh + GAP_Y
    return width, height, boxes


def diagram_layout(spec: MachineSpec) -> dict[StatePath, Box]:
    """A box per state (compound states around their children), rows from the initial state."""
    edges = [(t.source, t.dest) for t in spec.transitions if not t.wildcard and t.source]
    _, _, boxes = _place(spec.states, (), spec.initial, edges)
    return boxes


def clip(box: Box, towards: tuple[float, float]) -> tuple[float, float]:
    """Where the line from the box centre towards a point leaves the box."""
    cx, cy = box.centre
    dx, dy = towards[0] - cx, towards[1] - cy
    if dx == 0 and dy == 0:
        return cx, cy
    s = min(
        (box.w / 2) / abs(dx) if dx else math.inf,
        (box.h / 2) / abs(dy) if dy else math.inf,
    )
    return cx + s * dx, cy + s * dy
