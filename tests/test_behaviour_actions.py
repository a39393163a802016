"""Named actions: what they write to memory and what they tell the Mapper."""

from __future__ import annotations

import math

import numpy as np
import pytest
from test_behaviour_scene import corridor_walls, crossing_walls, percept_at

from pico_fsm.behaviour import actions as a
from pico_fsm.behaviour.library import library
from pico_fsm.behaviour.mapper import Mapper
from pico_fsm.behaviour.model import Pico
from pico_fsm.messages import Extrema, Percept, Pose, Situation

T_CROSSING = Situation("t_crossing", frozenset({"left", "right", "back"}), True, (3, 1, 0, 1))
FOUR_WAY = Situation("four_way", frozenset({"left", "right", "ahead", "back"}), True, (3, 1, 1, 1))
DEAD_END = Situation("dead_end", frozenset({"back"}), True, (3, 0, 0, 0))


def test_every_contract_action_is_registered() -> None:
    names = {"remember_width", "record_crossing", "choose_direction", "start_turn", "turn_back",
             "mark_state_entry"}  # fmt: skip
    assert names <= set(library.entries["action"])


@pytest.mark.parametrize("width", [0.8, 1.2])
def test_remember_width_from_the_wall_pair(width: float) -> None:
    pico = Pico(percept=percept_at(corridor_walls(width), 0.0, 0.12, math.radians(6.0)))
    a.remember_width(pico)
    assert pico.memory.corridor_width_m == pytest.approx(width, abs=0.01)


def test_remember_width_at_the_mouth_of_a_crossing_uses_the_corners() -> None:
    # Inside the T's cell the pair is gone; the corners' lateral distances still give the width.
    pico = Pico(percept=percept_at(crossing_walls({"left", "right"}, 1.0), -0.35, 0.05))
    a.remember_width(pico)
    assert pico.memory.corridor_width_m == pytest.approx(1.0, abs=0.03)


def test_record_crossing_and_turn_bookkeeping() -> None:
    pico = Pico(situation=T_CROSSING, percept=percept_at(corridor_walls(1.0), 0.0, 0.0, 0.4))
    pico.percept = type(pico.percept)(3.5, pico.percept.extrema, pico.percept.ranges,
                                      pico.percept.angles, Pose(1.0, 2.0, 0.4))  # fmt: skip
    a.record_crossing(pico)
    a.start_turn(pico)
    a.mark_state_entry(pico)
    assert pico.memory.crossing == "t_crossing"
    assert pico.memory.turn_start_yaw == pytest.approx(0.4)
    assert pico.state_entered_t == 3.5


@pytest.mark.parametrize(
    ("strategy", "situation", "expected"),
    [
        ("right_first", T_CROSSING, "right"),
        ("left_first", T_CROSSING, "left"),
        ("straight_first", FOUR_WAY, "ahead"),
        ("straight_first", T_CROSSING, "right"),
    ],
)
def test_choose_direction_by_strategy_without_a_mapper(strategy, situation, expected) -> None:
    pico = Pico(situation=situation)
    a.choose_direction(pico, strategy=strategy)
    assert pico.memory.turn_choice == expected


def test_balanced_alternates_and_random_uses_the_run_generator() -> None:
    pico = Pico(situation=T_CROSSING)
    picks = []
    for _ in range(4):
        a.choose_direction(pico, strategy="balanced")
        picks.append(pico.memory.turn_choice)
    assert picks == ["right", "left", "right", "left"]

    def draws(seed: int) -> list[str]:
        p = Pico(situation=FOUR_WAY)
        p.memory.rng = np.random.default_rng(seed)
        out = []
        for _ in range(12):
            a.choose_direction(p, strategy="random")
            out.append(p.memory.turn_choice)
        return out

    assert draws(5) == draws(5)
    assert set(draws(5)) == {"left", "right", "ahead"}


def test_choose_direction_asks_the_mapper_and_reports_the_turn() -> None:
    mapper = Mapper("right_first")
    pico = Pico(situation=T_CROSSING, mapper=mapper, percept=percept_at(corridor_walls(1.0), 0.0))
    a.choose_direction(pico, strategy="left_first")
    assert pico.memory.turn_choice == "left"
    # The T [3, 1, 0, 1] was pushed and rewritten as if arriving back along the left branch:
    # where PICO came from is now on the right, the unexplored branch ahead, the wall left.
    assert mapper.nodes[-1] == [3, 2, 1, 0]
    assert len(mapper.nodes) == 2


def test_dead_end_turns_back_and_marks_the_mapper() -> None:
    mapper = Mapper("right_first")
    pico = Pico(situation=T_CROSSING, mapper=mapper, percept=percept_at(corridor_walls(1.0), 0.0))
    a.choose_direction(pico)
    assert pico.memory.turn_choice == "right"
    pico.situation = DEAD_END
    a.choose_direction(pico)  # a dead end asks nothing: it is turn_back
    assert pico.memory.turn_choice == "back"
    assert mapper.returning
    assert mapper.nodes[-1] == [4, 0, 1, 2]  # the right branch taken is now a dead end


