"""Inputs the fuzz campaign (and issue 14's own list) found breaking the promise, kept as
regression tests: each is rejected with one located line, or accepted and then runs cleanly."""

from __future__ import annotations

import re
import time
from pathlib import Path

import pytest

from tests.fuzzing import Hang, Workspace, judge, time_limit, workspace


@pytest.fixture(scope="module")
def ws():
    with workspace() as w:
        yield w


def _edit(ws: Workspace, rel: str, old: str, new: str) -> Path:
    path = ws.root / rel
    text = path.read_text(encoding="utf-8")
    assert re.search(old, text, re.M), f"{old!r} not in {rel}"
    path.write_text(re.sub(old, new, text, count=1, flags=re.M), encoding="utf-8")
    return path


# (file in the workspace, regex to replace, replacement, expected outcome, text of the line)
CASES = [
    # YAML tags and aliases (issue 14's first two classes)
    ("machines/robot.yaml", r"beams: 1081", "beams: !!int abc", "rejected", "not a valid !!int"),
    ("machines/robot.yaml", r"enabled: true ", "enabled: !!bool maybe ", "rejected", "!!bool"),
    (
        "machines/run.yaml",
        r"^episode:",
        "x: !!timestamp nottime\nepisode:",
        "rejected",
        "!!timestamp",
    ),
    ("machines/robot.yaml", r"^robot:", "x: !!binary '%%'\nrobot:", "rejected", "!!binary"),
    (
        "machines/perception.yaml",
        r"^smoothing:",
        "x: &r {a: *r}\nsmoothing:",
        "rejected",
        "recursive",
    ),
    (
        "machines/robot.yaml",
        r"^robot:",
        "x: " + "[" * 400 + "]" * 400 + "\nrobot:",
        "rejected",
        "nested",
    ),
    ("scenarios/t_crossing_left.yaml", r"^name:", 'x: "a\x00b"\nname:', "rejected", "#x0000"),
    # numbers that are not sane
    ("mazes/corridor_left.yaml", r"origin: \[-1.5,", "origin: [.nan,", "rejected", "finite"),
    ("mazes/corridor_left.yaml", r"spawn: \[2.5,", "spawn: [.inf,", "rejected", "finite"),
    ("mazes/corridor_left.yaml", r"resolution: 0.025", "resolution: 10", "rejected", "m/pixel"),
    (
        "mazes/corridor_left.yaml",
        r"resolution: 0.025",
        "resolution: 1.0",
        "rejected",
        "corridor_left.yaml:",
    ),
    (
        "mazes/corridor_left.yaml",
        r"^negate: 0",
        "negate: 0\nexit: [1e6, 1e6, 1]",
        "rejected",
        "outside the map",
    ),
    ("mazes/grid_t.yaml", r"wall_thickness_m: 0.1", "wall_thickness_m: 1e9", "rejected", "<= 10"),
    (
        "scenarios/t_crossing_left.yaml",
        r"widths_m: \[0.8,",
        "widths_m: [.nan,",
        "rejected",
        "finite",
    ),
    (
        "scenarios/t_crossing_left.yaml",
        r"time_limit_s: 60",
        "time_limit_s: .inf",
        "rejected",
        "finite",
    ),
    (
        "scenarios/corridor_offset_start.yaml",
        r"heading_deg: 15.0",
        "heading_deg: .inf",
        "rejected",
        "finite",
    ),
    (
        "scenarios/corridor_offset_start.yaml",
        r"lateral_m: -0.2",
        "lateral_m: 100",
        "rejected",
        "wall",
    ),
    (
        "scenarios/corridor_offset_start.yaml",
        r"lateral_m: -0.2",
        "forward_m: -1e6",
        "rejected",
        "wall",
    ),
    (
        "scenarios/corridor_offset_start.yaml",
        r"lateral_m: -0.2",
        "wall_distance_m: -3",
        "rejected",
        ">= 0",
    ),
    # set: entries are validated and blamed on the scenario
    (
        "scenarios/t_crossing_left.yaml",
        r"^expect:",
        "set: ['robot.noise.range_sigma_m=.inf']\nexpect:",
        "rejected",
        "t_crossing_left.yaml:22:7",
    ),
    (
        "scenarios/t_crossing_left.yaml",
        r"^expect:",
        "set: ['nofile.x=1']\nexpect:",
        "rejected",
        "no machine file",
    ),
    (
        "scenarios/t_crossing_left.yaml",
        r"^expect:",
        "set: ['run.episode.max_time_s=-1']\nexpect:",
        "rejected",
        ">= 0.0",
    ),
    # found by the campaign
    (
        "machines/robot.yaml",
        r"^noise:",
        "noise: ~\nnoise_was:",
        "rejected",
        "unknown key 'noise_was'",
    ),
    ("machines/robot.yaml", r"^noise:\n(  .*\n)+", "", "accepted", ""),  # a section left out
    ("machines/run.yaml", r"^episode:\n(  .*\n)+", "", "accepted", ""),
    ("machines/run.yaml", r"^(.|\n)*", "# Episode settings, cut off\n", "accepted", ""),
    # Campaign 4 (4383bf3): AtCrossing without its on_enter actions is a valid machine; the
    # bundled scenario's choice (a strategy for choose_direction) then does not apply to it.
    (
        "machines/decision_making.yaml",
        r"    on_enter:\n      - record_crossing\n(.|\n)*?(?=  - name: Turning)",
        "",
        "accepted",
        "",
    ),
    ("scenarios/room_with_pillar.yaml", r"^widths_m: .*", "widths_m: []", "rejected", "empty"),
    ("machines/drive_safe.yaml", r"drive: 1", "drive: [-135, 0.25]", "rejected", "drive must be"),
    (
        "scenarios/fault_all_t_left.yaml",
        r"^expect:",
        "library: [no_such_module]\nexpect:",
        "rejected",
        "fault_all_t_left.yaml:23:11: no library module",
    ),
    (
        "machines/robot.yaml",
        r"angle_increment_deg: 0.25",
        "angle_increment_deg: 0.1",
        "rejected",
        "field of view",
    ),
    (
        "scenarios/fault_all_t_left.yaml",
        r"wall_thickness_m: 0.1",
        "wall_thickness_m: 0x1F",
        "rejected",
        "<= 1.0",
    ),
    (
        "mazes/corridor_left.yaml",
        r"image: corridor_left.pgm",
        "image: " + "x" * 300,
        "rejected",
        "no such file",
    ),
    (
        "machines/decision_making.yaml",
        r"include: drive_safe.yaml",
        "include: " + "y" * 300,
        "rejected",
        "not found",
    ),
]


