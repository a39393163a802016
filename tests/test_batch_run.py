"""`pico-fsm batch` end to end on the short corridor: the CLI, the executors, determinism."""

from __future__ import annotations

import csv
import json
from concurrent.futures import Executor, Future, ThreadPoolExecutor
from pathlib import Path

import pytest

from pico_fsm.batch import (
    WALL_CLOCK_KEYS,
    Sweep,
    make_jobs,
    process_pool,
    run_batch,
    run_job,
)
from pico_fsm.cli import main
from pico_fsm.errors import InputError
from pico_fsm.paths import MAZES_DIR
from pico_fsm.run import Session, run_episode
from pico_fsm.sim.maze import load_maze

CORRIDOR = str(MAZES_DIR / "corridor_left.yaml")
KEY = "perception.smoothing.window_far_deg"
SWEEP = [Sweep(KEY, ("5", "10"))]


def _behaviour(row: dict) -> dict:
    """A row without the keys that time the machine (they differ between identical runs)."""
    return {k: v for k, v in row.items() if k not in WALL_CLOCK_KEYS}


@pytest.fixture(scope="module")
def in_process() -> list[dict]:
    return run_batch(make_jobs([CORRIDOR], [0, 1], SWEEP, max_time_s=4.0))


def test_batch_json_has_a_row_per_run_files_and_the_grouped_table(tmp_path: Path, capsys) -> None:
    code = main(
        [
            "batch",
            CORRIDOR,
            "--seeds",
            "0-1",
            "--set",
            f"{KEY}=5,10",
            "--set",
            "run.episode.stop_on_collision=true",
            "--max-time",
            "3",
            "--jobs",
            "1",
            "--out",
            str(tmp_path),
            "--json",
        ]
    )
    out = capsys.readouterr().out
    assert code == 0
    assert out.count("\n") == 1, "--json prints exactly one JSON object"
    report = json.loads(out)
    assert report["runs"] == 4 and len(report["results"]) == 4
    assert [(r["seed"], r[KEY]) for r in report["results"]] == [(0, 5), (1, 5), (0, 10), (1, 10)]
    assert all(r["run.episode.stop_on_collision"] is True for r in report["results"])
    assert all(r["sim_time_s"] == pytest.approx(3.0, abs=0.05) for r in report["results"])
    # grouped by the swept key only (the one-value --set is a plain override), then all runs
    assert [(g["key"], g["value"], g["runs"]) for g in report["groups"]] == [
        (KEY, "5", 2),
        (KEY, "10", 2),
        ("all", "", 4),
    ]
    assert json.loads((tmp_path / "results.json").read_text()) == report["results"]
    with (tmp_path / "results.csv").open(newline="") as fh:
        table = list(csv.DictReader(fh))
    assert len(table) == 4
    assert {"maze", "seed", KEY, "solved", "reason", "crossings", "final_map"} <= set(table[0])
    assert json.loads(table[0]["final_map"]) == report["results"][0]["final_map"]


def test_batch_prints_the_table_and_where_the_results_are(tmp_path: Path, capsys) -> None:
    argv = ["batch", CORRIDOR, CORRIDOR, "--max-time", "1", "--jobs", "1", "--out", str(tmp_path)]
    assert main(argv) == 0
    out = capsys.readouterr().out
    assert "2 runs on 1 worker(s)" in out
    assert any(line.split()[:3] == ["all", "2", "0%"] for line in out.splitlines())
    assert str(tmp_path / "results.csv") in out


def test_two_processes_give_the_same_results_as_one(in_process: list[dict]) -> None:
    jobs = make_jobs([CORRIDOR], [0, 1], SWEEP, max_time_s=4.0)
    seen: list[tuple[int, int]] = []
    with process_pool(2) as pool:
        parallel = run_batch(jobs, pool, progress=lambda n, total, row: seen.append((n, total)))
    assert [_behaviour(r) for r in parallel] == [_behaviour(r) for r in in_process]
    assert seen == [(1, 4), (2, 4), (3, 4), (4, 4)]
    # the seeds matter: otherwise this test could not tell runs apart
    assert in_process[0]["distance_m"] != in_process[1]["distance_m"]


def test_run_batch_takes_any_executor(in_process: list[dict]) -> None:
    jobs = make_jobs([CORRIDOR], [0, 1], SWEEP, max_time_s=4.0)
    with ThreadPoolExecutor(max_workers=2) as pool:
        rows = run_batch(jobs, pool)
    assert [_behaviour(r) for r in rows] == [_behaviour(r) for r in in_process]


