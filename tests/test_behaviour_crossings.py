"""Crossing patterns (machines/crossings.yaml): recognition, the centre, turn complete, errors."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
from test_behaviour_scene import Eye, crossing_walls, exit_walls, percept_at

from pico_fsm.behaviour.crossings import CrossingPatterns, usable_fov_rad
from pico_fsm.config import parse_override
from pico_fsm.errors import InputError
from pico_fsm.paths import MACHINES_DIR

CROSSINGS = MACHINES_DIR / "crossings.yaml"

# pattern name -> the sides of the crossing cell that are open (the arrival is always open)
LAYOUTS = {
    "t_crossing": {"left", "right"},
    "left_corner": {"left"},
    "right_corner": {"right"},
    "left_straight": {"left", "ahead"},
    "right_straight": {"right", "ahead"},
    "four_way": {"left", "right", "ahead"},
    "dead_end": set(),
}
CODES = {
    "t_crossing": (3, 1, 0, 1),
    "right_corner": (3, 1, 0, 0),
    "left_corner": (3, 0, 0, 1),
    "four_way": (3, 1, 1, 1),
    "right_straight": (3, 1, 1, 0),
    "left_straight": (3, 0, 1, 1),
    "corridor": (3, 0, 1, 0),
}


@pytest.fixture(scope="module")
def patterns() -> CrossingPatterns:
    return CrossingPatterns.load(CROSSINGS)


def test_bundled_file_has_every_crossing_type(patterns: CrossingPatterns) -> None:
    assert set(patterns.names) >= {*LAYOUTS, "corridor", "open_space"}
    for name, code in CODES.items():
        assert patterns.codes()[name] == code


@pytest.mark.parametrize("name", sorted(LAYOUTS))
@pytest.mark.parametrize("width", [0.8, 1.0, 1.2])
def test_each_crossing_recognised_at_its_centre_under_noise(
    patterns: CrossingPatterns, name: str, width: float
) -> None:
    percept = percept_at(crossing_walls(LAYOUTS[name], width), 0.0, noise_sigma_m=0.01)
    situation = patterns.match(percept, corridor_width_m=width)
    assert situation.crossing == name
    assert situation.at_centre
    assert situation.openings == frozenset(LAYOUTS[name] | {"back"})


def test_corridor_is_recognised_and_never_a_centre(patterns: CrossingPatterns) -> None:
    percept = percept_at(crossing_walls({"ahead"}, 1.0), 0.0, noise_sigma_m=0.01)
    situation = patterns.match(percept, corridor_width_m=1.0)
    assert situation.crossing == "corridor"
    assert situation.code == (3, 0, 1, 0)
    assert not situation.at_centre


def test_open_space_after_leaving_the_maze(patterns: CrossingPatterns) -> None:
    walls = exit_walls(1.0)
    assert patterns.match(percept_at(walls, -1.0), 1.0).crossing == "corridor"
    assert patterns.match(percept_at(walls, 0.3), 1.0).crossing == "open_space"


def _approach(patterns: CrossingPatterns, name: str, width: float, noise: float) -> list:
    """Drive from 1.5 m before the centre at 1 cm per tick; (x, situation) per tick."""
    eye = Eye(crossing_walls(LAYOUTS[name], width), noise, seed=7)
    out = []
    for x in np.arange(-1.5, 0.2, 0.01):
        out.append((float(x), patterns.match(eye.see(float(x), 0.0, 0.0), width)))
    return out


@pytest.mark.parametrize("name", sorted(LAYOUTS))
@pytest.mark.parametrize("width", [0.8, 1.2])
def test_at_centre_becomes_true_near_the_centre_and_not_before(
    patterns: CrossingPatterns, name: str, width: float
) -> None:
    ticks = _approach(patterns, name, width, noise=0.01)
    first = next(x for x, s in ticks if s.at_centre)
    assert -0.15 <= first <= 0.02, first
    first_situation = next(s for _, s in ticks if s.at_centre)
    assert first_situation.crossing == name


def test_a_t_crossing_seen_from_afar_is_not_yet_a_centre(patterns: CrossingPatterns) -> None:
    # Far from the T the wall ahead is just a wall: the walk-in never reports a centre early.
    ticks = _approach(patterns, "t_crossing", 1.0, noise=0.0)
    assert not any(s.at_centre for x, s in ticks if x < -0.15)
    assert {s.crossing for x, s in ticks if x < -1.0} == {"corridor"}


def _turn(patterns: CrossingPatterns, name: str, choice: str, width: float, phi_deg: float) -> bool:
    sign = -1.0 if choice == "right" else 1.0
    percept = percept_at(
        crossing_walls(LAYOUTS[name], width), 0.0, 0.0, sign * math.radians(phi_deg), 0.01
    )
    return patterns.turn_complete(percept, name, choice, corridor_width_m=width)


TURNS = [
    (name, choice)
    for name in sorted(LAYOUTS)
    for choice in ("left", "right", "back")
    if choice in LAYOUTS[name] or choice == "back"
]


@pytest.mark.parametrize(("name", "choice"), TURNS)
def test_turn_complete_after_the_turn_and_not_halfway(
    patterns: CrossingPatterns, name: str, choice: str
) -> None:
    target = 180.0 if choice == "back" else 90.0
    assert _turn(patterns, name, choice, 1.0, target)
    assert _turn(patterns, name, choice, 0.8, target - 6.0)  # a little short is fine
    assert not _turn(patterns, name, choice, 1.0, 0.6 * target)
    assert not _turn(patterns, name, choice, 1.0, target + 40.0)


def test_every_crossing_has_turn_rules_for_each_of_its_turns(patterns: CrossingPatterns) -> None:
    for name, choice in TURNS:
        assert patterns.has_turn_rules(name, choice), (name, choice)
    assert not patterns.has_turn_rules("t_crossing", "ahead")


def test_matcher_scales_distances_with_the_remembered_width(patterns: CrossingPatterns) -> None:
    # 0.52 m to the wall ahead is the centre of a 1.0 m T, but 0.27 m short of a 1.6 m one's.
    percept = percept_at(crossing_walls({"left", "right"}, 1.0), -0.02)
    assert patterns.match(percept, corridor_width_m=1.0).at_centre
    assert not patterns.match(percept, corridor_width_m=0.7).at_centre


def _write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "crossings.yaml"
    path.write_text(text, encoding="utf-8")
    return path


def test_a_new_crossing_type_is_a_yaml_edit(tmp_path: Path) -> None:
    path = _write(
        tmp_path,
        """\
