"""The bundled mazes load, have sane sizes, a free spawn and a reachable exit."""

from __future__ import annotations

import math
import sys
from collections import Counter
from pathlib import Path

import pytest

from pico_fsm.paths import DEFAULT_MAZE, MAZES_DIR
from pico_fsm.sim.maze import load_maze
from pico_fsm.sim.mazecheck import check_maze
from pico_fsm.sim.occupancy import shortest_path_length
from pico_fsm.sim.textgrid import Grid, _blocked, parse_grid

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tools"))
import gen_maze  # noqa: E402

BUNDLED = sorted(MAZES_DIR.glob("*.yaml"))
CLEARANCE_M = 0.25  # about PICO's half width


def test_there_are_bundled_mazes() -> None:
    names = {p.stem for p in BUNDLED}
    assert {"emc2013", "corridor_left", "corridor_right", "emc_rooms"} <= names
    assert DEFAULT_MAZE.exists()


@pytest.mark.parametrize("path", BUNDLED, ids=lambda p: p.stem)
def test_bundled_maze_is_valid_and_solvable(path: Path) -> None:
    check_maze(path)
    maze = load_maze(path)
    s = maze.spawn
    assert not maze.in_wall(s.x, s.y, margin_m=CLEARANCE_M)
    assert len(maze.exits) == 1
    assert math.isfinite(shortest_path_length(maze, (s.x, s.y), CLEARANCE_M))


def test_emc2013_is_an_8_m_maze_of_few_rects_with_a_grey_dot_spawn() -> None:
    maze = load_maze(DEFAULT_MAZE)
    xmin, ymin, xmax, ymax = maze.bounds
    assert 7.5 < xmax - xmin < 8.5 and 7.5 < ymax - ymin < 8.5
    assert len(maze.walls) <= 300
    assert "\nspawn:" not in DEFAULT_MAZE.read_text()  # the grey dot marks it, as in the seed
    assert (maze.spawn.x, maze.spawn.y) == pytest.approx((3.5, 0.5), abs=0.03)
    assert maze.spawn.yaw == pytest.approx(math.pi / 2)  # along its corridor
    exit_ = maze.exits[0]
    assert exit_.y > ymax  # outside the outer wall
    # Solving it takes a good walk, not a straight line.
    assert shortest_path_length(maze, (maze.spawn.x, maze.spawn.y), CLEARANCE_M) > 12.0


def test_emc2013_pgm_is_what_its_generator_draws(tmp_path: Path) -> None:
    gen_maze.write_bundled(tmp_path)
    for name in ("emc2013", "corridor_left", "corridor_right", "emc_rooms"):
        assert (tmp_path / f"{name}.pgm").read_bytes() == (MAZES_DIR / f"{name}.pgm").read_bytes()
        assert (
            load_maze(tmp_path / f"{name}.yaml").walls
            == load_maze(MAZES_DIR / f"{name}.yaml").walls
        )


def test_emc_rooms_is_a_7_m_maze_with_a_2_by_4_m_start_room_and_a_second_room() -> None:
    maze = load_maze(MAZES_DIR / "emc_rooms.yaml")
    xmin, ymin, xmax, ymax = maze.bounds
    assert 6.0 <= xmax - xmin <= 8.0 and 6.0 <= ymax - ymin <= 8.0
    layout = gen_maze.layout_emc_maze(
        gen_maze.EMC_ROOMS_SEED, 5, 5, **gen_maze.EMC_ROOMS_OPTIONS, name="emc_rooms"
    )
    assert len(layout.rooms) == 2
    geo, start = layout.geometry, layout.rooms[0]
    size = sorted(
        (
            geo.xs[start.c0 + start.cols] - geo.xs[start.c0],
            geo.ys[start.r0] - geo.ys[start.r0 + start.rows],
        )
    )
    assert size[0] == pytest.approx(2.0, abs=0.4) and size[1] == pytest.approx(4.0, abs=0.4)
    clear = [w - layout.grid_wall_m for w in (*layout.column_widths_m, *layout.row_heights_m)]
    assert min(clear) < 1.0 and max(clear) > 1.4  # narrow and wide corridors in one maze
    assert all(0.7 - 1e-9 <= w <= 1.6 + 1e-9 for w in clear)
    # The loaded map is the generated maze: spawn (off-axis) in the start room, the exit.
    s, made = maze.spawn, layout.maze()
    assert (s.x, s.y, s.yaw) == pytest.approx((made.spawn.x, made.spawn.y, made.spawn.yaw))
    cell = geo.cell_at(s.x, s.y)
    assert cell is not None and start.contains(*cell)
    assert abs((math.degrees(s.yaw) + 45) % 90 - 45) > 1.0
    ((a,), (b,)) = maze.exits, made.exits
    assert (a.x, a.y) == pytest.approx((b.x, b.y), abs=0.1)
    assert shortest_path_length(maze, (s.x, s.y), CLEARANCE_M) > 8.0