class _DuckFuture:
    """A future that is not a concurrent.futures.Future (some cluster clients return these)."""

    def __init__(self, value: dict) -> None:
        self.value = value

    def result(self) -> dict:
        return self.value


class _EagerExecutor(Executor):
    def submit(self, fn, /, *args, **kwargs):  # type: ignore[override]
        return _DuckFuture(fn(*args, **kwargs))


def test_run_batch_waits_in_order_on_futures_of_other_kinds(in_process: list[dict]) -> None:
    jobs = make_jobs([CORRIDOR], [0, 1], SWEEP, max_time_s=4.0)
    rows = run_batch(jobs, _EagerExecutor())
    assert [_behaviour(r) for r in rows] == [_behaviour(r) for r in in_process]
    assert isinstance(ThreadPoolExecutor().submit(int), Future)  # the other branch's premise


def test_a_batch_row_is_the_single_run_summary_plus_its_parameters(in_process: list[dict]) -> None:
    overrides = make_jobs([CORRIDOR], [1], SWEEP, max_time_s=4.0)[0].overrides
    session = Session.build(load_maze(CORRIDOR), seed=1, overrides=overrides)
    single = run_episode(session, max_time_s=4.0).summary()
    row = in_process[1]
    assert row[KEY] == 5
    assert _behaviour(row) == {**_behaviour(single), KEY: 5}


def test_a_run_that_fails_is_a_row_with_reason_error_and_the_batch_goes_on(monkeypatch) -> None:
    real_build = Session.build

    def build(maze, seed=0, **kw):
        if seed == 1:
            raise RuntimeError("the robot caught fire")
        return real_build(maze, seed=seed, **kw)

    monkeypatch.setattr(Session, "build", build)
    rows = [run_job(job) for job in make_jobs([CORRIDOR], [0, 1], max_time_s=1.0)]
    assert rows[0]["reason"] == "timeout"
    assert rows[1]["reason"] == "error" and "caught fire" in rows[1]["error"]
    assert (rows[1]["maze"], rows[1]["seed"]) == ("corridor_left", 1)


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--set", "percepton.smoothing.window_far_deg=5,10"], "did you mean 'perception'"),
        (["--set", "perception.smoothing.window_fa_deg=5,10"], "unknown key 'window_fa_deg'"),
        (["--set", "run.episode.max_time_s=10,-1"], "must be >= 0.0"),
        (["--set", f"{KEY}=5", "--set", f"{KEY}=10"], "given twice"),
        (["--seeds", "5-1"], "--seeds"),
        (["--jobs", "0"], "--jobs"),
        (["--max-time", "-2"], "--max-time"),
        (["--max-time", "nan"], "--max-time"),
    ],
)
def test_bad_input_is_exit_2_with_one_line_before_anything_runs(
    args: list[str], message: str, tmp_path: Path, capsys
) -> None:
    out = tmp_path / "out"
    assert main(["batch", CORRIDOR, "--out", str(out), *args]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("pico-fsm: ") and message in lines[0]
    assert not out.exists(), "nothing ran, nothing was written"


def test_a_missing_maze_is_exit_2(tmp_path: Path, capsys) -> None:
    assert main(["batch", CORRIDOR, str(tmp_path / "nowhere.yaml")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "nowhere.yaml" in err[0]


def test_the_progress_bar_counts_runs_on_stderr(capsys) -> None:
    from pico_fsm.commands.batch import _ProgressBar

    bar = _ProgressBar(2)
    bar.update(1, 2, {"maze": "m", "seed": 0, "reason": "exit"})
    bar.update(2, 2, {"maze": "m", "seed": 1, "reason": "timeout"})
    bar.close()
    err = capsys.readouterr().err
    assert "2/2" in err


def test_jobs_can_read_another_machines_directory(tmp_path: Path) -> None:
    import shutil

    from pico_fsm.batch import validate
    from pico_fsm.paths import MACHINES_DIR

    machines = tmp_path / "machines"
    shutil.copytree(MACHINES_DIR, machines)
    run_yaml = machines / "run.yaml"
    run_yaml.write_text(run_yaml.read_text().replace("max_time_s: 600.0", "max_time_s: 1.5"))
    jobs = make_jobs([CORRIDOR], [0], machines_dir=machines)
    validate(jobs)
    assert run_job(jobs[0])["sim_time_s"] == pytest.approx(1.5, abs=0.05)
    (machines / "perception.yaml").unlink()
    with pytest.raises(InputError, match="no machine file 'perception.yaml'"):
        validate(make_jobs([CORRIDOR], [0], [Sweep(KEY, ("5",))], machines_dir=machines))
