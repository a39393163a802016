"""Occupancy grids: rectangle merge, rasterize, dilation, geodesic distance to the exit."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pico_fsm.messages import Pose
from pico_fsm.sim.maze import Maze, Rect
from pico_fsm.sim.occupancy import (
    centreline_path_length,
    dilate,
    grid_to_rects,
    rasterize,
    shortest_path_length,
)
from pico_fsm.sim.textgrid import maze_from_grid


def cover(rects: tuple[Rect, ...], shape: tuple[int, int]) -> np.ndarray:
    out = np.zeros(shape, dtype=int)
    for r in rects:
        out[round(r.y0) : round(r.y1), round(r.x0) : round(r.x1)] += 1
    return out


def test_random_grids_merge_into_disjoint_rects_with_exact_union() -> None:
    rng = np.random.default_rng(7)
    for _ in range(20):
        occ = rng.random((23, 17)) < 0.4
        rects = grid_to_rects(occ, 1.0)
        counts = cover(rects, occ.shape)
        assert (counts == occ).all()  # union exact, no overlaps
        assert len(rects) <= occ.sum()


def test_rect_merge_uses_resolution_and_origin() -> None:
    occ = np.ones((2, 3), dtype=bool)
    assert grid_to_rects(occ, 0.5, (1.0, -1.0)) == (Rect(1.0, -1.0, 2.5, 0.0),)


def test_rasterize_round_trips_a_grid_maze() -> None:
    grid = "o---o---o\n| S     |\no   o---o\n|       |\no---o   o\n"
    maze = maze_from_grid(grid, 1.0, 0.1)
    cells = rasterize(maze, 0.05)
    assert cells.shape == (42, 42)
    again = Maze("again", grid_to_rects(cells, 0.05, maze.bounds[:2]), maze.spawn)
    assert (rasterize(again, 0.05) == cells).all()
    # the middle wall (post line 1, cell 1) is 2 cells thick at y = 1.0
    iy = round((1.0 - maze.bounds[1]) / 0.05)
    ix = round((1.5 - maze.bounds[0]) / 0.05)
    assert cells[iy - 1 : iy + 1, ix].all() and not cells[iy - 2, ix] and not cells[iy + 1, ix]


def test_thin_walls_never_vanish() -> None:
    maze = Maze("thin", (Rect(0.0, 0.0, 1.0, 0.001), Rect(0.0, 0.0, 0.001, 1.0)), Pose(0.5, 0.5, 0))
    cells = rasterize(maze, 0.1)
    assert cells[0].all() and cells[:, 0].all()


def test_dilate_grows_by_the_radius() -> None:
    occ = np.zeros((11, 11), dtype=bool)
    occ[5, 5] = True
    grown = dilate(occ, 2.0)
    assert grown.sum() == 13  # the disc of radius 2 on a grid
    assert grown[5, 3] and grown[3, 5] and not grown[3, 3]


CORRIDOR = """\
o---o---o---o---o
| >             |
o---o---o---o   o
"""


def test_shortest_path_follows_the_corridor_to_the_exit() -> None:
    maze = maze_from_grid(CORRIDOR, 1.0, 0.1)
    assert len(maze.exits) == 1
    length = shortest_path_length(maze, (0.5, 0.5), 0.2)
    # right 3 m to the middle of the last cell, then down 0.5 m into the exit disc, corner cut
    assert 3.0 < length < 3.6


ZIGZAG = """\
o---o---o---o
| >     |   |
o---o   o   o
|       |   |
o   o---o   o
|           |
o---o---o   o
"""


def test_graph_distance_runs_through_the_crossing_centres() -> None:
    maze = maze_from_grid(ZIGZAG, 1.0, 0.1)
    start = (maze.spawn.x, maze.spawn.y)
    # right 1, down 1, left 1, down 1, right 2 (centre to centre), down 0.5 to the exit disc
    assert centreline_path_length(maze, start, 0.2) == pytest.approx(6.5, abs=0.15)
    assert shortest_path_length(maze, start, 0.2) < 5.0  # the tight way cuts every corner
    assert math.isinf(centreline_path_length(maze, start, 0.5))  # wider than the corridors


def test_clearance_wider_than_the_corridor_blocks_the_path() -> None:
    maze = maze_from_grid(CORRIDOR, 1.0, 0.1)
    assert math.isinf(shortest_path_length(maze, (0.5, 0.5), 0.5))


def test_without_exit_discs_the_way_out_is_leaving_the_bounds() -> None:
    corridor = maze_from_grid(CORRIDOR, 1.0, 0.1)
    box = Maze("box", (*corridor.walls, Rect(3.0, -0.05, 4.05, 0.05)), corridor.spawn)  # gap shut
    assert math.isinf(shortest_path_length(box, (0.5, 0.5), 0.2))
    open_bounds = Maze("open", corridor.walls, corridor.spawn)  # no discs: out of the bounds
    assert math.isfinite(shortest_path_length(open_bounds, (0.5, 0.5), 0.2))


def test_start_outside_is_zero() -> None:
    maze = maze_from_grid(CORRIDOR, 1.0, 0.1)
    d = maze.exits[0]
    assert shortest_path_length(maze, (d.x, d.y), 0.2) == 0.0


@pytest.mark.parametrize("res", [0.025, 0.05, 0.1])
def test_path_length_is_stable_across_resolutions(res: float) -> None:
    maze = maze_from_grid(CORRIDOR, 1.0, 0.1)
    assert shortest_path_length(maze, (0.5, 0.5), 0.2, res) == pytest.approx(3.3, abs=0.25)


def test_hand_edited_emc_sized_map_with_ragged_walls_stays_at_a_few_hundred_rects() -> None:
    # A 336×339 px map like the EMC simulator's: an 8×8 maze at 0.025 m/px whose walls carry
    # one-pixel bumps, as a GIMP-edited map does.
    import sys
    from pathlib import Path

    sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tools"))
    import gen_maze

    maze = maze_from_grid(gen_maze.EMC2013_GRID, 1.0, 0.1)
    cells = rasterize(maze, 0.025)  # 324×324 px
    canvas = np.zeros((339, 336), dtype=bool)
    canvas[: cells.shape[0], : cells.shape[1]] = cells
    rng = np.random.default_rng(1)
    edge = dilate(canvas, 1.0) & ~canvas
    bumps = edge & (rng.random(canvas.shape) < 0.02)
    noisy = canvas | bumps
    rects = grid_to_rects(noisy, 0.025)
    assert (cover_scaled(rects, noisy.shape, 0.025) == noisy).all()
    assert len(rects) <= 500


def cover_scaled(rects: tuple[Rect, ...], shape: tuple[int, int], res: float) -> np.ndarray:
    out = np.zeros(shape, dtype=int)
    for r in rects:
        out[round(r.y0 / res) : round(r.y1 / res), round(r.x0 / res) : round(r.x1 / res)] += 1
    return out
