"""The live view in a real window: a virtual X display (Xvfb) and matplotlib's Tk backend.

Skipped with a reason where Xvfb or Tk is missing; ``.ci/run`` installs Xvfb so CI covers it.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest

from pico_fsm.paths import MAZES_DIR


@pytest.fixture
def x_display():
    if shutil.which("Xvfb") is None:
        pytest.skip("Xvfb is not installed (apt-get install xvfb)")
    try:
        import tkinter  # noqa: F401
    except ImportError:
        pytest.skip("this Python has no tkinter for matplotlib's TkAgg backend")
    display = f":{90 + os.getpid() % 9}"
    server = subprocess.Popen(
        ["Xvfb", display, "-screen", "0", "1400x800x24"],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    time.sleep(1.0)
    try:
        yield display
    finally:
        server.terminate()
        server.wait(timeout=10)


@pytest.mark.early  # a CLI process with a window: collected first (tests/conftest.py), not last
def test_run_view_opens_a_window_and_finishes_the_episode(x_display, tmp_path: Path) -> None:
    env = {**os.environ, "DISPLAY": x_display}
    env.pop("MPLBACKEND", None)
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "pico_fsm",
            "run",
            str(MAZES_DIR / "corridor_left.yaml"),
            "--view",
            "--max-time",
            "1",
            "--out",
            str(tmp_path),
        ],
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 1, proc.stderr  # 1 s is too short to get out: a finished episode
    assert "needs a display" not in proc.stderr and "Traceback" not in proc.stderr
    assert (tmp_path / "summary.json").exists() and (tmp_path / "states.png").exists()
