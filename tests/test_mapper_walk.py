"""The Mapper exploring abstract mazes as PICO would: a graph of crossings, noisy odometry.

A tiny walker drives along the graph's passages and feeds the mapper the events the runtime
would (arrive / choose / turned / dead_end). Directions are quarter turns counter-clockwise,
0 = east; a branch maps to (other crossing, branch it enters by), DEAD or EXIT.
"""

from __future__ import annotations

import math
from collections import Counter, deque
from dataclasses import dataclass, field

import numpy as np
import pytest

from pico_fsm.behaviour.mapper import Mapper
from pico_fsm.behaviour.replay import ReplayPlan
from pico_fsm.behaviour.strategies import STRATEGIES

DEAD, EXIT = "dead", "exit"
SLOT = {"back": 0, "right": 1, "ahead": 2, "left": 3}
E, N, W, S = 0, 1, 2, 3

Link = tuple[str, int] | str


@dataclass
class Maze:
    pos: dict[str, tuple[float, float]]
    links: dict[str, dict[int, Link]] = field(default_factory=dict)
    spawn_xy: tuple[float, float] = (0.0, -2.0)
    spawn_heading: int = N
    first: str = "A"  # the crossing ahead of the spawn

    def __post_init__(self) -> None:
        # PICO spawns in a corridor, closed behind, whose end is the first crossing's back
        self.pos.setdefault("spawn", self.spawn_xy)
        self.join("spawn", self.spawn_heading, self.first, (self.spawn_heading + 2) % 4)

    def join(self, a: str, da: int, b: str, db: int) -> None:
        self.links.setdefault(a, {})[da] = (b, db)
        self.links.setdefault(b, {})[db] = (a, da)

    def end(self, a: str, da: int, what: str) -> None:
        self.links.setdefault(a, {})[da] = what

    def code(self, at: str, heading: int) -> list[int]:
        return [3] + [1 if (heading + 2 + s) % 4 in self.links[at] else 0 for s in (1, 2, 3)]

    def openings(self, at: str, heading: int) -> set[str]:
        return {d for d, s in SLOT.items() if (heading + 2 + s) % 4 in self.links[at]}


@dataclass
class Walk:
    solved: bool
    crossings: list[str]  # every crossing centre reached, in order
    turns: list[tuple[str, str]]  # (crossing, direction) at each decision
    dead_ends: int
    traversed: Counter[frozenset[tuple[str, int]]]  # passage -> times driven
    taken: set[tuple[str, int]]  # (crossing, branch) ever driven out of


def walk(
    maze: Maze,
    mapper: Mapper | None = None,
    plan: ReplayPlan | None = None,
    *,
    seed: int = 0,
    drift_sigma_m: float = 0.0,
    yaw: bool = False,
    max_events: int = 400,
) -> Walk:
    """Drive the maze; decisions come from ``mapper`` (exploring) or ``plan`` (replay)."""
    rng = np.random.default_rng(seed)
    drift = np.zeros(2)

    def odometry(xy: tuple[float, float]) -> tuple[float, float]:
        return (xy[0] + drift[0], xy[1] + drift[1])

    def yaw_of(heading: int) -> float | None:
        return heading * math.pi / 2 + rng.normal(0.0, 0.05) if yaw else None

    if mapper is not None:
        mapper.reset(start_xy=maze.spawn_xy, start_yaw_rad=maze.spawn_heading * math.pi / 2)
    links = maze.links
    at, out = "spawn", maze.spawn_heading
    result = Walk(False, [], [], 0, Counter(), set())
    for _ in range(max_events):
        target = links[at][out]
        drift += rng.normal(0.0, drift_sigma_m, 2)  # wheel odometry drifts along each passage
        if target == EXIT:
            result.solved = True
            return result
        if target == DEAD:
            result.dead_ends += 1
            assert mapper is not None, "a replay must not meet a dead end"
            mapper.dead_end(odometry(maze.pos[at]), yaw_of(out))
            heading = (out + 2) % 4  # back along the same passage
            result.traversed[frozenset({(at, out)})] += 1
        else:
            assert isinstance(target, tuple)
            nxt, entered = target
            result.traversed[frozenset({(at, out), (nxt, entered)})] += 1
            at, heading = nxt, (entered + 2) % 4
        result.crossings.append(at)
        if plan is not None:
            # a positioned plan finds its node by where PICO is (odometry) and its heading
            plan.arrive(maze.code(at, heading), odometry(maze.pos[at]), heading * math.pi / 2)
            direction = plan.choose(openings=maze.openings(at, heading))
        else:
            assert mapper is not None
            mapper.arrive(maze.code(at, heading), odometry(maze.pos[at]), yaw_of(heading))
            direction = mapper.choose()
            mapper.turned(direction)
        assert direction in maze.openings(at, heading), (at, direction)
        result.turns.append((at, direction))
        out = (heading + 2 + SLOT[direction]) % 4
        result.taken.add((at, out))
    return result


