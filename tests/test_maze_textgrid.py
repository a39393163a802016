"""Micromouse-style text grids: walls where drawn, start markers, exits from gaps, errors; mixed
cell sizes, also as a scenario's column_scale / row_scale."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from pico_fsm.errors import InputError
from pico_fsm.scenarios import SpawnOffset, load_scenario, maze_for, spawn_pose, start_width
from pico_fsm.sim.maze import load_maze
from pico_fsm.sim.textgrid import maze_from_grid, parse_grid

EXAMPLE = """\
o---o---o---o
| S     |   |
o   o---o   o
|           |
o---o   o---o
"""


def test_walls_are_where_they_are_drawn() -> None:
    g = parse_grid(EXAMPLE)
    assert (g.rows, g.cols) == (2, 3)
    assert g.h_walls == ((True, True, True), (False, True, False), (True, False, True))
    assert g.v_walls == ((True, False, True, True), (True, False, False, True))
    maze = maze_from_grid(EXAMPLE, 1.0, 0.1)
    assert maze.in_wall(2.0, 1.5)  # the '|' right of the first row's middle cell
    assert maze.in_wall(1.5, 1.0)  # the '---' under it
    assert not maze.in_wall(0.5, 1.0)  # the gap under the S cell
    assert not maze.in_wall(1.5, 0.5)


def test_cell_size_and_wall_thickness_scale_the_geometry() -> None:
    maze = maze_from_grid(EXAMPLE, 0.8, 0.2)
    assert maze.bounds == pytest.approx((-0.1, -0.1, 3 * 0.8 + 0.1, 2 * 0.8 + 0.1))
    assert maze.in_wall(0.8 * 2 + 0.09, 0.8 * 1.5)
    assert not maze.in_wall(0.8 * 2 + 0.11, 0.8 * 1.5)


def test_straight_wall_runs_become_single_rects() -> None:
    assert len(maze_from_grid(EXAMPLE, 1.0, 0.1).walls) == 7


def test_s_spawns_at_the_cell_centre_facing_the_longest_open_side() -> None:
    maze = maze_from_grid(EXAMPLE, 1.0, 0.1)
    assert (maze.spawn.x, maze.spawn.y) == (0.5, 1.5)
    assert maze.spawn.yaw == pytest.approx(0.0)  # right: 1 cell; down: 1 cell then a wall


def test_s_in_a_dead_end_faces_its_only_opening() -> None:
    grid = "o---o---o\n| S |   |\no   o   o\n|       |\no---o   o\n"
    maze = maze_from_grid(grid, 1.0, 0.1)
    assert maze.spawn.yaw == pytest.approx(-math.pi / 2)


@pytest.mark.parametrize(
    ("arrow", "yaw"), [("^", math.pi / 2), (">", 0.0), ("v", -math.pi / 2), ("<", math.pi)]
)
def test_arrow_gives_the_heading(arrow: str, yaw: float) -> None:
    maze = maze_from_grid(EXAMPLE.replace("S", arrow), 1.0, 0.1)
    assert maze.spawn.yaw == pytest.approx(yaw)


def test_gap_in_the_outer_wall_is_an_exit_one_cell_outside() -> None:
    maze = maze_from_grid(EXAMPLE, 1.0, 0.1)
    assert [(d.x, d.y, d.radius) for d in maze.exits] == [(1.5, -0.5, 0.5)]
    assert maze.is_out(1.5, -0.3) and not maze.is_out(1.5, 0.3)


def test_sealed_empty_parts_of_a_drawing_are_not_exits() -> None:
    grid = "o---o   o\n| S |    \no---o   o\n"  # right column: empty and open, but unreachable
    with pytest.raises(InputError, match="no exit"):
        maze_from_grid(grid, 1.0, 0.1)


def test_ragged_right_edges_read_as_spaces() -> None:
    ragged = "o---o---o---o\n| S     |   |\no   o---o   o\n|           |\no---o   o---o"
    trailing = "\n".join(line + "   " for line in ragged.split("\n"))
    assert maze_from_grid(ragged, 1.0, 0.1) == maze_from_grid(trailing, 1.0, 0.1)
    short = "o---o---o\n| S\no---o---o\n"  # the missing '|' is a gap: an exit on the right
    maze = maze_from_grid(short, 1.0, 0.1)
    assert [(d.x, d.y) for d in maze.exits] == [(2.5, 0.5)]


def test_indented_inline_grid_is_dedented() -> None:
    indented = "\n".join("        " + line for line in EXAMPLE.split("\n"))
    assert maze_from_grid(indented, 1.0, 0.1).walls == maze_from_grid(EXAMPLE, 1.0, 0.1).walls


def test_bad_character_points_at_row_and_column() -> None:
    bad = EXAMPLE.replace("| S     |", "| S   X |")
    with pytest.raises(InputError) as info:
        maze_from_grid(bad, 1.0, 0.1, source="s.yaml", first_line=10, first_col=5)
    loc = info.value.location
    assert (loc.file, loc.line, loc.col) == ("s.yaml", 11, 5 + 6)
    assert "unexpected 'X'" in info.value.message


def test_two_start_markers_and_no_start_are_errors() -> None:
    with pytest.raises(InputError, match="second start"):
        maze_from_grid(EXAMPLE.replace("|   |\no", "| S |\no", 1), 1.0, 0.1)
    with pytest.raises(InputError, match="no spawn"):
        maze_from_grid(EXAMPLE.replace("S", " "), 1.0, 0.1)


def test_grid_must_end_with_posts() -> None:
    with pytest.raises(InputError, match="end with a line of posts") as info:
        maze_from_grid("o---o\n| S |\no   o\n|   |\n", 1.0, 0.1)
    assert info.value.location.line == 4


def test_yaml_grid_file_errors_point_into_the_file(tmp_path: Path) -> None:
    p = tmp_path / "g.yaml"
    body = "".join(f"  {line}\n" for line in EXAMPLE.replace("|   |\no", "| ? |\no").split("\n"))
    p.write_text(f"name: g\ncell_size_m: 1.0\nwall_thickness_m: 0.1\ngrid: |\n{body}", "utf-8")
    with pytest.raises(InputError) as info:
        load_maze(p)
    loc = info.value.location
    assert (loc.file, loc.line, loc.col) == (str(p), 6, 3 + 10)


def test_yaml_grid_file_loads_with_explicit_spawn_and_exit(tmp_path: Path) -> None:
    p = tmp_path / "g.yaml"
    body = "".join(f"  {line}\n" for line in EXAMPLE.replace("S", " ").split("\n"))
    p.write_text(
        f"cell_size_m: 0.5\nwall_thickness_m: 0.05\nspawn: [0.25, 0.75, 0.0]\n"
        f"exit: [0.75, -0.25, 0.25]\ngrid: |\n{body}",
        "utf-8",
    )
    maze = load_maze(p)
    assert maze.name == "g" and maze.source == str(p)
    assert (maze.spawn.x, maze.spawn.y, maze.spawn.yaw) == (0.25, 0.75, 0.0)
    assert [(d.x, d.y, d.radius) for d in maze.exits] == [(0.75, -0.25, 0.25)]


def test_yaml_grid_unknown_key_and_bad_spawn(tmp_path: Path) -> None:
    p = tmp_path / "g.yaml"
    body = "".join(f"  {line}\n" for line in EXAMPLE.replace("S", " ").split("\n"))
    p.write_text(f"cell_size: 1.0\ngrid: |\n{body}", "utf-8")
    with pytest.raises(InputError, match="did you mean 'cell_size_m'") as info:
        load_maze(p)
    assert info.value.location.line == 1
    p.write_text(f"spawn: [2.0, 1.5, 0]\ngrid: |\n{body}", "utf-8")
    with pytest.raises(InputError, match="inside a wall") as info:
        load_maze(p)
    assert info.value.location.line == 1


def test_bare_txt_grid_uses_default_sizes(tmp_path: Path) -> None:
    p = tmp_path / "tiny.txt"
    p.write_text(EXAMPLE, "utf-8")
    maze = load_maze(p)
    assert maze.name == "tiny" and maze.bounds == pytest.approx((-0.05, -0.05, 3.05, 2.05))


# --- mixed cell sizes -------------------------------------------------------------------------

T_BRANCH = """\
o---o---o---o
  .
