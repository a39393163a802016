"""Generate maze files: random perfect mazes (with optional loops) and the bundled mazes.

    python tools/gen_maze.py --rows 8 --cols 8 --seed 3 -o out/m.yaml              # text grid
    python tools/gen_maze.py --rows 8 --cols 8 --loops 4 --format map -o out/m.yaml  # YAML+PGM
    python tools/gen_maze.py --bundled                # rebuild mazes/emc2013.* and corridor_*.*

Random mazes: randomized depth-first search from the spawn (the bottom-left corner cell, which is
therefore a dead end facing its only open side, down a corridor), then ``--loops`` extra interior
walls removed; one exit, a gap in the top wall on the far (right) half. Deterministic per seed.
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from pico_fsm.messages import Pose  # noqa: E402
from pico_fsm.sim.mapfile import save_map  # noqa: E402
from pico_fsm.sim.maze import Maze  # noqa: E402
from pico_fsm.sim.textgrid import maze_from_grid  # noqa: E402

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


def generate(rows: int, cols: int, cell_m: float, wall_m: float, loops: int, seed: int) -> str:
    """The text of a grid-format maze file (see :func:`generate_grid`)."""
    drawing = generate_grid(rows, cols, loops, seed)
    name = f"gen_{rows}x{cols}_l{loops}_s{seed}"
    comment = (
        f"generated: tools/gen_maze.py --rows {rows} --cols {cols} --loops {loops} --seed {seed}"
    )
    return grid_yaml(drawing, cell_m, wall_m, name, comment)


def generate_maze(
    rows: int, cols: int, cell_m: float, wall_m: float, loops: int, seed: int
) -> Maze:
    """The generated maze as a :class:`Maze`."""
    name = f"gen_{rows}x{cols}_l{loops}_s{seed}"
    return maze_from_grid(generate_grid(rows, cols, loops, seed), cell_m, wall_m, name=name)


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


def write_bundled(mazes_dir: Path) -> list[Path]:
    """Rebuild mazes/emc2013.{yaml,pgm} and mazes/corridor_{left,right}.{yaml,pgm}."""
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
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--rows", type=int, default=8)
    ap.add_argument("--cols", type=int, default=8)
    ap.add_argument("--cell", type=float, default=1.0, help="cell size, m")
    ap.add_argument("--wall", type=float, default=0.1, help="wall thickness, m")
    ap.add_argument("--loops", type=int, default=0, help="extra walls removed")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--format", choices=("grid", "map"), default="grid")
    ap.add_argument("--resolution", type=float, default=BUNDLED_RESOLUTION_M, help="m/pixel (map)")
    ap.add_argument("-o", "--output", type=Path, help="output .yaml (map: a .pgm beside it)")
    ap.add_argument("--bundled", action="store_true", help="rebuild the bundled mazes/ files")
    args = ap.parse_args(argv)
    if args.bundled:
        for p in write_bundled(ROOT / "mazes"):
            print(p)
        return 0
    if args.output is None:
        ap.error("-o PATH is required (or --bundled)")
    if args.rows < 2 or args.cols < 2 or not 0 < args.wall < args.cell:
        ap.error("need --rows, --cols >= 2 and 0 < --wall < --cell")
    args.output.parent.mkdir(parents=True, exist_ok=True)
    if args.format == "grid":
        text = generate(args.rows, args.cols, args.cell, args.wall, args.loops, args.seed)
        args.output.write_text(text, encoding="utf-8")
    else:
        maze = generate_maze(args.rows, args.cols, args.cell, args.wall, args.loops, args.seed)
        save_map(maze, args.output, args.resolution, max(args.cell / 2, args.resolution))
    print(args.output)
    return 0


__all__ = ["Pose", "generate", "generate_grid", "generate_maze", "main", "write_bundled"]

if __name__ == "__main__":
    raise SystemExit(main())
