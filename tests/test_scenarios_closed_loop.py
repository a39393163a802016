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
    assert {c.width_m for c in CASES} == {0.8, 1.0, 1.2}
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