o---o   o---o
    | ^ |
    o---o
"""


def test_column_widths_and_row_heights_place_every_wall_on_its_grid_line() -> None:
    # A 0.7 m side branch off a 1.4 m stem (0.1 m walls): the docstring's example.
    maze = maze_from_grid(
        T_BRANCH, 1.0, 0.1, column_widths_m=[0.8, 1.5, 0.8], row_heights_m=[0.8, 1.5]
    )
    assert maze.bounds == pytest.approx((-0.05, -0.05, 3.1 + 0.05, 2.3 + 0.05))
    # The stem's walls at x = 0.8 and 2.3, its clear width 1.4 m.
    assert maze.in_wall(0.8 + 0.04, 0.7) and maze.in_wall(2.3 - 0.04, 0.7)
    assert not maze.in_wall(0.8 + 0.06, 0.7) and not maze.in_wall(2.3 - 0.06, 0.7)
    # The branch: the line under it at y = 1.5, the outer wall at y = 2.3; 0.7 m clear.
    assert maze.in_wall(0.4, 1.5 + 0.04) and not maze.in_wall(0.4, 1.5 + 0.06)
    assert maze.in_wall(0.4, 2.3 - 0.04) and not maze.in_wall(0.4, 2.3 - 0.06)
    # The spawn is the start cell's centre; an exit disc sits outside each end of the branch,
    # as wide as its row.
    assert (maze.spawn.x, maze.spawn.y) == pytest.approx((1.55, 0.75))
    left, right = sorted(maze.exits, key=lambda d: d.x)
    assert (left.x, left.y, left.radius) == pytest.approx((-0.4, 1.9, 0.4))
    assert (right.x, right.y, right.radius) == pytest.approx((3.5, 1.9, 0.4))


def test_sizes_equal_to_the_cell_size_build_the_uniform_maze() -> None:
    uniform = maze_from_grid(EXAMPLE, 0.8, 0.1)
    listed = maze_from_grid(EXAMPLE, 5.0, 0.1, column_widths_m=[0.8] * 3, row_heights_m=[0.8] * 2)
    assert len(listed.walls) == len(uniform.walls)
    for a, b in zip(listed.walls, uniform.walls, strict=True):
        assert (a.x0, a.y0, a.x1, a.y1) == pytest.approx((b.x0, b.y0, b.x1, b.y1))
    assert (listed.spawn.x, listed.spawn.y, listed.spawn.yaw) == pytest.approx(
        (uniform.spawn.x, uniform.spawn.y, uniform.spawn.yaw)
    )
    assert len(listed.exits) == len(uniform.exits) == 1
    (a,), (b,) = listed.exits, uniform.exits
    assert (a.x, a.y, a.radius) == pytest.approx((b.x, b.y, b.radius))


def test_only_one_axis_may_be_listed() -> None:
    maze = maze_from_grid(EXAMPLE, 1.0, 0.1, column_widths_m=[2.0, 1.0, 0.5])
    assert maze.bounds == pytest.approx((-0.05, -0.05, 3.55, 2.05))
    assert maze.in_wall(3.0, 1.5)  # the '|' right of the middle cell of the first row
    assert (maze.spawn.x, maze.spawn.y) == pytest.approx((1.0, 1.5))
    assert maze.spawn.yaw == pytest.approx(0.0)  # S faces its longest open run: 1 m right


def _grid_file(tmp_path: Path, extra: str) -> Path:
    p = tmp_path / "g.yaml"
    body = "".join(f"  {line}\n" for line in EXAMPLE.split("\n"))
    p.write_text(f"name: g\nwall_thickness_m: 0.1\n{extra}grid: |\n{body}", "utf-8")
    return p


def test_yaml_grid_file_with_sizes_loads(tmp_path: Path) -> None:
    p = _grid_file(tmp_path, "column_widths_m: [1.2, 0.8, 1.0]\nrow_heights_m: [0.9, 1.6]\n")
    maze = load_maze(p)
    assert maze.bounds == pytest.approx((-0.05, -0.05, 3.05, 2.55))
    assert (maze.spawn.x, maze.spawn.y) == pytest.approx((0.6, 2.05))


@pytest.mark.parametrize(
    ("extra", "line", "message"),
    [
        ("column_widths_m: [1.0, 1.0]\n", 3, "column_widths_m has 2 values but the grid has 3"),
        ("row_heights_m: [1.0, 1.0, 1.0]\n", 3, "row_heights_m has 3 values but the grid has 2"),
        ("cell_size_m: 1.0\nrow_heights_m: [1.0, 0.15]\n", 4, r"row_heights_m\[1\] = 0.15"),
    ],
)
def test_yaml_grid_size_list_errors_point_at_the_key(
    tmp_path: Path, extra: str, line: int, message: str
) -> None:
    p = _grid_file(tmp_path, extra)
    with pytest.raises(InputError, match=message) as info:
        load_maze(p)
    loc = info.value.location
    assert (loc.file, loc.line) == (str(p), line)
    assert str(info.value).startswith(f"{p}:{line}:")


# --- scenario mazes: column_scale / row_scale (pico_fsm/scenarios.py) -------------------------


def _scenario_file(tmp_path: Path, maze_keys: str, widths: str = "[1.4]") -> Path:
    p = tmp_path / "s.yaml"
    body = "".join(f"    {line}\n" for line in T_BRANCH.rstrip("\n").split("\n"))
    p.write_text(
        "name: t_branch\n"
        "maze:\n"
        "  wall_thickness_m: 0.1\n"
        f"{maze_keys}"
        "  grid: |\n"
        f"{body}"
        f"widths_m: {widths}\n"
        "expect: {no_contact: true}\n",
        "utf-8",
    )
    return p


def test_scenario_scales_make_a_narrow_branch_off_a_wide_stem(tmp_path: Path) -> None:
    sc = load_scenario(
        _scenario_file(tmp_path, "  column_scale: [0.5, 1, 0.5]\n  row_scale: [0.5, 1]\n")
    )
    maze = maze_for(sc, 1.4)
    # As the explicit sizes 0.8, 1.5, 0.8 / 0.8, 1.5: stem walls at x = 0.8 and 2.3 (1.4 m
    # clear), the branch between y = 1.5 and 2.3 (0.7 m clear).
    same = maze_from_grid(
        T_BRANCH, 1.0, 0.1, column_widths_m=[0.8, 1.5, 0.8], row_heights_m=[0.8, 1.5]
    )
    assert len(maze.walls) == len(same.walls)
    for a, b in zip(maze.walls, same.walls, strict=True):
        assert (a.x0, a.y0, a.x1, a.y1) == pytest.approx((b.x0, b.y0, b.x1, b.y1))
    assert maze.in_wall(0.8 + 0.04, 0.7) and not maze.in_wall(0.8 + 0.06, 0.7)
    assert maze.in_wall(0.4, 1.5 + 0.04) and not maze.in_wall(0.4, 1.5 + 0.06)
    assert (maze.spawn.x, maze.spawn.y) == pytest.approx((1.55, 0.75))
    # PICO 0.3 m from the right wall of the 1.4 m stem (heading up: its column's width).
    width = start_width(sc, 1.4, maze.spawn)
    assert width == pytest.approx(1.4)
    s = spawn_pose(maze, SpawnOffset(wall_distance_m=0.3), width)
    assert s.x == pytest.approx(2.3 - 0.05 - 0.3)


def test_scenario_without_scales_keeps_the_uniform_cells(tmp_path: Path) -> None:
    sc = load_scenario(_scenario_file(tmp_path, "", "[0.8, 1.2]"))
    for width in (0.8, 1.2):
        assert maze_for(sc, width).walls == maze_from_grid(T_BRANCH, width + 0.1, 0.1).walls


@pytest.mark.parametrize(
    ("keys", "line", "message"),
    [
        ("  column_scale: [1, 1]\n", 4, "column_scale has 2 values but the grid has 3 columns"),
        ("  row_scale: [0.2, 1]\n", 4, r"row_scale\[0\] = 0.2: the 1.4 m corridor becomes 0.28 m"),
    ],
)
def test_scenario_scale_errors_point_at_the_key(
    tmp_path: Path, keys: str, line: int, message: str
) -> None:
    p = _scenario_file(tmp_path, keys)
    with pytest.raises(InputError, match=message) as info:
        load_scenario(p)
    assert (info.value.location.file, info.value.location.line) == (str(p), line)


@pytest.mark.parametrize(
    ("expect", "typo"),
    [
        ("expect:\n  states: [DriveSafe_Normal, DriveSafe_Rom]\n", "DriveSafe_Rom"),
        ("expect:\n  replay:\n    states: [DriveSafe_ToMout]\n", "DriveSafe_ToMout"),
    ],
)
def test_an_expected_state_the_machine_has_not_is_blamed_at_its_line(
    tmp_path: Path, expect: str, typo: str
) -> None:
    p = _scenario_file(tmp_path, "")
    p.write_text(p.read_text().replace("expect: {no_contact: true}\n", expect))
    with pytest.raises(InputError, match=f"unknown state '{typo}' \\(did you mean") as info:
        load_scenario(p)
    lines = p.read_text().splitlines()
    assert info.value.location.line == next(i for i, t in enumerate(lines, 1) if typo in t)
