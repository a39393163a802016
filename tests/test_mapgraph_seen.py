"""Passages exploring saw but did not drive: the laser's views down a crossing's openings link it
to crossings the views show a way to (``MapGraph.see``), and a crossing passed on a room's track
is reachable along that track. A replay's shortest way takes them."""

from __future__ import annotations

import math

import numpy as np
import pytest
from test_mapper_walk import E, N, S, W

from pico_fsm.behaviour.mapgraph import MapGraph
from pico_fsm.behaviour.mapper import Mapper
from pico_fsm.behaviour.model import Pico
from pico_fsm.behaviour.replay import ReplayPlan
from pico_fsm.behaviour.views import axis_depths
from pico_fsm.messages import Extrema, Percept, Pose


def _hops(g: MapGraph) -> list[tuple[tuple[float, float] | None, int]]:
    way = g.shortest_way()
    assert way is not None
    return [(g.nodes[h.node].xy, h.leaves) for h in way.hops[1:]]


def _block_to_b(east_view_m: float, west_view_m: float) -> tuple[MapGraph, int, int]:
    # A (0, 2) opens east and north; exploring goes north round a block, C (0, 4), D (3, 4), to
    # B (3, 2), which opens west (towards A) and south, and has just recorded B's views.
    g = MapGraph(start_heading=N)
    a = g.arrive((0.0, 2.0), N, [3, 1, 1, 0])
    g.see(a, {E: east_view_m, N: 2.3}, (0.0, 2.0))
    g.leave(N)
    g.arrive((0.0, 4.0), N, [3, 1, 0, 0])
    g.leave(E)
    g.arrive((3.0, 4.0), E, [3, 1, 0, 0])
    g.leave(S)
    b = g.arrive((3.0, 2.0), S, [3, 1, 1, 0])
    g.see(b, {W: west_view_m, S: 1.5}, (3.0, 2.0))
    return g, a, b


def _round_the_block(east_view_m: float, west_view_m: float) -> MapGraph:
    # ... and leaves B south, to the exit.
    g, _, _ = _block_to_b(east_view_m, west_view_m)
    g.leave(S)
    g.exit_at((3.0, 0.0))
    return g


def test_a_crossing_seen_straight_down_an_opening_is_linked_and_the_way_takes_it() -> None:
    g = _round_the_block(east_view_m=3.4, west_view_m=3.4)
    seen = [e for e in g.edges if e.seen]
    assert len(seen) == 1 and seen[0].length_m == pytest.approx(3.0)
    assert _hops(g) == [((0.0, 2.0), E), ((3.0, 2.0), S)]


def test_a_view_that_ends_before_the_far_crossing_links_nothing() -> None:
    g = _round_the_block(east_view_m=1.2, west_view_m=1.4)  # a wall between A and B
    assert not any(e.seen for e in g.edges)
    assert _hops(g) == [((0.0, 2.0), N), ((0.0, 4.0), E), ((3.0, 4.0), S), ((3.0, 2.0), S)]


def test_views_meeting_round_a_corner_link_through_a_corner_node() -> None:
    # A (0, 2) sees east 3.4 m; exploring goes north to C (0, 6), east to D (3, 6), south to
    # B (3, 4), which sees south 2.3 m and is left west to the exit. The views meet at (3, 2).
    g = MapGraph(start_heading=N)
    a = g.arrive((0.0, 2.0), N, [3, 1, 1, 0])
    g.see(a, {E: 3.4, N: 4.3}, (0.0, 2.0))
    g.leave(N)
    g.arrive((0.0, 6.0), N, [3, 1, 0, 0])
    g.leave(E)
    g.arrive((3.0, 6.0), E, [3, 1, 0, 0])
    g.leave(S)
    b = g.arrive((3.0, 4.0), S, [3, 1, 1, 0])
    g.see(b, {W: 0.5, S: 2.3}, (3.0, 4.1))  # seen from 0.1 m before the node
    g.leave(W)
    g.exit_at((2.0, 4.0))
    corners = [n for n in g.nodes if n.only_seen]
    assert len(corners) == 1 and corners[0].xy == pytest.approx((3.0, 2.0))
    assert g.nodes[b].seen[S] == pytest.approx(2.2)
    assert _hops(g) == [((0.0, 2.0), E), ((3.0, 2.0), N), ((3.0, 4.0), W)]
    back = MapGraph.from_dict(g.to_dict())
    assert back.shortest_way() == g.shortest_way()
    assert [n.only_seen for n in back.nodes] == [n.only_seen for n in g.nodes]


