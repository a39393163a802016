"""The mapped graph: every crossing seen and every passage driven, and the shortest way over it.

The abstract mazes and the walker of ``test_mapper_walk`` feed the Mapper the events the runtime
would; ``Mapper.graph`` records them beside the node stack. One closed-loop run at the end: a
ring PICO explores the long way round, replayed the short way.
"""

from __future__ import annotations

import json
import math

import pytest
from test_cli_run import _run_json
from test_mapper_walk import (
    DEAD,
    EXIT,
    E,
    Maze,
    N,
    S,
    W,
    Walk,
    double_loop_maze,
    loop_maze,
    solution,
    tree_maze,
    walk,
)

from pico_fsm.behaviour.map_summary import replay_from_summary
from pico_fsm.behaviour.mapgraph import MapGraph
from pico_fsm.behaviour.mapper import Mapper
from pico_fsm.behaviour.replay import ReplayPlan

STEP = {E: (1.0, 0.0), N: (0.0, 1.0), W: (-1.0, 0.0), S: (0.0, -1.0)}


def ring_maze() -> Maze:
    """A ring of six crossings A-B-C-D-F-G round a 2 x 4 m block, the exit off G (its east).

    Right first, PICO goes the long way round (A east, B, C with a dead end east, D, F) to G,
    tries G's south first — the passage back to A, recognised as a loop — turns round and leaves
    G east. The node stack is then the long way A-B-C-D-F-G; the shortest is A north, G east.
    """
    m = Maze(pos={"A": (0, 0), "B": (2, 0), "C": (2, 2), "D": (2, 4), "F": (0, 4),
                  "G": (0, 2)})  # fmt: skip
    m.join("A", E, "B", W)
    m.join("B", N, "C", S)
    m.end("C", E, DEAD)
    m.join("C", N, "D", S)
    m.join("D", W, "F", E)
    m.join("F", S, "G", N)
    m.join("G", S, "A", N)
    m.end("G", E, EXIT)
    return m


def explore(maze: Maze, strategy: str = "right_first", drift_sigma_m: float = 0.0) -> Mapper:
    """Walk the maze exploring; the graph's exit edge ends 1 m beyond the last crossing."""
    mapper = Mapper(strategy, loop_tolerance_m=0.5)
    result = walk(maze, mapper, seed=4, drift_sigma_m=drift_sigma_m, yaw=True)
    assert result.solved
    last = result.crossings[-1]
    out = next(d for d, link in maze.links[last].items() if link == EXIT)
    x, y = maze.pos[last]
    mapper.graph.exit_at((x + STEP[out][0], y + STEP[out][1]))
    return mapper


def way_length_m(maze: Maze, replay: Walk) -> float:
    pts = [maze.spawn_xy] + [maze.pos[c] for c in replay.crossings]
    return sum(math.dist(a, b) for a, b in zip(pts, pts[1:], strict=False))


def test_the_graph_keeps_the_popped_crossings_and_every_passage_driven() -> None:
    maze = ring_maze()
    mapper = explore(maze)
    graph = mapper.graph
    # the start and the six crossings, each once: G and A were met twice, A three times
    assert len(graph.nodes) == 7
    placed = {n.xy: i for i, n in enumerate(graph.nodes) if n.xy is not None}
    a, g = placed[(0.0, 0.0)], placed[(0.0, 2.0)]
    assert graph.nodes[a].open == {E, N, S} and graph.nodes[g].open == {N, S, E}
    # the ring's six passages and the start's, each once whichever way it was driven; C's dead
    # end is no edge
    assert len(graph.edges) == 7
    closing = [e for e in graph.edges if {e.a, e.b} == {a, g}]
    assert len(closing) == 1 and closing[0].length_m == pytest.approx(2.0)
    assert graph.exit is not None and graph.exit.node == g and graph.exit.leaves == E


