"""An installed wheel works from any directory: the bundled machines and mazes are package data.

Builds the wheel (not editable), installs it without dependencies into a fresh venv that borrows
this environment's packages, and runs ``pico-fsm check`` and a 5-second ``pico-fsm run`` from an
unrelated directory. Slow (a build), so it runs once.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import sysconfig
from pathlib import Path

import pytest

from pico_fsm.paths import ROOT

# The slowest single test: collected first so it overlaps the short ones (tests/conftest.py).
pytestmark = [pytest.mark.xdist_group("wheel"), pytest.mark.early]


def run(*cmd: str, cwd: Path, env: dict[str, str] | None = None) -> subprocess.CompletedProcess:
    return subprocess.run(
        cmd, cwd=cwd, capture_output=True, text=True, timeout=600, env=env, check=False
    )


def test_wheel_install_runs_check_and_run_from_another_directory(tmp_path: Path) -> None:
    if not (ROOT / "pyproject.toml").is_file():
        pytest.skip("not a source tree")
    src = tmp_path / "src"  # a clean copy: the build leaves build/ and egg-info behind
    done = run(
        "git",
        "-C",
        str(ROOT),
        "archive",
        "--format=tar",
        "-o",
        str(tmp_path / "s.tar"),
        "HEAD",
        cwd=tmp_path,
    )
    if done.returncode != 0:
        pytest.skip(f"git archive failed: {done.stderr.strip()}")
    src.mkdir()
    run("tar", "-xf", str(tmp_path / "s.tar"), "-C", str(src), cwd=tmp_path)
    wheels = tmp_path / "wheels"
    done = run(
        sys.executable,
        "-m",
        "pip",
        "wheel",
        "--no-deps",
        "-q",
        "-w",
        str(wheels),
        str(src),
        cwd=tmp_path,
    )
    assert done.returncode == 0, done.stderr
    (wheel,) = wheels.glob("pico_fsm-*.whl")

    venv = tmp_path / "venv"
    # Without its own pip (ensurepip costs ~3 s of CPU): this environment's pip installs into
    # it (``--python``).
    done = run(sys.executable, "-m", "venv", "--without-pip", str(venv), cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    py = venv / "bin" / "python"
    # The dependencies come from this environment: a .pth path entry (not a site dir, so this
    # environment's editable pico_fsm is not seen).
    site = run(
        str(py), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])", cwd=tmp_path
    ).stdout.strip()
    (Path(site) / "borrowed.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    done = run(
        sys.executable,
        "-m",
        "pip",
        "--python",
        str(py),
        "install",
        "-q",
        "--no-deps",
        str(wheel),
        cwd=tmp_path,
    )
    assert done.returncode == 0, done.stderr

    _copy_kernel_cache(ROOT / "pico_fsm", Path(site) / "pico_fsm")

    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH",)}
    where = run(
        str(py), "-c", "import pico_fsm.paths as p; print(p.MACHINES_DIR)", cwd=elsewhere, env=env
    )
    assert where.stdout.strip().startswith(str(venv)), where.stdout + where.stderr
    cli = venv / "bin" / "pico-fsm"
    done = run(str(cli), "check", cwd=elsewhere, env=env)
    assert done.returncode == 0, done.stderr
    assert "file(s) valid" in done.stdout
    done = run(str(cli), "run", "--max-time", "5", "--json", "--out", "out", cwd=elsewhere, env=env)
    assert done.returncode == 1, done.stderr  # 5 s: not out yet, but a clean run
    summary = json.loads(done.stdout)
    assert summary["error"] is None and summary["sim_time_s"] >= 5.0
    assert summary["maze"] == "emc2013" and (elsewhere / "out" / "summary.json").is_file()


def _copy_kernel_cache(source: Path, installed: Path) -> None:
    """This tree's compiled numba kernels, beside the installed copies of their modules.

    numba keys its cache by the source file's contents (not its path), so the installed wheel
    loads them instead of compiling them again (~10 s of CPU); where none are cached yet (or
    numba finds them stale) it compiles, as any fresh install does.
    """
    for cached in [*source.rglob("__pycache__/*.nbi"), *source.rglob("__pycache__/*.nbc")]:
        target = installed / cached.relative_to(source)
        if target.parent.parent.is_dir():  # the module's package was installed
            target.parent.mkdir(exist_ok=True)
            shutil.copy2(cached, target)