def solution(maze: Maze) -> list[tuple[str, int, int]]:
    """The shortest path: (crossing, branch arrived by, branch left by), by breadth-first search."""
    start = (maze.first, (maze.spawn_heading + 2) % 4)
    prev: dict[tuple[str, int], tuple[tuple[str, int], int] | None] = {start: None}
    queue = deque([start])
    while queue:
        node, came = queue.popleft()
        for d, link in maze.links[node].items():
            if d == came:
                continue
            if link == EXIT:
                path, cur, leave = [], (node, came), d
                while True:
                    path.append((cur[0], cur[1], leave))
                    back = prev[cur]
                    if back is None:
                        return path[::-1]
                    cur, leave = back
            if isinstance(link, tuple) and link not in prev:
                prev[link] = ((node, came), d)
                queue.append(link)
    raise AssertionError("maze has no exit")


def tree_maze() -> Maze:
    """An EMC-like tree: 4-way, T's, corners, dead ends; exit beyond G and I."""
    m = Maze(pos={"A": (0, 0), "B": (0, 2), "C": (2, 0), "D": (4, 0), "F": (4, 2),
                  "G": (0, 4), "H": (-2, 2), "I": (-2, 4)})  # fmt: skip
    m.end("A", W, DEAD)
    m.join("A", N, "B", S)
    m.join("A", E, "C", W)
    m.end("C", N, DEAD)
    m.end("C", S, DEAD)
    m.join("C", E, "D", W)
    m.join("D", N, "F", S)  # D: a left corner
    m.end("F", N, DEAD)
    m.end("F", E, DEAD)
    m.join("B", N, "G", S)
    m.join("B", W, "H", E)
    m.end("B", E, DEAD)
    for d in (N, W, S):
        m.end("H", d, DEAD)
    m.join("G", W, "I", E)
    m.end("G", E, DEAD)
    m.end("G", N, DEAD)
    m.end("I", N, EXIT)
    m.end("I", W, DEAD)
    return m


def loop_maze() -> Maze:
    """A ring A-C-F-E-A with spurs; the exit is off A, so a right-hand explorer goes round."""
    m = Maze(pos={"A": (0, 0), "C": (2, 0), "F": (2, 2), "E": (0, 2), "G": (0, 4),
                  "H": (-2, 0)})  # fmt: skip
    m.join("A", E, "C", W)
    m.join("C", N, "F", S)
    m.join("F", W, "E", E)
    m.join("E", S, "A", N)
    m.end("C", E, DEAD)
    m.end("F", E, DEAD)
    m.join("E", N, "G", S)
    m.end("G", N, DEAD)
    m.end("G", W, DEAD)
    m.join("A", W, "H", E)
    m.end("H", N, EXIT)
    m.end("H", W, DEAD)
    return m


def double_loop_maze() -> Maze:
    """Two rings sharing a passage (a 2x3 block of cells); exit in the far corner."""
    names = {(x, y): f"N{x}{y}" for x in range(3) for y in range(2)}
    m = Maze(pos={n: (2.0 * x, 2.0 * y) for (x, y), n in names.items()}, first="N00")
    for (x, y), n in names.items():
        if (x + 1, y) in names:
            m.join(n, E, names[(x + 1, y)], W)
        if (x, y + 1) in names:
            m.join(n, N, names[(x, y + 1)], S)
    m.end("N00", W, DEAD)
    m.end("N21", N, EXIT)
    return m


