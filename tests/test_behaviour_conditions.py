"""Named conditions of Drive Safe and Decision Making, on synthetic percepts."""

from __future__ import annotations

import math

import numpy as np
import pytest
from test_behaviour_scene import corridor_walls, crossing_walls, percept_at

from pico_fsm.behaviour import conditions as c
from pico_fsm.behaviour.crossings import CrossingPatterns
from pico_fsm.behaviour.library import library
from pico_fsm.behaviour.model import Pico
from pico_fsm.fsm.builtins import library as core
from pico_fsm.messages import Extrema, Extremum, Percept, Pose, Situation
from pico_fsm.paths import MACHINES_DIR

CONTRACT = {
    "between_walls", "entering_crossing", "wall_too_close", "clear_of_walls",
    "at_crossing_centre", "dead_end", "open_space", "turn_complete", "going_ahead", "choice_is",
    "time_in_state_over", "stuck", "time_limit",
}  # fmt: skip


def percept_of(*minima: tuple[float, float], t: float = 0.0, pose: Pose | None = None) -> Percept:
    ext = tuple(Extremum(0, math.radians(a), d) for a, d in minima)
    angles = np.linspace(-2.35, 2.35, 1081)
    return Percept(t, Extrema(ext, ()), np.full(1081, 5.0), angles, pose or Pose(0.0, 0.0, 0.0))


def test_every_contract_condition_is_registered_with_a_docstring() -> None:
    registered = {**core.entries["condition"], **library.entries["condition"]}
    assert set(registered) >= CONTRACT
    for name in CONTRACT:
        assert registered[name].doc, name


def test_between_walls_in_a_corridor_and_entering_at_a_t_crossing() -> None:
    pico = Pico(percept=percept_at(corridor_walls(1.0), 0.0, 0.1, math.radians(5.0)))
    assert c.between_walls(pico) and not c.entering_crossing(pico)
    # Inside the T's cell the side minima are the corners behind PICO: not 180° apart.
    pico.percept = percept_at(crossing_walls({"left", "right"}, 1.0), -0.3)
    assert not c.between_walls(pico) and c.entering_crossing(pico)


def test_between_walls_tolerance_and_distance() -> None:
    pico = Pico(percept=percept_of((100.0, 0.5), (-90.0, 0.5)))  # 190° apart
    feet = {"foot_span_deg": 0.0}  # bare minima, no ranges around them
    assert not c.between_walls(pico, angle_tolerance_deg=5.0, **feet)
    assert c.between_walls(pico, angle_tolerance_deg=12.0, **feet)
    assert not c.between_walls(pico, angle_tolerance_deg=12.0, max_distance_m=0.4, **feet)
    assert not c.between_walls(pico, angle_tolerance_deg=12.0)  # no wall around these minima
    assert not c.entering_crossing(Pico())  # no percept yet: nothing to decide


def test_wall_too_close_and_clear_of_walls_have_hysteresis() -> None:
    pico = Pico(percept=percept_of((30.0, 0.27), (-90.0, 0.6)))
    assert not c.wall_too_close(pico, safety_distance_m=0.25)
    assert not c.clear_of_walls(pico, release_distance_m=0.3)  # between the two: stay
    pico.percept = percept_of((30.0, 0.2))
    assert c.wall_too_close(pico, safety_distance_m=0.25)
    pico.percept = percept_of((30.0, 0.35), (-90.0, 0.6))
    assert c.clear_of_walls(pico, release_distance_m=0.3)


def test_centre_dead_end_and_open_space_read_the_situation() -> None:
    pico = Pico(situation=Situation("t_crossing", frozenset({"left", "right"}), True, (3, 1, 0, 1)))
    assert c.at_crossing_centre(pico) and not c.dead_end(pico) and not c.open_space(pico)
    pico.situation = Situation("dead_end", frozenset({"back"}), False)
    assert not c.dead_end(pico)
    pico.situation = Situation("dead_end", frozenset({"back"}), True)
    assert c.dead_end(pico) and c.at_crossing_centre(pico)
    pico.situation = Situation("open_space", frozenset({"ahead"}), False)
    assert c.open_space(pico) and not c.at_crossing_centre(pico)
    assert not c.at_crossing_centre(Pico())


def test_choice_conditions() -> None:
    pico = Pico()
    pico.memory.turn_choice = "ahead"
    assert c.going_ahead(pico) and c.choice_is(pico, direction="ahead")
    pico.memory.turn_choice = "left"
    assert not c.going_ahead(pico) and c.choice_is(pico, direction="left")


def test_time_conditions_use_simulated_time() -> None:
    pico = Pico(percept=percept_of(t=12.0))
    pico.state_entered_t = 10.5
    assert core.entries["condition"]["time_in_state_over"].fn(
        pico, seconds=1.0
    ) and not core.entries["condition"]["time_in_state_over"].fn(pico, seconds=2.0)
    assert c.time_limit(pico, max_time_s=12.0) and not c.time_limit(pico, max_time_s=30.0)


def test_stuck_after_a_window_without_progress() -> None:
    pico = Pico()
    for k in range(300):  # 7.5 s standing still
        pico.percept = percept_of(t=k / 40.0, pose=Pose(1.0, 2.0, 0.3))
        if c.stuck(pico, window_s=5.0, min_progress_m=0.05):
            break
    assert 5.0 < pico.t < 5.1
    # Driving (or turning on the spot) is progress.
    pico = Pico()
    for k in range(300):
        pico.percept = percept_of(t=k / 40.0, pose=Pose(0.01 * k, 0.0, 0.0))
        assert not c.stuck(pico, window_s=5.0)
    pico = Pico()
    for k in range(300):
        pico.percept = percept_of(t=k / 40.0, pose=Pose(0.0, 0.0, 0.02 * k))
        assert not c.stuck(pico, window_s=5.0)


