"""Room driving: follow the wall on the strategy's side (``follow_wall``), and the conditions
that bring Drive Safe into a room and out of it."""

from __future__ import annotations

import math

import numpy as np

from pico_fsm.behaviour.conditions import crossing_unresolved, sees_open_space
from pico_fsm.behaviour.controllers import follow_wall
from pico_fsm.behaviour.model import Pico
from pico_fsm.messages import Extrema, Percept, Pose

ANGLES = np.radians(-135.0 + 0.25 * np.arange(1081))


def wall_view(right_m: float | None = None, ahead_m: float | None = None, far: float = 3.0) -> Pico:
    """A straight wall along PICO's right at ``right_m`` and/or square ahead at ``ahead_m``."""
    ranges = np.full(ANGLES.shape, far)
    with np.errstate(divide="ignore"):
        if right_m is not None:
            side = np.where(ANGLES < -0.05, right_m / np.abs(np.sin(ANGLES)), np.inf)
            ranges = np.minimum(ranges, side)
        if ahead_m is not None:
            front = np.where(np.abs(ANGLES) < math.pi / 2 - 0.05, ahead_m / np.cos(ANGLES), np.inf)
            ranges = np.minimum(ranges, front)
    percept = Percept(0.0, Extrema((), ()), ranges, ANGLES, Pose(0.0, 0.0, 0.0))
    return Pico(percept=percept)


def test_follow_wall_turns_towards_a_wall_that_is_too_far_and_away_from_one_too_near() -> None:
    assert follow_wall(wall_view(right_m=0.8)).angular_z < 0.0  # right: towards it
    assert follow_wall(wall_view(right_m=0.25)).angular_z > 0.0  # left: away from it
    held = follow_wall(wall_view(right_m=0.45))
    assert abs(held.angular_z) < 0.05 and held.linear_x > 0.15  # at the distance: straight on


def test_follow_wall_on_the_left_mirrors_the_right() -> None:
    ranges = wall_view(right_m=0.8).percept.ranges[::-1].copy()  # type: ignore[union-attr]
    pico = Pico(percept=Percept(0.0, Extrema((), ()), ranges, ANGLES, Pose(0.0, 0.0, 0.0)))
    assert follow_wall(pico, side="left").angular_z > 0.0


def test_a_wall_ahead_turns_pico_on_the_spot_away_from_the_followed_side() -> None:
    twist = follow_wall(wall_view(right_m=0.45, ahead_m=0.5))
    assert twist.linear_x == 0.0 and twist.angular_z > 0.0


def test_no_wall_near_drives_straight_on_to_find_one() -> None:
    twist = follow_wall(wall_view())
    assert twist.linear_x > 0.0 and twist.angular_z == 0.0


def test_a_crossing_is_unresolved_once_pico_drove_past_where_its_centre_would_be() -> None:
    pico = wall_view()
    pico.memory.extra.update(entry_xy=(0.0, 0.0), entry_t=0.0)
    pico.memory.corridor_width_m = 1.0
    assert not crossing_unresolved(pico)
    moved = Percept(2.0, Extrema((), ()), pico.percept.ranges, ANGLES, Pose(1.4, 0.0, 0.0))  # type: ignore[union-attr]
    pico.percept = moved
    assert crossing_unresolved(pico)  # 1.4 m > 1.3 widths
    pico.memory.corridor_width_m = 1.6  # a wide corridor: its centre lies farther on
    assert not crossing_unresolved(pico)


def test_a_room_is_not_open_space_but_the_outside_is() -> None:
    assert not sees_open_space(wall_view(far=4.0))  # a 4 m room's far wall
    assert sees_open_space(wall_view(far=30.0))