def check_final_map(maze: Maze, result: Walk, final: list[list[int]]) -> None:
    path = solution(maze)
    assert len(final) == len(path) + 1  # the start node, then one node per crossing passed
    assert final[0] == [3, 0, 2, 0]
    for (name, came, left), code in zip(path, final[1:], strict=True):
        assert code[0] == 3, (name, code)  # rewritten after the solution's turn
        for s in (1, 2, 3):
            branch = (left + s) % 4  # the node is written as if arriving back along `left`
            if branch not in maze.links[name]:
                assert code[s] == 0, (name, code)
            elif branch == came:
                assert code[s] == 2, (name, code)
            elif (name, branch) in result.taken:
                assert code[s] == 4, (name, code)  # explored: a dead end, never a 1
            else:
                assert code[s] == 1, (name, code)  # never explored


@pytest.mark.parametrize("strategy", STRATEGIES)
def test_tree_maze_is_explored_to_the_exit_with_dead_end_marks(strategy: str) -> None:
    maze = tree_maze()
    mapper = Mapper(strategy, np.random.default_rng(11), loop_tolerance_m=0.5)
    result = walk(maze, mapper, seed=1, drift_sigma_m=0.03)
    assert result.solved
    assert all(n <= 2 for n in result.traversed.values())  # depth first: each passage twice
    check_final_map(maze, result, mapper.nodes)
    if result.dead_ends:
        assert any(4 in code[1:] or code[0] == 4 for code in mapper.nodes)
    assert not mapper.loops


@pytest.mark.parametrize("yaw", [False, True])
def test_right_first_in_the_tree_meets_dead_ends_and_replay_goes_straight_out(yaw: bool) -> None:
    maze = tree_maze()
    mapper = Mapper("right_first")
    explored = walk(maze, mapper, seed=2, drift_sigma_m=0.03, yaw=yaw)
    assert explored.solved and explored.dead_ends >= 5
    # A and B: left north with their east dead and west unexplored; G: west after two dead
    # ends; I: right to the exit, its west never seen
    assert mapper.nodes == [[3, 0, 2, 0], [3, 1, 2, 4], [3, 1, 2, 4], [3, 2, 4, 4], [3, 1, 0, 2]]
    replay = walk(maze, plan=ReplayPlan(mapper.nodes))
    assert replay.solved and replay.dead_ends == 0
    assert replay.turns == [("A", "ahead"), ("B", "ahead"), ("G", "left"), ("I", "right")]
    assert [n for n, _, _ in solution(maze)] == replay.crossings


@pytest.mark.parametrize("seed", range(8))
def test_random_strategy_solves_and_replays_for_any_seed(seed: int) -> None:
    maze = tree_maze()
    mapper = Mapper("random", np.random.default_rng(seed))
    result = walk(maze, mapper, seed=seed, drift_sigma_m=0.03)
    assert result.solved
    check_final_map(maze, result, mapper.nodes)
    replay = walk(maze, plan=ReplayPlan(mapper.nodes))
    assert replay.solved and replay.crossings == [n for n, _, _ in solution(maze)]


def test_random_strategy_is_deterministic_for_a_seed() -> None:
    runs = []
    for _ in range(2):
        mapper = Mapper("random", np.random.default_rng(42))
        runs.append((walk(tree_maze(), mapper, seed=5).turns, mapper.nodes))
    assert runs[0] == runs[1]


