"""`pico-fsm run` and `pico-fsm check` end to end: exit codes, the JSON summary, the files."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from pico_fsm.cli import main
from pico_fsm.paths import MAZES_DIR
from pico_fsm.run import Session, run_episode
from pico_fsm.sim.maze import load_maze

SUMMARY_KEYS = {
    "maze",
    "solved",
    "reason",
    "sim_time_s",
    "wall_time_s",
    "real_time_factor",
    "distance_m",
    "collisions",
    "min_clearance_m",
    "crossings",
    "final_map",
    "final_map_poses",
    "mapped_graph",
    "states_visited",
    "transitions_fired",
    "seed",
}
CORRIDOR = MAZES_DIR / "corridor_left.yaml"
FIRST_EXIT = (
    "decision_making.states.AtCrossing.on_enter.choose_direction.params.strategy=first_exit"
)


def _run_json(capsys, *argv: str) -> tuple[int, dict]:
    code = main(["run", *argv, "--json"])
    out = capsys.readouterr().out
    assert out.count("\n") == 1, "--json prints exactly one JSON object"
    return code, json.loads(out)


def test_corridor_challenge_run_exits_by_the_first_exit_and_writes_its_files(
    tmp_path, capsys
) -> None:
    code, summary = _run_json(
        capsys, str(CORRIDOR), "--seed", "0", "--out", str(tmp_path), "--set", FIRST_EXIT
    )
    assert set(summary) >= SUMMARY_KEYS
    assert code == 0 and summary["solved"] and summary["reason"] == "exit"
    assert summary["collisions"] == []
    assert summary["crossings"] and summary["crossings"][0]["choice"] == "left"
    assert all(len(node) == 4 for node in summary["final_map"])
    # where each node is, for --replay: [x, y, heading in quarter turns] per node
    assert len(summary["final_map_poses"]) == len(summary["final_map"])
    assert all(p is None or len(p) == 3 for p in summary["final_map_poses"])
    assert 0.0 < summary["geodesic_path_m"] <= summary["shortest_path_m"]
    for name in ("summary.json", "ticks.csv", "trajectory.png"):
        assert (tmp_path / name).stat().st_size > 0
    assert json.loads((tmp_path / "summary.json").read_text())["seed"] == 0


def test_same_seed_same_run_bit_for_bit(tmp_path, capsys) -> None:
    runs = [
        _run_json(
            capsys, str(CORRIDOR), "--seed", "3", "--max-time", "8", "--out", str(tmp_path / str(i))
        )[1]
        for i in range(2)
    ]
    for s in runs:
        for k in ("wall_time_s", "real_time_factor", "ms_per_tick", "stage_ms_per_tick"):
            s.pop(k)
    assert runs[0] == runs[1]
    assert (tmp_path / "0" / "ticks.csv").read_text() == (tmp_path / "1" / "ticks.csv").read_text()


def test_time_limit_ends_the_run_with_exit_code_1(tmp_path, capsys) -> None:
    code, summary = _run_json(capsys, str(CORRIDOR), "--max-time", "2", "--out", str(tmp_path))
    assert code == 1 and summary["reason"] == "timeout" and not summary["solved"]
    assert 2.0 <= summary["sim_time_s"] < 2.1


@pytest.mark.parametrize(
    "argv, message",
    [
        (["run", "no/such/maze.yaml"], "no/such/maze.yaml: no such file"),
        (
            ["run", str(CORRIDOR), "--set", "drive_safe.states.Normall.params.beta=1"],
            "did you mean 'Normal'",
        ),
        (["run", str(CORRIDOR), "--replay", "absent.json"], "absent.json: no such file"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(argv, message, capsys) -> None:
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and "\n" not in err and "Traceback" not in err


def test_a_run_that_fails_mid_way_still_has_its_summary_and_log(tmp_path) -> None:
    from pico_fsm.behaviour.runtime import Behaviour
    from pico_fsm.commands.run import write_outputs

    class Breaks(Behaviour):
        def step(self, percept):  # type: ignore[override]
            if percept.t > 1.0:
                raise RuntimeError("controller blew up")
            return super().step(percept)

    maze = load_maze(CORRIDOR)
    session = Session.build(maze, behaviour_factory=lambda **kw: Breaks.load(**kw))
    episode = run_episode(session)
    assert episode.reason == "error" and "controller blew up" in (episode.error or "")
    paths = write_outputs(maze, episode, episode.summary(), tmp_path)
    assert json.loads(paths["summary"].read_text())["reason"] == "error"
    assert len(paths["log"].read_text().splitlines()) > 40  # the ticks before the failure


def test_check_accepts_the_bundled_files_and_rejects_a_bad_scenario(tmp_path, capsys) -> None:
    assert main(["check"]) == 0
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: x\nmaze: {grid: 'o---o'}\nexpect:\n  crosing: t_crossing\n")
    assert main(["check", str(bad)]) == 2
    err = capsys.readouterr().err
    assert f"{bad}:4:3: unknown key 'crosing' (did you mean 'crossing'?)" in err


def test_check_finds_a_typo_in_a_machine_file(tmp_path, capsys) -> None:
    machines = tmp_path / "machines"
    machines.mkdir()
    for f in (Path(__file__).parents[1] / "machines").glob("*.yaml"):
        (machines / f.name).write_text(f.read_text())
    ds = machines / "drive_safe.yaml"
    ds.write_text(
        ds.read_text().replace("controller: follow_corridor", "controller: folow_corridor")
    )
    assert main(["check", str(machines)]) == 2
    err = capsys.readouterr().err
    assert "drive_safe.yaml:" in err and "did you mean 'follow_corridor'" in err


def test_replay_drives_the_stored_solution_without_exploring(tmp_path, capsys) -> None:
    # corridor_left's dead end is seen from its crossing: exploring drives it here only with
    # dead_ends_seen off, so the replay has one to leave out
    drive_dead_end = (
        "decision_making.states.AtCrossing.on_enter.choose_direction.params.dead_ends_seen=false"
    )
    code, explored = _run_json(
        capsys, str(CORRIDOR), "--out", str(tmp_path / "explore"), "--set", drive_dead_end
    )
    assert code == 0 and any(c["type"] == "dead_end" for c in explored["crossings"])
    code, replayed = _run_json(
        capsys,
        str(CORRIDOR),
        "--out",
        str(tmp_path / "replay"),
        "--replay",
        str(tmp_path / "explore" / "summary.json"),
    )
    assert code == 0 and replayed["solved"]
    assert [c["choice"] for c in replayed["crossings"]] == ["left"]
    assert replayed["distance_m"] < 0.85 * explored["distance_m"]


def test_replay_of_a_summary_without_a_solution_is_bad_input(tmp_path, capsys) -> None:
    bad = tmp_path / "summary.json"
    bad.write_text(json.dumps({"final_map": [[3, 0, 0, 0], [3, 0, 0, 0]]}))
    assert main(["run", str(CORRIDOR), "--replay", str(bad)]) == 2
    assert "cannot replay" in capsys.readouterr().err


def test_debug_log_shows_fired_transitions_in_short_lines(tmp_path, caplog) -> None:
    code = main(["-vv", "run", str(CORRIDOR), "--max-time", "20", "--out", str(tmp_path)])
    assert code == 1  # not out yet at 20 s
    messages = [r.getMessage() for r in caplog.records]
    assert any("Normal --tick--> DriveSafe_EnterCrossing" in m for m in messages)
    assert not [r for r in caplog.records if r.name.startswith("transitions")]  # needs -vvv
    assert max(len(m) for m in messages) < 400  # no scans printed
