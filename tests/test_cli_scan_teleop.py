"""`pico-fsm scan` and `pico-fsm teleop --keys`, run through the CLI entry point."""

from __future__ import annotations

import io
import re
from pathlib import Path

import pytest

from pico_fsm.cli import main
from pico_fsm.paths import DEFAULT_MAZE

GRID = """\
o---o---o---o
| >         |
o---o---o   o
|           |
o   o---o---o
"""


@pytest.fixture
def maze(tmp_path: Path) -> Path:
    path = tmp_path / "small.txt"
    path.write_text(GRID)
    return path


def _png(path: Path) -> bool:
    return path.exists() and path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_scan_writes_the_picture_and_says_where(maze: Path, tmp_path: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    out = tmp_path / "pics" / "scan.png"
    assert main(["scan", str(maze), "--pose", "2.5,0.5,1.57", "--seed", "3", "-o", str(out)]) == 0
    assert _png(out)
    assert str(out) in capsys.readouterr().out


def test_scan_defaults_to_the_spawn_and_runs_scan_png(
    maze: Path, tmp_path: Path, monkeypatch
) -> None:  # type: ignore[no-untyped-def]
    monkeypatch.chdir(tmp_path)
    assert main(["scan", str(maze), "--set", "robot.noise.enabled=false"]) == 0
    assert _png(tmp_path / "runs" / "scan.png")


@pytest.mark.skipif(not DEFAULT_MAZE.exists(), reason="the bundled maze is not there yet")
def test_scan_of_the_default_maze(tmp_path: Path) -> None:
    assert main(["scan", "-o", str(tmp_path / "s.png")]) == 0


@pytest.mark.parametrize("pose", ["1,2", "a,b,c", "1,2,3,4", "nan,1,0"])
def test_scan_with_a_bad_pose_is_bad_input(maze: Path, tmp_path: Path, pose: str, capsys) -> None:  # type: ignore[no-untyped-def]
    assert main(["scan", str(maze), "--pose", pose, "-o", str(tmp_path / "x.png")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("pico-fsm: --pose:") and err.count("\n") == 1
    assert not (tmp_path / "x.png").exists()


def test_scan_from_inside_a_wall_is_bad_input(maze: Path, tmp_path: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    assert main(["scan", str(maze), "--pose", "1.0,1.0,0", "-o", str(tmp_path / "x.png")]) == 2
    assert "overlaps a wall" in capsys.readouterr().err


def test_scan_with_a_misspelt_setting_is_bad_input(maze: Path, tmp_path: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    args = ["scan", str(maze), "--set", "robot.laser.beam=100", "-o", str(tmp_path / "x.png")]
    assert main(args) == 2
    assert "did you mean 'beams'" in capsys.readouterr().err


def test_scan_with_a_setting_of_another_file_is_bad_input(maze: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    assert main(["scan", str(maze), "--set", "perception.smoothing.window_min=3"]) == 2
    assert "robot." in capsys.readouterr().err


def test_teleop_replays_keys_and_prints_a_status_per_key_and_a_summary(maze: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    assert main(["teleop", str(maze), "--keys", "wwwwaaddss q", "--seed", "1"]) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    assert len(lines) == 12  # 11 keys before q, then the summary
    assert lines[0].startswith("t=  0.20 s") and "+0.50 m/s" in lines[0]  # W capped to the limit
    assert "+0.50 rad/s" in lines[4] and "-0.50 rad/s" in lines[6] and "-0.50 m/s" in lines[8]
    assert "+0.00 m/s, +0.00 rad/s" in lines[10]  # space stops
    summary = lines[-1]
    assert summary.startswith("teleop: 11 keys, 2.20 s simulated") and "0 collisions" in summary
    x = float(re.search(r"pose \(([-\d.]+),", summary).group(1))  # type: ignore[union-attr]
    assert 0.6 < x < 1.0  # forward ~0.3 m from the spawn at 0.5, back ~0.1 m


def test_teleop_into_a_wall_counts_the_collision(maze: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    assert main(["teleop", str(maze), "--keys", "w" * 30]) == 0
    assert "1 collisions" in capsys.readouterr().out.splitlines()[-1]


def test_teleop_without_keys_or_terminal_is_a_clear_error(maze: Path, monkeypatch, capsys) -> None:  # type: ignore[no-untyped-def]
    monkeypatch.setattr("sys.stdin", io.StringIO(""))
    assert main(["teleop", str(maze)]) == 2
    err = capsys.readouterr().err
    assert "--keys" in err and err.count("\n") == 1


def test_teleop_with_a_bad_setting_is_bad_input(maze: Path) -> None:
    assert main(["teleop", str(maze), "--keys", "w", "--set", "robot.teleop.turn_rps=-1"]) == 2


def test_teleop_reads_a_real_terminal_and_restores_it(maze: Path) -> None:
    import os
    import pty
    import select
    import subprocess
    import sys
    import termios

    master, slave = pty.openpty()
    before = termios.tcgetattr(slave)
    proc = subprocess.Popen(
        [sys.executable, "-m", "pico_fsm", "teleop", str(maze)],
        stdin=slave,
        stdout=slave,
        stderr=slave,
        close_fds=True,
    )
    out = b""

    def read_until(marker: bytes) -> None:
        nonlocal out
        while marker not in out:
            ready, _, _ = select.select([master], [], [], 30)
            assert ready, f"no {marker!r} from teleop; got {out!r}"
            out += os.read(master, 4096)

    try:
        read_until(b"Reading from keyboard")  # the terminal is in cbreak mode now
        os.write(master, b"wwq")
        read_until(b"teleop:")
        assert proc.wait(timeout=30) == 0
        assert termios.tcgetattr(slave)[3] == before[3]  # ICANON and ECHO are back
    finally:
        proc.kill()
        os.close(master)
    text = out.decode()
    assert "Reading from keyboard" in text and "teleop: 2 keys, 0.40 s simulated" in text
    os.close(slave)