def test_turn_back_without_a_mapper() -> None:
    pico = Pico(situation=DEAD_END)
    a.turn_back(pico)
    assert pico.memory.turn_choice == "back"


def test_choose_direction_gives_the_mapper_the_yaml_loop_tolerance() -> None:
    mapper = Mapper("right_first")
    pico = Pico(situation=T_CROSSING, mapper=mapper, percept=percept_at(corridor_walls(1.0), 0.0))
    a.choose_direction(pico, loop_tolerance_m=0.8)
    assert mapper.loop_tolerance_m == 0.8


def test_open_space_sides_sees_the_way_out_through_an_opening() -> None:
    angles = np.linspace(-2.35, 2.35, 1081)
    ranges = np.full(1081, 1.0)
    ranges[np.abs(angles - math.pi / 2) <= math.radians(30.0)] = 30.0  # nothing to the left
    percept = Percept(0.0, Extrema((), ()), ranges, angles, Pose(0.0, 0.0, 0.0))
    assert a.open_space_sides(Pico(percept=percept)) == ["left"]
    assert a.open_space_sides(Pico(percept=percept), beyond_m=40.0) == []


def test_choose_direction_prefers_the_opening_onto_open_space() -> None:
    angles = np.linspace(-2.35, 2.35, 1081)
    ranges = np.full(1081, 1.0)
    ranges[np.abs(angles - math.pi / 2) <= math.radians(30.0)] = 30.0
    percept = Percept(0.0, Extrema((), ()), ranges, angles, Pose(0.0, 0.0, 0.0))
    pico = Pico(situation=T_CROSSING, mapper=Mapper("right_first"), percept=percept)
    a.choose_direction(pico, strategy="right_first")
    assert pico.memory.turn_choice == "left"  # right_first, but the exit is on the left
    pico = Pico(situation=T_CROSSING, mapper=Mapper("right_first"), percept=percept)
    a.choose_direction(pico, strategy="right_first", prefer_open_space=False)
    assert pico.memory.turn_choice == "right"


# -- mark_entry: the crossing's depth -----------------------------------------------------------


def _corridor_end(ahead: list[tuple[float, float, float, float]]) -> Pico:
    """PICO at the end of a 0.7 m corridor along x (its walls end at x = 0), facing +x."""
    stem = [(-3.0, 0.35, 0.0, 0.35), (-3.0, -0.35, 0.0, -0.35)]
    pico = Pico(percept=percept_at([*stem, *ahead], -0.05, 0.0, 0.0))
    pico.memory.corridor_width_m = 0.7
    return pico


def test_mark_entry_takes_a_wide_t_crossings_far_wall_as_its_depth() -> None:
    # Side arms 1.4 m wide, twice the corridor: the far wall at 1.4 m runs on flat both ways.
    t_wide = [(1.4, -4.0, 1.4, 4.0), (0.0, 0.35, 0.0, 4.0), (0.0, -0.35, 0.0, -4.0)]
    pico = _corridor_end(t_wide)
    a.mark_entry(pico)
    assert pico.memory.crossing_depth_m == pytest.approx(1.45, abs=0.03)


def test_mark_entry_ignores_an_arm_ahead_that_ends_in_a_wall() -> None:
    # The corridor goes on 1.4 m past a side opening and ends: as far ahead as the wide T's wall,
    # but between its own side walls, so no crossing depth (the corridor's width scales).
    dead_arm = [(0.7, 0.35, 1.4, 0.35), (0.0, -0.35, 1.4, -0.35), (1.4, -0.35, 1.4, 0.35)]
    pico = _corridor_end(dead_arm)
    a.mark_entry(pico)
    assert pico.memory.crossing_depth_m is None


LEFT_STRAIGHT = Situation("left_straight", frozenset({"left", "ahead", "back"}), True, (3, 0, 1, 1))


@pytest.mark.parametrize(
    ("far_wall_m", "expected"), [(0.75, "left_corner"), (2.0, "left_straight")]
)
def test_check_ahead_takes_a_near_far_wall_for_a_corner(far_wall_m: float, expected: str) -> None:
    # A corner into an arm wider than the corridor: its far wall reads beyond one corridor width
    # (the patterns' "free ahead") though it is 0.75 m away — not an arm going on ahead.
    from pico_fsm.behaviour.crossings import CrossingPatterns
    from pico_fsm.paths import MACHINES_DIR

    far = far_wall_m
    walls = [(-3.0, 0.4, -0.5, 0.4), (-3.0, -0.4, far, -0.4), (far, -0.4, far, 3.0)]
    pico = Pico(situation=LEFT_STRAIGHT, percept=percept_at(walls, 0.0),
                crossings=CrossingPatterns.load(MACHINES_DIR / "crossings.yaml"))  # fmt: skip
    a.record_crossing(pico)
    a.check_ahead(pico)
    assert pico.situation.crossing == pico.memory.crossing == expected
    assert ("ahead" in pico.situation.openings) == (expected == "left_straight")
    assert pico.situation.at_centre