@pytest.fixture(scope="module")
def patterns() -> CrossingPatterns:
    return CrossingPatterns.load(MACHINES_DIR / "crossings.yaml")


def turning_pico(
    patterns: CrossingPatterns, walls, choice: str, crossing: str, yaw_deg: float
) -> Pico:
    pico = Pico(
        percept=percept_at(walls, 0.0, 0.0, math.radians(yaw_deg), noise_sigma_m=0.01),
        crossings=patterns,
    )
    pico.memory.turn_choice, pico.memory.crossing = choice, crossing
    pico.memory.turn_start_yaw, pico.memory.corridor_width_m = 0.0, 1.0
    return pico


def test_turn_complete_after_a_left_turn_at_a_t(patterns: CrossingPatterns) -> None:
    walls = crossing_walls({"left", "right"}, 1.0)
    assert not c.turn_complete(turning_pico(patterns, walls, "left", "t_crossing", 40.0))
    assert c.turn_complete(turning_pico(patterns, walls, "left", "t_crossing", 88.0))
    assert c.turn_complete(turning_pico(patterns, walls, "right", "t_crossing", -90.0))


def test_turn_complete_after_turning_back_in_a_dead_end(patterns: CrossingPatterns) -> None:
    walls = crossing_walls(set(), 1.0)
    assert not c.turn_complete(turning_pico(patterns, walls, "back", "dead_end", 0.0))
    assert not c.turn_complete(turning_pico(patterns, walls, "back", "dead_end", 120.0))
    assert c.turn_complete(turning_pico(patterns, walls, "back", "dead_end", 178.0))


def test_turn_complete_needs_most_of_the_turn_where_views_repeat(
    patterns: CrossingPatterns,
) -> None:
    # A 4-way looks the same before and after a quarter turn: odometry must agree.
    walls = crossing_walls({"left", "right", "ahead"}, 1.0)
    pico = turning_pico(patterns, walls, "left", "four_way", 0.0)
    assert patterns.turn_complete(pico.percept, "four_way", "left", 1.0)  # the regions alone
    assert not c.turn_complete(pico)
    assert c.turn_complete(turning_pico(patterns, walls, "left", "four_way", 90.0))


def test_turn_complete_safety_bound_on_the_turned_angle(patterns: CrossingPatterns) -> None:
    # The minima say no (walls unlike any crossing), odometry says 125° of a 90° turn: stop.
    pico = Pico(percept=percept_of(pose=Pose(0.0, 0.0, math.radians(125.0))), crossings=patterns)
    pico.memory.turn_choice, pico.memory.crossing, pico.memory.turn_start_yaw = (
        "left",
        "t_crossing",
        0.0,
    )
    assert c.turn_complete(pico, max_overshoot_deg=30.0)
    assert not c.turn_complete(pico, max_overshoot_deg=40.0, unreferenced_overshoot_deg=40.0)
    # A right turn's angle counts clockwise; a start wobble the wrong way is not a full turn.
    pico.percept = percept_of(pose=Pose(0.0, 0.0, math.radians(2.0)))
    pico.memory.turn_choice = "right"
    assert not c.turn_complete(pico)


def test_turn_complete_without_rules_ends_at_the_odometry_target() -> None:
    pico = Pico(percept=percept_of(pose=Pose(0.0, 0.0, math.radians(-89.0))))
    pico.memory.turn_choice, pico.memory.turn_start_yaw = "right", 0.0
    assert not c.turn_complete(pico)
    pico.percept = percept_of(pose=Pose(0.0, 0.0, math.radians(-90.5)))
    assert c.turn_complete(pico)
    pico.memory.turn_choice = "ahead"
    assert c.turn_complete(pico)  # nothing to turn


def test_clear_of_walls_releases_in_the_middle_of_a_narrow_corridor() -> None:
    # 0.8 m cells with 0.12 m walls: 0.34 m to either wall in the middle, below the 0.35 m
    # release distance; the release adapts to the remembered width (95 % of 0.34 = 0.323 m).
    pico = Pico(percept=percept_of((90.0, 0.34), (-90.0, 0.34)))
    assert not c.clear_of_walls(pico)  # no width remembered: 0.35 m
    pico.memory.corridor_width_m = 0.68
    assert c.clear_of_walls(pico)
    pico.percept = percept_of((90.0, 0.31), (-90.0, 0.37))
    assert not c.clear_of_walls(pico)  # still off-centre: nearer than 0.323 m
    pico.memory.corridor_width_m = 0.5  # never below min_release_m (above the safety distance)
    pico.percept = percept_of((90.0, 0.305), (-90.0, 0.4))
    assert not c.clear_of_walls(pico)


def test_away_from_crossing_after_three_quarters_of_a_width() -> None:
    pico = Pico(percept=percept_of(pose=Pose(0.0, 0.0, 0.0)))
    assert not c.away_from_crossing(pico)  # no crossing centre marked yet
    pico.memory.crossing_xy = (0.0, 0.0)
    pico.memory.corridor_width_m = 1.0
    pico.percept = percept_of(pose=Pose(0.7, 0.0, 0.0))
    assert not c.away_from_crossing(pico)
    pico.percept = percept_of(pose=Pose(0.0, 0.76, 0.0))
    assert c.away_from_crossing(pico)
