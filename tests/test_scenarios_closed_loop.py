"""Every scenario file, at every corridor width and seed, in closed loop (laser noise and dust on).

These are the same runs as ``pico-fsm scenarios``; each case is one test so a failure names the
scenario, the width and the seed. The cases of the files that a command test runs too (the
README's ``pico-fsm scenarios mazes/scenarios/t_crossing_left.yaml``, the JSON command on
``dead_end``) are run once per worker and shared (tests/conftest.py).
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from conftest import SHARED_SCENARIOS, scenario_group

from pico_fsm import scenarios
from pico_fsm.cli import main
from pico_fsm.paths import SCENARIOS_DIR
from pico_fsm.scenarios import cases, load_scenarios

CASES = list(cases(load_scenarios([SCENARIOS_DIR])))


def _param(case: scenarios.Case) -> object:
    stem = Path(case.scenario.file).stem
    marks = [scenario_group(stem)] if stem in SHARED_SCENARIOS else []
    return pytest.param(case, id=f"{case.name}-seed{case.seed}", marks=marks)


@pytest.mark.parametrize("case", [_param(c) for c in CASES])
def test_scenario(case, shared_scenario_runs) -> None:
    result, _ = scenarios.run_case(case)
    assert result.passed, "; ".join(result.failures)


def test_every_crossing_type_has_scenarios() -> None:
    expected = {c.scenario.expect.crossing for c in CASES}
    assert {
        "t_crossing",
        "four_way",
        "left_straight",
        "right_straight",
        "left_corner",
        "right_corner",
        "dead_end",
    } <= expected
    assert {0.8, 1.0, 1.2} <= {c.width_m for c in CASES}  # replay_seen_corner adds 1.4 m
    assert all(c.scenario.sensors.noise and c.scenario.sensors.dust for c in CASES)


@scenario_group("dead_end")
def test_scenarios_command_json_and_coverage(capsys, shared_scenario_runs) -> None:
    code = main(
        ["scenarios", str(SCENARIOS_DIR / "dead_end.yaml"), "--seeds", "1", "--json", "--coverage"]
    )
    report = json.loads(capsys.readouterr().out)
    assert code == 0 and report["passed"] == 3 and report["failed"] == 0
    row = report["results"][0]
    assert {
        "name",
        "seed",
        "passed",
        "detected",
        "collisions",
        "sim_time_s",
        "min_clearance_m",
    } <= set(row)
    assert row["detected"] == "dead_end"
    fired = [k for k, v in report["coverage"].items() if v]
    assert any("TurnBack" in k for k in fired)
    assert set(report["never_fired"]) == {k for k, v in report["coverage"].items() if v == 0}


def test_a_failing_expectation_fails_the_command(tmp_path, capsys) -> None:
    text = (SCENARIOS_DIR / "dead_end.yaml").read_text()
    wrong = tmp_path / "wrong.yaml"
    wrong.write_text(
        text.replace("crossing: dead_end", "crossing: t_crossing").replace(
            "widths_m: [0.8, 1.0, 1.2]", "widths_m: [1.0]"
        )
    )
    assert main(["scenarios", str(wrong), "--seeds", "1"]) == 1
    assert "detected dead_end, expected t_crossing" in capsys.readouterr().out


def test_a_choice_the_machine_has_no_place_for_is_blamed_on_the_scenarios_line(
    tmp_path, capsys
) -> None:
    # A machine of the user's own without AtCrossing's choose_direction: the scenario's
    # `choice:` (an override the user never typed as --set) cannot apply — its line says so.
    import shutil

    from pico_fsm.paths import MACHINES_DIR

    machines = tmp_path / "machines"
    shutil.copytree(MACHINES_DIR, machines)
    root = machines / "decision_making.yaml"
    text = root.read_text()
    assert "      - name: choose_direction\n" in text
    root.write_text(
        text.replace("      - name: choose_direction\n", "      - name: record_crossing\n")
    )
    scenario = SCENARIOS_DIR / "t_crossing_left.yaml"
    line = scenario.read_text().splitlines().index("choice: left") + 1
    assert main(["scenarios", str(scenario), "--machine", str(root), "--seeds", "1"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith(f"pico-fsm: {scenario}:{line}:") and "\n" not in err
    assert "choice: left" in err and "no element 'choose_direction'" in err
    # a `set:` entry of the scenario likewise, at its own line
    mine = tmp_path / "mine.yaml"
    key = "decision_making.states.AtCrossing.on_enter.choose_direction.params.loop_tolerance_m"
    mine.write_text(scenario.read_text().replace("choice: left\n", f"set:\n  - {key}=0.4\n"))
    line = mine.read_text().splitlines().index(f"  - {key}=0.4") + 1
    assert main(["scenarios", str(mine), "--machine", str(root), "--seeds", "1"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith(f"pico-fsm: {mine}:{line}:") and "set:" in err


def test_a_replay_expectation_the_replay_does_not_meet_fails_the_case(tmp_path, capsys) -> None:
    text = (SCENARIOS_DIR / "room_two_openings_one_dead_end.yaml").read_text()
    assert "DriveSafe_ToMouth, DriveSafe_Normal]" in text
    wrong = tmp_path / "wrong.yaml"
    wrong.write_text(
        text.replace(
            "DriveSafe_ToMouth, DriveSafe_Normal]", "DriveSafe_ToMouth, DriveSafe_RoomTurn]"
        ).replace("widths_m: [0.8, 1.0, 1.2]", "widths_m: [1.0]")
    )
    assert main(["scenarios", str(wrong), "--seeds", "1", "--json"]) == 1
    (row,) = json.loads(capsys.readouterr().out)["results"]
    assert row["replay_states"][:3] == ["DriveSafe_Normal", "DriveSafe_Room", "DriveSafe_ToMouth"]
    assert [f[:8] for f in row["failures"]] == ["replay: "] and "RoomTurn" in row["failures"][0]
