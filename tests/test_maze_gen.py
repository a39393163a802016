"""tools/gen_maze.py: deterministic per seed, solvable, spawn facing a corridor, both formats;
EMC-like mazes (rooms, mixed widths and walls, pillars); the acceptance sets' mazes."""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import pytest

from pico_fsm.sim.maze import Maze, Rect, load_maze
from pico_fsm.sim.occupancy import shortest_path_length
from pico_fsm.sim.textgrid import parse_grid, reachable

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tools"))
import gen_maze  # noqa: E402
import maze_acceptance  # noqa: E402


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


# --- EMC-like mazes ---------------------------------------------------------------------------

WIDTHS, WALLS, JITTER = (0.7, 1.6), (0.05, 0.2), 20.0


def openings(layout: gen_maze.EmcLayout, room: gen_maze.Room) -> int:
    """Open sides of a room to cells outside it (the exit gap not counted)."""
    rows, cols = layout.walls.v.shape[0], layout.walls.h.shape[1]
    count = 0
    for r, c in room.cells():
        for dr, dc in ((-1, 0), (1, 0), (0, -1), (0, 1)):
            n = (r + dr, c + dc)
            inside = 0 <= n[0] < rows and 0 <= n[1] < cols
            if inside and not room.contains(*n) and gen_maze._is_open(layout.walls, r, c, dr, dc):
                count += 1
    return count


def exit_cell(layout: gen_maze.EmcLayout) -> tuple[int, int]:
    kind, r, c = layout.exit
    rows, cols = layout.walls.v.shape[0], layout.walls.h.shape[1]
    if kind == "h":
        return (0 if r == 0 else rows - 1), c
    return r, (0 if c == 0 else cols - 1)


def rect_gap(a: Rect, b: Rect) -> float:
    dx = max(a.x0 - b.x1, b.x0 - a.x1, 0.0)
    dy = max(a.y0 - b.y1, b.y0 - a.y1, 0.0)
    return math.hypot(dx, dy)


EMC_CASES = [(0, 3, 3), (1, 4, 6), (2, 6, 5), (3, 6, 6)]


@pytest.mark.parametrize(("seed", "rows", "cols"), EMC_CASES)
def test_emc_maze_has_rooms_mixed_widths_and_walls_and_a_spawn_in_the_start_room(
    seed: int, rows: int, cols: int
) -> None:
    layout = gen_maze.layout_emc_maze(seed, rows, cols, loops=seed % 2)
    maze = layout.maze()
    # Column widths and row heights: a clear width of the range plus the thickest wall.
    for size in (*layout.column_widths_m, *layout.row_heights_m):
        assert WIDTHS[0] + WALLS[1] - 1e-9 <= size <= WIDTHS[1] + WALLS[1] + 1e-9
    assert len(set(layout.column_widths_m)) > 1
    # Wall segments of mixed thickness.
    thicknesses = set(layout.thickness.values())
    assert len(thicknesses) > 1 and all(WALLS[0] <= t <= WALLS[1] for t in thicknesses)
    # Rooms: 2..3 x 2..3 cells, no inner walls, not touching, each with two openings or more.
    assert 1 <= len(layout.rooms) <= 2
    for room in layout.rooms:
        assert 2 <= room.rows <= 3 and 2 <= room.cols <= 3
        assert openings(layout, room) >= 2
        for r, c in room.cells():
            if room.contains(r + 1, c):
                assert not layout.walls.h[r + 1, c]
            if room.contains(r, c + 1):
                assert not layout.walls.v[r, c + 1]
    if len(layout.rooms) == 2:
        assert not layout.rooms[0].touches(layout.rooms[1])
    # Every cell reachable; the spawn in the start room, clear of the walls, heading off-axis.
    grid = parse_grid(gen_maze.draw(layout.walls, (-1, -1), " "))
    assert len(reachable(grid, (0, 0))) == rows * cols
    s = maze.spawn
    cell = layout.geometry.cell_at(s.x, s.y)
    assert cell is not None and layout.rooms[0].contains(*cell)
    assert not maze.in_wall(s.x, s.y, margin_m=0.45)
    off_axis = abs((math.degrees(s.yaw) + 45) % 90 - 45)
    assert off_axis <= JITTER + 1e-6
    # One exit, outside the outer wall; PICO (radius 0.2 m) gets there.
    (d,) = maze.exits
    xmin, ymin, xmax, ymax = maze.bounds
    assert not (xmin < d.x < xmax and ymin < d.y < ymax)
    assert math.isfinite(shortest_path_length(maze, (s.x, s.y), 0.2))


