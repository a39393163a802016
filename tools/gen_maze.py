"""Generate maze files: random perfect mazes (with optional loops), EMC-like mazes with rooms,
and the bundled mazes.

    python tools/gen_maze.py --rows 8 --cols 8 --seed 3 -o out/m.yaml              # text grid
    python tools/gen_maze.py --rows 8 --cols 8 --loops 4 --format map -o out/m.yaml  # YAML+PGM
    python tools/gen_maze.py --emc --rows 5 --cols 6 --seed 3 -o out/e.yaml        # EMC-like
    python tools/gen_maze.py --emc --rows 6 --cols 6 --widths 0.7-1.6 --wall 0.05-0.2 \
        --rooms 2 --pillar --exit-from room --loops 1 --format map -o out/e.yaml
    python tools/gen_maze.py --bundled    # rebuild mazes/emc2013.*, corridor_*.* and emc_rooms.*

Random mazes: randomized depth-first search from the spawn (the bottom-left corner cell, which is
therefore a dead end facing its only open side, down a corridor), then ``--loops`` extra interior
walls removed; one exit, a gap in the top wall on the far (right) half. Deterministic per seed.

EMC-like mazes (``--emc``, :func:`generate_emc_maze`), shaped like the course's maps;
deterministic per seed:

- every column's width and every row's height is drawn from ``--widths`` (default 0.7-1.6): the
  corridor's clear width between walls; a cell is that plus the thickest wall of ``--wall``, so
  the drawn width is the corridor's least clear width.
- ``--rooms`` (default 1-2) rooms: blocks of 2 x 2 to 3 x 3 cells with no inner walls, not
  touching each other, each left by at least two corridors from its sides. The first is the start
  room, 2 x 3 or 3 x 2 cells when it fits (about 2 x 4 m, as on the course).
- the spawn is inside the start room, off its centre, at least 0.45 m from every wall, facing an
  axis direction ± ``--heading-jitter`` degrees (default 20).
- every wall segment (post to post) has its own thickness from ``--wall`` (default 0.05-0.2);
  posts are squares as thick as their thickest segment, the outer wall's outer face is flush.
  The text grid holds one thickness: the range's thickest (so its corridors are exactly the drawn
  widths), with the sizes as ``column_widths_m``/``row_heights_m`` and the spawn as ``spawn``.
- the rest is a randomized depth-first search maze over the cells and rooms (a room is one node)
  plus ``--loops`` extra walls removed; every cell is reachable, and PICO (radius 0.2 m) fits
  everywhere.
- one exit: a gap in the outer wall at the border cell farthest (graph distance) from the spawn:
  of a room other than the start room (``--exit-from room``; a corridor's when no such room is on
  the border), of a corridor cell (``corridor``) or either (``any``). The maze is "out" in the
  disc just outside the gap, as for the text grids.
- ``--pillar``: a free-standing wall piece 0.3-0.6 m long with 0.8 m free all round it, in the
  second room (so at least two rooms; the room is widened within ``--widths`` when it is too
  small). Map format only: a text grid cannot hold it.
"""

from __future__ import annotations

import argparse
import math
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from pico_fsm.messages import Pose  # noqa: E402
from pico_fsm.sim.mapfile import save_map  # noqa: E402
from pico_fsm.sim.maze import Disc, Maze, Rect  # noqa: E402
from pico_fsm.sim.textgrid import CellGeometry, maze_from_grid  # noqa: E402

# Directions in the drawing: name -> (d_row, d_col); row 0 is the top.
_STEPS = {"^": (-1, 0), ">": (0, 1), "v": (1, 0), "<": (0, -1)}


@dataclass
class Walls:
    """Wall flags of a rows×cols maze, in the text grid's layout."""

    h: np.ndarray  # (rows + 1, cols) bool: wall above cell row r (r = rows: the bottom)
    v: np.ndarray  # (rows, cols + 1) bool: wall left of cell column c (c = cols: the right)

    @classmethod
    def closed(cls, rows: int, cols: int) -> Walls:
        return cls(np.ones((rows + 1, cols), dtype=bool), np.ones((rows, cols + 1), dtype=bool))

    def open_between(self, a: tuple[int, int], b: tuple[int, int]) -> None:
        (r, c), (r2, c2) = a, b
        if r2 != r:
            self.h[max(r, r2), c] = False
        else:
            self.v[r, max(c, c2)] = False


def carve(rows: int, cols: int, rng: np.random.Generator, start: tuple[int, int]) -> Walls:
    """A perfect maze by randomized depth-first search (iterative backtracker) from ``start``."""
    walls = Walls.closed(rows, cols)
    seen = np.zeros((rows, cols), dtype=bool)
    seen[start] = True
    stack = [start]
    while stack:
        r, c = stack[-1]
        options = [
            (r + dr, c + dc)
            for dr, dc in _STEPS.values()
            if 0 <= r + dr < rows and 0 <= c + dc < cols and not seen[r + dr, c + dc]
        ]
        if not options:
            stack.pop()
            continue
        nxt = options[int(rng.integers(len(options)))]
        walls.open_between((r, c), nxt)
        seen[nxt] = True
        stack.append(nxt)
    return walls


def add_loops(walls: Walls, loops: int, rng: np.random.Generator, keep: tuple[int, int]) -> None:
    """Remove ``loops`` standing interior walls (none around the cell ``keep``)."""
    rows, cols = walls.v.shape[0], walls.h.shape[1]
    kr, kc = keep
    candidates = [("h", r, c) for r in range(1, rows) for c in range(cols) if walls.h[r, c]]
    candidates += [("v", r, c) for r in range(rows) for c in range(1, cols) if walls.v[r, c]]
    candidates = [
        (k, r, c)
        for k, r, c in candidates
        if not (
            (k == "h" and c == kc and r in (kr, kr + 1))
            or (k == "v" and r == kr and c in (kc, kc + 1))
        )
    ]
    order = rng.permutation(len(candidates))
    for i in order[: max(0, loops)]:
        k, r, c = candidates[int(i)]
        (walls.h if k == "h" else walls.v)[r, c] = False


def draw(walls: Walls, start: tuple[int, int], mark: str) -> str:
    """The text-grid drawing of ``walls`` with ``mark`` in the start cell."""
    rows, cols = walls.v.shape[0], walls.h.shape[1]
    lines = []
    for r in range(rows + 1):
        lines.append("o" + "".join(("---" if walls.h[r, c] else "   ") + "o" for c in range(cols)))
        if r == rows:
            break
        cells = []
        for c in range(cols):
            inside = f" {mark} " if (r, c) == start else "   "
            cells.append(("|" if walls.v[r, c] else " ") + inside)
        lines.append("".join(cells) + ("|" if walls.v[r, cols] else " "))
    return "\n".join(lines) + "\n"