patterns:
  - name: wall_right_only   # a made-up type: an opening on the left, nothing else checked
    openings: [left, back]
    match:
      - free: [70, 110]
      - {minimum: [-100, -80], distance: [0.3, 0.7]}
    centre:
      - {no_minimum: [-10, 10]}
""",
    )
    patterns = CrossingPatterns.load(path)
    percept = percept_at(crossing_walls({"left", "ahead"}, 1.0), 0.0)
    situation = patterns.match(percept, 1.0)
    assert situation.crossing == "wall_right_only"
    assert situation.at_centre
    assert situation.code is None


def test_region_outside_the_field_of_view_is_an_error_with_its_line(tmp_path: Path) -> None:
    path = _write(
        tmp_path,
        """\
patterns:
  - name: peek_behind
    openings: [back]
    match:
      - free: [-12, 12]
      - minimum: [150, 170]
""",
    )
    with pytest.raises(InputError) as err:
        CrossingPatterns.load(path)
    assert str(err.value).startswith(f"{path}:6:9:")
    assert "outside the laser's field of view" in str(err.value)


def test_regions_are_checked_against_the_actual_scanner(tmp_path: Path) -> None:
    # A 1000-beam ±2 rad scanner sees ±114.6°: a rule at 120° fits the Hokuyo, not it.
    path = _write(
        tmp_path,
        "patterns:\n  - name: x\n    openings: [back]\n    match:\n      - minimum: [100, 120]\n",
    )
    CrossingPatterns.load(path)  # the Hokuyo's ±135°: fine
    fov = usable_fov_rad(-2.0, 4.0 / 999, 1000)
    assert fov == pytest.approx((-2.0, 2.0))
    with pytest.raises(InputError, match=r"crossings.yaml:5:9: .*\[-114.6, 114.6\]"):
        CrossingPatterns.load(path, fov_rad=fov)


def test_unknown_key_is_an_error_with_did_you_mean(tmp_path: Path) -> None:
    path = _write(
        tmp_path,
        """\
patterns:
  - name: t
    openings: [back]
    match:
      - free: [-12, 12]
    center:
      - minimum: [-10, 10]