def test_emc_same_seed_same_maze_other_seed_other_maze() -> None:
    a = gen_maze.generate_emc_maze(4, 5, 5)
    assert a == gen_maze.generate_emc_maze(4, 5, 5)
    assert a.walls != gen_maze.generate_emc_maze(5, 5, 5).walls
    assert a.spawn.yaw != pytest.approx(round(a.spawn.yaw / (math.pi / 2)) * math.pi / 2)


def test_emc_heading_jitter_zero_faces_an_axis() -> None:
    s = gen_maze.generate_emc_maze(4, 5, 5, heading_jitter_deg=0.0).spawn
    assert abs((math.degrees(s.yaw) + 45) % 90 - 45) == pytest.approx(0.0, abs=1e-9)


@pytest.mark.parametrize("exit_from", ["room", "corridor"])
def test_emc_exit_leaves_from_the_asked_kind_of_cell_as_far_as_possible(
    exit_from: gen_maze.ExitFrom,
) -> None:
    for seed in range(4):
        layout = gen_maze.layout_emc_maze(seed, 6, 6, rooms=(2, 2), exit_from=exit_from)
        assert len(layout.rooms) == 2
        r, c = exit_cell(layout)
        in_room = [k for k, room in enumerate(layout.rooms) if room.contains(r, c)]
        assert in_room == ([1] if exit_from == "room" else [])
        start = layout.geometry.cell_at(layout.spawn.x, layout.spawn.y)
        assert start is not None
        dist = gen_maze._open_cells(layout.walls, start)
        same_kind = [
            (rr, cc)
            for (rr, cc) in dist
            if gen_maze._outer_sides(6, 6, rr, cc)
            and any(room.contains(rr, cc) for room in layout.rooms[1:]) == (exit_from == "room")
            and not layout.rooms[0].contains(rr, cc)
        ]
        assert dist[(r, c)] == max(dist[rc] for rc in same_kind)


def test_emc_rooms_form_a_tree_and_loops_remove_walls() -> None:
    for seed in range(4):
        perfect = gen_maze.layout_emc_maze(seed, 5, 6)
        nodes = gen_maze._Nodes(5, 6, perfect.rooms)
        links = {seg for links in nodes.links.values() for seg in links.values()}
        open_links = [seg for seg in links if seg not in perfect.thickness]
        n_nodes = len(set(nodes.of.values()))
        assert len(open_links) == n_nodes - 1  # a spanning tree over cells and rooms
        loopy = gen_maze.layout_emc_maze(seed, 5, 6, loops=2)
        assert len([seg for seg in links if seg not in loopy.thickness]) == n_nodes - 1 + 2


def test_emc_pillar_stands_free_in_the_second_room() -> None:
    for seed in range(4):
        layout = gen_maze.layout_emc_maze(seed, 6, 6, pillar=True)
        pillar = layout.pillar
        assert pillar is not None
        maze = layout.maze()
        length = max(pillar.x1 - pillar.x0, pillar.y1 - pillar.y0)
        assert 0.3 - 1e-9 <= length <= 0.6 + 1e-9
        cell = layout.geometry.cell_at((pillar.x0 + pillar.x1) / 2, (pillar.y0 + pillar.y1) / 2)
        assert cell is not None and layout.rooms[1].contains(*cell)
        assert min(rect_gap(pillar, w) for w in maze.walls if w != pillar) >= 0.8 - 1e-9
        s = maze.spawn
        assert not maze.in_wall(s.x, s.y, margin_m=0.45)
        assert math.isfinite(shortest_path_length(maze, (s.x, s.y), 0.2))


def test_emc_options_that_cannot_be_met_are_value_errors() -> None:
    with pytest.raises(ValueError, match="second room"):
        gen_maze.generate_emc_maze(0, 3, 3, pillar=True)
    with pytest.raises(ValueError, match="widths"):
        gen_maze.generate_emc_maze(0, 4, 4, widths=(0.3, 1.0))
    with pytest.raises(ValueError, match="3 rows"):
        gen_maze.generate_emc_maze(0, 2, 4)


def test_emc_cli_grid_file_loads_with_the_drawn_sizes_and_spawn(tmp_path: Path) -> None:
    out = tmp_path / "e.yaml"
    args = ["--emc", "--rows", "4", "--cols", "5", "--seed", "3", "--loops", "1"]
    assert gen_maze.main([*args, "--exit-from", "corridor", "-o", str(out)]) == 0
    text = out.read_text()
    assert "column_widths_m: [" in text and "wall_thickness_m: 0.2\n" in text
    loaded = load_maze(out)
    made = gen_maze.generate_emc_maze(3, 4, 5, exit_from="corridor", loops=1)
    assert (loaded.spawn.x, loaded.spawn.y) == pytest.approx((made.spawn.x, made.spawn.y))
    assert loaded.spawn.yaw == pytest.approx(made.spawn.yaw, abs=1e-9)
    assert loaded.bounds == pytest.approx(made.bounds, abs=1e-6)
    ((a,), (b,)) = loaded.exits, made.exits
    assert (a.x, a.y, a.radius) == pytest.approx((b.x, b.y, b.radius))


