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
that runs an episode would compile the laser's, perception's and physics' kernels (~10 s of
CPU). Under xdist the controller starts one short ``pico-fsm run`` in the background when the
cache is empty; it compiles and caches them while the workers start and collect, and each
worker waits for it after collecting (it touches a marker file when done, named in
``PICO_FSM_WARMUP_MARKER``), so neither the workers nor the processes their tests start (a
batch's pool, a Dask cluster, the CLI) compile them again.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tempfile
import time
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
_MARKER_ENV = "PICO_FSM_WARMUP_MARKER"  # the file the warm-up run touches when it is done
_WARMUP_CODE = """import sys
from pico_fsm.cli import main
try:
    main(sys.argv[2:])
finally:
    open(sys.argv[1], "w").close()
"""
_WARMUP_WAIT_S = 300.0  # a worker waits at most this long for the kernels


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
    os.environ.pop(_MARKER_ENV, None)
    package = ROOT / "pico_fsm"
    if not package.is_dir() or any(package.rglob("*.nbi")):
        return  # not a source tree, or the kernels are cached already
    out = tempfile.mkdtemp(prefix="pico-fsm-warmup-")
    marker = str(Path(out) / "done")
    argv = ["run", str(MAZES_DIR / "corridor_left.yaml"), "--max-time", "0.1", "--out", out]
    proc = subprocess.Popen(
        [sys.executable, "-c", _WARMUP_CODE, marker, *argv],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    config.stash[_WARMUP] = (proc, out)
    os.environ[_MARKER_ENV] = marker  # the workers, started after this, inherit it


def pytest_collection_finish(session: pytest.Session) -> None:
    """A worker, collected, waits for the warm-up run's kernels (see the module doc)."""
    marker = os.environ.get(_MARKER_ENV)
    if not marker or not hasattr(session.config, "workerinput"):
        return
    deadline = time.monotonic() + _WARMUP_WAIT_S
    while not os.path.exists(marker) and time.monotonic() < deadline:
        time.sleep(0.05)


def pytest_unconfigure(config: pytest.Config) -> None:
    warmup = config.stash.get(_WARMUP, None)
    if warmup is not None:
        warmup[0].wait()
        shutil.rmtree(warmup[1], ignore_errors=True)


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    items.sort(key=lambda item: item.get_closest_marker("early") is None)  # stable
