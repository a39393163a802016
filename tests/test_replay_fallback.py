"""A lost replay explores (``machines/decision_making.yaml``'s LostAtCrossing, LostAtDeadEnd,
LostInRoom; ``pico_fsm/behaviour/fallback.py``): the way recorded in one maze is replayed in a
maze that differs from it, and PICO still gets out, without a contact."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from pico_fsm.behaviour.fallback import explore_instead, replan_or_explore, replay_lost
from pico_fsm.behaviour.mapgraph import MapGraph
from pico_fsm.behaviour.mapper import Mapper
from pico_fsm.behaviour.model import Pico
from pico_fsm.behaviour.replay import ReplayError, ReplayPlan
from pico_fsm.messages import Extrema, Percept, Pose
from pico_fsm.run import Session, run_episode
from pico_fsm.sim.maze import load_maze

# A T off the start corridor; both its arms lead round a block to the exit in the top wall.
# Right-first exploring goes right. Below, the same maze with the right arm walled off.
RING = """\
name: {name}
cell_size_m: 1.0
wall_thickness_m: 0.1
grid: |
  o---o   o---o
  |           |
  o   o---o{top}o
  |   |   |   |
  o   o---o   o
  |{t}|
  o---o   o---o
      | ^ |
      o---o
"""


def _maze(tmp_path: Path, name: str, top: str = "   ", t: str = " " * 11) -> Any:
    path = tmp_path / f"{name}.yaml"
    path.write_text(RING.format(name=name, top=top, t=t))
    return load_maze(path)


def _replay_in(explored: Any, replayed: Any, seed: int = 0) -> Any:
    first = run_episode(Session.build(explored, seed=seed)).summary()
    assert first["solved"] and first["mapped_graph"]["exit"] is not None
    return run_episode(
        Session.build(
            replayed,
            seed=seed,
            replay=first["final_map"],
            replay_poses=first["final_map_poses"],
            replay_graph=first["mapped_graph"],
        )
    )


def _fired(episode: Any, name: str) -> int:
    return sum(n for key, n in episode.transitions_fired.items() if key.endswith(name))


def test_a_crossing_without_the_way_s_opening_is_explored_from_and_pico_gets_out(
    tmp_path: Path,
) -> None:
    # The T's right arm is walled off: the crossing is a left corner, the plan's "right" is no
    # opening of it (before: ReplayError, the run ended with reason "error" there).
    episode = _replay_in(_maze(tmp_path, "ring"), _maze(tmp_path, "ring_t", t="       |   "))
    assert _fired(episode, "AtCrossing→AtCrossing") == 1
    assert episode.solved and episode.reason == "exit"
    assert not episode.collisions


def test_a_dead_end_on_the_way_is_explored_from_and_pico_gets_out(tmp_path: Path) -> None:
    # The right arm ends below the top row: the replay meets a dead end on its way.
    episode = _replay_in(_maze(tmp_path, "ring"), _maze(tmp_path, "ring_shut", top="---"))
    assert _fired(episode, "TurnBack→TurnBack") == 1
    assert episode.solved and not episode.collisions


def _plan_with_way() -> ReplayPlan:
    g = MapGraph((0.0, 0.0), start_heading=1)
    g.arrive((0.0, 2.0), 1, [3, 1, 1, 0])
    g.leave(0)
    g.exit_at((3.0, 2.0))
    return ReplayPlan([], graph=g.to_dict())


def _pico(plan: Any, t: float) -> Pico:
    angles = np.linspace(-2.0, 2.0, 9)
    ranges = np.full(angles.size, 5.0)
    percept = Percept(t, Extrema((), ()), ranges, angles, Pose(0.0, 1.0, 0.5))
    return Pico(percept=percept, mapper=plan)


def test_the_plan_is_lost_off_its_way_and_overdue_on_it() -> None:
    plan = _plan_with_way()
    assert plan.way_length_m == pytest.approx(5.0)
    assert not replay_lost(_pico(plan, 10.0))
    # far longer on the way than its 5 m need: 60 s + 12 s/m × 5 m
    assert not replay_lost(_pico(plan, 119.0)) and replay_lost(_pico(plan, 121.0))
    plan.enter_room((5.0, 5.0))  # a room the way does not cross
    assert "room" in plan.lost and replay_lost(_pico(plan, 10.0))
    other = _plan_with_way()
    other.dead_end((0.0, 1.0))
    assert "dead end" in other.lost
    assert not replay_lost(_pico(Mapper(), 1000.0))  # exploring is never lost


def test_explore_instead_puts_an_exploring_mapper_in_the_plan_s_place() -> None:
    plan = _plan_with_way()
    pico = _pico(plan, 5.0)
    assert not replay_lost(pico)
    explore_instead(pico)
    assert pico.mapper is plan  # not lost: nothing changes
    plan.dead_end((0.0, 1.0))
    explore_instead(pico)
    assert pico.mapper is plan  # lost, but replay_lost has not said so this tick
    assert replay_lost(pico)  # as the machine does: the condition finds, the action takes
    explore_instead(pico)
    assert isinstance(pico.mapper, Mapper) and "dead end" in pico.memory.replay_lost
    assert pico.mapper.positions() == [(0.0, 1.0)]  # its start: where PICO is


def _square_loop() -> MapGraph:
    # Node 1 at (0, 2) north of the start; the short way north to node 2 (0, 4), east to node 3
    # (2, 4) and out north (5 m after node 1); the long way east to node 4 (3, 2), north and
    # round a bend west into node 3 (7 m). Exploring drove both.
    g = MapGraph((0.0, 0.0), start_heading=1)
    g.arrive((0.0, 2.0), 1, [3, 1, 1, 0])  # node 1
    g.leave(0)
    g.arrive((3.0, 2.0), 0, [3, 0, 0, 1])  # node 4 (index 2)
    g.leave(1)
    g.arrive((2.0, 4.0), 2, [3, 1, 1, 0])  # node 3 (index 3), from the east
    g.leave(2)
    g.arrive((0.0, 4.0), 2, [3, 0, 0, 1])  # node 2 (index 4)
    g.leave(3)
    g.arrive((0.0, 2.0), 3, [3, 0, 1, 1])  # node 1 again
    g.leave(1)
    g.arrive((0.0, 4.0), 1, [3, 1, 0, 0])
    g.leave(0)
    g.arrive((2.0, 4.0), 0, [3, 0, 0, 1])
    g.leave(1)
    g.exit_at((2.0, 5.0))
    return g


def _pico_at(plan: Any, x: float, y: float, yaw: float, t: float = 30.0) -> Pico:
    angles = np.linspace(-2.0, 2.0, 9)
    percept = Percept(t, Extrema((), ()), np.full(angles.size, 5.0), angles, Pose(x, y, yaw))
    return Pico(percept=percept, mapper=plan)


def test_a_dead_end_on_the_way_is_planned_round_over_the_mapped_graph() -> None:
    plan = ReplayPlan([], graph=_square_loop().to_dict())
    assert plan.way is not None and [h.node for h in plan.way.hops] == [0, 1, 4, 3]
    pico = _pico_at(plan, 0.0, 3.0, math.pi / 2)  # north of node 1, heading into a dead end
    plan.dead_end((0.0, 3.0))
    assert replay_lost(pico)
    replan_or_explore(pico)
    # before: a fresh exploring Mapper that knew nothing of the map took the plan's place
    assert pico.mapper is plan and not plan.lost and plan.replans == 1
    assert [h.node for h in plan.way.hops] == [1, 2, 3]  # back to node 1, the long way round
    plan.dead_end((0.0, 3.0))  # TurnBack begins again with the new way: no news
    assert not plan.lost
    plan.arrive([3, 0, 1, 1], (0.0, 2.0), heading_rad=-math.pi / 2)  # node 1, heading south
    assert plan.choose() == "left"  # east


def test_a_crossing_without_the_way_s_opening_is_planned_round_and_the_budget_is_kept() -> None:
    plan = ReplayPlan([], graph=_square_loop().to_dict())
    plan.arrive([3, 1, 0, 0], (0.0, 2.0), heading_rad=math.pi / 2)  # node 1: north shut
    with pytest.raises(ReplayError):
        plan.choose()
    plan.lose("the crossing should open ahead")  # as choose_direction does
    pico = _pico_at(plan, 0.0, 2.0, math.pi / 2)
    assert replay_lost(pico)
    replan_or_explore(pico, max_replans=1)
    assert pico.mapper is plan and [h.node for h in plan.way.hops] == [1, 2, 3]
    plan.arrive([3, 1, 0, 0], (0.0, 2.0), heading_rad=math.pi / 2)
    assert plan.choose() == "right"
    plan.dead_end((3.0, 3.0))  # lost again: the budget of one replan is spent
    assert replay_lost(pico)
    replan_or_explore(pico, max_replans=1)
    assert isinstance(pico.mapper, Mapper)


def _room_then_square_loop() -> MapGraph:
    # The square loop with the start in a room: PICO spawns at (0, -0.5), follows the room's
    # wall to its mouth at (0, 0.5) and leaves it north to node 1.
    g = MapGraph((0.0, -0.5), start_heading=1)
    g.enter_room((0.0, -0.5), 1, start=True)
    for y in (-0.25, 0.0, 0.25, 0.5):
        g.trace((0.0, y))
    g.leave_room((0.0, 0.5), 1)
    loop = _square_loop()
    for code, xy, heading, leave in [
        ([3, 1, 1, 0], (0.0, 2.0), 1, 0),
        ([3, 0, 0, 1], (3.0, 2.0), 0, 1),
        ([3, 1, 1, 0], (2.0, 4.0), 2, 2),
        ([3, 0, 0, 1], (0.0, 4.0), 2, 3),
        ([3, 0, 1, 1], (0.0, 2.0), 3, 1),
        ([3, 1, 0, 0], (0.0, 4.0), 1, 0),
        ([3, 0, 0, 1], (2.0, 4.0), 0, 1),
    ]:
        g.arrive(xy, heading, code)
        g.leave(leave)
    g.exit_at((2.0, 5.0))
    assert len(g.nodes) == len(loop.nodes) + 1  # the room's mouth besides
    return g


@pytest.mark.parametrize("shut", [True, False])
def test_a_room_met_on_a_passage_of_the_way_shuts_that_passage_for_the_new_way(shut: bool) -> None:
    # On the way's passage north from node 1 PICO comes into a room the way does not cross
    # (the passage runs through it), heading east there. Planned again from the room's mouth
    # with that passage open, the way is the rest of the one that got lost (refused: explored
    # afresh from the room, EMC pick 1 s502258 s0, 1.78 x); shut, it goes round by node 4.
    plan = ReplayPlan([], graph=_room_then_square_loop().to_dict())
    assert plan.way is not None
    graph = plan.graph
    assert graph is not None
    nodes = [graph.nodes[h.node].xy for h in plan.way.hops]
    assert nodes[1:] == [(0.0, 0.5), (0.0, 2.0), (0.0, 4.0), (2.0, 4.0)]
    plan.leave_room((0.0, 0.5), heading_rad=math.pi / 2)
    plan.arrive([3, 1, 1, 0], (0.0, 2.0), heading_rad=math.pi / 2)
    assert plan.choose() == "ahead"
    plan.enter_room((0.3, 3.0), heading_rad=0.0)  # turned east in it: not straight on across
    assert plan.lost_at == "room"
    pico = _pico_at(plan, 0.3, 3.0, 0.0)
    assert replay_lost(pico)
    replan_or_explore(pico, room_shuts_passage=shut)
    if not shut:
        assert isinstance(pico.mapper, Mapper)  # the same way again: refused
        return
    assert pico.mapper is plan and not plan.lost and plan.replans == 1
    round_by_4 = [(0.0, 0.5), (0.0, 2.0), (3.0, 2.0), (2.0, 4.0)]
    assert [graph.nodes[h.node].xy for h in plan.way.hops] == round_by_4