def test_the_shortest_way_over_the_graph_takes_the_loop_the_tree_path_goes_round() -> None:
    maze = ring_maze()
    mapper = explore(maze)
    tree = walk(maze, plan=ReplayPlan(mapper.nodes, mapper.poses()))
    assert tree.crossings == ["A", "B", "C", "D", "F", "G"]  # the node stack: the long way

    plan = ReplayPlan(mapper.nodes, mapper.poses(), graph=mapper.graph)
    assert plan.way is not None
    assert [(mapper.graph.nodes[h.node].xy, h.leaves) for h in plan.way.hops[1:]] == [
        ((0.0, 0.0), N),
        ((0.0, 2.0), E),
    ]
    assert plan.way.length_m == pytest.approx(2.0 + 2.0 + 1.0)  # spawn to A to G, the exit
    shortest = walk(maze, plan=plan)
    assert shortest.solved and shortest.dead_ends == 0
    assert shortest.turns == [("A", "ahead"), ("G", "right")]
    assert [n for n, _, _ in solution(maze)] == shortest.crossings
    assert way_length_m(maze, shortest) < way_length_m(maze, tree) / 2


@pytest.mark.parametrize("maze_fn", [tree_maze, loop_maze, double_loop_maze, ring_maze])
@pytest.mark.parametrize("strategy", ["right_first", "left_first", "straight_first", "balanced"])
def test_replay_over_the_graph_drives_the_shortest_way_under_drift(maze_fn, strategy: str) -> None:  # type: ignore[no-untyped-def]
    maze = maze_fn()
    mapper = explore(maze, strategy, drift_sigma_m=0.03)
    tree = walk(maze, plan=ReplayPlan(mapper.nodes, mapper.poses()), seed=5)
    replay = walk(maze, plan=ReplayPlan(mapper.nodes, mapper.poses(), graph=mapper.graph), seed=5)
    assert replay.solved and replay.dead_ends == 0
    assert len(replay.crossings) == len(set(replay.crossings))  # a simple path
    assert way_length_m(maze, replay) <= way_length_m(maze, tree) + 1e-9


def test_the_mapped_graph_goes_through_json_and_a_summary_file(tmp_path) -> None:  # type: ignore[no-untyped-def]
    maze = ring_maze()
    mapper = explore(maze)
    stored = json.loads(json.dumps(mapper.graph.to_dict()))
    assert stored["nodes"][0] == {"xy": [0.0, -2.0], "open": [N], "start": True}
    assert stored["exit"]["leaves"] == E and stored["exit"]["length_m"] == 1.0
    again = MapGraph.from_dict(stored)
    assert again.to_dict() == stored
    summary = tmp_path / "summary.json"
    summary.write_text(
        json.dumps(
            {"final_map": mapper.nodes, "final_map_poses": mapper.poses(), "mapped_graph": stored}
        )
    )
    replay = walk(maze, plan=replay_from_summary(summary))
    assert replay.turns == [("A", "ahead"), ("G", "right")]
    # a replay's own summary has no node poses, but passes the graph it drove on
    again_replayed = walk(maze, plan=ReplayPlan(mapper.nodes, [], graph=stored))
    assert again_replayed.turns == [("A", "ahead"), ("G", "right")]


def test_without_an_exit_edge_the_replay_drives_the_tree_path() -> None:
    maze = ring_maze()
    mapper = explore(maze)
    graph = mapper.graph.to_dict()
    graph["exit"] = None  # as a run that did not get out stores it
    plan = ReplayPlan(mapper.nodes, mapper.poses(), graph=graph)
    assert plan.way is None
    assert walk(maze, plan=plan).crossings == ["A", "B", "C", "D", "F", "G"]


def test_the_graph_replays_where_the_node_stack_cannot() -> None:
    maze = ring_maze()
    mapper = explore(maze)
    unreadable = [*mapper.nodes[:-1], [4, 2, 0, 4]]  # no single solution branch at G
    with pytest.raises(ValueError, match="no single solution branch"):
        ReplayPlan(unreadable, mapper.poses())
    plan = ReplayPlan(unreadable, mapper.poses(), graph=mapper.graph)
    assert walk(maze, plan=plan).turns == [("A", "ahead"), ("G", "right")]