def test_emc_cli_map_loads_like_the_generated_maze(tmp_path: Path) -> None:
    out = tmp_path / "m.yaml"
    args = ["--emc", "--rows", "6", "--cols", "6", "--seed", "1", "--pillar", "--format", "map"]
    assert gen_maze.main([*args, "--wall", "0.05-0.15", "-o", str(out)]) == 0
    loaded = load_maze(out)
    made = gen_maze.generate_emc_maze(1, 6, 6, walls=(0.05, 0.15), pillar=True)
    assert loaded.bounds == pytest.approx(made.bounds, abs=0.03)
    assert (loaded.spawn.x, loaded.spawn.y) == pytest.approx((made.spawn.x, made.spawn.y))
    ((a,), (b,)) = loaded.exits, made.exits
    assert (a.x, a.y) == pytest.approx((b.x, b.y), abs=0.1)


def test_cli_rejects_a_pillar_in_a_text_grid_and_a_wall_range_without_emc(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = str(tmp_path / "x.yaml")
    with pytest.raises(SystemExit) as info:
        gen_maze.main(["--emc", "--rows", "6", "--cols", "6", "--pillar", "-o", out])
    assert info.value.code == 2
    assert "--format map" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        gen_maze.main(["--wall", "0.05-0.2", "-o", out])
    assert "needs --emc" in capsys.readouterr().err


# --- the EMC-like acceptance set (tools/maze_acceptance.py --kind emc) ------------------------


def test_emc_acceptance_set_is_deterministic_and_as_issue_11_asks() -> None:
    specs = maze_acceptance.pick_mazes(0, "emc")
    assert specs == maze_acceptance.pick_mazes(0, "emc")
    assert specs != maze_acceptance.pick_mazes(1, "emc")
    assert [s.name for s in specs if s.bundled] == ["emc_rooms"]
    generated = [s for s in specs if not s.bundled]
    assert len(generated) == 20 and all(s.kind == "emc" for s in generated)
    assert sum(1 for s in generated if s.emc and s.emc.pillar) == 5
    assert sum(1 for s in generated if s.loops > 0) == 5
    assert all(s.loops <= 2 for s in generated)
    exits = set()
    for s in generated:
        assert s.emc is not None
        assert 3 <= s.rows <= 6 and 3 <= s.cols <= 6
        assert s.emc.widths == (0.7, 1.6) and s.emc.walls == (0.05, 0.2)
        rooms = s.emc.rooms[0]
        exits.add(s.emc.exit_from)
        # The name gives the parameters.
        want = (
            f"emc_{s.rows}x{s.cols}_r{rooms}_p{int(s.emc.pillar)}"
            f"_e{s.emc.exit_from[:4]}_l{s.loops}_s{s.seed}"
        )
        assert s.name == want
        layout = gen_maze.layout_emc_maze(s.seed, s.rows, s.cols, loops=s.loops, **vars(s.emc))
        assert len(layout.rooms) == rooms
        maze = s.build()
        assert maze.walls == layout.maze().walls and maze.name == s.name
        sp = maze.spawn
        assert math.isfinite(shortest_path_length(maze, (sp.x, sp.y), 0.2))
    assert exits == {"room", "corridor"}


def test_grid_acceptance_set_is_still_the_default() -> None:
    grid = maze_acceptance.pick_mazes(0)
    assert grid == maze_acceptance.pick_mazes(0, "grid")
    assert [s.kind for s in grid] == ["bundled"] * 3 + ["grid"] * 20
    known = maze_acceptance.MazeSpec(
        "gen_3x3_c1.13_w0.129_l0_s316466", 3, 3, 1.13, 0.129, 0, 316466
    )
    assert known in grid  # as issue 6's set was picked


def test_acceptance_cli_runs_the_emc_kind(capsys: pytest.CaptureFixture[str]) -> None:
    argv = ["--kind", "emc", "--only", "emc_rooms", "--seeds", "0", "--max-time", "1", "--json"]
    assert maze_acceptance.main(argv) in (0, 1)
    out = json.loads(capsys.readouterr().out)
    assert [(r["maze"], r["seed"], r["error"]) for r in out["runs"]] == [("emc_rooms", 0, None)]