def test_pico_runs_in_emc_rooms() -> None:
    from pico_fsm.run import Session, run_episode

    ep = run_episode(Session.build(load_maze(MAZES_DIR / "emc_rooms.yaml"), seed=0), 3.0)
    assert ep.error is None
    assert ep.sim_time_s > 0 and ep.shortest_path_m is not None
    assert math.isfinite(ep.shortest_path_m)


# --- the crossing types a robot meets in emc2013 ----------------------------------------------

_SIDES = {"N": (-1, 0), "E": (0, 1), "S": (1, 0), "W": (0, -1)}
_LEFT = {"N": "W", "W": "S", "S": "E", "E": "N"}
_RIGHT = {v: k for k, v in _LEFT.items()}
_TYPES = {
    frozenset(): "dead end",
    frozenset({"left", "right"}): "T",
    frozenset({"ahead", "left"}): "left+straight",
    frozenset({"ahead", "right"}): "right+straight",
    frozenset({"left"}): "left corner",
    frozenset({"right"}): "right corner",
    frozenset({"ahead"}): "corridor",
    frozenset({"ahead", "left", "right"}): "4-way",
}


def crossing_types(grid: Grid) -> tuple[Counter[str], int, int]:
    """Crossing types met on first arrival at each cell (breadth first from the start), the
    number of cells reached, and the number of ways out."""
    assert grid.start is not None
    r0, c0, _ = grid.start
    heading: dict[tuple[int, int], str | None] = {(r0, c0): None}
    queue, types, ways_out = [(r0, c0)], Counter[str](), 0
    while queue:
        r, c = queue.pop(0)
        opens = [s for s in "NESW" if not _blocked(grid, r, c, *_SIDES[s])]
        h = heading[(r, c)]
        if h is not None:
            rel = {"ahead": h, "left": _LEFT[h], "right": _RIGHT[h]}
            types[_TYPES[frozenset(k for k, s in rel.items() if s in opens)]] += 1
        for s in opens:
            n = (r + _SIDES[s][0], c + _SIDES[s][1])
            if not (0 <= n[0] < grid.rows and 0 <= n[1] < grid.cols):
                ways_out += 1
            elif n not in heading:
                heading[n] = s
                queue.append(n)
    return types, len(heading), ways_out


def test_emc2013_has_every_crossing_type_and_one_exit() -> None:
    grid = parse_grid(gen_maze.EMC2013_GRID)
    types, reached, ways_out = crossing_types(grid)
    assert reached == grid.rows * grid.cols == 64
    assert ways_out == 1
    assert types["T"] >= 2 and types["4-way"] == 1
    for kind in ("left corner", "right corner", "dead end", "left+straight", "right+straight"):
        assert types[kind] >= 1, kind


@pytest.mark.parametrize("side", ["left", "right"])
def test_corridor_first_exit_is_on_its_side_some_metres_ahead(side: str) -> None:
    maze = load_maze(MAZES_DIR / f"corridor_{side}.yaml")
    s, (d,) = maze.spawn, maze.exits
    assert s.yaw == pytest.approx(math.pi / 2)
    ahead = d.y - s.y
    lateral = d.x - s.x  # + is right when facing +y
    assert 4.0 <= ahead <= 6.0
    assert (lateral < -1.0) if side == "left" else (lateral > 1.0)
    length = shortest_path_length(maze, (s.x, s.y), CLEARANCE_M)
    assert ahead < length < ahead + abs(lateral) + 0.5
