"""The replay's way across a room: what the laser shows free, and where ToMouth steers."""

from __future__ import annotations

import math

import numpy as np

from pico_fsm.behaviour.model import Pico
from pico_fsm.behaviour.replay import ReplayPlan, RoomTarget
from pico_fsm.behaviour.shortcut import (
    at_mouth,
    crossing_overdue,
    drive_to_mouth,
    line_offsets,
    planned_room,
    start_shortcut,
    take_planned_room,
    visible,
)
from pico_fsm.messages import Extrema, Percept, Pose

ANGLES = np.linspace(-0.75 * math.pi, 0.75 * math.pi, 1081)
ORIGIN = Pose(0.0, 0.0, 0.0)


def wall_ahead_percept(x_m: float = 1.0, pose: Pose = ORIGIN) -> Percept:
    """Open 5 m all round, but a wall 0.6 m wide straight ahead at ``x_m``."""
    ranges = np.full(ANGLES.size, 5.0)
    y = np.tan(ANGLES) * x_m
    ahead = (np.abs(ANGLES) < 0.5 * math.pi) & (np.abs(y) <= 0.3)
    ranges[ahead] = x_m / np.cos(ANGLES[ahead])
    return Percept(0.0, Extrema((), ()), ranges, ANGLES, pose)


def test_a_point_behind_a_wall_or_behind_pico_is_not_visible() -> None:
    p = wall_ahead_percept()
    points = np.array([[2.0, 0.0], [0.0, 2.0], [2.0, 2.0], [-2.0, 0.0], [0.5, 0.0]])
    assert visible(p, points, clearance_m=0.35).tolist() == [False, True, True, False, True]
    # a line that passes the wall's end within the clearance is not free either
    assert visible(p, np.array([[2.0, 0.9]]), clearance_m=0.35).tolist() == [False]
    assert visible(p, np.array([[2.0, 0.9]]), clearance_m=0.1).tolist() == [True]


def test_offsets_on_a_mouths_line() -> None:
    along, across = line_offsets((1.0, 2.5), (1.0, 3.0), 0.5 * math.pi)  # mouth north at y=3
    assert math.isclose(along, -0.5) and math.isclose(across, 0.0, abs_tol=1e-12)
    along, across = line_offsets((0.8, 3.2), (1.0, 3.0), 0.5 * math.pi)
    assert math.isclose(along, 0.2) and math.isclose(across, 0.2)  # west of it is its left


def _plan_with(target: RoomTarget) -> ReplayPlan:
    plan = ReplayPlan([])
    plan._room_target = target
    return plan


def test_to_mouth_aims_past_the_wall_at_the_farthest_free_track_point() -> None:
    # The track goes round the wall 2 m ahead (left of it) to a mouth far north-east.
    track = ((0.0, 0.0), (1.0, 0.2), (2.5, 1.0), (4.0, 1.0), (4.0, 3.0))
    target = RoomTarget(track, None, 1)  # its corridor leaves north
    pico = Pico(percept=wall_ahead_percept(2.0), mapper=_plan_with(target))
    twist = drive_to_mouth(pico)
    # (4, 1) is hidden by the wall's end; (2.5, 1) is free, 22° left: it drives and turns left
    assert twist.linear_x > 0.0 and twist.angular_z > 0.0
    assert math.isclose(twist.angular_z, 2.0 * math.atan2(1.0, 2.5))  # gain x bearing
    assert not at_mouth(pico)


def test_to_mouth_turns_on_the_spot_when_the_way_is_behind() -> None:
    track = ((0.0, 0.0), (-1.0, 0.0), (-2.0, 0.0))
    target = RoomTarget(track, None, 2)  # west
    pico = Pico(percept=wall_ahead_percept(), mapper=_plan_with(target))
    twist = drive_to_mouth(pico)
    assert twist.linear_x == 0.0 and twist.angular_z != 0.0


def test_at_the_mouth_to_mouth_follows_its_centre_line_and_hands_over() -> None:
    track = ((0.0, 0.0), (2.0, 0.0), (3.0, 0.0))
    target = RoomTarget(track, None, 0, reached=2)  # east; PICO is 5 cm left of the line
    # (the track with the point in front of the mouth: 0, 1, front, mouth; 2 reached)
    pose = Pose(2.9, 0.05, 0.0)
    pico = Pico(percept=wall_ahead_percept(5.0, pose), mapper=_plan_with(target))
    twist = drive_to_mouth(pico)
    assert twist.linear_x > 0.0 and twist.angular_z < 0.0  # back towards the line, to the right
    assert at_mouth(pico)
    # 0.2 m off: more than line_turn_deg to turn (atan(2 x 0.2) = 22°): square up first
    pico.percept = wall_ahead_percept(5.0, Pose(2.9, 0.2, 0.0))
    twist = drive_to_mouth(pico)
    assert twist.linear_x == 0.0 and twist.angular_z < 0.0