""",
    )
    with pytest.raises(InputError) as err:
        CrossingPatterns.load(path)
    assert str(err.value) == f"{path}:6:5: unknown key 'center' (did you mean 'centre'?)"


@pytest.mark.parametrize(
    ("rule", "message"),
    [
        ("{minimum: [10, -10]}", "first angle must be the smaller"),
        ("{minimum: [-10, 10], free: [20, 30]}", "exactly one of"),
        ("{distance: [0.1, 0.5]}", "exactly one of"),
        ("{free: [-10, 10], distance: [0.1, 0.5]}", "'distance' applies to minimum rules"),
        ("{minimum: [-10, 10], fraction: 0.5}", "'fraction' applies to free/blocked"),
        ("{free: [-10, 10], fraction: 1.5}", "must be <= 1.0"),
        ("{minimum: [-10]}", "expected a list of 2 values"),
    ],
)
def test_bad_rules_are_errors(tmp_path: Path, rule: str, message: str) -> None:
    path = _write(
        tmp_path, f"patterns:\n  - name: x\n    openings: [back]\n    match:\n      - {rule}\n"
    )
    with pytest.raises(InputError, match=message) as err:
        CrossingPatterns.load(path)
    assert str(err.value).startswith(f"{path}:5:")


def test_bad_pattern_fields_are_errors(tmp_path: Path) -> None:
    base = "patterns:\n  - name: x\n    openings: [back]\n    match:\n      - free: [-1, 1]\n"
    cases = {
        base + "    code: [3, 1, 2, 0]\n": ":6:5: code is [3, right, ahead, left]",
        base + "    turn_complete:\n      sideways: []\n": ":7:7: unknown choice 'sideways'",
        base + "    turn_complete:\n      left: []\n": ":7:7: 'left' is not among the openings",
        "patterns:\n  - name: x\n    openings: [up]\n    match: [{free: [-1, 1]}]\n": ":3:16:",
        base + base[len("patterns:\n") :]: ":6:5: duplicate pattern 'x'",
        "patterns: []\n": ":1:1: no patterns",
    }
    for text, expected in cases.items():
        with pytest.raises(InputError) as err:
            CrossingPatterns.load(_write(tmp_path, text))
        assert expected in str(err.value), (text, str(err.value))


def test_set_overrides_reach_the_patterns() -> None:
    ov = parse_override("crossings.patterns.t_crossing.centre.0.distance=[0.3, 0.9]")
    patterns = CrossingPatterns.load(CROSSINGS, [ov])
    percept = percept_at(crossing_walls({"left", "right"}, 1.0), -0.15)  # 0.65 m to the wall
    assert patterns.match(percept, 1.0).at_centre
    assert not CrossingPatterns.load(CROSSINGS).match(percept, 1.0).at_centre


def test_an_opening_into_an_open_room_is_centred_by_its_near_corner(
    patterns: CrossingPatterns,
) -> None:
    # Right of the crossing an open room: no far corner at -45°, only the near corner, which
    # reaches the edge of the usable view (±130°) just before the centre.
    h = 0.5
    walls = [(-3.0, h, 3.0, h), (-3.0, -h, -h, -h), (-h, -h, -h, -3.0), (-h, -3.0, 3.0, -3.0)]
    eye = Eye(walls, 0.01, seed=7)
    ticks = [(float(x), patterns.match(eye.see(float(x), 0.0, 0.0), 1.0)) for x in
             np.arange(-1.5, 0.2, 0.01)]  # fmt: skip
    first = next(x for x, s in ticks if s.at_centre)
    assert -0.15 <= first <= 0.02, first
    assert next(s for _, s in ticks if s.at_centre).crossing == "right_straight"
    plain = CrossingPatterns.load(
        MACHINES_DIR / "crossings.yaml",
        [parse_override("crossings.patterns.right_straight.centre_or=[]")],
    )
    views = [percept_at(walls, x, 0.0, 0.0, noise_sigma_m=0.01) for x in (-0.1, -0.05, 0.0)]
    assert [patterns.match(v, 1.0).crossing for v in views] == ["right_straight"] * 3
    assert not any(plain.match(v, 1.0).at_centre for v in views)  # the far-corner rule alone


def test_the_rule_table_gives_what_each_rule_gives_by_itself(patterns: CrossingPatterns) -> None:
    """``holds`` reads every rule from one compiled evaluation per percept and width; each
    must equal the rule evaluated alone (``holds_one``), in every crossing and at several widths,
    with a hand-made NaN and negative range too."""
    rules = [
        r
        for p in patterns.spec.patterns
        for section in (p.match, p.centre, p.centre_or, *p.turn_complete.values())
        for r in section
    ]
    seen_true = seen_false = 0
    for name, open_sides in LAYOUTS.items():
        walls = crossing_walls(open_sides)
        for x in (-1.5, -0.6, -0.2, 0.0, 0.3):
            percept = percept_at(walls, x, noise_sigma_m=0.01)
            if name == "four_way" and x == 0.0:  # ranges nobody measured: NaN and negative
                ranges = percept.ranges.copy()
                ranges[500:510], ranges[300:305] = np.nan, -1.0
                percept = dataclasses.replace(percept, ranges=ranges)
            for width in (0.8, 1.0, 1.37, math.inf):
                for rule in rules:
                    expected = patterns.holds_one(rule, percept, width)
                    assert patterns.holds(rule, percept, width) == expected, (name, x, rule)
                    seen_true += expected
                    seen_false += not expected
    assert seen_true > 100 and seen_false > 100  # both outcomes were compared