def test_no_shortest_way_crosses_a_room() -> None:
    # A square A (0, 2), C (2, 2), D (2, 4), B (0, 4): A to C was driven across a room (where
    # the wall leads a replay out of it depends on where it came in), the rest along corridors.
    g = MapGraph(start_heading=N)
    g.arrive((0.0, 2.0), N, [3, 1, 1, 0])  # A: east and north open
    g.leave(E)
    g.through_room()
    g.arrive((2.0, 2.0), E, [3, 0, 1, 1])  # C
    g.leave(N)
    g.arrive((2.0, 4.0), N, [3, 0, 0, 1])  # D
    g.leave(W)
    g.arrive((0.0, 4.0), W, [3, 0, 0, 1])  # B
    g.leave(S)
    g.arrive((0.0, 2.0), S, [3, 0, 1, 1])  # A again
    g.leave(E)
    g.through_room()
    g.arrive((2.0, 2.0), E, [3, 0, 1, 1])  # C again, across the room again
    g.leave(E)
    g.exit_at((3.0, 2.0))
    assert len(g.nodes) == 5 and sum(e.via_room for e in g.edges) == 1
    way = g.shortest_way()
    assert way is not None
    assert [(g.nodes[h.node].xy, h.leaves) for h in way.hops[1:]] == [
        ((0.0, 2.0), N),
        ((0.0, 4.0), E),
        ((2.0, 4.0), S),
        ((2.0, 2.0), E),
    ]
    stored = g.to_dict()
    assert [e.get("via_room", False) for e in stored["edges"]].count(True) == 1
    assert MapGraph.from_dict(stored).shortest_way() == way


def test_the_mapper_tells_the_graph_when_pico_crosses_a_room() -> None:
    # East from A into a room at (1, 2), along its wall (1.5, 2.5) (2.5, 2.5), out of its far
    # mouth at (3, 2) east to C, and out: the room is two mouth nodes and the passage between.
    mapper = Mapper("right_first")
    mapper.reset(start_xy=(0.0, 0.0), start_yaw_rad=math.pi / 2)
    mapper.arrive([3, 1, 1, 0], (0.0, 2.0), math.pi / 2)  # A
    mapper.turned(mapper.choose())  # right: east, into a room
    mapper.enter_room((1.0, 2.0), heading_rad=0.0)
    for xy in [(1.5, 2.5), (2.0, 2.55), (2.5, 2.5)]:
        mapper.trace(xy)
    mapper.leave_room((3.0, 2.0), heading_rad=0.0)
    mapper.arrive([3, 0, 1, 1], (4.0, 2.0), 0.0)  # beyond the room's far mouth
    mapper.turned(mapper.choose())
    g = mapper.graph
    g.exit_at((4.0, 3.0), N)
    mouths = [(n.xy, n.out) for n in g.nodes if n.room is not None]
    assert mouths == [((1.0, 2.0), W), ((3.0, 2.0), E)]
    (passage,) = g.passages.values()
    assert passage.track == ((1.0, 2.0), (1.5, 2.5), (2.0, 2.55), (2.5, 2.5), (3.0, 2.0))
    way = g.shortest_way()
    assert way is not None and [c.out for c in way.room_crossings] == [E]
    assert not any(e.via_room for e in g.edges)
    restored = MapGraph.from_dict(g.to_dict())
    again = restored.shortest_way()
    assert again is not None and again.hops == way.hops
    assert restored.passages.keys() == g.passages.keys()
    plan = ReplayPlan([], graph=g.to_dict())
    (room,) = plan.rooms
    assert room.entry_xy == (1.0, 2.0) and room.xy == (3.0, 2.0) and room.entry_heading == E
    assert plan.room_target is None
    plan.enter_room((1.3, 2.1))  # the replay comes in by that mouth: the plan crosses the room
    assert plan.room_target is not None and plan.room_target.out == E
    plan.leave_room((3.0, 2.0))
    plan.enter_room((1.0, 2.0))  # a room crossed once: the wall again (no shortcut)
    assert plan.room_target is None


