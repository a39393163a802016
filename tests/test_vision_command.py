"""`pico-fsm vision`, the run summary's signs and the README's signs run."""

from __future__ import annotations

import json
import re
import shlex
from pathlib import Path

import pytest
from PIL import Image

from pico_fsm.cli import main
from pico_fsm.paths import MAZES_DIR, ROOT
from pico_fsm.run import Session, run_episode
from pico_fsm.sim.maze import load_maze

DEMO = MAZES_DIR / "signs_demo.yaml"


def test_vision_png_shows_the_confirmed_sign(tmp_path: Path, capsys) -> None:
    out = tmp_path / "frame.png"
    assert main(["vision", str(DEMO), "--pose", "0.5,1.5,1.5708", "-o", str(out)]) == 0
    text = capsys.readouterr().out
    assert "last frame: right" in text and "confirmed: right at (0.0" in text, text
    with Image.open(out) as img:
        assert img.size == (480, 360)  # the 240 x 180 frame, enlarged twice


def test_vision_gif_while_driving(tmp_path: Path, capsys) -> None:
    out = tmp_path / "vision.gif"
    args = ["vision", str(DEMO), "--drive", "1", "--from", "0.5,1.3,1.5708", "-o", str(out)]
    assert main(args) == 0
    assert "10 frames" in capsys.readouterr().out
    with Image.open(out) as img:
        assert img.n_frames == 10


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--pose", "0.0,2.5,0"], "--pose"),
        (["--from", "0.5,0.5,0"], "--from goes with --drive"),
        (["--set", "drive_safe.x=1"], "only perception.* and robot.*"),
    ],
)
def test_vision_bad_input_is_one_line(
    tmp_path: Path, capsys, args: list[str], message: str
) -> None:
    assert main(["vision", str(DEMO), *args, "-o", str(tmp_path / "f.png")]) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err and err.count("\n") == 1, err


def test_camera_off_runs_no_vision_and_reports_no_signs() -> None:
    session = Session.build(load_maze(DEMO), seed=0)
    ep = run_episode(session, max_time_s=1.0)
    assert session.vision is None and ep.signs is None
    assert "vision" not in ep.stage_ms_per_tick


def _readme_signs_run() -> str:
    block = README_SIGNS.split("**Arrow signs, the camera and the Vision node.**", 1)[1]
    code = re.search(r"```sh\n(.*?)```", block, re.S)
    assert code
    (line,) = [ln for ln in code.group(1).splitlines() if ln.startswith("pico-fsm ")]
    return line


README_SIGNS = (ROOT / "README.md").read_text(encoding="utf-8")


@pytest.mark.early  # a whole maze: collected first (tests/conftest.py)
def test_readme_signs_run_follows_the_signs_out(tmp_path: Path, monkeypatch, capsys) -> None:
    monkeypatch.chdir(tmp_path)
    argv = [
        str(ROOT / a) if a.startswith("mazes/") else a for a in shlex.split(_readme_signs_run())
    ]
    assert main(argv[1:]) == 0
    capsys.readouterr()
    summary = json.loads((tmp_path / "runs/signs/summary.json").read_text())
    signs = summary["signs"]
    assert len(signs["in_maze"]) == 5 and signs["obeyed"] >= 3
    assert all(d["obeyed"] for d in signs["decided"])
    assert summary["collisions"] == [] and summary["exploration_ratio"] < 1.15
    assert (tmp_path / "runs/signs/trajectory.png").stat().st_size > 0


def test_live_view_shows_the_camera_frame_with_the_camera_on() -> None:
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    from pico_fsm.config import parse_override
    from pico_fsm.viz.live import LiveView

    overrides = [parse_override("robot.camera.enabled=true")]
    session = Session.build(load_maze(DEMO), seed=0, overrides=overrides)
    view = LiveView(session, Figure(figsize=(13, 6.5)), pump=lambda: None, every_ticks=4)
    run_episode(session, max_time_s=2.0, on_tick=view.on_tick)
    assert view.camera is not None and view.camera.frames == 20
    assert view.camera.image.get_array().shape == (180, 240, 3)
    off = Session.build(load_maze(DEMO), seed=0)
    assert LiveView(off, Figure(), pump=lambda: None).camera is None