def test_a_view_is_kept_only_for_the_crossing_just_arrived_at() -> None:
    m = Mapper("right_first", loop_tolerance_m=0.5)
    m.arrive([3, 1, 1, 0], (0.0, 2.0), heading_rad=1.5708)
    m.see({E: 2.0}, (0.05, 2.0))
    m.see({N: 9.0}, (0.0, 3.0))  # not where the crossing is: ignored
    node = next(n for n in m.graph.nodes if n.xy == (0.0, 2.0))
    assert node.seen == {E: pytest.approx(2.05)}


def test_a_crossing_passed_on_a_room_track_is_reached_along_it() -> None:
    # PICO spawns in a room at (0, 0), follows its wall north to a mouth at (0, 3), and later
    # comes to a crossing at (0.1, 1.5), right beside the track, that it leaves west to the exit.
    g = MapGraph((0.0, 0.0), start_heading=N)
    g.enter_room((0.0, 0.0), N, start=True)
    for y in (0.5, 1.0, 1.5, 2.0, 2.5):
        g.trace((0.0, y))
    mouth = g.leave_room((0.0, 3.0), N)
    x = g.arrive((0.1, 1.5), W, [3, 0, 1, 0])
    g.leave(W)
    g.exit_at((-1.0, 1.5))
    assert g.passages[frozenset({0, x})].length_m == pytest.approx(1.6)
    assert g.passages[frozenset({mouth, x})].length_m == pytest.approx(1.6)
    plan = ReplayPlan([], graph=g.to_dict())
    assert len(plan.rooms) == 1
    target = plan.rooms[0]
    assert not target.mouth and target.out == W and target.xy == (0.1, 1.5)
    assert target.track[0] == (0.0, 0.0)


def test_a_seen_passage_through_a_room_is_on_no_way() -> None:
    stored = _round_the_block(east_view_m=3.4, west_view_m=3.4).to_dict()
    stored["nodes"].append({"xy": [1.5, 2.2], "open": [1], "room": 0, "out": 1})  # a mouth on it
    g = MapGraph.from_dict(stored)
    assert any(e.seen for e in g.edges)
    assert _hops(g) == [((0.0, 2.0), N), ((0.0, 4.0), E), ((3.0, 4.0), S), ((3.0, 2.0), S)]


def test_the_view_down_each_maze_axis_is_its_nearest_beam_and_none_behind() -> None:
    angles = np.linspace(-0.75 * math.pi, 0.75 * math.pi, 1081)
    ranges = np.full(angles.size, 4.0)
    ranges[np.abs(angles - 0.5 * math.pi) < math.radians(1.0)] = 1.5  # a wall 1.5 m left
    ranges[np.abs(angles) < math.radians(3.0)] = 2.5  # 2.5 m ahead (wider than the window)
    pose = Pose(0.0, 0.0, 0.5 * math.pi)  # heading north: ahead north, left west
    pico = Pico(percept=Percept(0.0, Extrema((), ()), ranges, angles, pose))
    assert axis_depths(pico, window_deg=2.0) == {
        E: pytest.approx(4.0),
        N: pytest.approx(2.5),
        W: pytest.approx(1.5),
    }  # south, behind, is out of the laser's view


def test_a_view_meeting_a_corridor_driven_across_it_splits_it_at_a_node_only_seen() -> None:
    # Along the top corridor from D (4, 4) west to C (0, 4), exploring passed a T at (2, 4)
    # without stopping; it came down from C to A (0, 2), east to B (2, 2), whose view north
    # reaches the top corridor. The exit is off B's east.
    g = MapGraph(start_heading=W)
    g.arrive((4.0, 4.0), W, [3, 0, 1, 0])  # D, heading west
    g.leave(W)
    g.arrive((0.0, 4.0), W, [3, 0, 0, 1])  # C: a left corner
    g.leave(S)
    g.arrive((0.0, 2.0), S, [3, 0, 0, 1])  # A: a left corner
    g.leave(E)
    b = g.arrive((2.0, 2.0), E, [3, 0, 1, 1])  # B: ahead east, left north
    g.see(b, {N: 2.4, E: 3.0}, (2.0, 2.0))
    g.leave(E)
    g.exit_at((3.0, 2.0))
    split = [i for i, n in enumerate(g.nodes) if n.only_seen]
    assert len(split) == 1 and g.nodes[split[0]].xy == pytest.approx((2.0, 4.0))
    assert _hops(g) == [((4.0, 4.0), W), ((2.0, 4.0), S), ((2.0, 2.0), E)]
    way = g.shortest_way()
    assert way is not None and way.length_m == pytest.approx(2.0 + 2.0 + 1.0)
    # A replay turns there by position, a crossing centre found or not.
    plan = ReplayPlan([], graph=g.to_dict())
    assert plan.turn_due((2.5, 4.0), math.pi, reach_m=0.25) is None  # not there yet
    assert plan.turn_due((2.1, 4.0), math.pi, reach_m=0.25) is None  # near, but still ahead
    assert plan.turn_due((1.5, 4.0), math.pi, reach_m=0.25) is None  # far past it
    due = plan.turn_due((1.99, 4.1), math.pi, reach_m=0.25)  # at it (a little aside)
    assert due is not None and due[1] == "left"  # heading west, south is its left
    plan.take_turn(due[0])
    assert plan.turn_due((2.0, 4.0), -0.5 * math.pi, reach_m=0.25) is None  # done
    # B was driven: only Enter Crossing unresolved there turns by the plan (PlannedTurnUnresolved),
    # up to ahead_m short of it (a replay at the corner after a crossing it passed straight on
    # through, no centre found, took the corner for a room: EMC pick 2 s260159).
    assert plan.turn_due((2.0, 2.3), -0.5 * math.pi, reach_m=0.5, ahead_m=0.5) is None
    at_b = plan.turn_due((2.0, 2.3), -0.5 * math.pi, reach_m=0.5, ahead_m=0.5, only_seen=False)
    assert at_b is not None and at_b[1] == "left"  # heading south, east is its left


