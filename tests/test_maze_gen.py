"""tools/gen_maze.py: deterministic per seed, solvable, spawn facing a corridor, both formats."""

from __future__ import annotations

import math
import sys
from pathlib import Path

import pytest

from pico_fsm.sim.maze import Maze, load_maze
from pico_fsm.sim.occupancy import shortest_path_length
from pico_fsm.sim.textgrid import parse_grid, reachable

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tools"))
import gen_maze  # noqa: E402


def test_same_seed_same_maze_other_seed_other_maze() -> None:
    a = gen_maze.generate_grid(8, 8, 0, seed=5)
    assert a == gen_maze.generate_grid(8, 8, 0, seed=5)
    assert a != gen_maze.generate_grid(8, 8, 0, seed=6)


@pytest.mark.parametrize("seed", range(6))
def test_perfect_maze_reaches_every_cell_and_has_one_exit_far_away(seed: int) -> None:
    grid = parse_grid(gen_maze.generate_grid(6, 7, 0, seed))
    assert grid.start is not None
    r, c, _ = grid.start
    assert (r, c) == (5, 0)
    assert len(reachable(grid, (r, c))) == 6 * 7
    gaps = [k for k, wall in enumerate(grid.h_walls[0]) if not wall]
    assert len(gaps) == 1 and gaps[0] >= 7 // 2
    # A perfect maze is a tree: cells - 1 passages.
    inner_h = sum(not w for row in grid.h_walls[1:-1] for w in row)
    inner_v = sum(not w for row in grid.v_walls for w in row[1:-1])
    assert inner_h + inner_v == 6 * 7 - 1


@pytest.mark.parametrize("seed", range(6))
def test_spawn_faces_down_a_corridor(seed: int) -> None:
    maze = gen_maze.generate_maze(5, 5, 1.0, 0.1, loops=3, seed=seed)
    s = maze.spawn
    ahead = (s.x + 0.9 * math.cos(s.yaw), s.y + 0.9 * math.sin(s.yaw))
    assert not maze.in_wall(*ahead, margin_m=0.2)  # an open cell in front, not a wall


def wall_area(maze: Maze) -> float:
    return sum((w.x1 - w.x0) * (w.y1 - w.y0) for w in maze.walls)


def test_loops_remove_extra_walls_and_stay_solvable() -> None:
    perfect = gen_maze.generate_maze(8, 8, 1.0, 0.1, loops=0, seed=3)
    loopy = gen_maze.generate_maze(8, 8, 1.0, 0.1, loops=6, seed=3)
    assert wall_area(loopy) < wall_area(perfect)
    s = loopy.spawn
    assert math.isfinite(shortest_path_length(loopy, (s.x, s.y), 0.25))


def test_cli_writes_a_grid_file_that_loads(tmp_path: Path) -> None:
    out = tmp_path / "g.yaml"
    assert gen_maze.main(["--rows", "4", "--cols", "5", "--seed", "2", "-o", str(out)]) == 0
    maze = load_maze(out)
    assert maze.bounds == pytest.approx((-0.05, -0.05, 5.05, 4.05))
    s = maze.spawn
    assert math.isfinite(shortest_path_length(maze, (s.x, s.y), 0.25))


def test_cli_writes_a_map_that_loads_like_the_grid(tmp_path: Path) -> None:
    out = tmp_path / "m.yaml"
    args = ["--rows", "4", "--cols", "4", "--cell", "0.8", "--wall", "0.1", "--loops", "2"]
    assert gen_maze.main([*args, "--seed", "9", "--format", "map", "-o", str(out)]) == 0
    assert (tmp_path / "m.pgm").exists()
    from_map = load_maze(out)
    from_grid = gen_maze.generate_maze(4, 4, 0.8, 0.1, 2, 9)
    assert from_map.bounds == pytest.approx(from_grid.bounds, abs=0.03)
    assert from_map.spawn.yaw == pytest.approx(from_grid.spawn.yaw)
    s = from_map.spawn
    assert math.isfinite(shortest_path_length(from_map, (s.x, s.y), 0.2))
    (d,) = from_map.exits
    (g,) = from_grid.exits
    assert (d.x, d.y) == pytest.approx((g.x, g.y), abs=0.1)