def generate_grid(rows: int, cols: int, loops: int, seed: int) -> str:
    """A random maze drawing: spawn in the bottom-left corner facing its open side, one exit in
    the top wall's right half, ``loops`` extra walls removed. Deterministic per seed."""
    if rows < 2 or cols < 2:
        raise ValueError("a maze needs at least 2 rows and 2 columns")
    rng = np.random.default_rng(seed)
    start = (rows - 1, 0)
    walls = carve(rows, cols, rng, start)
    add_loops(walls, loops, rng, keep=start)
    exit_col = int(rng.integers(cols // 2, cols))
    walls.h[0, exit_col] = False
    r, c = start
    # DFS from the corner leaves it a dead end: face its only open side.
    mark = next(m for m, (dr, dc) in _STEPS.items() if _is_open(walls, r, c, dr, dc))
    return draw(walls, start, mark)


def _is_open(walls: Walls, r: int, c: int, dr: int, dc: int) -> bool:
    if dr:
        return not walls.h[r + (dr > 0), c]
    return not walls.v[r, c + (dc > 0)]


def grid_yaml(drawing: str, cell_m: float, wall_m: float, name: str, comment: str = "") -> str:
    """A text-grid maze file holding ``drawing``."""
    head = "".join(f"# {line}\n" for line in comment.splitlines())
    body = "".join(f"  {line}\n" for line in drawing.rstrip("\n").split("\n"))
    return f"{head}name: {name}\ncell_size_m: {cell_m}\nwall_thickness_m: {wall_m}\ngrid: |\n{body}"


@dataclass(frozen=True)
class SignOptions:
    """``--signs``: arrow signs at the crossings of the way out (:func:`place_signs`)."""

    fraction: float = 1.0  # of the crossings on the way out that get a sign
    misleading: float = 0.0  # of the signs that point the wrong way
    size_m: float = 0.3


def generate(
    rows: int,
    cols: int,
    cell_m: float,
    wall_m: float,
    loops: int,
    seed: int,
    signs: SignOptions | None = None,
) -> str:
    """The text of a grid-format maze file (see :func:`generate_grid`)."""
    drawing = generate_grid(rows, cols, loops, seed)
    name = f"gen_{rows}x{cols}_l{loops}_s{seed}"
    comment = (
        f"generated: tools/gen_maze.py --rows {rows} --cols {cols} --loops {loops} --seed {seed}"
    )
    if signs is not None:
        comment += f" --signs --sign-fraction {signs.fraction} --misleading {signs.misleading}"
    text = grid_yaml(drawing, cell_m, wall_m, name, comment)
    if signs is not None:
        text += signs_yaml(
            place_signs(drawing, signs.fraction, signs.misleading, seed, signs.size_m)
        )
    return text


def generate_maze(
    rows: int,
    cols: int,
    cell_m: float,
    wall_m: float,
    loops: int,
    seed: int,
    signs: SignOptions | None = None,
) -> Maze:
    """The generated maze as a :class:`Maze` (with ``signs``: arrow signs on the way out)."""
    name = f"gen_{rows}x{cols}_l{loops}_s{seed}"
    drawing = generate_grid(rows, cols, loops, seed)
    maze = maze_from_grid(drawing, cell_m, wall_m, name=name)
    if signs is None:
        return maze
    placed = place_signs(drawing, signs.fraction, signs.misleading, seed, signs.size_m)
    geo = CellGeometry.of(*_shape(drawing), cell_m)
    return with_grid_signs(maze, drawing, geo, wall_m, placed)


def _shape(drawing: str) -> tuple[int, int]:
    from pico_fsm.sim.textgrid import parse_grid

    grid = parse_grid(drawing)
    return grid.rows, grid.cols


# --- arrow signs on the way out (--signs) --------------------------------------------------------

SIDES = {(-1, 0): "north", (1, 0): "south", (0, 1): "east", (0, -1): "west"}


def _world(step: tuple[int, int]) -> tuple[int, int]:
    """A drawing step (d_row, d_col) as a map-frame direction (x right, y up)."""
    return step[1], -step[0]


def solution_path(grid: Any) -> list[tuple[int, int]]:
    """The cells from the start cell to the exit's cell (breadth-first: a shortest way), then
    one step outside the grid through the exit gap."""
    from collections import deque

    from pico_fsm.sim.textgrid import _blocked

    assert grid.start is not None
    start = grid.start[:2]
    prev: dict[tuple[int, int], tuple[int, int] | None] = {start: None}
    queue = deque([start])
    while queue:
        r, c = queue.popleft()
        for dr, dc in SIDES:
            if _blocked(grid, r, c, dr, dc):
                continue
            nxt = (r + dr, c + dc)
            if not (0 <= nxt[0] < grid.rows and 0 <= nxt[1] < grid.cols):
                path = [nxt, (r, c)]
                while prev[path[-1]] is not None:
                    path.append(prev[path[-1]])  # type: ignore[arg-type]
                return path[::-1]
            if nxt not in prev:
                prev[nxt] = (r, c)
                queue.append(nxt)
    raise ValueError("no way out of the maze from its start")


def _open_ways(grid: Any, cell: tuple[int, int], back: tuple[int, int]) -> list[tuple[int, int]]:
    from pico_fsm.sim.textgrid import _blocked

    return [d for d in SIDES if d != back and not _blocked(grid, *cell, *d)]


def _face_sign(
    cell: tuple[int, int], side: tuple[int, int], way: tuple[int, int], size_m: float
) -> dict[str, Any]:
    """The ``signs:`` entry of a sign on the ``side`` wall of ``cell`` pointing ``way``."""
    wx, wy = _world(side)
    nx, ny = -wx, -wy  # the wall's inner face looks back into the cell
    right = (-ny, nx)
    points = "right" if _world(way) == right else "left"
    return {"cell": [cell[0], cell[1]], "wall": SIDES[side], "points": points, "size_m": size_m}


def _sign_for(
    grid: Any,
    path: list[tuple[int, int]],
    i: int,
    way: tuple[int, int],
    size_m: float,
    taken: set[tuple[tuple[int, int], tuple[int, int]]] | None = None,
) -> dict[str, Any] | None:
    """A sign at crossing ``path[i]`` pointing ``way`` (a drawing step): on a wall whose face
    runs along ``way`` and that PICO, arriving, looks at: the far wall of the crossing (or of
    the cell beyond it) for a turn, a side wall of the crossing (or of the cell before or
    beyond) for straight on; one sign per wall face (``taken``). None: no such wall."""
    from pico_fsm.sim.textgrid import _blocked

    cell, before = path[i], path[i - 1]
    h = (cell[0] - before[0], cell[1] - before[1])
    beyond = (cell[0] + h[0], cell[1] + h[1])
    inside = 0 <= beyond[0] < grid.rows and 0 <= beyond[1] < grid.cols
    if way == h:  # straight on: a side wall (of the crossing, the cell before, the cell beyond)
        sides = [(h[1], -h[0]), (-h[1], h[0])]
        spots = [(cell, d) for d in sides] + [(before, d) for d in sides]
        if inside:
            spots += [(beyond, d) for d in sides]
    else:  # a turn: the far wall (of the crossing, or of the cell beyond)
        spots = [(cell, h)]
        if not _blocked(grid, *cell, *h) and inside:
            spots.append((beyond, h))
    for (r, c), side in spots:
        if not _blocked(grid, r, c, *side) or ((r, c), side) in (taken or set()):
            continue
        if taken is not None:
            taken.add(((r, c), side))
        return _face_sign((r, c), side, way, size_m)
    return None


def open_areas(grid: Any) -> dict[tuple[int, int], int]:
    """The cells of open areas (rooms of a grid maze: every cell of a 2 x 2 block with no wall
    inside it), each with the number of its area (connected through open sides)."""
    from pico_fsm.sim.textgrid import _blocked

    cells: set[tuple[int, int]] = set()
    for r in range(grid.rows - 1):
        for c in range(grid.cols - 1):
            inner = (
                _blocked(grid, r, c, 0, 1),
                _blocked(grid, r + 1, c, 0, 1),
                _blocked(grid, r, c, 1, 0),
                _blocked(grid, r, c + 1, 1, 0),
            )
            if not any(inner):
                cells |= {(r, c), (r, c + 1), (r + 1, c), (r + 1, c + 1)}
    area: dict[tuple[int, int], int] = {}
    for first in sorted(cells):
        if first in area:
            continue
        n, todo = len(set(area.values())), [first]
        area[first] = n
        while todo:
            r, c = todo.pop()
            for dr, dc in SIDES:
                nxt = (r + dr, c + dc)
                if nxt in cells and nxt not in area and not _blocked(grid, r, c, dr, dc):
                    area[nxt] = n
                    todo.append(nxt)
    return area


def _mouths(
    grid: Any, area: dict[tuple[int, int], int], n: int
) -> list[tuple[tuple[int, int], tuple[int, int]]]:
    """The mouths of open area ``n``: (its cell, the step) to a cell of the grid outside it."""
    from pico_fsm.sim.textgrid import _blocked

    return [
        (cell, d)
        for cell, k in sorted(area.items())
        if k == n
        for d in SIDES
        if not _blocked(grid, *cell, *d)
        and (cell[0] + d[0], cell[1] + d[1]) not in area
        and 0 <= cell[0] + d[0] < grid.rows
        and 0 <= cell[1] + d[1] < grid.cols
    ]


def _mouth_sign(
    grid: Any,
    area: dict[tuple[int, int], int],
    mouth: tuple[tuple[int, int], tuple[int, int]],
    size_m: float,
    taken: set[tuple[tuple[int, int], tuple[int, int]]],
) -> dict[str, Any] | None:
    """A sign beside a room's mouth: on a side wall of the corridor cell just outside it,
    pointing out along the corridor — the face that looks towards the room's middle first
    (the one PICO sees from inside the room). None: that cell has no side wall, or a sign on
    one already (a crossing's)."""
    from pico_fsm.sim.textgrid import _blocked

    cell, step = mouth
    out = (cell[0] + step[0], cell[1] + step[1])
    room = [c for c, k in area.items() if k == area[cell]]
    mid = (sum(c[0] for c in room) / len(room), sum(c[1] for c in room) / len(room))
    sides = [(step[1], -step[0]), (-step[1], step[0])]
    # The face looking towards the room's middle: its wall lies on the far side of ``out``.
    sides.sort(key=lambda d: d[0] * (mid[0] - out[0]) + d[1] * (mid[1] - out[1]))
    if any((out, side) in taken for side in sides):
        return None  # the crossing's own sign stands there already
    for side in sides:
        if _blocked(grid, *out, *side) and (out, side) not in taken:
            taken.add((out, side))
            return _face_sign(out, side, step, size_m)
    return None


def place_signs(
    drawing: str,
    fraction: float = 1.0,
    misleading: float = 0.0,
    seed: int = 0,
    size_m: float = 0.3,
) -> list[dict[str, Any]]:
    """Signs at the crossings of the way out of a drawing (``signs:`` entries, cell/wall form).

    Every crossing on the shortest way (a cell with two or more ways on besides the way in)
    gets, with probability ``fraction``, a sign pointing along the way out; with probability
    ``misleading`` that sign points into another way instead (a dead end or a detour). A
    crossing without a wall to carry its sign (see :func:`_sign_for`) gets none.

    An open area (:func:`open_areas`) may be one PICO crosses as a room, with no crossing
    centre where such a sign is read: where the way out leaves an open area, a second sign is
    beside that mouth (:func:`_mouth_sign`, with probability ``fraction``), pointing out of the
    room; a misleading one (probability ``misleading``) is beside another mouth (not the one the
    way came in by), pointing into it. A room left through the maze's exit gets none (PICO sees
    the open space). The mouths draw from their own generator: the crossings' signs are those of
    a maze without open areas."""
    from pico_fsm.sim.textgrid import parse_grid

    grid = parse_grid(drawing)
    path = solution_path(grid)
    area = open_areas(grid)
    rng = np.random.default_rng(seed)
    mouth_rng = np.random.default_rng([seed, 1])
    signs = []
    taken: set[tuple[tuple[int, int], tuple[int, int]]] = set()  # one sign per wall face
    entry: tuple[tuple[int, int], tuple[int, int]] | None = None  # the room's mouth came in by
    for i in range(1, len(path) - 1):
        cell, before, after = path[i], path[i - 1], path[i + 1]
        back = (before[0] - cell[0], before[1] - cell[1])
        way = (after[0] - cell[0], after[1] - cell[1])
        ways = _open_ways(grid, cell, back)
        if len(ways) >= 2 and rng.uniform() < fraction:
            if rng.uniform() < misleading:
                way = [w for w in ways if w != way][int(rng.integers(len(ways) - 1))]
            sign = _sign_for(grid, path, i, way, size_m, taken)
            if sign is not None:
                signs.append(sign)
        if cell not in area:
            continue
        if before not in area:
            entry = (cell, back)
        inside = 0 <= after[0] < grid.rows and 0 <= after[1] < grid.cols
        if after in area or not inside or mouth_rng.uniform() >= fraction:
            continue
        mouth = (cell, (after[0] - cell[0], after[1] - cell[1]))
        if mouth_rng.uniform() < misleading:
            others = [m for m in _mouths(grid, area, area[cell]) if m not in (mouth, entry)]
            if others:
                mouth = others[int(mouth_rng.integers(len(others)))]
        sign = _mouth_sign(grid, area, mouth, size_m, taken)
        if sign is not None:
            signs.append(sign)
    return signs


def signs_yaml(signs: list[dict[str, Any]]) -> str:
    if not signs:
        return ""
    rows = "".join(
        f"  - {{cell: [{s['cell'][0]}, {s['cell'][1]}], wall: {s['wall']}, points: {s['points']},"
        f" size_m: {s['size_m']}}}\n"
        for s in signs
    )
    return "signs:\n" + rows


def with_grid_signs(
    maze: Maze, drawing: str, geo: CellGeometry, wall_m: float, signs: list
) -> Maze:
    """``maze`` (built from ``drawing``) with the cell/wall ``signs`` placed on it."""
    import dataclasses

    from pico_fsm.sim.signs import WALLS, Sign, grid_face_locator
    from pico_fsm.sim.textgrid import parse_grid

    face = grid_face_locator(parse_grid(drawing), geo, wall_m)
    placed = []
    for s in signs:
        xy = face(s["cell"], s["wall"])
        assert not isinstance(xy, str), xy
        placed.append(Sign(xy[0], xy[1], WALLS[s["wall"]], s["points"], s["size_m"]))
    return dataclasses.replace(maze, signs=tuple(placed))


# --- EMC-like mazes: rooms, mixed widths, mixed walls --------------------------------------------

ExitFrom = Literal["any", "room", "corridor"]
ROBOT_CLEARANCE_M = 0.45  # the spawn's least distance from any wall
PILLAR_LENGTH_M = (0.3, 0.6)
PILLAR_CLEARANCE_M = 0.8  # free space all round a pillar
NARROWEST_M = 0.4  # PICO's diameter: a clear width at or below it cannot be driven


@dataclass(frozen=True)
class EmcOptions:
    """The options of :func:`generate_emc_maze` besides its seed, size and loops."""

    widths: tuple[float, float] = (0.7, 1.6)  # clear corridor width between walls, m
    walls: tuple[float, float] = (0.05, 0.2)  # wall thickness, m (per segment)
    rooms: tuple[int, int] = (1, 2)  # how many rooms, inclusive
    pillar: bool = False  # a free-standing wall piece in a room other than the start room
    exit_from: ExitFrom = "any"
    heading_jitter_deg: float = 20.0  # the spawn heading: an axis direction ± this


@dataclass(frozen=True)
class Room:
    """A block of cells with no inner walls: rows r0.., columns c0.. of the grid."""

    r0: int
    c0: int
    rows: int
    cols: int

    def contains(self, r: int, c: int) -> bool:
        return self.r0 <= r < self.r0 + self.rows and self.c0 <= c < self.c0 + self.cols

    def cells(self) -> list[tuple[int, int]]:
        return [
            (r, c)
            for r in range(self.r0, self.r0 + self.rows)
            for c in range(self.c0, self.c0 + self.cols)
        ]

    def touches(self, other: Room) -> bool:
        """True when the two blocks overlap or share a wall or a post (no cell in between)."""
        return not (
            self.r0 + self.rows < other.r0
            or other.r0 + other.rows < self.r0
            or self.c0 + self.cols < other.c0
            or other.c0 + other.cols < self.c0
        )


Segment = tuple[str, int, int]  # ("h", r, c): Walls.h[r, c]; ("v", r, c): Walls.v[r, c]


@dataclass
class EmcLayout:
    """An EMC-like maze before it becomes walls: the drawing, the sizes, the rooms, the spawn."""

    name: str
    walls: Walls
    column_widths_m: list[float]  # grid line to grid line, left first
    row_heights_m: list[float]  # grid line to grid line, top first
    thickness: dict[Segment, float]  # m, per standing wall segment
    grid_wall_m: float  # the text grid's one thickness: the range's thickest
    rooms: list[Room]  # rooms[0] holds the spawn
    spawn: Pose
    exit: Segment  # the gap in the outer wall
    pillar: Rect | None

    @property
    def geometry(self) -> CellGeometry:
        rows, cols = len(self.row_heights_m), len(self.column_widths_m)
        return CellGeometry.of(rows, cols, 1.0, self.column_widths_m, self.row_heights_m)

    def maze(self) -> Maze:
        """Walls of mixed thickness (each segment post to post, each post a square as thick as
        its thickest segment; the outer wall's outer face flush, at half the thickest wall
        outside the grid lines), the pillar, the spawn and one exit disc outside the gap."""
        geo, h, v = self.geometry, self.walls.h, self.walls.v
        xs, ys, face = geo.xs, geo.ys, self.grid_wall_m / 2
        rows, cols = v.shape[0], h.shape[1]
        rects = []
        for (kind, r, c), t in sorted(self.thickness.items()):
            if kind == "h":
                y0, y1 = ys[r] - t / 2, ys[r] + t / 2
                if r == 0:
                    y0, y1 = ys[0] + face - t, ys[0] + face
                elif r == rows:
                    y0, y1 = ys[rows] - face, ys[rows] - face + t
                rects.append(Rect(xs[c], y0, xs[c + 1], y1))
            else:
                x0, x1 = xs[c] - t / 2, xs[c] + t / 2
                if c == 0:
                    x0, x1 = xs[0] - face, xs[0] - face + t
                elif c == cols:
                    x0, x1 = xs[cols] + face - t, xs[cols] + face
                rects.append(Rect(x0, ys[r + 1], x1, ys[r]))
        for r in range(rows + 1):
            for c in range(cols + 1):
                touching = [("h", r, c - 1), ("h", r, c), ("v", r - 1, c), ("v", r, c)]
                t = max((self.thickness.get(seg, 0.0) for seg in touching), default=0.0)
                if t == 0:
                    continue
                x, y = xs[c], ys[r]
                rects.append(  # on the outer wall: out to its face
                    Rect(
                        xs[0] - face if c == 0 else x - t / 2,
                        ys[rows] - face if r == rows else y - t / 2,
                        xs[cols] + face if c == cols else x + t / 2,
                        ys[0] + face if r == 0 else y + t / 2,
                    )
                )
        if self.pillar is not None:
            rects.append(self.pillar)
        return Maze(self.name, tuple(rects), self.spawn, (self._exit_disc(geo),))

    def _exit_disc(self, geo: CellGeometry) -> Disc:
        kind, r, c = self.exit
        if kind == "h":
            radius = geo.width(c) / 2
            y = geo.ys[0] + radius if r == 0 else geo.ys[-1] - radius
            return Disc((geo.xs[c] + geo.xs[c + 1]) / 2, y, radius)
        radius = geo.height(r) / 2
        x = geo.xs[0] - radius if c == 0 else geo.xs[-1] + radius
        return Disc(x, (geo.ys[r] + geo.ys[r + 1]) / 2, radius)

    def grid_yaml(self, comment: str = "") -> str:
        """The text-grid file: the drawing, the sizes, one wall thickness, the spawn key."""
        if self.pillar is not None:
            raise ValueError("a text grid cannot hold a pillar; write the map format")
        drawing = draw(self.walls, (-1, -1), " ")
        head = "".join(f"# {line}\n" for line in comment.splitlines())
        body = "".join(f"  {line}\n" for line in drawing.rstrip("\n").split("\n"))
        s = self.spawn
        return (
            f"{head}name: {self.name}\n"
            f"wall_thickness_m: {self.grid_wall_m:g}\n"
            f"column_widths_m: [{', '.join(f'{w:g}' for w in self.column_widths_m)}]\n"
            f"row_heights_m: [{', '.join(f'{w:g}' for w in self.row_heights_m)}]\n"
            f"spawn: [{s.x:g}, {s.y:g}, {s.yaw:.10g}]\n"
            f"grid: |\n{body}"
        )


def place_rooms(rows: int, cols: int, count: int, rng: np.random.Generator) -> list[Room]:
    """Up to ``count`` rooms that do not touch each other. The first (the start room) is 2 × 3
    or 3 × 2 cells when it fits, the others 2–3 × 2–3; a room never fills the grid. Up to
    ROOM_TRIES random placements, the first that holds ``count`` rooms (else the fullest)."""
    best: list[Room] = []
    for _ in range(ROOM_TRIES):
        rooms = _try_rooms(rows, cols, count, rng)
        if len(rooms) > len(best):
            best = rooms
        if len(best) == count:
            break
    return best


ROOM_TRIES = 20


def _try_rooms(rows: int, cols: int, count: int, rng: np.random.Generator) -> list[Room]:
    rooms: list[Room] = []
    for i in range(count):
        shapes = [(2, 3), (3, 2)] if i == 0 else [(a, b) for a in (2, 3) for b in (2, 3)]
        order = [shapes[int(k)] for k in rng.permutation(len(shapes))]
        if i == 0:
            order.append((2, 2))
        for h, w in order:
            if h > rows or w > cols or (h == rows and w == cols):
                continue
            spots = [
                Room(r, c, h, w)
                for r in range(rows - h + 1)
                for c in range(cols - w + 1)
                if not any(Room(r, c, h, w).touches(o) for o in rooms)
            ]
            if spots:
                rooms.append(spots[int(rng.integers(len(spots)))])
                break
    return rooms


class _Nodes:
    """The maze graph of a grid with rooms: a room is one node, every other cell is one."""

    def __init__(self, rows: int, cols: int, rooms: list[Room]) -> None:
        self.rows, self.cols = rows, cols
        self.of: dict[tuple[int, int], int] = {}
        for k, room in enumerate(rooms):
            for cell in room.cells():
                self.of[cell] = k
        n = len(rooms)
        for r in range(rows):
            for c in range(cols):
                self.of.setdefault((r, c), n + r * cols + c)
        # (node, neighbour) -> the wall segment between them, in a fixed order.
        self.links: dict[int, dict[int, Segment]] = {}
        for r in range(rows):
            for c in range(cols):
                for dr, dc in ((1, 0), (0, 1)):
                    r2, c2 = r + dr, c + dc
                    if r2 >= rows or c2 >= cols:
                        continue
                    a, b = self.of[(r, c)], self.of[(r2, c2)]
                    if a == b:
                        continue
                    seg: Segment = ("h", r2, c) if dr else ("v", r, c2)
                    self.links.setdefault(a, {})[b] = seg
                    self.links.setdefault(b, {})[a] = seg


def _carve_rooms(nodes: _Nodes, rooms: list[Room], rng: np.random.Generator) -> set[frozenset[int]]:
    """A spanning tree of the node graph by randomized depth-first search from the start room,
    then rearranged so that every room has at least two openings. Returns its edges."""
    tree: set[frozenset[int]] = set()
    seen, stack = {0}, [0]
    while stack:
        options = [b for b in nodes.links[stack[-1]] if b not in seen]
        if not options:
            stack.pop()
            continue
        nxt = options[int(rng.integers(len(options)))]
        tree.add(frozenset((stack[-1], nxt)))
        seen.add(nxt)
        stack.append(nxt)
    for k in range(len(rooms)):
        while _degree(tree, k) < 2 and _add_opening(tree, nodes, k, len(rooms), rng):
            pass
    return tree


def _degree(tree: set[frozenset[int]], node: int) -> int:
    return sum(1 for e in tree if node in e)


def _add_opening(
    tree: set[frozenset[int]], nodes: _Nodes, room: int, n_rooms: int, rng: np.random.Generator
) -> bool:
    """Connect ``room`` to one more neighbour and cut the cycle that makes elsewhere (an edge
    that leaves every room two openings), so the tree stays a tree. False when impossible."""
    others = [b for b in nodes.links[room] if frozenset((room, b)) not in tree]
    for i in rng.permutation(len(others)):
        x = others[int(i)]
        path = _tree_path(tree, x, room)
        for a, b in zip(path, path[1:], strict=False):
            if room in (a, b):
                continue
            if any(n < n_rooms and _degree(tree, n) <= 2 for n in (a, b)):
                continue
            tree.discard(frozenset((a, b)))
            tree.add(frozenset((room, x)))
            return True
    return False


def _tree_path(tree: set[frozenset[int]], start: int, goal: int) -> list[int]:
    adjacent: dict[int, list[int]] = {}
    for e in tree:
        a, b = tuple(e)
        adjacent.setdefault(a, []).append(b)
        adjacent.setdefault(b, []).append(a)
    came: dict[int, int] = {start: start}
    todo = [start]
    while todo:
        node = todo.pop()
        for nxt in sorted(adjacent.get(node, [])):
            if nxt not in came:
                came[nxt] = node
                todo.append(nxt)
    path = [goal]
    while path[-1] != start:
        path.append(came[path[-1]])
    return path[::-1]


def _open_cells(walls: Walls, start: tuple[int, int]) -> dict[tuple[int, int], int]:
    """Steps from ``start`` to every cell reachable inside the grid (breadth first)."""
    rows, cols = walls.v.shape[0], walls.h.shape[1]
    dist, todo = {start: 0}, [start]
    for r, c in todo:
        for dr, dc in _STEPS.values():
            n = (r + dr, c + dc)
            inside = 0 <= n[0] < rows and 0 <= n[1] < cols
            if inside and n not in dist and _is_open(walls, r, c, dr, dc):
                dist[n] = dist[(r, c)] + 1
                todo.append(n)
    return dist


def _outer_sides(rows: int, cols: int, r: int, c: int) -> list[Segment]:
    sides: list[Segment] = []
    if r == 0:
        sides.append(("h", 0, c))
    if r == rows - 1:
        sides.append(("h", rows, c))
    if c == 0:
        sides.append(("v", r, 0))
    if c == cols - 1:
        sides.append(("v", r, cols))
    return sides


def _check_range(name: str, value: tuple[float, float], low: float) -> None:
    lo, hi = value
    if not low < lo <= hi:
        raise ValueError(f"{name} must be a range {low} < low <= high, got {lo}-{hi}")


def layout_emc_maze(
    seed: int,
    rows: int,
    cols: int,
    widths: tuple[float, float] = (0.7, 1.6),
    walls: tuple[float, float] = (0.05, 0.2),
    rooms: tuple[int, int] = (1, 2),
    pillar: bool = False,
    exit_from: ExitFrom = "any",
    heading_jitter_deg: float = 20.0,
    loops: int = 0,
    name: str | None = None,
) -> EmcLayout:
    """The layout of :func:`generate_emc_maze` (which see); deterministic per seed."""
    if rows < 3 or cols < 3:
        raise ValueError("an EMC-like maze needs at least 3 rows and 3 columns")
    _check_range("widths", widths, NARROWEST_M)
    _check_range("walls", walls, 0.0)
    if not 1 <= rooms[0] <= rooms[1]:
        raise ValueError(f"rooms must be a range 1 <= low <= high, got {rooms[0]}-{rooms[1]}")
    if pillar and rooms[1] < 2:
        raise ValueError("a pillar stands in a room other than the start room: need rooms up to 2+")
    if exit_from not in ("any", "room", "corridor"):
        raise ValueError(f"exit_from must be any, room or corridor, got {exit_from!r}")
    rng = np.random.default_rng(seed)
    thickest = walls[1]

    def clear() -> float:
        return round(float(rng.uniform(*widths)), 2)

    col_clear = [clear() for _ in range(cols)]
    row_clear = [clear() for _ in range(rows)]
    count = int(rng.integers(max(rooms[0], 2 if pillar else 1), rooms[1] + 1))
    placed = place_rooms(rows, cols, count, rng)
    if pillar and len(placed) < 2:
        raise ValueError(f"no room for a second room (and its pillar) in {rows}x{cols} cells")

    pillar_size: tuple[float, float] | None = None  # (along x, along y), m
    if pillar:
        length = round(float(rng.uniform(*PILLAR_LENGTH_M)), 2)
        t = round(float(rng.uniform(*walls)), 3)
        pillar_size = (length, t) if rng.integers(2) else (t, length)
        room = placed[1]
        for sizes, first, n, need in (
            (col_clear, room.c0, room.cols, pillar_size[0]),
            (row_clear, room.r0, room.rows, pillar_size[1]),
        ):
            _widen(sizes, first, n, need + 2 * PILLAR_CLEARANCE_M + 0.02, thickest, widths[1])
    col_w = [round(w + thickest, 3) for w in col_clear]
    row_h = [round(w + thickest, 3) for w in row_clear]

    nodes = _Nodes(rows, cols, placed)
    tree = _carve_rooms(nodes, placed, rng)
    maze_walls = Walls.closed(rows, cols)
    for e in tree:
        a, b = tuple(e)
        _knock(maze_walls, nodes.links[a][b])
    standing = sorted(
        {seg for links in nodes.links.values() for seg in links.values()}
        - {nodes.links[a][b] for a, b in (tuple(e) for e in tree)}
    )
    for i in rng.permutation(len(standing))[: max(0, loops)]:
        _knock(maze_walls, standing[int(i)])
    for room in placed:  # no inner walls
        for r, c in room.cells():
            if room.contains(r + 1, c):
                maze_walls.h[r + 1, c] = False
            if room.contains(r, c + 1):
                maze_walls.v[r, c + 1] = False

    geo = CellGeometry.of(rows, cols, 1.0, col_w, row_h)
    spawn = _spawn_in(placed[0], geo, thickest, heading_jitter_deg, rng)
    spawn_cell = geo.cell_at(spawn.x, spawn.y)
    assert spawn_cell is not None
    exit_seg = _pick_exit(maze_walls, placed, spawn_cell, exit_from, rng)
    _knock(maze_walls, exit_seg)

    thickness: dict[Segment, float] = {}
    for kind, flags in (("h", maze_walls.h), ("v", maze_walls.v)):
        for r, c in zip(*np.nonzero(flags), strict=True):
            thickness[(kind, int(r), int(c))] = round(float(rng.uniform(*walls)), 3)
    pillar_rect = None
    if pillar_size is not None:
        pillar_rect = _place_pillar(placed[1], geo, pillar_size, thickest, rng)
    return EmcLayout(
        name=name or f"emc_{rows}x{cols}_l{loops}_s{seed}",
        walls=maze_walls,
        column_widths_m=col_w,
        row_heights_m=row_h,
        thickness=thickness,
        grid_wall_m=thickest,
        rooms=placed,
        spawn=spawn,
        exit=exit_seg,
        pillar=pillar_rect,
    )


def _knock(walls: Walls, seg: Segment) -> None:
    kind, r, c = seg
    (walls.h if kind == "h" else walls.v)[r, c] = False


def _widen(
    clears: list[float], first: int, n: int, need_m: float, wall_m: float, most: float
) -> None:
    """Widen the clear widths ``clears[first:first+n]`` (each at most ``most``) until the room
    they span is ``need_m`` wide inside its walls."""
    inside = sum(clears[first : first + n]) + (n - 1) * wall_m
    short = need_m - inside
    if short <= 0:
        return
    for k in range(first, first + n):
        clears[k] = min(most, math.ceil((clears[k] + short / n) * 100) / 100)
    if sum(clears[first : first + n]) + (n - 1) * wall_m < need_m - 1e-9:
        raise ValueError(f"a room of {n} cells cannot hold the pillar with --widths up to {most}")


def _room_inside(room: Room, geo: CellGeometry, wall_m: float) -> tuple[float, ...]:
    """(x0, y0, x1, y1) of the room's floor inside its walls (as thick as ``wall_m`` at most)."""
    half = wall_m / 2
    return (
        geo.xs[room.c0] + half,
        geo.ys[room.r0 + room.rows] + half,
        geo.xs[room.c0 + room.cols] - half,
        geo.ys[room.r0] - half,
    )


def _spawn_in(
    room: Room, geo: CellGeometry, wall_m: float, jitter_deg: float, rng: np.random.Generator
) -> Pose:
    """A point of the room at least ROBOT_CLEARANCE_M from its walls, off its centre, facing an
    axis direction ± ``jitter_deg``."""
    x0, y0, x1, y1 = _room_inside(room, geo, wall_m)
    m = ROBOT_CLEARANCE_M
    cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
    x, y = cx, cy
    while math.hypot(x - cx, y - cy) < 0.1:  # off the centre
        x = round(float(rng.uniform(x0 + m, x1 - m)), 3)
        y = round(float(rng.uniform(y0 + m, y1 - m)), 3)
    yaw = int(rng.integers(4)) * math.pi / 2 + math.radians(
        float(rng.uniform(-jitter_deg, jitter_deg))
    )
    return Pose(x, y, math.atan2(math.sin(yaw), math.cos(yaw)))


def _pick_exit(
    walls: Walls,
    rooms: list[Room],
    start: tuple[int, int],
    exit_from: ExitFrom,
    rng: np.random.Generator,
) -> Segment:
    """The outer-wall segment of the border cell farthest (graph distance) from ``start``: of a
    room other than the start room, of a corridor cell, or of either (``any``). With ``room``
    and no such room on the border, a corridor cell's."""
    rows, cols = walls.v.shape[0], walls.h.shape[1]
    dist = _open_cells(walls, start)

    def kind(r: int, c: int) -> str:
        k = next((i for i, room in enumerate(rooms) if room.contains(r, c)), None)
        return "corridor" if k is None else ("start" if k == 0 else "room")

    border = [(r, c) for r in range(rows) for c in range(cols) if _outer_sides(rows, cols, r, c)]
    wanted = {"any": ("corridor", "room", "start"), "room": ("room",), "corridor": ("corridor",)}
    cells = [rc for rc in border if kind(*rc) in wanted[exit_from]]
    if not cells:
        cells = [rc for rc in border if kind(*rc) == "corridor"]
    far = max(dist[rc] for rc in cells)
    sides = [seg for rc in cells if dist[rc] == far for seg in _outer_sides(rows, cols, *rc)]
    return sides[int(rng.integers(len(sides)))]


def _place_pillar(
    room: Room,
    geo: CellGeometry,
    size: tuple[float, float],
    wall_m: float,
    rng: np.random.Generator,
) -> Rect:
    """A wall block of ``size`` inside ``room``, PILLAR_CLEARANCE_M from every wall."""
    x0, y0, x1, y1 = _room_inside(room, geo, wall_m)
    m = PILLAR_CLEARANCE_M
    sx, sy = size
    cx = round(float(rng.uniform(x0 + m + sx / 2, x1 - m - sx / 2)), 3)
    cy = round(float(rng.uniform(y0 + m + sy / 2, y1 - m - sy / 2)), 3)
    return Rect(cx - sx / 2, cy - sy / 2, cx + sx / 2, cy + sy / 2)


def generate_emc_maze(
    seed: int,
    rows: int,
    cols: int,
    widths: tuple[float, float] = (0.7, 1.6),
    walls: tuple[float, float] = (0.05, 0.2),
    rooms: tuple[int, int] = (1, 2),
    pillar: bool = False,
    exit_from: ExitFrom = "any",
    heading_jitter_deg: float = 20.0,
    loops: int = 0,
    name: str | None = None,
) -> Maze:
    """An EMC-like maze (see the module docstring): rows × cols cells whose column widths and
    row heights are drawn from ``widths`` (the clear width between walls, m), one or more rooms
    (``rooms``, inclusive), the spawn inside the first one, wall segments of thicknesses drawn
    from ``walls`` (m), one exit gap (``exit_from``: ``any``, ``room``, ``corridor``), an
    optional pillar, ``loops`` extra walls removed. Deterministic per seed; ``ValueError`` for
    options that cannot be met."""
    return layout_emc_maze(
        seed, rows, cols, widths, walls, rooms, pillar, exit_from, heading_jitter_deg, loops, name
    ).maze()


def generate_emc(seed: int, rows: int, cols: int, **options: Any) -> str:
    """The text-grid file of :func:`generate_emc_maze` (no pillar; one wall thickness, the
    range's thickest), with the command that makes it as a comment."""
    layout = layout_emc_maze(seed, rows, cols, **options)
    return layout.grid_yaml(emc_command(seed, rows, cols, **options))


def emc_command(seed: int, rows: int, cols: int, **options: Any) -> str:
    """The gen_maze command line that generates this EMC-like maze."""
    flags = {"walls": "wall", "heading_jitter_deg": "heading-jitter"}
    words = ["tools/gen_maze.py --emc", f"--rows {rows} --cols {cols} --seed {seed}"]
    for key, value in options.items():
        if key == "name":
            continue
        flag = "--" + flags.get(key, key).replace("_", "-")
        if isinstance(value, bool):
            words += [flag] if value else []
        elif isinstance(value, tuple):
            words.append(f"{flag} {'-'.join(f'{v:g}' for v in value)}")
        else:
            words.append(f"{flag} {value:g}" if isinstance(value, float) else f"{flag} {value}")
    return "generated: " + " ".join(words)


# --- the bundled mazes ------------------------------------------------------------------------

# The EMC 2013-style maze, designed by hand: 8×8 cells of 1 m. The spawn (^) is at a corridor
# start at the bottom centre, as in the seed's maze.pgm; one exit in the top wall. BFS from the
# spawn meets T-crossings, a 4-way crossing, left and right corners, left+straight and
# right+straight junctions and dead ends (tests/test_maze_bundled.py checks this).
EMC2013_GRID = """\
o---o---o---o---o---o   o---o---o
|               |       |       |
o   o---o---o   o   o   o   o   o
|       |   |       |   |   |   |
o---o   o   o---o---o   o---o   o
|       |               |       |
o   o---o---o---o   o---o   o---o
|   |           |   |           |
o   o   o   o   o   o---o   o   o
|   |   |   |   |       |   |   |
o   o   o   o   o---o   o---o   o
|   |   |   |   |   |           |
o   o   o   o   o   o---o---o   o
|       |   |   |           |   |
o   o---o   o   o   o   o---o   o
|           | ^ |               |
o---o---o---o---o---o---o---o---o
"""

# The corridor challenge: a 1 m corridor, the robot at its bottom end facing up, the first side
# exit 5 m ahead leading out; the corridor itself ends 1 m further on.
CORRIDOR_LEFT_GRID = """\
o   o   o---o
        |   |
o---o---o   o
            |
o---o---o   o
        |   |
o   o   o   o
        |   |
o   o   o   o
        |   |
o   o   o   o
        |   |
o   o   o   o
        | ^ |
o   o   o---o
"""


def _mirror(drawing: str) -> str:
    """Mirror a drawing left-right (arrows too)."""
    lines = drawing.rstrip("\n").split("\n")
    width = max(len(ln) for ln in lines)
    swap = str.maketrans({"<": ">", ">": "<"})
    return "\n".join(ln.ljust(width)[::-1].rstrip().translate(swap) for ln in lines) + "\n"


CORRIDOR_RIGHT_GRID = _mirror(CORRIDOR_LEFT_GRID)

BUNDLED_RESOLUTION_M = 0.025  # m per pixel of the bundled PGMs
BUNDLED_MARGIN_M = 0.5  # free border around the walls (room for the exit disc)
MARKER_RADIUS_M = 0.06  # the grey spawn dot of emc2013.pgm


# The bundled EMC-like maze (mazes/emc_rooms.*): seed and options of generate_emc_maze, picked
# for a start room of about 2 x 4 m in a maze of about 7 x 7 m.
EMC_ROOMS_SEED = 7
EMC_ROOMS_OPTIONS: dict[str, Any] = {"rooms": (2, 2), "exit_from": "corridor", "loops": 1}


def write_bundled(mazes_dir: Path) -> list[Path]:
    """Rebuild mazes/emc2013.{yaml,pgm}, mazes/corridor_{left,right}.{yaml,pgm} and
    mazes/emc_rooms.{yaml,pgm}."""
    out = []
    emc = maze_from_grid(EMC2013_GRID, 1.0, 0.1, name="emc2013")
    out.append(
        save_map(
            emc,
            mazes_dir / "emc2013.yaml",
            BUNDLED_RESOLUTION_M,
            BUNDLED_MARGIN_M,
            marker_radius_m=MARKER_RADIUS_M,
            write_spawn=False,
            comment="EMC 2013-style maze, 8x8 m, 1 m cells, 0.1 m walls; the grey dot is the\n"
            "spawn. Built by tools/gen_maze.py --bundled from its EMC2013_GRID.",
        )
    )
    for side, grid in (("left", CORRIDOR_LEFT_GRID), ("right", CORRIDOR_RIGHT_GRID)):
        maze = maze_from_grid(grid, 1.0, 0.1, name=f"corridor_{side}")
        out.append(
            save_map(
                maze,
                mazes_dir / f"corridor_{side}.yaml",
                BUNDLED_RESOLUTION_M,
                BUNDLED_MARGIN_M,
                write_spawn=True,
                comment=f"Corridor challenge: 1 m corridor, first exit on the {side} 5 m ahead.\n"
                "Built by tools/gen_maze.py --bundled.",
            )
        )
    rooms = layout_emc_maze(EMC_ROOMS_SEED, 5, 5, **EMC_ROOMS_OPTIONS, name="emc_rooms")
    command = emc_command(EMC_ROOMS_SEED, 5, 5, **EMC_ROOMS_OPTIONS).removeprefix("generated: ")
    out.append(
        save_map(
            rooms.maze(),
            mazes_dir / "emc_rooms.yaml",
            BUNDLED_RESOLUTION_M,
            BUNDLED_MARGIN_M,
            write_spawn=True,
            comment="EMC-like maze, 7 x 7 m: a start room of 2.3 x 4.2 m, a second room,\n"
            "corridors 0.7-1.6 m, walls 0.05-0.2 m thick, one loop, the exit off a corridor.\n"
            f"Built by tools/gen_maze.py --bundled, as\n{command} --format map",
        )
    )
    return out


def parse_range(text: str, kind: type = float) -> tuple[Any, Any]:
    """``0.7-1.6`` (or one value ``1.0``) → (low, high)."""
    lo, sep, hi = text.partition("-")
    try:
        low = kind(lo)
        return low, kind(hi) if sep else low
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected LOW-HIGH or one value, got {text!r}") from None


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--rows", type=int, default=8)
    ap.add_argument("--cols", type=int, default=8)
    ap.add_argument("--cell", type=float, default=1.0, help="cell size, m")
    ap.add_argument("--wall", default=None, help="wall thickness, m (--emc: a range, 0.05-0.2)")
    ap.add_argument("--loops", type=int, default=0, help="extra walls removed")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--format", choices=("grid", "map"), default="grid")
    ap.add_argument("--resolution", type=float, default=BUNDLED_RESOLUTION_M, help="m/pixel (map)")
    ap.add_argument("-o", "--output", type=Path, help="output .yaml (map: a .pgm beside it)")
    ap.add_argument("--bundled", action="store_true", help="rebuild the bundled mazes/ files")
    emc = ap.add_argument_group("EMC-like mazes (--emc)")
    emc.add_argument("--emc", action="store_true", help="rooms, mixed widths and walls")
    emc.add_argument("--widths", default="0.7-1.6", help="clear corridor widths, m (range)")
    emc.add_argument("--rooms", default="1-2", help="how many rooms (range)")
    emc.add_argument("--pillar", action="store_true", help="a pillar in the second room")
    emc.add_argument("--exit-from", choices=("any", "room", "corridor"), default="any")
    emc.add_argument("--heading-jitter", type=float, default=20.0, help="spawn heading ± deg")
    sg = ap.add_argument_group("arrow signs (--signs; plain mazes)")
    sg.add_argument("--signs", action="store_true", help="signs at the crossings of the way out")
    sg.add_argument("--sign-fraction", type=float, default=1.0, help="of those crossings (0-1)")
    sg.add_argument("--misleading", type=float, default=0.0, help="signs pointing wrong (0-1)")
    sg.add_argument("--sign-size", type=float, default=0.3, help="the boards' side, m")
    args = ap.parse_args(argv)
    if args.bundled:
        for p in write_bundled(ROOT / "mazes"):
            print(p)
        return 0
    if args.output is None:
        ap.error("-o PATH is required (or --bundled)")
    if args.emc:
        if args.signs:
            ap.error("--signs places signs in plain mazes (no --emc)")
        return _main_emc(ap, args)
    signs = None
    if args.signs:
        if not (0 <= args.sign_fraction <= 1 and 0 <= args.misleading <= 1):
            ap.error("--sign-fraction and --misleading are fractions in 0..1")
        signs = SignOptions(args.sign_fraction, args.misleading, args.sign_size)
    try:
        wall = float(args.wall) if args.wall is not None else 0.1
    except ValueError:
        ap.error(f"--wall: expected a thickness in m, got {args.wall!r} (a range needs --emc)")
    if args.rows < 2 or args.cols < 2 or not 0 < wall < args.cell:
        ap.error("need --rows, --cols >= 2 and 0 < --wall < --cell")
    args.output.parent.mkdir(parents=True, exist_ok=True)
    if args.format == "grid":
        text = generate(args.rows, args.cols, args.cell, wall, args.loops, args.seed, signs)
        args.output.write_text(text, encoding="utf-8")
    else:
        maze = generate_maze(args.rows, args.cols, args.cell, wall, args.loops, args.seed, signs)
        save_map(maze, args.output, args.resolution, max(args.cell / 2, args.resolution))
        if maze.signs:
            with args.output.open("a", encoding="utf-8") as f:
                f.write("signs:\n")
                for sg in maze.signs:
                    d = sg.as_dict()
                    f.write(
                        f"  - {{x: {d['x']}, y: {d['y']}, facing_deg: {d['facing_deg']},"
                        f" points: {d['points']}, size_m: {d['size_m']}}}\n"
                    )
    print(args.output)
    return 0


def _main_emc(ap: argparse.ArgumentParser, args: argparse.Namespace) -> int:
    try:
        options: dict[str, Any] = {
            "widths": parse_range(args.widths),
            "walls": parse_range(args.wall or "0.05-0.2"),
            "rooms": parse_range(args.rooms, int),
            "pillar": args.pillar,
            "exit_from": args.exit_from,
            "heading_jitter_deg": args.heading_jitter,
            "loops": args.loops,
        }
        if args.format == "grid" and args.pillar:
            raise ValueError("a text grid cannot hold a pillar: use --format map")
        layout = layout_emc_maze(args.seed, args.rows, args.cols, **options)
    except (ValueError, argparse.ArgumentTypeError) as exc:
        ap.error(str(exc))
    args.output.parent.mkdir(parents=True, exist_ok=True)
    if args.format == "grid":
        args.output.write_text(generate_emc(args.seed, args.rows, args.cols, **options), "utf-8")
    else:
        save_map(layout.maze(), args.output, args.resolution, BUNDLED_MARGIN_M)
    print(args.output)
    return 0


__all__ = [
    "EmcLayout",
    "EmcOptions",
    "Pose",
    "SignOptions",
    "generate",
    "generate_emc",
    "generate_emc_maze",
    "generate_grid",
    "generate_maze",
    "layout_emc_maze",
    "main",
    "place_signs",
    "write_bundled",
]

if __name__ == "__main__":
    raise SystemExit(main())
