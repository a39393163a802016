"""Every command the README shows is run here, as a newcomer would type it."""

from __future__ import annotations

import json
import re
import shlex
from pathlib import Path

import pytest
from conftest import SHARED_SCENARIOS, scenario_group

from pico_fsm.cli import main
from pico_fsm.paths import ROOT

README = (ROOT / "README.md").read_text(encoding="utf-8")


def _examples() -> list[str]:
    block = README.split("Examples (each is run by the test suite):", 1)[1]
    code = re.search(r"```sh\n(.*?)```", block, re.S)
    assert code, "the README's examples block is missing"
    lines = [ln.split("#", 1)[0].strip() for ln in code.group(1).splitlines()]
    return [ln for ln in lines if ln.startswith("pico-fsm ")]


def test_quick_start_is_the_two_make_commands() -> None:
    quick = README.split("## Quick start", 1)[1].split("##", 1)[0]
    assert "make run" in quick and "make test" in quick
    makefile = (ROOT / "Makefile").read_text()
    assert re.search(r"^run: ", makefile, re.M) and re.search(r"^test: ", makefile, re.M)


# The examples that run a dozen episodes or a whole maze: collected first (tests/conftest.py).
LONG = ("examples/pledge/scenarios", "--gif", "run --seed 1 --json", "perceive --drive")


def _param(line: str) -> object:
    """A README line; a scenario file whose cases the scenario suite runs too shares them."""
    marks = [pytest.mark.early] if any(k in line for k in LONG) else []
    shared = [s for s in SHARED_SCENARIOS if f"pico-fsm scenarios mazes/scenarios/{s}.yaml" in line]
    marks += [scenario_group(s) for s in shared]
    return pytest.param(line, marks=marks)


@pytest.mark.parametrize("line", [_param(ln) for ln in _examples()])
def test_readme_example_runs(
    line: str, tmp_path: Path, monkeypatch, capsys, shared_scenario_runs
) -> None:
    monkeypatch.chdir(tmp_path)
    argv = [
        str(ROOT / a) if a.startswith(("machines/", "mazes/", "examples/")) else a
        for a in shlex.split(line)[1:]
    ]
    code = main(argv)
    out = capsys.readouterr().out
    if argv[0] == "run":
        assert code in (0, 1)  # solved or not: both are a finished episode
        if "--json" in argv:
            assert json.loads(out)["seed"] == int(argv[argv.index("--seed") + 1])
    else:
        assert code == 0, f"{line} exited {code}"
    if "-o" in argv:
        assert (tmp_path / argv[argv.index("-o") + 1]).stat().st_size > 0


def test_readme_explore_then_replay_runs_in_order(tmp_path: Path, monkeypatch, capsys) -> None:
    block = README.split("Run in order by the test\nsuite:", 1)[1]
    code = re.search(r"```sh\n(.*?)```", block, re.S)
    assert code, "the README's explore-then-replay block is missing"
    lines = [ln.strip() for ln in code.group(1).splitlines() if ln.startswith("pico-fsm ")]
    assert len(lines) == 2 and "--replay" in lines[1]
    monkeypatch.chdir(tmp_path)
    for line in lines:
        argv = [str(ROOT / a) if a.startswith("mazes/") else a for a in shlex.split(line)[1:]]
        assert main(argv) == 0, line
    capsys.readouterr()
    replayed = json.loads((tmp_path / "runs/rooms-replay/summary.json").read_text())
    explored = json.loads((tmp_path / "runs/rooms/summary.json").read_text())
    assert replayed["solved"] and replayed["distance_m"] < explored["distance_m"]


def test_readme_acceptance_command_is_the_tool_and_its_flags() -> None:
    import sys

    sys.path.insert(0, str(ROOT / "tools"))
    from maze_acceptance import main as acceptance

    assert "tools/maze_acceptance.py --jobs 2 --seeds 0-2 --replay" in README
    # the same flags on the smallest part of the set (the full table takes minutes)
    assert acceptance(["--seeds", "0", "--replay", "--only", "corridor_right"]) == 0
