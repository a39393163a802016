"""What the whole suite shares: long tests scheduled first, closed-loop scenario runs shared.

**Long tests first.** A test marked ``early`` (a wheel build, a Dask cluster, a dozen episodes
in one README command) is collected first, so on both xdist workers it overlaps the many short
tests instead of running alone at the end (``--dist loadgroup`` hands work units out in
collection order, groups of several tests first).

**Shared scenario runs.** A closed-loop scenario case is one deterministic episode: the same
case (scenario content, width, seed, extra settings, machine, libraries) gives the same
``(CaseResult, Episode)``. Tests that run a case another test also runs (``pico-fsm scenarios
FILE`` in the README, the ``--json --coverage`` command on ``dead_end``) take
:func:`shared_scenario_runs`: within it ``pico_fsm.scenarios.run_case`` computes each case of the
files in :data:`SHARED_SCENARIOS` once per worker process, and the tests that read the same
cases carry the same ``xdist_group`` (:func:`scenario_group`) so one worker runs them all. The
cache is keyed by the scenario's full content, so an edited copy of a file is a new case.

**Kernels compiled once.** On a fresh clone numba's on-disk cache is empty and every process
that runs an episode would compile the laser's and perception's kernels (~5 s of CPU each).
Under xdist the controller starts one short ``pico-fsm run`` in the background when the cache
is empty; it compiles and caches them while the workers start and collect, so the workers
load them instead of compiling them twice more.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
import tempfile
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import Any

import pytest

from pico_fsm import scenarios
from pico_fsm.paths import MAZES_DIR, ROOT

# Scenario files whose cases more than one test runs (the README's example, the JSON command).
SHARED_SCENARIOS = (
    "t_crossing_left",
    "dead_end",
    "replay_crossing_walled_off",
    "replay_dead_end_on_the_way",
    "replay_room_pillar_put_up",
)
_RUNS: dict[tuple[Any, ...], tuple[Any, Any]] = {}
_run_case = scenarios.run_case  # the real one
_WARMUP = pytest.StashKey[tuple[subprocess.Popen, str]]()  # the background run, its --out


def scenario_group(name: str) -> pytest.MarkDecorator:
    """The xdist group of every test that runs cases of the scenario file ``name``."""
    return pytest.mark.xdist_group(f"scenario-{name}")


def shared_run_case(
    case: scenarios.Case,
    extra: Sequence[Any] = (),
    machine: Path | None = None,
    libraries: Sequence[str] = (),
) -> tuple[Any, Any]:
    """``run_case``, computed once per worker for the cases of :data:`SHARED_SCENARIOS`."""
    if Path(case.scenario.file or "").stem not in SHARED_SCENARIOS:
        return _run_case(case, list(extra), machine, libraries)
    key = (repr(case), repr(list(extra)), str(machine), tuple(libraries))
    if key not in _RUNS:
        _RUNS[key] = _run_case(case, list(extra), machine, libraries)
    return _RUNS[key]


@pytest.fixture()
def shared_scenario_runs(monkeypatch: pytest.MonkeyPatch) -> Iterator[None]:
    """``pico_fsm.scenarios.run_case`` (what ``pico-fsm scenarios`` calls) shares its runs."""
    monkeypatch.setattr(scenarios, "run_case", shared_run_case)
    yield


def pytest_configure(config: pytest.Config) -> None:
    under_xdist = getattr(config.option, "dist", "no") != "no"
    if hasattr(config, "workerinput") or not under_xdist:
        return
    package = ROOT / "pico_fsm"
    if not package.is_dir() or any(package.rglob("*.nbi")):
        return  # not a source tree, or the kernels are cached already
    out = tempfile.mkdtemp(prefix="pico-fsm-warmup-")
    argv = ["run", str(MAZES_DIR / "corridor_left.yaml"), "--max-time", "0.1", "--out", out]
    proc = subprocess.Popen(
        [sys.executable, "-m", "pico_fsm", *argv],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    config.stash[_WARMUP] = (proc, out)


def pytest_unconfigure(config: pytest.Config) -> None:
    warmup = config.stash.get(_WARMUP, None)
    if warmup is not None:
        warmup[0].wait()
        shutil.rmtree(warmup[1], ignore_errors=True)


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    items.sort(key=lambda item: item.get_closest_marker("early") is None)  # stable