@pytest.mark.parametrize("strategy", STRATEGIES)
@pytest.mark.parametrize("maze_fn", [loop_maze, double_loop_maze])
def test_maze_with_loops_is_solved_without_circling(strategy: str, maze_fn) -> None:  # type: ignore[no-untyped-def]
    maze = maze_fn()
    mapper = Mapper(strategy, np.random.default_rng(3), loop_tolerance_m=0.5)
    result = walk(maze, mapper, seed=4, drift_sigma_m=0.04)
    assert result.solved
    assert all(n <= 2 for n in result.traversed.values()), result.traversed
    assert max(Counter(result.crossings).values()) <= 4  # each crossing: at most once per branch
    replay = walk(maze, plan=ReplayPlan(mapper.nodes))
    assert replay.solved and replay.dead_ends == 0
    assert len(replay.crossings) == len(set(replay.crossings))  # a simple path


@pytest.mark.parametrize("yaw", [False, True])
def test_right_hand_explorer_goes_round_the_ring_and_closes_the_loop(yaw: bool) -> None:
    maze = loop_maze()
    mapper = Mapper("right_first", loop_tolerance_m=0.5)
    result = walk(maze, mapper, seed=6, drift_sigma_m=0.04, yaw=yaw)
    assert result.solved
    assert len(mapper.loops) == 1 and mapper.loops[0].node_index == 1  # A, found again
    assert result.crossings.count("A") == 3  # first visit, loop closed, back from the ring
    # A is left west towards the exit; its north (the ring's closing passage) and east are dead
    assert mapper.nodes == [[3, 0, 2, 0], [3, 2, 4, 4], [3, 1, 0, 2]]
    assert walk(maze, plan=ReplayPlan(mapper.nodes)).turns == [("A", "left"), ("H", "right")]


@pytest.mark.parametrize(
    ("maze_fn", "strategy"), [(loop_maze, "balanced"), (double_loop_maze, "straight_first")]
)
def test_without_loop_recognition_pico_would_circle(maze_fn, strategy: str) -> None:  # type: ignore[no-untyped-def]
    # The tolerance is what breaks the circle: zero never recognises a crossing under drift.
    blind = walk(maze_fn(), Mapper(strategy, loop_tolerance_m=0.0), seed=6, drift_sigma_m=0.04)
    assert not blind.solved and len(blind.crossings) == 400
    seeing = walk(maze_fn(), Mapper(strategy, loop_tolerance_m=0.5), seed=6, drift_sigma_m=0.04)
    assert seeing.solved and len(seeing.crossings) < 30


def test_curved_passage_back_into_the_same_crossing_uses_odometry_yaw() -> None:
    # A passage leaves A east and bends round into A's north: the loop closes at the top node.
    maze = Maze(pos={"A": (0.0, 0.0)})
    maze.join("A", E, "A", N)
    maze.end("A", W, EXIT)
    mapper = Mapper("right_first")
    result = walk(maze, mapper, seed=0, drift_sigma_m=0.02, yaw=True)
    assert result.solved
    assert result.turns == [("A", "right"), ("A", "right")]  # round once, then west
    assert len(mapper.loops) == 1
    assert mapper.nodes == [[3, 0, 2, 0], [3, 2, 4, 4]]


def test_replay_plan_stands_in_for_the_mapper() -> None:
    maze = tree_maze()
    mapper = Mapper("left_first")
    assert walk(maze, mapper, seed=3).solved
    plan = ReplayPlan(mapper.nodes)
    replay = walk(maze, plan)  # type: ignore[arg-type]  # driven through the Mapper's calls
    assert replay.solved and replay.dead_ends == 0
    assert replay.crossings == [n for n, _, _ in solution(maze)]
    assert plan.done and plan.nodes == mapper.nodes


@pytest.mark.parametrize("maze_fn", [tree_maze, loop_maze, double_loop_maze])
def test_positioned_replay_drives_the_solution_by_where_the_nodes_are(maze_fn) -> None:  # type: ignore[no-untyped-def]
    maze = maze_fn()
    mapper = Mapper("right_first", loop_tolerance_m=0.5)
    assert walk(maze, mapper, seed=4, drift_sigma_m=0.03, yaw=True).solved
    plain = walk(maze, plan=ReplayPlan(mapper.nodes))
    positioned = walk(maze, plan=ReplayPlan(mapper.nodes, mapper.poses()), seed=5)
    assert positioned.solved and positioned.dead_ends == 0
    assert positioned.turns == plain.turns
