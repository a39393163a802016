"""A dead end seen from the crossing (pico_fsm.behaviour.arms.closed_arm, Mapper.dead_seen).

Scenes are wall segments cast exactly (tests/test_perception_scenes.py): PICO at a crossing
centre at the origin facing +x, having come along a stem from -x. The right arm runs to -y.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from pico_fsm.behaviour import actions as a
from pico_fsm.behaviour.arms import SIDE_BEARINGS, axis_offset_rad, closed_arm
from pico_fsm.behaviour.mapper import Mapper
from pico_fsm.behaviour.model import Pico
from pico_fsm.messages import Extrema, Percept, Pose, Situation
from tests.test_perception_scenes import HOKUYO, exact_ranges

RIGHT = SIDE_BEARINGS["right"]


def _t_crossing(
    arm_len_m: float = 1.0, half_m: float = 0.45, side_gap: tuple[float, float] | None = None
) -> list[tuple[float, float, float, float]]:
    """A stem along +x into a crossing of half-width ``half_m``; a long arm ahead, a right arm
    of ``arm_len_m`` beyond the crossing ending in a wall; ``side_gap`` (from, to) along the
    right arm's west wall opens a corridor going on west."""
    w, end = half_m, -(half_m + arm_len_m)
    west = [(-w, -w, -w, end)]
    if side_gap is not None:
        g0, g1 = -(w + side_gap[0]), -(w + side_gap[1])
        west = [(-w, -w, -w, g0), (-w, g1, -w, end), (-10.0, g0, -w, g0), (-10.0, g1, -w, g1)]
    return [
        (-10.0, w, -w, w),  # stem's north wall
        (-10.0, -w, -w, -w),  # stem's south wall, ends at the right arm's corner post
        (-w, w, -w, 10.0),  # (the crossing's north side: nothing, the ahead arm runs on)
        (w, w, 10.0, w),  # the ahead arm's north wall
        (w, -w, 10.0, -w),  # the ahead arm's south wall, from the right arm's east post
        (w, -w, w, end),  # the right arm's east wall
        (-w, end, w, end),  # the right arm's far wall
        *west,
    ]


def _scan(segments: list[tuple[float, float, float, float]], yaw: float = 0.0) -> np.ndarray:
    g = HOKUYO
    return exact_ranges(segments, 0.0, 0.0, yaw, g["beams"], g["angle_min"], g["angle_increment"])


def _angles() -> np.ndarray:
    g = HOKUYO
    return g["angle_min"] + g["angle_increment"] * np.arange(g["beams"])


def test_a_short_arm_with_unbroken_walls_is_seen_closed() -> None:
    ranges = _scan(_t_crossing())
    assert closed_arm(_angles(), ranges, None, RIGHT)


def test_the_open_arm_ahead_is_not_closed() -> None:
    ranges = _scan(_t_crossing())
    assert not closed_arm(_angles(), ranges, None, SIDE_BEARINGS["ahead"])


@pytest.mark.parametrize(
    ("half", "arm", "gap"),
    [
        (0.45, 1.6, (0.5, 1.0)),
        (0.45, 1.6, (0.2, 0.9)),
        (0.35, 2.0, (1.1, 1.8)),
        (0.8, 1.5, (0.1, 0.8)),
    ],
)
def test_a_side_gap_a_corridor_leaves_by_keeps_the_arm_open(
    half: float, arm: float, gap: tuple[float, float]
) -> None:
    assert closed_arm(_angles(), _scan(_t_crossing(arm_len_m=arm, half_m=half)), None, RIGHT)
    ranges = _scan(_t_crossing(arm_len_m=arm, half_m=half, side_gap=gap))
    assert not closed_arm(_angles(), ranges, None, RIGHT)


def test_an_arm_whose_far_wall_is_beyond_the_depth_limit_is_open() -> None:
    ranges = _scan(_t_crossing(arm_len_m=3.0, half_m=0.8))
    assert closed_arm(_angles(), ranges, None, RIGHT, max_depth_m=6.0)
    assert not closed_arm(_angles(), ranges, None, RIGHT, max_depth_m=2.5)


def test_a_long_narrow_arm_is_open_a_gap_far_down_it_would_not_show() -> None:
    # 0.7 m wide, its far wall 3.35 m away: a 0.7 m gap at 2.6 m would end its beams within
    # 0.1 m of the wall's line
    ranges = _scan(_t_crossing(arm_len_m=3.0, half_m=0.35))
    assert not closed_arm(_angles(), ranges, None, RIGHT)
    assert closed_arm(_angles(), _scan(_t_crossing(arm_len_m=1.5, half_m=0.35)), None, RIGHT)


