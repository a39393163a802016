"""`pico-fsm batch` without running anything: seeds, sweeps, the product, files and the table."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest

from pico_fsm.batch import (
    Job,
    Sweep,
    combinations,
    format_table,
    group_table,
    make_jobs,
    parse_seeds,
    parse_sweep,
    split_top_level,
    write_results,
)
from pico_fsm.errors import InputError

KEY = "perception.smoothing.window_far_deg"


@pytest.mark.parametrize(
    ("text", "seeds"),
    [
        ("0-9", list(range(10))),
        ("3", [3]),
        ("0,2,5", [0, 2, 5]),
        ("0-2,7", [0, 1, 2, 7]),
        ("4-4", [4]),
        (" 1 , 1-2 ", [1, 2]),
    ],
)
def test_seeds_are_ranges_numbers_or_lists(text: str, seeds: list[int]) -> None:
    assert parse_seeds(text) == seeds


@pytest.mark.parametrize("text", ["9-0", "a", "1-b", "", "1,,2", "-3"])
def test_bad_seeds_are_input_errors(text: str) -> None:
    with pytest.raises(InputError, match="--seeds"):
        parse_seeds(text)


def test_values_split_only_on_top_level_commas() -> None:
    assert split_top_level("1,[2, 3], {a: 1, b: 2},'x,y', \"p,q\"") == [
        "1",
        "[2, 3]",
        "{a: 1, b: 2}",
        "'x,y'",
        '"p,q"',
    ]
    assert split_top_level("[[1, 2], [3, 4]],5") == ["[[1, 2], [3, 4]]", "5"]


def test_sweep_keeps_value_texts_and_reads_them_as_yaml() -> None:
    sweep = parse_sweep("robot.laser.noise=[0.01, 0.02],[0.0, 0.0],true")
    assert sweep == Sweep("robot.laser.noise", ("[0.01, 0.02]", "[0.0, 0.0]", "true"))
    job = Job("m.yaml", 0, (("robot.laser.noise", sweep.values[0]), (KEY, "7.5")))
    assert job.params == {"robot.laser.noise": [0.01, 0.02], KEY: 7.5}
    assert [ov.value for ov in job.overrides] == [[0.01, 0.02], 7.5]


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("no_equals_sign", "expected KEY=V1,V2"),
        ("perception=1,2", "must be FILE.path"),
        (f"{KEY}=1,,2", "empty value"),
        (f"{KEY}=1,2,1", "listed twice"),
        (f"{KEY}=[1, 2", "cannot read value"),
    ],
)
def test_bad_sweeps_are_input_errors(text: str, match: str) -> None:
    with pytest.raises(InputError, match=match):
        parse_sweep(text)


def test_several_sets_give_the_cartesian_product() -> None:
    a = Sweep("perception.a", ("1", "2"))
    b = Sweep("robot.b", ("x", "y", "z"))
    one = Sweep("run.episode.max_time_s", ("30",))
    combos = combinations([a, b, one])
    assert len(combos) == 6
    assert combos[0] == (("perception.a", "1"), ("robot.b", "x"), ("run.episode.max_time_s", "30"))
    assert {(c[0][1], c[1][1]) for c in combos} == {(p, q) for p in "12" for q in "xyz"}
    assert combinations([]) == [()]


def test_jobs_nest_maze_then_combination_then_seed() -> None:
    jobs = make_jobs(["m1.yaml", "m2.yaml"], [0, 1], [Sweep(KEY, ("5", "10"))], max_time_s=5.0)
    assert len(jobs) == 8
    assert [(Path(j.maze).stem, j.settings[0][1], j.seed) for j in jobs[:4]] == [
        ("m1", "5", 0),
        ("m1", "5", 1),
        ("m1", "10", 0),
        ("m1", "10", 1),
    ]
    assert all(j.max_time_s == 5.0 for j in jobs)


def _row(maze: str, seed: int, value: float, solved: bool, contacts: int, t: float, ratio) -> dict:
    return {
        "maze": maze,
        "seed": seed,
        KEY: value,
        "solved": solved,
        "reason": "exit" if solved else "timeout",
        "sim_time_s": t,
        "collisions": [{"t": 1.0, "x": 0.0, "y": 0.0}] * contacts,
        "crossings": [{"t": 2.5, "type": "T", "choice": "left"}],
        "final_map": [[3, 1, 0, 2]],
        "exploration_ratio": ratio,
        "error": None,
    }


ROWS = [
    _row("a", 0, 5, True, 0, 40.0, 1.2),
    _row("a", 1, 5, False, 2, 60.0, None),
    _row("a", 0, 10, True, 1, 30.0, 1.0),
    _row("a", 1, 10, True, 0, 50.0, 1.4),
]


def test_table_groups_by_each_swept_value() -> None:
    groups = {(g.key, g.value): g for g in group_table(ROWS, [KEY])}
    assert list(groups) == [(KEY, "5"), (KEY, "10"), ("all", "")]
    five, ten, every = groups[(KEY, "5")], groups[(KEY, "10")], groups[("all", "")]
    assert (five.runs, five.exits, five.collisions) == (2, 1, 2)
    assert five.exit_rate == 0.5 and five.mean_sim_time_s == 50.0
    assert five.mean_exploration_ratio == 1.2  # the run without a ratio does not count
    assert (ten.exit_rate, ten.collisions, ten.mean_sim_time_s) == (1.0, 1, 40.0)
    assert ten.mean_exploration_ratio == pytest.approx(1.2)
    assert (every.runs, every.exits, every.collisions) == (4, 3, 3)
    text = format_table(list(groups.values()))
    lines = text.splitlines()
    assert lines[0].split()[:3] == ["key", "value", "runs"]
    assert lines[1].split() == [KEY, "5", "2", "50%", "2", "50.0", "1.20"]
    assert lines[3].split() == ["all", "4", "75%", "3", "45.0", "1.20"]


def test_csv_and_json_have_one_row_per_run_with_parameter_columns(tmp_path: Path) -> None:
    rows = [*ROWS, {"maze": "a", "seed": 2, KEY: 5, "solved": False, "reason": "error"}]
    paths = write_results(rows, tmp_path)
    assert json.loads(paths["json"].read_text()) == rows
    with paths["csv"].open(newline="") as fh:
        table = list(csv.DictReader(fh))
    assert len(table) == len(rows)
    assert list(table[0])[:3] == ["maze", "seed", KEY]
    assert table[0][KEY] == "5" and table[0]["solved"] == "True"
    # list-valued keys are JSON in their cell; a key a row lacks is an empty cell
    assert json.loads(table[1]["collisions"]) == ROWS[1]["collisions"]
    assert json.loads(table[0]["final_map"]) == [[3, 1, 0, 2]]
    assert json.loads(table[0]["crossings"])[0]["choice"] == "left"
    assert table[1]["exploration_ratio"] == "" and table[4]["sim_time_s"] == ""
