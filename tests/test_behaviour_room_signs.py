"""Arrow signs in rooms (pico_fsm/behaviour/signs.py): which sign seen from a room sends PICO
where, by exact geometry through the real perception pipeline."""

from __future__ import annotations

import dataclasses
import math

from test_behaviour_scene import Segment, percept_at

from pico_fsm.behaviour.model import Memory, Pico
from pico_fsm.behaviour.signs import (
    aim_at_sign,
    at_sign_goal,
    facing_sign_way,
    looked_from,
    looked_round,
    mark_blind,
    mark_looked_round,
    room_sign,
    room_sign_goal,
    to_sign_goal,
)
from pico_fsm.messages import ConfirmedSign, Signs

# A 3 x 3 m room (x 0..3, y 0..3) with a mouth in its east wall at y 0..1 into a corridor 1 m
# wide that runs east to x = 6.
ROOM: list[Segment] = [
    (0.0, 0.0, 0.0, 3.0),
    (0.0, 3.0, 3.0, 3.0),
    (0.0, 0.0, 3.0, 0.0),
    (3.0, 1.0, 3.0, 3.0),
    (3.0, 0.0, 6.0, 0.0),  # the corridor's south wall (the sign's)
    (3.0, 1.0, 6.0, 1.0),
    (6.0, 0.0, 6.0, 1.0),
]
# On the corridor's south wall, its face looking north, pointing east (out along it).
MOUTH_SIGN = ConfirmedSign("left", 4.0, 0.0, first_t=0.0, last_t=0.1, seen=5, direction=0.0)


def pico_seeing(
    sign: ConfirmedSign, walls: list[Segment] = ROOM, x: float = 1.5, y: float = 1.5
) -> Pico:
    percept = percept_at(walls, x, y, -0.3)
    signs = Signs(stamp=percept.t, confirmed=(dataclasses.replace(sign, last_t=percept.t),))
    return Pico(percept=dataclasses.replace(percept, signs=signs), memory=Memory(1.0))


def test_a_sign_beside_a_mouth_sends_pico_to_its_lane_before_the_mouth() -> None:
    pico = pico_seeing(MOUTH_SIGN)
    found = room_sign_goal(pico)
    assert found is not None
    gx, gy = found.goal_xy
    assert math.isclose(gy, 0.5, abs_tol=1e-9)  # half a width out from the sign's face
    # Before the sign, not past it; the nearest point half a width back cuts the mouth's
    # corner (3, 1), so a point farther back is taken.
    assert 2.4 <= gx <= 3.1
    assert math.isclose(found.way_rad, 0.0, abs_tol=1e-9)
    assert room_sign(pico)
    assert not room_sign(pico, follow_signs=False)


def test_a_sign_on_a_rooms_own_wall_is_no_mouths_sign() -> None:
    # On the room's north wall, facing south, pointing east: nothing across it but the room.
    far_wall = dataclasses.replace(MOUTH_SIGN, x=1.5, y=3.0)
    assert room_sign_goal(pico_seeing(far_wall, x=1.5, y=1.0)) is None


def test_a_sign_whose_lane_pico_cannot_see_free_is_not_taken() -> None:
    # A wall across the room between PICO and the mouth's lane.
    blocked = [*ROOM, (1.0, 1.2, 3.0, 1.2)]
    assert room_sign_goal(pico_seeing(MOUTH_SIGN, blocked)) is None


def test_a_sign_not_seen_lately_or_too_far_does_not_count() -> None:
    pico = pico_seeing(MOUTH_SIGN)
    assert room_sign_goal(pico, max_distance_m=2.0) is None
    stale = dataclasses.replace(MOUTH_SIGN, last_t=-5.0)
    percept = pico.percept
    assert percept is not None and percept.signs is not None
    pico.percept = dataclasses.replace(
        percept, signs=dataclasses.replace(percept.signs, confirmed=(stale,))
    )
    assert room_sign_goal(pico) is None


def test_aiming_at_a_sign_uses_it_up_and_steers_to_its_goal_then_its_way() -> None:
    pico = pico_seeing(MOUTH_SIGN)
    assert room_sign(pico)  # as the machine does: the condition finds, the action takes
    aim_at_sign(pico)
    assert pico.memory.sign_goal_xy is not None and pico.memory.sign_way_rad == 0.0
    assert pico.memory.signs_decided[-1]["obeyed"]
    assert not room_sign(pico)  # it decides once
    assert not at_sign_goal(pico)
    cmd = to_sign_goal(pico)
    assert cmd.linear_x > 0.0 and cmd.angular_z < 0.0  # the goal is ahead-right (down, east)
    pico.memory.sign_goal_xy = (1.5, 1.55)  # reached (within reach_m)
    assert at_sign_goal(pico)
    pico.memory.sign_goal_xy = (0.5, 1.5)  # behind: turn on the spot first
    cmd = to_sign_goal(pico)
    assert cmd.linear_x == 0.0 and cmd.angular_z != 0.0
    assert not facing_sign_way(pico)  # PICO faces -0.3 rad, the way is 0
    assert facing_sign_way(pico, tolerance_deg=20.0)


def test_aiming_takes_only_what_room_sign_found_on_the_same_tick() -> None:
    pico = pico_seeing(MOUTH_SIGN)
    assert room_sign(pico)
    assert pico.percept is not None  # a tick later: the finding is stale, nothing is aimed at
    pico.percept = dataclasses.replace(pico.percept, t=pico.percept.t + 0.025)
    aim_at_sign(pico)
    assert pico.memory.sign_goal_xy is None and not pico.memory.signs_decided


def at(pico: Pico, t: float) -> None:
    """The same view, at simulated time ``t``."""
    assert pico.percept is not None
    pico.percept = dataclasses.replace(pico.percept, t=t)


def test_a_look_round_interrupted_by_blind_goes_on_without_the_time_blind() -> None:
    """RoomLook's look lasts ``seconds`` of turning: Blind's stops (dropouts every second or
    so) neither restart it nor count towards it, and it keeps the state it began from."""
    pico = pico_seeing(MOUTH_SIGN)
    at(pico, 10.0)
    pico.previous_state, pico.state_entered_t = "DriveSafe_EnterCrossing", pico.t
    mark_looked_round(pico)
    for _ in range(12):  # 0.8 s of turning, then 0.5 s blind, twelve times over
        at(pico, pico.t + 0.8)
        assert not looked_round(pico, seconds=10.5)
        mark_blind(pico)
        at(pico, pico.t + 0.5)
        pico.previous_state, pico.state_entered_t = "Blind", pico.t
        mark_looked_round(pico)
    assert pico.t - pico.state_entered_t < 10.5
    assert looked_round(pico, seconds=9.5) and not looked_round(pico, seconds=9.7)
    assert looked_from(pico, "DriveSafe_EnterCrossing") and not looked_from(pico, "Blind")
    assert pico.memory.looked_round_t == 10.0  # where the look began: resume_crossing's


def test_a_new_look_round_starts_afresh() -> None:
    pico = pico_seeing(MOUTH_SIGN)
    at(pico, 10.0)
    pico.previous_state, pico.state_entered_t = "DriveSafe_Room", 10.0
    mark_looked_round(pico)
    at(pico, pico.t + 11.0)
    assert looked_round(pico, seconds=10.5)
    pico.previous_state, pico.state_entered_t = "DriveSafe_Room", pico.t
    mark_looked_round(pico)
    assert not looked_round(pico, seconds=10.5) and looked_from(pico, "DriveSafe_Room")