def test_back_from_a_dead_end_into_the_room_it_left_is_that_room_however_far_along() -> None:
    # A start room left west by its mouth at (3.4, 0.8); the corridor ends 2.6 m on and PICO,
    # back east, sees the room begin at (2.25, 0.75), 1.15 m before the mouth (a wide corridor):
    # that is the room it left, not a new room behind a mouth reached heading away from it.
    # Then along its wall north and out by a mouth at (0.5, 3.5) north, and out.
    g = MapGraph((2.5, 2.6), start_heading=S)
    g.enter_room((2.5, 2.6), S, start=True)
    g.trace((3.5, 1.2))
    g.leave_room((3.4, 0.8), W)
    g.dead_end()
    g.enter_room((2.25, 0.75), E)
    for xy in [(4.5, 1.0), (4.5, 4.2), (1.5, 4.2), (1.5, 3.0)]:
        g.trace(xy)
    g.leave_room((0.5, 3.5), N)
    g.exit_at((0.5, 6.0))
    assert {g.nodes[i].room for i in range(len(g.nodes)) if g.nodes[i].room is not None} == {0}
    way = g.shortest_way()
    assert way is not None
    (crossing,) = way.room_crossings  # start, the mouth left by and back, the far mouth
    assert g.nodes[crossing.nodes[-1]].xy == (0.5, 3.5)
    plan = ReplayPlan([], graph=g.to_dict())
    (room,) = plan.rooms
    assert room.entry_xy == (2.5, 2.6) and room.xy == (0.5, 3.5) and room.out == N


@pytest.mark.parametrize(
    ("broken", "message"),
    [
        ({"nodes": []}, "not the start"),
        ({"edges": [{"from": 0, "leaves": 5, "to": 1, "enters": 0, "length_m": 1.0}]}, "0..3"),
        ({"edges": [{"from": 0, "leaves": 1, "to": 99, "enters": 0, "length_m": 1.0}]}, "99"),
        ({"exit": {"from": 1}}, "not a mapped graph"),
    ],
)
def test_a_broken_mapped_graph_is_a_value_error(broken: dict, message: str) -> None:
    good = explore(ring_maze()).graph.to_dict()
    with pytest.raises(ValueError, match=message):
        MapGraph.from_dict({**good, **broken})


# The physical ring_maze: PICO spawns facing east in a dead-end corridor inside a ring; right
# first it goes round the ring (A south, B, C, D) to G, turns into G's south — the passage back
# to A, a loop closed — turns round and leaves G by its east, round the corner to the exit.
RING_GRID = """\
o---o---o---o---o   o
|                   |
o   o---o---o   o---o
|   | >         |   |
o   o---o---o   o---o
|               |   |
o---o---o---o---o---o
"""


def test_a_ring_explored_the_long_way_round_is_replayed_the_short_way(tmp_path, capsys) -> None:  # type: ignore[no-untyped-def]
    maze = tmp_path / "ring.yaml"
    body = "".join(f"  {line}\n" for line in RING_GRID.splitlines())
    maze.write_text(f"name: ring\ncell_size_m: 1.0\nwall_thickness_m: 0.1\ngrid: |\n{body}")
    # Crossing by crossing only (no Room fallback): the ring's loop is closed at A as the seed's
    # Mapper does it, which is what gives the graph its shortcut.
    crossings_only = [
        "--set",
        "drive_safe.transitions.InRoom.conditions.crossing_unresolved.params.widths=100",
        "--set",
        "crossings.patterns.room.match.0.beyond=100",
    ]
    code, explored = _run_json(
        capsys, str(maze), "--out", str(tmp_path / "explore"), *crossings_only
    )
    assert code == 0 and explored["solved"] and not explored["collisions"]
    assert "back" in [c["choice"] for c in explored["crossings"]]  # turned round at A
    graph = explored["mapped_graph"]
    assert graph["exit"] is not None and len(graph["edges"]) >= 6
    summary = tmp_path / "explore" / "summary.json"
    plan = replay_from_summary(summary)
    tree_only = json.loads(summary.read_text())
    del tree_only["mapped_graph"]
    (tmp_path / "tree.json").write_text(json.dumps(tree_only))
    code, by_tree = _run_json(
        capsys, str(maze), "--out", str(tmp_path / "t"), "--replay", str(tmp_path / "tree.json")
    )
    code_g, by_graph = _run_json(
        capsys, str(maze), "--out", str(tmp_path / "g"), "--replay", str(summary)
    )
    assert code == 0 and code_g == 0 and by_tree["solved"] and by_graph["solved"]
    assert plan.way is not None and len(plan.way.hops) == 4  # start, A, G, the exit's corner
    # A left (north) onto G, G right (east), the corner left to the exit
    assert [c["choice"] for c in by_graph["crossings"]] == ["left", "right", "left"]
    assert by_graph["distance_m"] < 0.5 * by_tree["distance_m"] < 0.5 * explored["distance_m"]
    assert by_graph["exploration_ratio"] <= 1.1 and not by_graph["collisions"]


