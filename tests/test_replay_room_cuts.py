"""The replay's ways across rooms over a hand-made mapped graph: a mouth whose corridor turns at
once (``bend_mouth``), a later room of the way cut across to (``drive_to_mouth``'s
``later_look_m``), and a shortcut that keeps meeting Safety given up (``max_safety``)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from pico_fsm.behaviour.model import Pico
from pico_fsm.behaviour.replay import ReplayPlan
from pico_fsm.behaviour.shortcut import (
    bend_mouth,
    count_shortcut_safety,
    crossing_overdue,
    drive_to_mouth,
    room_in_view,
    start_shortcut,
    take_room_in_view,
)
from pico_fsm.messages import Extrema, Percept, Pose

ANGLES = np.linspace(-0.75 * math.pi, 0.75 * math.pi, 1081)


def open_percept(pose: Pose) -> Percept:
    """Nothing within 10 m all round."""
    return Percept(0.0, Extrema((), ()), np.full(ANGLES.size, 10.0), ANGLES, pose)


def _node(xy: tuple[float, float], opened: list[int], **kw: Any) -> dict[str, Any]:
    return {"xy": list(xy), "open": opened, **kw}


def bent_mouth_graph(corridor_m: float) -> dict[str, Any]:
    # A start room whose mouth (2, 0) leads south; the corridor turns west corridor_m further
    # on, to a crossing 1 m along, which the way leaves west to the exit.
    turn_y = -corridor_m
    return {
        "nodes": [
            _node((0.0, 0.0), [0], start=True, room=0),
            _node((2.0, 0.0), [3], room=0, out=3),
            _node((1.0, turn_y), [0, 2]),
        ],
        "edges": [{"from": 1, "leaves": 3, "to": 2, "enters": 2, "length_m": corridor_m + 1.0}],
        "room_passages": [
            {"from": 0, "to": 1, "length_m": 2.0, "track": [[0.0, 0.0], [1.0, 0.5], [2.0, 0.0]]}
        ],
        "start_leaves": 0,
        "exit": {"from": 2, "leaves": 2, "length_m": 1.0, "xy": [0.0, turn_y]},
    }


def test_a_mouth_whose_corridor_turns_at_once_is_made_for_where_it_turns() -> None:
    plan = ReplayPlan([], graph=bent_mouth_graph(0.1))
    plan.cross_room(0)
    bend_mouth(Pico(mapper=plan), within_m=0.5, slack_m=0.5)
    target = plan.room_target
    assert target is not None
    # the corner (2, -0.1), left heading west (2): ToMouth no longer drives on south, into
    # the wall the corridor turns at (EMC pick 6 s275983: Safety again and again, 2.4 x)
    assert target.xy == (2.0, -0.1) and target.out == 2 and not target.mouth
    assert target.track[:-1] == ((0.0, 0.0), (1.0, 0.5))


def test_a_mouth_whose_corridor_goes_on_is_made_for_as_before() -> None:
    plan = ReplayPlan([], graph=bent_mouth_graph(2.0))
    plan.cross_room(0)
    bend_mouth(Pico(mapper=plan), within_m=0.5, slack_m=0.5)
    target = plan.room_target
    assert target is not None and target.xy == (2.0, 0.0) and target.out == 3 and target.mouth


def two_rooms_graph() -> dict[str, Any]:
    # A start room left by its mouth (0, -1) south, a corridor round a loop (three corners),
    # and the room the way leaves the maze by, entered at (3, -1) heading north: its track
    # passes (1, 1.5), 1.8 m from the spawn, on to its mouth (1, 3) north.
    return {
        "nodes": [
            _node((0.0, 0.0), [3], start=True, room=0),
            _node((0.0, -1.0), [3], room=0, out=3),
            _node((0.0, -3.0), [1, 0]),
            _node((3.0, -3.0), [2, 1]),
            _node((3.0, -1.0), [3], room=1, out=3),
            _node((1.0, 3.0), [1], room=1, out=1),
        ],
        "edges": [
            {"from": 1, "leaves": 3, "to": 2, "enters": 3, "length_m": 2.0},
            {"from": 2, "leaves": 0, "to": 3, "enters": 0, "length_m": 3.0},
            {"from": 3, "leaves": 1, "to": 4, "enters": 1, "length_m": 2.0},
        ],
        "room_passages": [
            {"from": 0, "to": 1, "length_m": 1.0, "track": [[0.0, 0.0], [0.0, -1.0]]},
            {
                "from": 4,
                "to": 5,
                "length_m": 5.0,
                "track": [[3.0, -1.0], [2.0, 0.5], [1.0, 1.5], [1.0, 3.0]],
            },
        ],
        "start_leaves": 3,
        "exit": {"from": 5, "leaves": 1, "length_m": 1.0, "xy": [1.0, 4.0]},
    }


def test_a_later_room_of_the_way_seen_free_is_cut_across_to() -> None:
    plan = ReplayPlan([], graph=two_rooms_graph())
    assert len(plan.rooms) == 2
    plan.cross_room(0)
    # facing north-east: room 1's track points (2, 0.5) and (1, 1.5) are in view and free
    pico = Pico(percept=open_percept(Pose(0.0, 0.0, 0.8)), mapper=plan)
    drive_to_mouth(pico, later_look_m=6.0)
    target = plan.room_target
    assert target is not None and target.xy == (1.0, 3.0) and target.reached == 2
    assert plan._progress == 5 and plan.remaining == 0  # the loop's two corners are cut off
    # later_look_m 0: along the start room's own track to its mouth, as before
    plan = ReplayPlan([], graph=two_rooms_graph())
    plan.cross_room(0)
    drive_to_mouth(Pico(percept=open_percept(Pose(0.0, 0.0, 0.8)), mapper=plan), later_look_m=0)
    assert plan.room_target is not None and plan.room_target.xy == (0.0, -1.0)


def test_a_later_room_behind_pico_is_turned_to_on_the_spot_first() -> None:
    plan = ReplayPlan([], graph=two_rooms_graph())
    plan.cross_room(0)
    pico = Pico(percept=open_percept(Pose(0.0, 0.0, -2.4)), mapper=plan)  # facing away
    twist = drive_to_mouth(pico, later_look_m=6.0, later_margin_deg=15.0, ray_step_m=0.0)
    assert twist.linear_x == 0.0 and twist.angular_z != 0.0
    assert plan.room_target is not None and plan.room_target.xy == (0.0, -1.0)


def test_a_shortcut_gives_up_after_max_safety_interruptions() -> None:
    from types import SimpleNamespace

    plan = ReplayPlan([], graph=two_rooms_graph())
    plan.cross_room(0)
    pico = Pico(mapper=plan)
    pico.percept = SimpleNamespace(t=10.0)  # type: ignore[assignment]
    start_shortcut(pico)
    for _ in range(3):
        count_shortcut_safety(pico)
    assert not crossing_overdue(pico, seconds=60.0, max_safety=4)
    count_shortcut_safety(pico)
    assert crossing_overdue(pico, seconds=60.0, max_safety=4)
    assert not crossing_overdue(pico, seconds=60.0, max_safety=0)  # 0: the clock only
    start_shortcut(pico)  # a new room: counted from none again
    assert not crossing_overdue(pico, seconds=60.0, max_safety=4)


def test_the_ways_next_room_seen_free_from_its_corridor_is_crossed_from_there() -> None:
    # two_rooms_graph's way, driven round its loop up to the last corner (3, -3): the next
    # place it passes is room 1's entry (3, -1). Its track point (2, 0.5) is in view, north
    # and free: across to it now (EMC pick 3 s943883 drove to where exploring entered the
    # room, 2.3 m beyond, and back: 1.43 x).
    plan = ReplayPlan([], graph=two_rooms_graph())
    plan._rooms_used.add(0)
    plan._progress = 3
    pico = Pico(percept=open_percept(Pose(3.0, -2.8, 0.5 * math.pi)), mapper=plan)
    assert room_in_view(pico, look_m=6.0)
    take_room_in_view(pico)
    target = plan.room_target
    assert target is not None and target.xy == (1.0, 3.0) and target.reached == 2
    # not while a crossing to turn at comes first (the loop's corners), nor beyond look_m
    plan = ReplayPlan([], graph=two_rooms_graph())
    plan._rooms_used.add(0)
    plan._progress = 1
    assert not room_in_view(Pico(percept=open_percept(Pose(0.0, -2.0, 0.0)), mapper=plan))
    plan._progress = 3
    far = Pico(percept=open_percept(Pose(3.0, -2.8, 0.5 * math.pi)), mapper=plan)
    assert not room_in_view(far, look_m=1.0)


def wall_ahead(x_m: float, pose: Pose) -> Percept:
    """Open 10 m all round, but a wall 0.6 m wide straight ahead at ``x_m``."""
    ranges = np.full(ANGLES.size, 10.0)
    y = np.tan(ANGLES) * x_m
    ahead = (np.abs(ANGLES) < 0.5 * math.pi) & (np.abs(y) <= 0.3)
    ranges[ahead] = x_m / np.cos(ANGLES[ahead])
    return Percept(0.0, Extrema((), ()), ranges, ANGLES, pose)


def test_back_from_safety_to_mouth_aims_afresh() -> None:
    # The aim only moves on while ToMouth turns towards it; but once Safety has interrupted the
    # way (a cut that grazed a wall end), the aim is found again (EMC pick 2 s298491: Safety
    # four times at one wall end, then ShortcutFailed, 1.33 x).
    from pico_fsm.behaviour.replay import RoomTarget

    track = ((0.0, 0.0), (1.0, 0.8), (3.0, 0.0), (4.0, 0.0), (5.0, 0.0))
    plan = ReplayPlan([])
    plan._room_target = RoomTarget(track, None, 0)
    pico = Pico(percept=open_percept(Pose(0.0, 0.0, 0.0)), mapper=plan)
    drive_to_mouth(pico, later_look_m=0.0)
    assert plan._room_target.aim == 4  # the point in front of the mouth, all free
    pico.percept = wall_ahead(2.0, Pose(0.0, 0.0, 0.0))  # now a wall hides it
    straight = drive_to_mouth(pico, later_look_m=0.0)
    assert straight.angular_z == 0.0  # the aim held: on towards it
    pico.memory.shortcut_safety = 1  # Safety came between
    twist = drive_to_mouth(pico, later_look_m=0.0)
    assert plan._room_target.aim == 1 and twist.angular_z > 0.0  # round the wall's end, left


def straight_on_graph() -> dict[str, Any]:
    # A start room left by its mouth (0, -1) south, down a corridor through a crossing (0, -3)
    # that exploring looked east from (2.5 m free) and on south to a corner (0, -5), out east.
    return {
        "nodes": [
            _node((0.0, 0.0), [3], start=True, room=0),
            _node((0.0, -1.0), [3], room=0, out=3),
            _node((0.0, -3.0), [1, 3, 0], seen={"0": 2.5}),
            _node((0.0, -5.0), [1, 0]),
        ],
        "edges": [
            {"from": 1, "leaves": 3, "to": 2, "enters": 3, "length_m": 2.0},
            {"from": 2, "leaves": 3, "to": 3, "enters": 3, "length_m": 2.0},
        ],
        "room_passages": [
            {"from": 0, "to": 1, "length_m": 1.0, "track": [[0.0, 0.0], [0.0, -1.0]]}
        ],
        "start_leaves": 3,
        "exit": {"from": 3, "leaves": 0, "length_m": 1.0, "xy": [1.0, -5.0]},
    }


def test_a_crossing_of_the_way_seen_down_its_opening_is_cut_across_to() -> None:
    # EMC pick 5 s263237's start room opens onto a crossing's side that exploring only looked
    # into (1.38 x): straight to what it saw free there, then to the crossing and on.
    plan = ReplayPlan([], graph=straight_on_graph())
    plan.cross_room(0)
    rays = {xy: k for _, k, xy in plan.later_rays(0.5, 0.3)}
    assert rays[(0.0, -3.0)] == 0 and rays[(1.0, -3.0)] == 2 and rays[(2.0, -3.0)] == 4
    assert (2.5, -3.0) not in rays  # within ray_margin_m of the depth seen
    assert (0.0, -5.0) not in rays  # the way turns there: not cut to (EMC pick 5 s527980)
    # PICO at the start room's mouth facing south, a wall 1.5 m ahead hiding the crossing
    # itself and the view's (0.5, -3); its (1, -3) free: there, then to the crossing, on south
    pico = Pico(percept=wall_ahead(1.5, Pose(0.0, -1.0, -0.5 * math.pi)), mapper=plan)
    drive_to_mouth(pico, later_look_m=2.3, ray_step_m=0.5, ray_margin_m=0.3)
    target = plan.room_target
    assert target is not None and not target.mouth and target.out == 3
    assert target.track[-2:] == ((1.0, -3.0), (0.0, -3.0)) and plan._progress == 2
    assert plan.remaining == 1  # its step is done; the corner (0, -5) comes next
    # ray_step_m 0: the crossings and their views are not used
    plan = ReplayPlan([], graph=straight_on_graph())
    plan.cross_room(0)
    pico = Pico(percept=open_percept(Pose(0.0, -1.0, -1.0)), mapper=plan)
    drive_to_mouth(pico, later_look_m=2.3, ray_step_m=0.0)
    assert plan.room_target is not None and plan.room_target.xy == (0.0, -1.0)


def straight_run_graph(last_leaves: int) -> dict[str, Any]:
    # From the start (0, 0) east to a corner (2, 0), south to a corner (2, -2), west straight
    # through two crossings (1, -2) and (0, -2) that exploring drove through, to a node
    # (-1, -2) it leaves ``last_leaves``, out of the maze a metre on.
    end = {2: [-2.0, -2.0], 3: [-1.0, -3.0]}[last_leaves]
    return {
        "nodes": [
            _node((0.0, 0.0), [0], start=True),
            _node((2.0, 0.0), [2, 3]),
            _node((2.0, -2.0), [1, 2]),
            _node((1.0, -2.0), [0, 1, 2]),
            _node((0.0, -2.0), [0, 1, 2]),
            _node((-1.0, -2.0), [0, last_leaves]),
        ],
        "edges": [
            {"from": 0, "leaves": 0, "to": 1, "enters": 0, "length_m": 2.0},
            {"from": 1, "leaves": 3, "to": 2, "enters": 3, "length_m": 2.0},
            {"from": 2, "leaves": 2, "to": 3, "enters": 2, "length_m": 1.0},
            {"from": 3, "leaves": 2, "to": 4, "enters": 2, "length_m": 1.0},
            {"from": 4, "leaves": 2, "to": 5, "enters": 2, "length_m": 1.0},
        ],
        "start_leaves": 0,
        "exit": {"from": 5, "leaves": last_leaves, "length_m": 1.0, "xy": end},
    }


def test_a_room_on_a_straight_run_is_crossed_to_its_far_end() -> None:
    # EMC pick 4 s607355 s1: after the corner, Enter Crossing passed the way's next crossing
    # unresolved and took the corridor for a room beyond it; aimed at that crossing (behind
    # PICO by then), ToMouth turned back and round its side branch until the shortcut failed,
    # and the replay, lost, explored to the time limit. Straight on to where the way turns.
    for last_leaves in (3, 2):
        plan = ReplayPlan([], graph=straight_run_graph(last_leaves))
        plan.arrive((3, 1, 0, 0), (2.0, 0.0), 0.0)
        assert plan.choose() == "right"
        plan.turned("right")
        plan.arrive((3, 1, 0, 0), (2.0, -2.0), -0.5 * math.pi)
        assert plan.choose() == "right"
        plan.turned("right")
        plan.enter_room((1.7, -2.0), heading_rad=math.pi)  # Enter Crossing began here
        target = plan.room_target
        assert target is not None and not target.mouth and not plan.lost
        assert target.track == ((1.7, -2.0), (-1.0, -2.0)) and target.out == last_leaves
        assert plan._progress == 5 and plan._used == {0, 1, 2, 3, 4}  # passed: done


def test_a_long_track_across_a_room_is_given_time_by_its_length() -> None:
    # EMC pick 1 s724789 s1: the start room's track round its walls to the mouth is 17 m (the
    # walls hide the mouth: no corner to cut); ToMouth was 0.35 m short of it after 60 s,
    # ShortcutFailed, and the replay, lost, explored: 3.87 x. 6 s a metre: 102 s there.
    from types import SimpleNamespace

    graph = two_rooms_graph()
    track = [[0.0, 0.0], [0.0, 4.0], [4.0, 4.0], [4.0, -1.0], [0.0, -1.0]]  # to its mouth
    graph["room_passages"][0]["track"] = track
    plan = ReplayPlan([], graph=graph)
    plan.cross_room(0)
    pico = Pico(mapper=plan)
    pico.percept = SimpleNamespace(t=0.0)  # type: ignore[assignment]
    start_shortcut(pico)
    pico.percept = SimpleNamespace(t=100.0)  # type: ignore[assignment]
    assert not crossing_overdue(pico, seconds=60.0, seconds_per_m=6.0)  # 17 m: 102 s
    assert crossing_overdue(pico, seconds=60.0, seconds_per_m=0.0)  # the clock alone
    pico.percept = SimpleNamespace(t=103.0)  # type: ignore[assignment]
    assert crossing_overdue(pico, seconds=60.0, seconds_per_m=6.0)


def test_a_room_of_the_way_is_not_due_before_the_turns_on_the_way_to_it() -> None:
    # EMC pick 8 s987299 s0: just round a corner, PICO stood 1.2 m past a room's entry (a
    # crossing of the way five turns further on) through the wall between; PlannedRoom made
    # for its mouth: Safety four times, ShortcutFailed, lost, explored (3.20 x).
    plan = ReplayPlan([], graph=two_rooms_graph())
    plan.cross_room(0)
    plan.leave_room((0.0, -1.0))
    args = ((3.2, -0.5), 0.5 * math.pi, 0.2, 1.2, 0.5, 45.0, 0.3)  # north, past (3, -1)
    assert plan.room_due(*args) is None  # the corners (0, -3) and (3, -3) come first
    plan.take_turn(0)
    assert plan.room_due(*args) is None
    plan.take_turn(1)
    assert plan.room_due(*args) == 1


def test_a_room_left_for_back_off_does_not_keep_the_next_room_from_being_due() -> None:
    # EMC pick 5 s652369: ToMouth backed off (NoProgress) twice in the start room and never
    # left it by its mouth; that room stayed the target, the way's next room was never due
    # (PlannedRoom, RoomInView) and the replay drove round a loop beside it (1.51 x).
    plan = ReplayPlan([], graph=two_rooms_graph())
    plan.cross_room(0)  # no leave_room: Back Off came between
    plan.take_turn(0)
    plan.take_turn(1)
    assert plan.room_due((3.2, -0.5), 0.5 * math.pi, 0.2, 1.2, 0.5, 45.0, 0.3) == 1
    assert plan.room_ahead()[0][:2] == (1, 1)


def test_a_cut_across_to_a_later_room_restarts_the_shortcut_s_clock() -> None:
    # Crossing the start room from t = 0, cut across to room 1's track at 37 s: a new crossing.
    # Counted from 0, ShortcutFailed gave up at 60 s with PICO 1.6 m from the later room's
    # point, and the replay, lost, explored (EMC pick 8 s987276 s0: 1.27 x; 0.87 restarted).
    def crossing(restart: bool) -> list[bool]:
        plan = ReplayPlan([], graph=two_rooms_graph())
        plan.cross_room(0)
        pico = Pico(percept=open_percept(Pose(0.0, 0.0, 0.8)), mapper=plan)
        start_shortcut(pico)
        overdue = [crossing_overdue(pico, seconds=60.0, restart_on_cut=restart)]
        ranges = np.full(ANGLES.size, 10.0)
        pico.percept = Percept(37.0, Extrema((), ()), ranges, ANGLES, Pose(0.0, 0.0, 0.8))
        drive_to_mouth(pico, later_look_m=6.0)  # the cut
        assert plan.room_target is not None and plan.room_target.xy == (1.0, 3.0)
        for t in (37.0, 61.0, 98.0):
            pico.percept = Percept(t, Extrema((), ()), ranges, ANGLES, Pose(0.5, 1.0, 0.8))
            overdue.append(crossing_overdue(pico, seconds=60.0, restart_on_cut=restart))
        return overdue

    assert crossing(restart=True) == [False, False, False, True]
    assert crossing(restart=False) == [False, False, True, True]
