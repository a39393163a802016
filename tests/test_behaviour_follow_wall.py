"""Room driving: follow the wall on the strategy's side (``follow_wall``), and the conditions
that bring Drive Safe into a room and out of it."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pico_fsm.behaviour.actions import (
    forget_crossing_depth,
    forget_room_track,
    mark_entry,
    track_room,
    track_turn,
)
from pico_fsm.behaviour.conditions import (
    circling,
    crossing_unresolved,
    past_corridor_end,
    sees_open_space,
    situation_is,
)
from pico_fsm.behaviour.controllers import clear_bearing, follow_wall, lane_blocked, open_bearing
from pico_fsm.behaviour.model import Pico
from pico_fsm.messages import Extrema, Percept, Pose, Situation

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
    held = follow_wall(wall_view(right_m=0.4))
    assert abs(held.angular_z) < 0.05 and held.linear_x > 0.15  # at the distance: straight on


def test_follow_wall_on_the_left_mirrors_the_right() -> None:
    ranges = wall_view(right_m=0.8).percept.ranges[::-1].copy()  # type: ignore[union-attr]
    pico = Pico(percept=Percept(0.0, Extrema((), ()), ranges, ANGLES, Pose(0.0, 0.0, 0.0)))
    assert follow_wall(pico, side="left").angular_z > 0.0


def test_a_wall_ahead_turns_pico_on_the_spot_away_from_the_followed_side() -> None:
    twist = follow_wall(wall_view(right_m=0.4, ahead_m=0.5))
    assert twist.linear_x == 0.0 and twist.angular_z > 0.0


def test_no_wall_near_drives_straight_on_to_find_one() -> None:
    twist = follow_wall(wall_view())
    assert twist.linear_x > 0.0 and twist.angular_z == 0.0


def test_a_crossing_is_unresolved_once_pico_drove_past_where_its_centre_would_be() -> None:
    pico = wall_view()
    pico.memory.entry_xy, pico.memory.entry_t = (0.0, 0.0), 0.0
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


def at(pico: Pico, x: float, y: float, t: float = 0.0) -> Pico:
    assert pico.percept is not None
    pico.percept = Percept(t, Extrema((), ()), pico.percept.ranges, ANGLES, Pose(x, y, 0.0))
    return pico


def test_a_lap_round_a_free_standing_wall_is_circling_and_a_straight_run_is_not() -> None:
    pico = wall_view(right_m=0.4)
    for k in range(40):  # 10 m straight on: never back where it was
        track_room(at(pico, 0.25 * k, 0.0))
    assert not circling(pico)
    forget_room_track(pico)
    for k in range(30):  # round a 1 m pillar at 0.9 m: back at the start after 5.7 m
        a = 2 * math.pi * k / 23
        track_room(at(pico, 0.9 * math.cos(a), 0.9 * math.sin(a)))
    assert circling(pico)
    forget_room_track(pico)
    assert not circling(pico)


def test_out_along_a_wall_and_back_beside_it_is_not_a_lap() -> None:
    # Safety left PICO facing the wrong way along a wall: it follows it 1.5 m, turns round and
    # comes back beside its own track — back near where it was, but turned half a lap, not one
    pico = wall_view(right_m=0.4)
    out = [(0.0, 0.25 * k) for k in range(7)]
    turn = [(0.125 - 0.125 * math.cos(a), 1.5 + 0.2 * math.sin(a)) for a in (0.8, 1.6, 2.4)]
    back = [(0.25, 1.5 - 0.25 * k) for k in range(1, 7)]  # to beside the start
    for x, y in out + turn + back:
        track_room(at(pico, x, y))
        assert not circling(pico), (x, y)
    assert track_turn(pico.memory.room_track) == pytest.approx(-math.pi, abs=0.6)


def test_the_crossing_depth_seen_at_the_corridor_end_scales_the_patterns() -> None:
    pico = wall_view(ahead_m=0.75)  # a T's branch of 0.75 m seen from a 1.4 m stem's end
    pico.memory.corridor_width_m = 1.4
    mark_entry(pico)
    assert pico.memory.crossing_depth_m == pytest.approx(0.75, abs=0.01)
    assert pico.memory.pattern_width_m == pico.memory.crossing_depth_m
    forget_crossing_depth(pico)
    assert pico.memory.pattern_width_m == 1.4
    mark_entry(wall_view())  # nothing near ahead (a crossing open ahead): the corridor's width
    open_ahead = wall_view(far=30.0)
    open_ahead.memory.corridor_width_m = 1.0
    mark_entry(open_ahead)
    assert open_ahead.memory.crossing_depth_m is None


def test_room_is_its_own_situation_and_past_the_corridor_end_is_measured() -> None:
    pico = wall_view()
    pico.memory.entry_xy, pico.memory.entry_t = (0.0, 0.0), 0.0
    pico.memory.corridor_width_m = 1.0
    assert not past_corridor_end(at(pico, 0.2, 0.0))
    assert past_corridor_end(at(pico, 0.35, 0.0))
    pico.situation = Situation(crossing="room")
    assert situation_is(pico, "room") and not situation_is(pico, "t_crossing")


def test_room_makes_for_the_outside_seen_through_a_gap_before_following_on() -> None:
    pico = wall_view(right_m=0.4)
    assert pico.percept is not None
    ranges = pico.percept.ranges.copy()
    gap = (np.degrees(ANGLES) > 30.0) & (np.degrees(ANGLES) < 50.0)  # nothing there: out
    ranges[gap] = 30.0
    pico.percept = Percept(0.0, Extrema((), ()), ranges, ANGLES, Pose(0.0, 0.0, 0.0))
    assert open_bearing(pico, 20.0, 8.0) == pytest.approx(math.radians(40.0), abs=0.01)
    assert follow_wall(pico).angular_z > 0.3  # left, towards it, not along the right wall
    ranges[gap & (np.degrees(ANGLES) > 35.0)] = 3.0  # only 5°: a slit, not a way out
    assert open_bearing(pico, 20.0, 8.0) is None


def test_room_bends_round_a_corner_that_cuts_the_lane_to_the_outside() -> None:
    # The outside seen at 50-70° left past a wall end 0.4 m away at 75°: the straight line to
    # the gap's middle (60°) passes 0.10 m from the corner (Safety, then lost in the room).
    # PICO aims right of it, at the nearest bearing whose lane (0.25 m either side) is free.
    pico = wall_view(right_m=0.4)
    assert pico.percept is not None
    ranges = pico.percept.ranges.copy()
    deg = np.degrees(ANGLES)
    ranges[(deg > 50.0) & (deg < 70.0)] = 30.0
    ranges[np.abs(deg - 75.0) < 1.0] = 0.4  # the wall end
    percept = Percept(0.0, Extrema((), ()), ranges, ANGLES, Pose(0.0, 0.0, 0.0))
    assert lane_blocked(percept, math.radians(60.0), 0.25, 1.5) == 1.0  # on its left
    aim = clear_bearing(percept, math.radians(60.0), 0.25, 1.5, 60.0)
    assert aim == pytest.approx(math.radians(35.0))
    assert clear_bearing(percept, math.radians(60.0), 0.25, 1.5, 10.0) is None
    ranges[np.abs(deg - 75.0) < 1.0] = 3.0  # corner passed: the gap's middle itself
    percept = Percept(0.0, Extrema((), ()), ranges, ANGLES, Pose(0.0, 0.0, 0.0))
    assert clear_bearing(percept, math.radians(60.0), 0.25, 1.5, 60.0) == math.radians(60.0)


def test_rounding_the_end_of_the_wall_is_held_while_pico_turns_round_it() -> None:
    # The followed wall's end 0.45 m away at -95° (not yet behind corner_behind_deg, 100°) and
    # a wall ahead at 0.5 m: an inner corner, PICO turns left on the spot. Rounding that end
    # already (it was at -105° a tick ago, turning right brought it forward): on round it.
    ranges = np.full(ANGLES.shape, 3.0)
    deg = np.degrees(ANGLES)
    ranges[np.abs(deg + 95.0) < 2.0] = 0.45
    ranges[np.abs(deg) < 20.0] = 0.5
    pico = Pico(percept=Percept(0.0, Extrema((), ()), ranges, ANGLES, Pose(0.0, 0.0, 0.0)))
    assert follow_wall(pico).angular_z > 0.0 and not pico.memory.rounding
    pico.memory.rounding = True
    twist = follow_wall(pico)
    assert twist.linear_x > 0.0 and twist.angular_z < 0.0 and pico.memory.rounding
    forget_room_track(pico)
    assert not pico.memory.rounding
