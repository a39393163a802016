"""``pico-fsm perceive`` and ``tools/bench_perception.py``, run as a user would."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
import pytest  # noqa: E402
from PIL import Image  # noqa: E402

from pico_fsm.cli import main  # noqa: E402
from pico_fsm.paths import ROOT  # noqa: E402
from pico_fsm.perception.extrema import _seen_both_sides  # noqa: E402


def test_perceive_writes_a_png_of_the_spawn(tmp_path: Path, capsys) -> None:
    out = tmp_path / "p.png"
    assert main(["perceive", "-o", str(out)]) == 0
    with Image.open(out) as png:
        assert png.format == "PNG"
    line = capsys.readouterr().out
    assert "minima:" in line and str(out) in line


def test_perceive_drives_straight_into_a_gif_with_one_frame_per_every_ticks(tmp_path: Path) -> None:
    out = tmp_path / "drive.gif"
    assert main(["perceive", "--drive", "0.5", "--every", "5", "--seed", "3", "-o", str(out)]) == 0
    with Image.open(out) as gif:
        assert gif.format == "GIF" and gif.n_frames == 4  # 20 ticks at 40 Hz, every 5th


def test_perceive_replays_keys_with_perception_overrides(tmp_path: Path, capsys) -> None:
    out = tmp_path / "keys.gif"
    args = [
        "perceive",
        "--keys",
        "wa",
        "--every",
        "8",
        "-o",
        str(out),
        "--set",
        "perception.averaging.method=median",
        "--set",
        "robot.noise.enabled=false",
    ]
    assert main(args) == 0
    with Image.open(out) as gif:
        assert gif.n_frames == 2  # 2 keys x 0.2 s = 16 ticks
    assert "frames" in capsys.readouterr().out


@pytest.mark.parametrize(
    "extra, message",
    [
        (["-o", "x.jpg"], "expected a .png or .gif file"),
        (["--set", "drive_safe.normal.gain=2", "-o", "x.png"], "only perception.* and robot.*"),
        (["--set", "perception.averaging.scan=3", "-o", "x.png"], "did you mean 'scans'"),
        (["--pose", "0,0,0", "-o", "x.png"], "overlaps a wall"),
        (["--drive", "-1", "-o", "x.png"], "--drive: expected a positive number"),
        (["--pose", "1,2", "-o", "x.png"], "expected X,Y,YAW"),
    ],
)
def test_perceive_bad_input_is_one_line_and_exit_code_2(
    extra: list[str], message: str, tmp_path: Path, capsys, monkeypatch
) -> None:
    monkeypatch.chdir(tmp_path)
    assert main(["perceive", *extra]) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and "\n" not in err


def _bench():
    spec = importlib.util.spec_from_file_location(
        "bench_perception", ROOT / "tools" / "bench_perception.py"
    )
    module = importlib.util.module_from_spec(spec)
    assert spec.loader is not None
    spec.loader.exec_module(module)
    return module


@pytest.mark.parametrize(
    "extra", [[], ["--synthetic", "--set", "perception.averaging.method=median"]]
)
def test_bench_agrees_with_the_per_index_loops_and_prints_json_last(extra, capsys) -> None:
    code = _bench().main(
        ["--scans", "30", "--baseline-scans", "6", "--repeats", "1", "--json", *extra]
    )
    report = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert code == 0 and report["agree"] is True
    assert report["max_difference_m"] <= 1e-9
    assert report["ratio"] == pytest.approx(
        report["baseline_ms_per_scan"] / report["ms_per_scan"], rel=0.05
    )


@pytest.mark.parametrize("h, k", [(1, 1), (7, 1), (40, 8), (40, 20), (500, 3)])
def test_edge_margin_check_matches_a_loop(h: int, k: int) -> None:
    valid = np.random.default_rng(h).random(300) > 0.9
    expected = [
        any(valid[max(i - h, 0) : max(i - k + 1, 0)]) and any(valid[i + k : i + h + 1])
        for i in range(300)
    ]
    assert _seen_both_sides(valid, h, k).tolist() == expected