@pytest.mark.parametrize(("rel", "old", "new", "outcome", "says"), CASES)
def test_regression(ws: Workspace, rel: str, old: str, new: str, outcome: str, says: str) -> None:
    path = _edit(ws, rel, old, new)
    try:
        verdict = judge(ws, path)
    finally:
        ws.restore()
    assert verdict.ok, f"{verdict.outcome}: {verdict.detail}"
    assert verdict.outcome == outcome and says in verdict.detail, verdict.detail


@pytest.mark.parametrize(
    "header",
    [b"P5\n65535 65535\n255\n", b"P5\n0 0\n255\n", b"P5\n100000 2\n255\n", b""],
)
def test_lying_or_empty_image_headers_are_located(ws: Workspace, header: bytes) -> None:
    pgm = ws.mazes / "corridor_left.pgm"
    pgm.write_bytes(header + ws.originals[pgm][15:] if header else b"")
    try:
        verdict = judge(ws, ws.mazes / "corridor_left.yaml")
    finally:
        ws.restore()
    assert verdict.ok and verdict.outcome == "rejected", verdict.detail
    assert "corridor_left.yaml:4:1: image" in verdict.detail


def test_undecodable_scenario_is_located(ws: Workspace) -> None:
    path = ws.scenarios / "t_crossing_left.yaml"
    path.write_bytes(b"name: x\ndescription: caf\xe9\n")
    try:
        verdict = judge(ws, path)
    finally:
        ws.restore()
    assert verdict.ok and ":2:" in verdict.detail and "not UTF-8" in verdict.detail


def test_a_hang_is_cpu_time_so_a_loaded_machine_does_not_make_one() -> None:
    # Half a second of sleep burns no CPU: within a 0.3 s CPU budget (its wall backstop is 3 s).
    with time_limit(0.3):
        time.sleep(0.5)
    with pytest.raises(Hang, match="CPU"), time_limit(0.1, wall_factor=1000.0):
        while True:
            pass
    # A wait that burns nothing is caught too, by the wall-clock backstop.
    with pytest.raises(Hang, match="wall-clock"), time_limit(0.02):
        time.sleep(2.0)
