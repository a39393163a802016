"""A small part of issue 6's acceptance (tools/maze_acceptance.py) in CI: whole mazes, noise on.

The two corridor-challenge mazes and two small generated mazes (one with loops), seed 0: PICO
leaves each through its exit without touching a wall; replaying the solution of corridor_left
drives close to the shortest way out. The full table: tools/maze_acceptance.py.
"""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tools"))

from maze_acceptance import MazeSpec, parse_seeds, pick_mazes, run_one, totals  # noqa: E402

SMALL = [
    MazeSpec("corridor_left"),
    MazeSpec("corridor_right"),
    MazeSpec("gen_3x3_c1.13_w0.129_l0_s316466", 3, 3, 1.13, 0.129, 0, 316466),
    MazeSpec("gen_3x7_c1.17_w0.111_l3_s729496", 3, 7, 1.17, 0.111, 3, 729496),  # with loops
]


# corridor_left: exploring takes the first (wrong) exit branch first; its replay drives the
# graph distance. The loop maze: the replay drives the shortest way over the mapped graph
# (0.98 × the graph distance); issue 11's target for every maze is 1.2.
REPLAYED = [(SMALL[0], 1.1), (SMALL[3], 1.2)]
_REPLAYED_NAMES = {s.name for s, _ in REPLAYED}
_ROWS: dict[str, dict] = {}


def _row(spec: MazeSpec) -> dict:
    """The acceptance row of ``spec`` at seed 0, run once per process: a replayed maze's row
    (exploration, then the replay) also serves the exploration test, which reads its first
    half; the xdist group keeps both tests of a maze on one worker."""
    if spec.name not in _ROWS:
        replay = spec.name in _REPLAYED_NAMES
        _ROWS[spec.name] = run_one(spec, seed=0, max_time_s=300.0, sets=(), replay=replay)
    return _ROWS[spec.name]


def _grouped(spec: MazeSpec, *values: object) -> object:
    return pytest.param(
        spec, *values, id=spec.name, marks=pytest.mark.xdist_group(f"acceptance-{spec.name}")
    )


@pytest.mark.parametrize("spec", [_grouped(s) for s in SMALL])
def test_pico_gets_out_of_the_maze_without_touching_a_wall(spec: MazeSpec) -> None:
    row = _row(spec)
    assert row["error"] is None
    assert row["solved"], row
    assert row["reason"] == "exit"
    assert row["collisions"] == 0, row
    # Never shorter than the tightest way out (through open areas PICO may cut the corners of
    # the corridors' middles, so the graph distance itself is no lower bound)
    assert row["exploration_ratio"] is not None
    assert row["distance_m"] >= row["geodesic_path_m"], row


def test_the_acceptance_set_is_deterministic_and_as_the_issue_asks() -> None:
    specs = pick_mazes(0)
    assert specs == pick_mazes(0)
    generated = [s for s in specs if not s.bundled]
    assert [s.name for s in specs if s.bundled] == ["emc2013", "corridor_left", "corridor_right"]
    assert len(generated) == 20
    assert sum(1 for s in generated if s.loops > 0) == 5
    assert all(3 <= s.rows <= 7 and 3 <= s.cols <= 7 for s in generated)
    assert all(0.8 <= s.cell_m <= 1.2 and 0.05 <= s.wall_m <= 0.15 for s in generated)
    assert all(s in specs for s in SMALL)  # the CI subset is part of the full acceptance


def test_totals_count_exits_and_collisions() -> None:
    rows = [
        {"solved": True, "exploration_ratio": 2.0, "collisions": 0},
        {"solved": False, "exploration_ratio": None, "collisions": 1},
    ]
    tot = totals(rows)
    assert (tot["runs"], tot["solved"], tot["collisions"]) == (2, 1, 1)
    assert tot["mean_exploration_ratio"] == 2.0
    assert not tot["passed"]
    assert parse_seeds("0-2") == [0, 1, 2] and parse_seeds("1,4") == [1, 4]


@pytest.mark.parametrize(("spec", "max_ratio"), [_grouped(s, r) for s, r in REPLAYED])
def test_replaying_the_solution_drives_it_without_exploring(
    spec: MazeSpec, max_ratio: float
) -> None:
    row = _row(spec)
    assert row["solved"] and row["error"] is None, row
    assert row["replay_error"] is None, row
    assert row["replay_solved"], row
    assert row["replay_collisions"] == 0, row
    assert row["replay_ratio"] <= max_ratio, row
    assert row["replay_distance_m"] >= row["geodesic_path_m"], row
    # No exploration this time: no longer than exploring drove, give or take the few cm by which
    # a room's track pulled taut differs from a way exploring already drove straight (there
    # gen_3x7_c1.17 made for the exit seen across an open area: 5.58 m explored, 5.61 replayed).
    assert row["replay_distance_m"] <= row["distance_m"] + 0.1, row


def test_totals_count_replays_and_their_collisions_fail_the_target() -> None:
    def row(replay_ratio: float | None, replay_collisions: int | None) -> dict:
        replayed = replay_collisions is not None
        return {
            "solved": True,
            "exploration_ratio": 1.5,
            "collisions": 0,
            "replay_solved": replay_ratio is not None if replayed else None,
            "replay_ratio": replay_ratio,
            "replay_collisions": replay_collisions,
        }

    clean = totals([row(1.0, 0), row(1.2, 0), row(None, None)])
    assert (clean["replay_runs"], clean["replay_solved"], clean["replay_collisions"]) == (2, 2, 0)
    assert clean["mean_replay_ratio"] == 1.1
    assert clean["passed"]
    touching = totals([row(1.0, 2), row(None, 0)])  # the second replay did not get out
    assert (touching["replay_runs"], touching["replay_solved"]) == (2, 1)
    assert touching["mean_replay_ratio"] == 1.0 and touching["replay_collisions"] == 2
    assert not touching["passed"]
    assert "replay_runs" not in totals([row(None, None)])  # no replay data, no replay totals
