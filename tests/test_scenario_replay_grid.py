"""``expect.replay.grid``: a scenario's replay runs in the maze changed since exploring
(pico_fsm/scenarios.py), where its plan no longer fits — the Lost* transitions of
decision_making.yaml and Drive Safe's ShortcutFailed fire in the scenario suite."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest
from conftest import scenario_group

from pico_fsm import scenarios
from pico_fsm.cli import main
from pico_fsm.errors import InputError
from pico_fsm.paths import SCENARIOS_DIR
from pico_fsm.scenarios import load_scenario, maze_for, replay_scenario

GRID = """\
    o---o   o---o
    |           |
    o   o---o   o
    |   |   |   |
    o   o---o   o
    |           |
    o---o   o---o
        | ^ |
        o---o
"""


def _file(tmp_path: Path, replay_grid: str, extra: str = "") -> Path:
    p = tmp_path / "changed.yaml"
    p.write_text(
        "name: changed\n"
        "maze:\n"
        "  grid: |\n" + "".join(f"  {line}\n" for line in GRID.splitlines()) + "expect:\n"
        "  exit_cell: [0, 1]\n"
        "  replay:\n"
        f"{extra}"
        "    grid: |\n" + "".join(f"    {line}\n" for line in replay_grid.splitlines()),
        "utf-8",
    )
    return p


def _replay_line(p: Path) -> int:
    return p.read_text().splitlines().index("    grid: |") + 1


def test_the_replay_runs_in_the_changed_drawing_and_exploring_in_the_first(
    tmp_path: Path,
) -> None:
    walled = GRID.replace("    |           |\n    o---o", "    |       |   |\n    o---o")
    sc = load_scenario(_file(tmp_path, walled, "    exit_cell: [0, 1]\n"))
    first, changed = maze_for(sc, 1.0), maze_for(replay_scenario(sc), 1.0)
    # The T's right arm: open when exploring, walled off for the replay.
    x, y = 2.2, 1.65  # on the grid line between the T's middle and right cells
    assert not first.in_wall(x, y) and changed.in_wall(x, y)
    assert (changed.spawn.x, changed.spawn.y) == (first.spawn.x, first.spawn.y)
    plain = load_scenario(SCENARIOS_DIR / "room_two_openings_one_dead_end.yaml")
    assert replay_scenario(plain) is plain


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (
            lambda g: g.replace("        | ^ |\n        o---o\n", ""),
            "is 3 × 3 cells, the maze's 4 × 3",
        ),
        (
            lambda g: g.replace("| ^ |", "|   |").replace("|   |   |   |", "| ^ |   |   |"),
            "must have the maze's start marker",
        ),
    ],
)
def test_a_replay_grid_that_is_not_the_same_maze_is_blamed_at_its_key(
    tmp_path: Path, change, message: str
) -> None:
    p = _file(tmp_path, change(GRID))
    with pytest.raises(InputError, match=message) as info:
        load_scenario(p)
    assert (info.value.location.file, info.value.location.line) == (str(p), _replay_line(p))


def test_a_bad_character_in_the_replay_grid_points_into_it(tmp_path: Path, capsys) -> None:
    p = _file(tmp_path, GRID.replace("|   |   |   |", "|   | x |   |"))
    assert main(["check", str(p)]) == 2
    first = capsys.readouterr().err.splitlines()[0]
    line = _replay_line(p) + 4  # the grid's fourth line, the x in its eighth column + indent
    assert first.startswith(f"{p}:{line}:15: unexpected 'x' in a cell")


def _fallback(stem: str, fired: str) -> object:
    # The file's xdist group at collection (a marker applied while the test runs does not
    # schedule it): on the worker that runs the file's test_scenario cases, whose runs it reads.
    return pytest.param(stem, fired, marks=scenario_group(stem))


@pytest.mark.parametrize(
    ("stem", "fired"),
    [
        _fallback("replay_crossing_walled_off", "decision_making.yaml AtCrossing→AtCrossing"),
        _fallback("replay_dead_end_on_the_way", "decision_making.yaml TurnBack→TurnBack"),
        _fallback("replay_room_pillar_put_up", "drive_safe.yaml ToMouth→Room"),
        _fallback(
            "replay_room_pillar_put_up", "decision_making.yaml DriveSafe_Room→DriveSafe_Room"
        ),
    ],
)
def test_the_changed_maze_scenarios_fire_the_fallbacks(
    stem: str, fired: str, shared_scenario_runs: None
) -> None:
    # over the file's cases (the runs test_scenario makes too, shared): each gets out, and the
    # fallback fires in at least one of them
    fired_in = {}
    for case in scenarios.cases([load_scenario(SCENARIOS_DIR / f"{stem}.yaml")]):
        result, _ = scenarios.run_case(case)
        assert result.passed, (case, result.failures)
        for k, n in result.transitions_fired.items():
            fired_in[k] = fired_in.get(k, 0) + n
    file, edge = fired.split(" ")  # coverage keys are "file:line source→dest"
    here = [n for k, n in fired_in.items() if k.startswith(f"{file}:") and k.endswith(f" {edge}")]
    assert sum(here) >= 1, fired_in


PILLAR = "replay_room_pillar_put_up"


@pytest.mark.parametrize("stem", [pytest.param(PILLAR, marks=scenario_group(PILLAR))])
def test_a_shortcut_into_a_wall_put_up_gives_up_after_max_safety_interruptions(
    stem: str, shared_scenario_runs: None
) -> None:
    # replay_room_pillar_put_up: ToMouth meets the new wall, Safety backs off, ToMouth again...
    # ShortcutFailed gives up at crossing_overdue's max_safety (4) interruptions, not after
    # ~8 of them at its 60 s (the shared runs of test_scenario, summed over the file's cases).
    cases = list(scenarios.cases([load_scenario(SCENARIOS_DIR / f"{stem}.yaml")]))
    to_safety = 0
    for case in cases:
        result, _ = scenarios.run_case(case)
        assert result.passed, (case, result.failures)
        to_safety += sum(
            n for k, n in result.transitions_fired.items() if k.endswith(" ToMouth→Safety")
        )
    assert 0 < to_safety <= 4 * len(cases)


def test_a_replay_over_its_max_ratio_fails_and_no_limit_finds_no_shortest_way() -> None:
    # judge_replay on a stand-in episode (no run): 10 m driven over a 4 m way out is 2.5 ×
    from pico_fsm.run import Episode

    sc = load_scenario(SCENARIOS_DIR / "replay_seen_corner.yaml")
    case = next(iter(scenarios.cases([sc])))
    maze = scenarios.maze_for(sc, case.width_m)
    asked: list[int] = []

    def replayed() -> Episode:
        ep = Episode(maze=maze.name, seed=0, solved=True, reason="exit", distance_m=10.0)
        ep.states_visited = list(sc.expect.replay.states) if sc.expect.replay else []
        ep.ways_out_of = lambda: asked.append(1) or (4.0, 3.0)
        return ep

    limit = sc.expect.replay.max_ratio
    assert limit is not None and limit < 2.5

    def at_exit(ep: Episode) -> Episode:
        cell = sc.expect.exit_cell
        if cell is not None:  # standing in the expected exit
            from pico_fsm.run import TickRecord

            disc = scenarios._exit_disc(maze, case, cell)
            ep.trajectory = [TickRecord(0.0, disc.x, disc.y, 0.0, "Exit", 0, 0.0, 0.0, 1.0)]
        return ep

    failures = scenarios.judge_replay(case, maze, at_exit(replayed()))
    assert failures == [f"drove 2.50 × the shortest way, over {limit}"], failures
    assert asked == [1]
    replay = dataclasses.replace(sc.expect.replay, max_ratio=None)
    unlimited = dataclasses.replace(
        case, scenario=dataclasses.replace(sc, expect=dataclasses.replace(sc.expect, replay=replay))
    )
    assert scenarios.judge_replay(unlimited, maze, at_exit(replayed())) == []
    assert asked == [1]  # no limit: the maze's ways out were not looked for