def test_a_dropout_in_the_arm_leaves_it_unknown() -> None:
    ranges = _scan(_t_crossing())
    rel = np.abs(_angles() - RIGHT)
    valid = np.ones(ranges.shape, dtype=bool)
    valid[np.argmin(np.abs(rel - math.radians(20.0)))] = False
    assert not closed_arm(_angles(), ranges, valid, RIGHT)


def test_turned_off_its_axis_the_arm_is_looked_at_along_the_maze_axis() -> None:
    yaw = math.radians(6.0)  # PICO stopped 6 degrees left of the maze axis
    ranges = _scan(_t_crossing(), yaw=yaw)
    offset = axis_offset_rad(yaw)
    assert offset == pytest.approx(-yaw)
    assert closed_arm(_angles(), ranges, None, RIGHT + offset)


def test_the_mapper_records_a_seen_dead_end_and_never_chooses_it() -> None:
    m = Mapper("right_first")
    m.reset(start_xy=(0.0, 0.0))
    m.arrive([3, 1, 1, 0], (0.0, 2.0))  # a T: right and ahead open
    assert m.dead_seen("right")
    assert m.nodes[-1] == [3, 4, 1, 0]
    assert m.choose() == "ahead"
    assert not m.dead_seen("left")  # a wall: nothing to record
    assert not m.dead_seen("right")  # already a dead end


def test_with_the_hokuyo_noise_the_verdicts_hold() -> None:
    rng = np.random.default_rng(3)
    closed = _scan(_t_crossing(arm_len_m=1.2))
    gapped = _scan(_t_crossing(arm_len_m=1.6, side_gap=(0.5, 1.2)))
    for _ in range(20):
        assert closed_arm(_angles(), closed + rng.normal(0.0, 0.01, closed.shape), None, RIGHT)
        noisy = gapped + rng.normal(0.0, 0.01, gapped.shape)
        assert not closed_arm(_angles(), noisy, None, RIGHT)


def test_a_wall_stub_near_the_axis_is_no_arm_to_tell_by() -> None:
    # the crossing centre 0.2 m beside a narrow arm's wall: not an arm PICO drives down
    segments = _t_crossing(arm_len_m=1.0, half_m=0.45)
    segments.append((-0.15, -0.95, -0.15, -1.45))
    assert not closed_arm(_angles(), _scan(segments), None, RIGHT)


def _percept(segments: list[tuple[float, float, float, float]]) -> Percept:
    angles = _angles()
    return Percept(0.0, Extrema((), ()), _scan(segments), angles, Pose(0.0, 0.0, 0.0))


def test_choose_direction_does_not_drive_the_dead_end_it_sees() -> None:
    situation = Situation(
        "right_straight", frozenset({"right", "ahead", "back"}), True, (3, 1, 1, 0)
    )
    mapper = Mapper("right_first")
    pico = Pico(situation=situation, mapper=mapper, percept=_percept(_t_crossing()))
    a.choose_direction(pico, dead_ends_seen=True)
    assert pico.memory.turn_choice == "ahead"  # right_first, but the right arm is seen closed
    mapper = Mapper("right_first")
    pico = Pico(situation=situation, mapper=mapper, percept=_percept(_t_crossing()))
    a.choose_direction(pico, dead_ends_seen=False)
    assert pico.memory.turn_choice == "right"


def test_the_last_way_on_is_driven_even_if_it_looks_closed() -> None:
    corner = Situation("right_corner", frozenset({"right", "back"}), True, (3, 1, 0, 0))
    walled = [*_t_crossing(), (0.45, -0.45, 0.45, 0.45)]  # the way ahead walled off
    pico = Pico(situation=corner, mapper=Mapper("right_first"), percept=_percept(walled))
    a.choose_direction(pico, dead_ends_seen=True)
    assert pico.memory.turn_choice == "right"
    pico = Pico(situation=corner, mapper=Mapper("right_first"), percept=_percept(walled))
    a.choose_direction(pico, dead_ends_seen=True, dead_end_keep_last=False)
    assert pico.memory.turn_choice == "back"


def test_deepest_first_takes_the_opening_that_reads_free_farthest() -> None:
    situation = Situation(
        "right_straight", frozenset({"right", "ahead", "back"}), True, (3, 1, 1, 0)
    )
    for deepest, expected in ((True, "ahead"), (False, "right")):
        pico = Pico(
            situation=situation, mapper=Mapper("right_first"), percept=_percept(_t_crossing())
        )
        a.choose_direction(pico, dead_ends_seen=False, deepest_first=deepest)
        assert pico.memory.turn_choice == expected