# A 2 x 3-cell start room with two mouths in its bottom wall: right first, PICO follows the wall
# into the right one (a dead end), back out and round the room to the left one and the exit.
ROOM_GRID = """\
o---o---o---o
|           |
o   o   o   o
|     ^     |
o   o---o   o
|   |   |   |
o   o   o   o
|   |   |   |
o   o---o---o
"""


def test_a_room_explored_along_its_wall_is_replayed_straight_across(tmp_path, capsys) -> None:  # type: ignore[no-untyped-def]
    maze = tmp_path / "room.yaml"
    body = "".join(f"  {line}\n" for line in ROOM_GRID.splitlines())
    maze.write_text(f"name: room\ncell_size_m: 1.0\nwall_thickness_m: 0.1\ngrid: |\n{body}")
    code, explored = _run_json(capsys, str(maze), "--out", str(tmp_path / "explore"))
    assert code == 0 and explored["solved"] and not explored["collisions"]
    graph = explored["mapped_graph"]
    # the two passages driven (spawn to the dead end's mouth, and on round to the other), and
    # the spawn to the other mouth where the second track meets the first (trace_room.join_m)
    assert graph["nodes"][0].get("room") == 0 and len(graph["room_passages"]) == 3
    code, replayed = _run_json(
        capsys, str(maze), "--replay", str(tmp_path / "explore" / "summary.json")
    )
    assert code == 0 and replayed["solved"] and not replayed["collisions"]
    assert "DriveSafe_ToMouth" in replayed["states_visited"]
    assert "DriveSafe_ToMouth" not in explored["states_visited"]
    # the wall followed round the room and into the dead end: 11 m; straight across: 3.4 m
    assert replayed["exploration_ratio"] <= 1.1 < 2 * 1.1 < explored["exploration_ratio"]


def test_a_replay_across_a_room_stops_blind_in_to_mouth_and_goes_on_there(tmp_path, capsys) -> None:  # type: ignore[no-untyped-def]
    # Dropouts in one scan of twenty: ToMouth stops in Blind like every Drive Safe state and
    # resumes by Drive Safe's history, still across the room (not along its wall again).
    maze = tmp_path / "room.yaml"
    body = "".join(f"  {line}\n" for line in ROOM_GRID.splitlines())
    maze.write_text(f"name: room\ncell_size_m: 1.0\nwall_thickness_m: 0.1\ngrid: |\n{body}")
    faults = ("--set", "robot.faults.dropouts.probability=0.05")
    code, explored = _run_json(capsys, str(maze), "--out", str(tmp_path / "explore"), *faults)
    assert code == 0 and explored["solved"] and not explored["collisions"]
    summary = str(tmp_path / "explore" / "summary.json")
    code, replayed = _run_json(capsys, str(maze), "--replay", summary, *faults)
    assert code == 0 and replayed["solved"] and not replayed["collisions"]
    states = replayed["states_visited"]
    around = [states[i - 1 : i + 2] for i, s in enumerate(states) if s == "Blind"]
    assert ["DriveSafe_ToMouth", "Blind", "DriveSafe_ToMouth"] in around
    assert replayed["exploration_ratio"] <= 1.2
