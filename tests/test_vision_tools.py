"""tools/bench_vision.py and tools/gen_maze.py --signs."""

from __future__ import annotations

import importlib
import json
import math
import sys
from pathlib import Path

import numpy as np
import pytest

from pico_fsm.cli import main as cli
from pico_fsm.messages import Pose
from pico_fsm.paths import ROOT

sys.path.insert(0, str(ROOT / "tools"))


def _tool(name: str):
    return importlib.import_module(name)  # tools/ is on sys.path


def test_bench_vision_meets_precision_and_recall(capsys) -> None:
    assert _tool("bench_vision").main(["--no-cost", "--json"]) == 0
    out = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert out["frames"] == 140 and out["with_arrow"] == 70
    assert out["precision"] >= 0.99 and out["recall"] >= 0.95


def test_bench_baselines_do_what_the_fast_paths_do() -> None:
    import dataclasses

    bench = _tool("bench_vision")
    from pico_fsm.sim.camera import CameraParams
    from pico_fsm.sim.signs import Sign

    params = dataclasses.replace(CameraParams(), noise=False)
    sign = Sign(3.0, 0.0, 180.0, "left", 0.3)
    plain = bench._camera(params, "empty", sign)
    pose = Pose(1.0, 0.3, 0.2)
    fast = plain.render(pose).data.astype(int)
    slow = bench.render_by_column(plain, pose).astype(int)
    # The same walls, floor and ceiling (the fast path also shades faces along y a little).
    assert np.mean(np.abs(fast - slow).max(axis=2) <= 30) > 0.97
    frame = bench._camera(params, "left", sign).render(pose)
    vision = bench.load_perception_params().vision
    (fast_blob,) = bench.detect(frame, plain.info, vision)
    (slow_blob,) = bench.detect_plain(frame.data, vision)
    assert fast_blob.points == slow_blob.points == "left"
    assert fast_blob.box == slow_blob.box


def test_gen_maze_signs_point_along_the_way_out(tmp_path: Path) -> None:
    gen = _tool("gen_maze")
    from pico_fsm.sim.textgrid import parse_grid

    drawing = gen.generate_grid(5, 5, 1, 8)
    grid = parse_grid(drawing)
    path = gen.solution_path(grid)
    signs = gen.place_signs(drawing)
    assert len(signs) == 5  # 4 crossings' and one beside the mouth the way leaves its room by
    # On the way out: a crossing's cell, or the cell just before or beyond it.
    assert all(
        min(abs(r - pr) + abs(c - pc) for pr, pc in path) <= 1
        for r, c in (s["cell"] for s in signs)
    )
    out = tmp_path / "m.yaml"
    assert (
        gen.main(
            ["--rows", "5", "--cols", "5", "--loops", "1", "--seed", "8", "--signs", "-o", str(out)]
        )
        == 0
    )
    assert cli(["check", str(out)]) == 0
    assert out.read_text().count("cell:") == 5


def test_gen_maze_puts_a_sign_beside_the_mouth_the_way_leaves_a_room_by() -> None:
    gen = _tool("gen_maze")
    from pico_fsm.sim.textgrid import parse_grid

    drawing = gen.generate_grid(5, 5, 1, 8)
    grid = parse_grid(drawing)
    area = gen.open_areas(grid)
    assert set(area) == {(2, 3), (3, 3), (2, 4), (3, 4)}  # a 2 x 2 block with no inner wall
    path = gen.solution_path(grid)
    leave = next(i for i, c in enumerate(path) if c in area and path[i + 1] not in area)
    out = path[leave + 1]  # (1, 4): the corridor cell just outside the mouth, going north
    assert out == (1, 4)
    assert {"cell": [1, 4], "wall": "east", "points": "left", "size_m": 0.3} in gen.place_signs(
        drawing
    )
    # Misleading: beside another mouth of the room (not the way in, not the way out).
    wrong = gen.place_signs(drawing, misleading=1.0)
    mouths = gen._mouths(grid, area, 0)
    beside = {(m[0][0] + m[1][0], m[0][1] + m[1][1]) for m in mouths}
    assert not any(s["cell"] == [1, 4] for s in wrong if s["wall"] in ("east", "west"))
    assert any(tuple(s["cell"]) in beside - {(1, 4), (4, 3)} for s in wrong)


def test_gen_maze_misleading_signs_point_elsewhere() -> None:
    gen = _tool("gen_maze")
    right = gen.place_signs(gen.generate_grid(6, 6, 0, 3))
    wrong = gen.place_signs(gen.generate_grid(6, 6, 0, 3), misleading=1.0)
    assert right and len(wrong) >= 1
    assert [s["points"] for s in right] != [s["points"] for s in wrong] or [
        s["wall"] for s in right
    ] != [s["wall"] for s in wrong]
    assert gen.place_signs(gen.generate_grid(6, 6, 0, 3), fraction=0.0) == []


@pytest.mark.parametrize("maze_kind", ["grid", "map"])
def test_gen_maze_writes_signs_in_both_formats(tmp_path: Path, maze_kind: str) -> None:
    gen = _tool("gen_maze")
    out = tmp_path / "m.yaml"
    args = ["--rows", "4", "--cols", "4", "--seed", "2", "--signs", "--format", maze_kind]
    assert gen.main([*args, "-o", str(out)]) == 0
    from pico_fsm.sim.maze import load_maze

    maze = load_maze(out)
    assert len(maze.signs) == 2
    assert all(math.isfinite(s.x) for s in maze.signs)


def test_sign_acceptance_rows_are_maze_acceptances_with_the_sign_columns() -> None:
    signs = _tool("sign_acceptance")
    acceptance = _tool("maze_acceptance")
    spec = next(s for s in signs.maze_specs(10) if s.rows * s.cols <= 15)
    row = signs.run_one(spec, 0, 0.0, 2.0)
    columns = set(acceptance.failed_row(spec, 0, "x"))
    assert columns <= set(row)
    assert {"signs", "seen", "decided", "obeyed", "vision_ms_per_tick", "real_time_factor"} <= set(
        row
    )
    assert row["maze"] == spec.name and row["signs"] >= 1 and row["reason"] == "timeout"
    assert row["vision_ms_per_tick"] is not None  # the camera was on