def test_two_room_tracks_that_meet_are_one_free_space_a_replay_switches_at() -> None:
    # PICO spawns in a room at (0, 0), follows its wall east along y = 0 and round north to a
    # mouth at (4, 3) whose corridor is a dead end; back in the room it follows the wall the
    # other way round — north from (4, 3)'s side, west along y = 3, down x = 0 and east along
    # y = 0.1 again — to a mouth at (2, 0.1) heading south, out to the exit. The way out is
    # along the first track to where the second meets it at (2, 0) and down: 2 m, not the two
    # whole tracks (7 m + 10 m) round the room.
    def explore(join_m: float) -> MapGraph:
        g = MapGraph((0.0, 0.0), start_heading=E)
        g.enter_room((0.0, 0.0), E, start=True)
        for x in (0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0):
            g.trace((x, 0.0), join_m=join_m)
        for y in (0.5, 1.0, 1.5, 2.0, 2.5):
            g.trace((4.0, y), join_m=join_m)
        dead = g.leave_room((4.0, 3.0), N)
        g.dead_end()
        g.enter_room((4.0, 3.0), S)
        for xy in [(3.5, 3.0), (2.5, 3.0), (1.5, 3.0), (0.5, 3.0), (0.0, 2.5), (0.0, 1.5)]:
            g.trace(xy, join_m=join_m)
        for xy in [(0.0, 0.5), (0.5, 0.1), (1.0, 0.1), (1.5, 0.1)]:
            g.trace(xy, join_m=join_m)
        mouth = g.leave_room((2.0, 0.1), S)
        assert dead != mouth
        g.exit_at((2.0, -1.0))
        return g

    apart = explore(0.0)  # not joined: round both tracks
    way = apart.shortest_way()
    assert way is not None and way.length_m > 15.0
    g = explore(0.3)
    way = g.shortest_way()
    assert way is not None and way.length_m == pytest.approx(2.0 + 0.1 + 1.1, abs=0.05)
    (room,) = ReplayPlan([], graph=g.to_dict()).rooms
    assert room.track[0] == (0.0, 0.0) and room.track[-1] == (2.0, 0.1)
    assert max(y for _, y in room.track) < 0.2  # along y = 0, never round by y = 3


def test_a_room_crossed_from_a_crossing_on_its_track_is_planned_from_that_crossing() -> None:
    # A corner at (0, 2) (east and south open) that exploring passed on a room's track: the way
    # drives north to it and crosses the room from there west to a mouth at (-3, 2). The plan
    # takes the room at the corner (within near_m, or past it heading north); before, the room
    # had no entry heading, PlannedRoom never fired there and the replay turned east at the
    # corner, round a loop and back (EMC pick 2 s332986: 1.70 x).
    data = {
        "nodes": [
            {"xy": [0.0, 0.0], "open": [N], "start": True},
            {"xy": [0.0, 2.0], "open": [E, S]},
            {"xy": [-3.0, 2.0], "open": [W], "room": 0, "out": W},
        ],
        "edges": [{"from": 0, "leaves": N, "to": 1, "enters": N, "length_m": 2.0}],
        "room_passages": [
            {
                "from": 1,
                "to": 2,
                "length_m": 3.2,
                "track": [[0.0, 2.0], [-1.0, 2.3], [-2.0, 2.2], [-3.0, 2.0]],
            },
        ],
        "start_leaves": N,
        "exit": {"from": 2, "leaves": W, "length_m": 0.5, "xy": [-3.5, 2.0]},
    }
    plan = ReplayPlan([], graph=data)
    (room,) = plan.rooms
    assert room.entry_xy == (0.0, 2.0) and room.entry_heading == N and room.out == W
    assert plan.room_due((0.0, 1.0), math.pi / 2, 0.2, 1.2, 0.5, 45.0, 0.3) is None  # not yet
    assert plan.room_due((0.05, 1.8), math.pi / 2, 0.2, 1.2, 0.5, 45.0, 0.3) == 0  # near it