def test_safety_on_the_way_does_not_restart_the_shortcuts_clock() -> None:
    # ToMouth -> Safety -> ToMouth re-enters the state; ShortcutFailed still gives up 60 s after
    # the shortcut began (a way into a wall met again and again: a replay stuck for ever).
    from types import SimpleNamespace

    pico = Pico()
    pico.percept = SimpleNamespace(t=10.0)  # type: ignore[assignment]
    start_shortcut(pico)
    pico.percept, pico.state_entered_t = SimpleNamespace(t=65.0), 60.0  # type: ignore[assignment]
    assert not crossing_overdue(pico, seconds=60.0)  # back from Safety 5 s ago
    pico.percept = SimpleNamespace(t=70.5)  # type: ignore[assignment]
    assert crossing_overdue(pico, seconds=60.0)
    pico.memory.shortcut_since_t = None  # no start recorded: since ToMouth was entered
    assert not crossing_overdue(pico, seconds=60.0)


def test_a_wall_whose_beams_are_masked_still_hides_what_is_behind_it() -> None:
    # Turning on the spot, averaging masks the beams that changed: the wall ahead then leaves no
    # scan point on the line, but its own beam does not read past it — not free (a replay's
    # shortcut aimed through a wall and met Safety again and again: EMC pick 1 s724789).
    p = wall_ahead_percept()
    valid = np.abs(ANGLES) > 0.3  # the beams at the wall masked
    masked = Percept(0.0, Extrema((), ()), p.ranges, ANGLES, ORIGIN, valid=valid)
    points = np.array([[2.0, 0.0], [0.5, 0.0], [0.0, 2.0]])
    assert visible(masked, points, 0.1).tolist() == [False, False, True]
    assert visible(p, np.array([[4.0, 2.0]]), 0.1).tolist() == [True]  # open: 5 m beams


def test_the_way_s_room_is_crossed_by_position_when_it_is_not_seen_as_one() -> None:
    # Exploring came into the room by a mouth at (0, 0) heading east; its mouth out is north.
    room = RoomTarget(((0.0, 0.0), (1.0, 0.5), (2.0, 2.0)), 0, 1)
    plan = ReplayPlan([])
    plan.rooms = [room]

    def at(x: float, y: float, yaw: float = 0.0) -> Pico:
        return Pico(percept=wall_ahead_percept(5.0, Pose(x, y, yaw)), mapper=plan)

    assert not planned_room(at(-0.4, 0.0))  # not yet in
    assert planned_room(at(0.1, -0.2, -2.0))  # near the mouth, turned in a bend there
    assert not planned_room(at(0.5, 0.7))  # off the mouth's line
    assert not planned_room(at(1.5, 0.0))  # farther in than max_along_m
    assert not planned_room(at(0.5, 0.4, math.pi))  # ... heading out of it, off the mouth
    pico = at(0.5, 0.1)
    assert planned_room(pico) and plan.room_target is None
    take_planned_room(pico)
    assert plan.room_target is not None and plan.room_target.xy == (2.0, 2.0)
    plan.leave_room((2.0, 2.0))
    assert not planned_room(at(0.5, 0.1))  # crossed once


def test_a_thin_wall_end_the_averaging_smears_blocks_the_line_in_safetys_view() -> None:
    # A thin wall end 0.3 m left of the line to a point 2 m ahead: the raw scan has it 0.8 m
    # ahead, the averaged ranges (the wide close-range window) smear it to 5 m. In the
    # averaged view the line is free and ToMouth drove by it into Safety again and again (EMC
    # pick 2 s849236: 1.64 x); in Safety's view (raw_window_deg) it is not.
    raw = np.full(ANGLES.size, 5.0)
    end = np.abs(ANGLES - math.atan2(0.3, 0.8)) < math.radians(3.0)
    raw[end] = math.hypot(0.8, 0.3)
    p = Percept(0.0, Extrema((), ()), np.full(ANGLES.size, 5.0), ANGLES, ORIGIN, raw=raw)
    point = np.array([[2.0, 0.0]])
    assert visible(p, point, 0.35).tolist() == [True]  # the averaged view only
    assert visible(p, point, 0.35, raw_window_deg=5.0, corner_margin_m=0.08).tolist() == [False]
    assert visible(p, point, 0.25, raw_window_deg=5.0, corner_margin_m=0.08).tolist() == [True]