def test_a_room_on_a_straight_passage_of_the_way_is_crossed_straight_to_its_far_node() -> None:
    # The way goes north from a crossing at (0, 2) to one at (0, 6) that exploring only saw
    # down the opening (a seen edge), then east to the exit. Replaying, the passage crosses an
    # open area exploring never entered: straight on across it to (0, 6), which the way then
    # turns at — not lost there (the replay explored from it: EMC pick 1 s276891, 1.9-3.0 x).
    data = {
        "nodes": [
            {"xy": [0.0, 0.0], "open": [N], "start": True},
            {"xy": [0.0, 2.0], "open": [N, S]},
            {"xy": [0.0, 6.0], "open": [E, S]},
        ],
        "edges": [
            {"from": 0, "leaves": N, "to": 1, "enters": N, "length_m": 2.0},
            {"from": 1, "leaves": N, "to": 2, "enters": N, "length_m": 4.0, "seen": True},
        ],
        "start_leaves": N,
        "exit": {"from": 2, "leaves": E, "length_m": 1.0, "xy": [1.0, 6.0]},
    }
    plan = ReplayPlan([], graph=data)
    plan.arrive([3, 0, 1, 0], (0.0, 2.0), math.pi / 2)
    assert plan.choose() == "ahead"
    plan.turned("ahead")
    plan.enter_room((0.1, 3.0), heading_rad=math.pi / 2)  # an open area on the way north
    assert not plan.lost
    target = plan.room_target
    assert target is not None and target.track == ((0.1, 3.0), (0.0, 6.0))
    assert target.out == E and not target.mouth
    off = ReplayPlan([], graph=data)
    off.enter_room((0.1, 3.0), heading_rad=0.0)  # heading east: not along the way
    assert off.lost and off.room_target is None


def test_a_passage_seen_first_then_driven_is_a_driven_edge() -> None:
    # The block's seen edge A-B, then driven from B west to A: no longer only seen. A seen
    # edge near a room is off every way (the room's box), a driven one is not: kept seen, the
    # corridor beside a room was off the replay's way, and the replay had no way out at all
    # (EMC pick 11 s467073, 1.38 x: it explored afresh).
    g, a, b = _block_to_b(east_view_m=3.4, west_view_m=3.4)
    assert [e.seen for e in g.edges if {e.a, e.b} == {a, b}] == [True]
    g.leave(W)
    assert g.arrive((0.0, 2.0), W, [3, 0, 0, 1]) == a
    assert [e.seen for e in g.edges if {e.a, e.b} == {a, b}] == [False]
    back = MapGraph.from_dict(g.to_dict())
    assert [e.seen for e in back.edges if {e.a, e.b} == {a, b}] == [False]


def test_a_crossing_beside_a_sparse_stretch_of_a_room_s_track_is_linked_along_it() -> None:
    # A T at (0.1, 2.4) (west, north and south open), then a room entered at a mouth 0.4 m
    # south of it, heading north; its track has no point between (0, 2) and (0, 3.9) (PICO was
    # in another state there) and ends where PICO got out, at (0, 4.5). The T lies 0.1 m off
    # the track's segment: passages from both ends to it. Before, only the track's points were
    # measured to — the nearest, the mouth, 0.4 m away, too near an end — and the replay drove
    # past the T to a corner and back through it (EMC pick 13 s853060: 1.32 x; 1.06).
    g = MapGraph(start_heading=N)
    t = g.arrive((0.1, 2.4), W, [3, 1, 0, 1])
    g.leave(S)
    g.enter_room((0.0, 2.0), N)
    for xy in ((0.0, 2.0), (0.0, 3.9), (0.0, 4.15)):
        g.trace(xy)
    g.exit_at((0.0, 4.5), heading=N)
    ends = {frozenset({p.a, p.b}): p.length_m for p in g.passages.values()}
    mouth, out = (n for n, node in enumerate(g.nodes) if node.room is not None)
    assert ends[frozenset({mouth, out})] == pytest.approx(2.5)
    assert ends[frozenset({t, out})] == pytest.approx(2.1 + 0.1, abs=0.01)
    assert ends[frozenset({t, mouth})] == pytest.approx(0.4 + 0.1, abs=0.01)
