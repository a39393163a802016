"""The seed's Mapper, exploring: remember the crossings on the way, their explored and dead-end
branches (it follows ``pico_fsm.behaviour.mapping.CrossingMap``, as the replay plan does).

Every crossing is a node ``[current, right, ahead, left]`` (counter-clockwise, in the frame of
the robot arriving at it). ``current`` is 3 (arriving) or 4 (returning from a dead end); the
others are 0 wall, 1 open and unexplored, 2 came from there, 4 open but leads to dead end(s).

    m = Mapper("right_first")
    m.reset(start_xy=(0.0, 0.0))        # the start node [3,0,1,0]
    m.arrive([3, 1, 1, 0], (0.0, 2.0))  # at a crossing centre
    d = m.choose()                      # "right"
    m.turned(d)                         # node rewritten: [3, 1, 0, 2]
    m.dead_end((2.0, 2.0))              # ... that branch ended: 3 -> 4, drive back
    m.arrive([3, 1, 0, 1], (0.0, 2.0))  # back at the node, now [4, 1, 0, 2]

After a turn the node is rewritten as if PICO were arriving back along the branch it took: that
branch becomes ``current`` and the rest rotate with it (a right corner [3,1,0,0] passed becomes
[3,0,0,2]). A node with nothing left to explore is popped when PICO leaves it the way it came,
and the branch of the previous node that led to it becomes 4. So after the exit the array is the
solution path with its dead-end marks, and ``pico_fsm.behaviour.replay.ReplayPlan`` can drive it
again without exploring.

Internally each node keeps its branches by absolute direction (quarter turns counter-clockwise
from the start heading) and the frame it is written in; the observable arrays are those of the
seed. Loops are closed by recognising a crossing on the path by its odometry position
(``pico_fsm.behaviour.loops``); the closing passage is then a dead end at both ends.

Beside the stack, ``Mapper.graph`` (``pico_fsm.behaviour.mapgraph``) records every crossing seen
and every passage driven, popped or not: the summary's ``mapped_graph``, over which a replay
drives the shortest way out.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from pico_fsm.behaviour.loops import XY, LoopClosure, find_revisit
from pico_fsm.behaviour.mapgraph import MapGraph
from pico_fsm.behaviour.mapping import (
    CAME_FROM,
    CURRENT,
    DEAD_END,
    OPEN,
    RETURNING,
    SLOT,
    SLOTS,
    WALL,
    absolute,
    check_code,
    heading_index,
)
from pico_fsm.behaviour.rooms import ROOM_CODE, Mouth, RoomMapping
from pico_fsm.behaviour.strategies import STRATEGIES, Strategy, check_strategy, make_strategy

log = logging.getLogger(__name__)

START_CODE = (CURRENT, WALL, OPEN, WALL)  # the seed: a corridor is a node only at the start

StrategyName = Literal[
    "right_first", "left_first", "straight_first", "first_exit", "balanced", "random"
]

__all__ = ["STRATEGIES", "Mapper", "MapperParams"]


@dataclass(frozen=True)
class MapperParams:
    """The ``mapper`` section: how Decision Making explores and how loops are recognised."""

    strategy: StrategyName = "right_first"  # which unexplored opening to take first
    loop_tolerance_m: float = field(default=0.5, metadata={"min": 0.0})  # revisit radius, m
    # returning: a crossing farther than this from the node returned to was missed going out, m
    return_tolerance_m: float = field(default=0.5, metadata={"min": 0.0})


@dataclass
class _Node:
    cells: list[int]  # branch state by absolute direction: 0, 1, 2, 3 (being explored), 4
    frame: int  # absolute heading of the robot the node is written for
    position: XY | None
    start: bool = False
    room: bool = False  # an open area crossed along its wall (pico_fsm.behaviour.rooms)
    mouths: list[Mouth] = field(default_factory=list)  # a room's branches
    track: list[XY] = field(default_factory=list)  # a room's: where PICO drove in it (odometry)
    current_mouth: int | None = None  # the one being explored
    mouth_turns: int = 0  # a room's: times PICO turned back in a known mouth (skip_mouth)
    pocket_turns: int = 0  # a room's: times PICO turned back at a dead end in the room itself

    def behind(self) -> int:
        return (self.frame + 2) % 4

    def code(self) -> list[int]:
        if self.room:
            return list(ROOM_CODE)
        current = RETURNING if self.cells[self.behind()] == DEAD_END else CURRENT
        return [current] + [self.cells[absolute(self.frame, s)] for s in (1, 2, 3)]

    def is_corridor(self) -> bool:
        open_dirs = [d for d in range(4) if self.cells[d] != WALL]
        return len(open_dirs) == 2 and (open_dirs[1] - open_dirs[0]) == 2


class Mapper(RoomMapping):
    """The node array of the seed's Mapper and the decision among its open branches.

    The runtime calls, as PICO drives: ``arrive`` at every crossing centre (and on the way back
    at the crossing it returns to), ``choose`` then ``turned`` there, and ``dead_end`` when a
    corridor ends. ``heading_rad`` (odometry yaw, same frame as ``reset(start_yaw_rad=...)``) may
    be passed to ``arrive``/``dead_end``; without it the heading is tracked from the turns, which
    suffices where every bend is a node (the seed's corners are).
    """

    def __init__(
        self,
        strategy: str = "right_first",
        rng: np.random.Generator | None = None,
        loop_tolerance_m: float = 0.5,
        return_tolerance_m: float = 0.5,
    ) -> None:
        if not loop_tolerance_m >= 0.0:
            raise ValueError(f"loop_tolerance_m must be >= 0, got {loop_tolerance_m}")
        self.strategy = check_strategy(strategy)
        self.rng = rng
        self.loop_tolerance_m = float(loop_tolerance_m)
        self.return_tolerance_m = float(return_tolerance_m)
        self._strategies: dict[str, Strategy] = {}
        self._strategy(strategy)  # 'random' without a Generator fails here, not mid-run
        self.reset()

    @classmethod
    def from_params(cls, params: MapperParams, rng: np.random.Generator | None = None) -> Mapper:
        return cls(params.strategy, rng, params.loop_tolerance_m, params.return_tolerance_m)

    # -- state -----------------------------------------------------------------------------

    def reset(self, start_xy: XY | None = None, start_yaw_rad: float | None = None) -> None:
        """Forget everything; PICO stands in the start corridor facing ahead.

        ``start_xy`` (odometry at spawn) lets a crossing found right at the spawn replace the
        start node (a start 4-way); without it the start stays a corridor node.
        """
        self._heading = heading_index(start_yaw_rad) if start_yaw_rad is not None else 0
        cells = [WALL] * 4
        cells[absolute(self._heading, SLOT["back"])] = CAME_FROM
        cells[absolute(self._heading, SLOT["ahead"])] = OPEN
        xy = None if start_xy is None else (float(start_xy[0]), float(start_xy[1]))
        self._nodes: list[_Node] = [_Node(cells, self._heading, xy, start=True)]
        self._graph_node: int | None = None  # the graph's node last arrived at (None: none)
        self._awaiting = True  # at the top node's centre, its turn not yet made
        self._returning = False  # driving back to the top node
        self._loop_uturn = False  # at a recognised crossing: must turn back
        self._uturn_node: _Node | None = None  # ... this one
        # Returning, turned back at a deeper crossing (``_passed_on_the_way_back``) on this leg.
        self._turned_at_deeper = False
        # Crossings popped with nothing left to explore: all beyond them led to dead ends.
        self._done: list[_Node] = []
        self._room_pass = ""  # returning to a room, at a crossing on the way: the way on
        self._choice: str | None = None  # decided at the current crossing ...
        self._choice_by = ""  # ... by this strategy
        self.loops: list[LoopClosure] = []
        self.graph = MapGraph(xy, self._heading)  # every crossing seen, every passage driven
        for name in list(self._strategies):
            self._strategies[name] = make_strategy(name, self.rng)

    @property
    def nodes(self) -> list[list[int]]:
        """The node array (``final_map`` in the run summary)."""
        return [n.code() for n in self._nodes]

    @property
    def returning(self) -> bool:
        """True while PICO drives back towards the last node after a dead end."""
        return self._returning

    @property
    def heading(self) -> int:
        """The robot's heading in quarter turns counter-clockwise from the start."""
        return self._heading

    def positions(self) -> list[XY | None]:
        return [n.position for n in self._nodes]

    def poses(self) -> list[list[float] | None]:
        """Per node ``[x, y, frame]``: its odometry position and the heading (quarter turns) its
        code is written for — ``final_map_poses`` in the run summary, for a replay that finds
        the nodes by where they are. None for a node without a position."""
        return [
            None if n.position is None else [n.position[0], n.position[1], n.frame]
            for n in self._nodes
        ]

    # -- events ----------------------------------------------------------------------------

    def arrive(
        self,
        code: tuple[int, int, int, int] | list[int],
        position_xy: XY,
        heading_rad: float | None = None,
    ) -> None:
        """At a crossing centre: push the node, or recognise the one returned to or revisited."""
        self._arrive(code, position_xy, heading_rad)
        self._graph_node = None
        self._graph_arrive(code)

    def see(self, depths: Mapping[int, float], from_xy: XY, **params: float) -> None:
        """The laser at the crossing just arrived at shows the way free ``depths[d]`` m along
        absolute direction ``d``: the graph keeps it (:meth:`MapGraph.see`, ``params``)."""
        node = self._graph_node
        xy = None if node is None else self.graph.nodes[node].xy
        if node is not None and xy is not None and math.dist(xy, from_xy) <= self.loop_tolerance_m:
            self.graph.see(node, depths, from_xy, **params)

    def _arrive(
        self,
        code: tuple[int, int, int, int] | list[int],
        position_xy: XY,
        heading_rad: float | None = None,
    ) -> None:
        arrival = check_code(code)
        if arrival[1:] == (WALL, OPEN, WALL):
            log.debug("mapper: a straight corridor is not a node; ignored")
            return
        xy = (float(position_xy[0]), float(position_xy[1]))
        if self._at_start_crossing(xy):
            self._replace_start(arrival, heading_rad)
            return
        self._settle()
        if heading_rad is not None:
            self._heading = heading_index(heading_rad)
        if self._returning and self._nodes:
            if self._passed_on_the_way_back(arrival, xy):
                return
            if self._missed_on_the_way_out(arrival, xy):
                self._push(arrival, xy, back=DEAD_END, ahead=CAME_FROM)
                self._returning = False
                log.debug("mapper: missed crossing found returning, %s", self._nodes[-1].code())
                return
            if self._nodes[-1].room:  # on the way back into the room: drive on towards it
                ways = [SLOTS[s] for s in (1, 2, 3) if arrival[s] == OPEN]
                self._room_pass = "ahead" if "ahead" in ways or len(ways) != 1 else ways[0]
                self._awaiting, self._choice = True, None
                return
            self._arrive_back(arrival)
            return
        self._returning = False
        known = self._closable(arrival, lambda i, n: n.start and n.is_corridor())
        closure = find_revisit(xy, known, self.loop_tolerance_m)
        if closure is not None:
            self._close_loop(closure)
            return
        done = [n.position if self._same_openings(n, arrival) else None for n in self._done]
        revisit = find_revisit(xy, done, self.loop_tolerance_m)
        if revisit is not None:
            self._into_done(self._done[revisit.node_index])
            return
        self._push(arrival, xy, back=CAME_FROM)
        log.debug("mapper: new node %s at %s", self._nodes[-1].code(), xy)

    def open_seen(self, direction: str) -> None:
        """At the crossing arrived at, the laser sees open space — the way out — through
        ``direction`` (right / ahead / left), an opening of the crossing seen now that its node
        has as a wall: recorded from another spot (returned to from another side, a crossing
        first seen from its corner), the way out was not in view then. It is open now, for
        ``choose`` to prefer (EMC pick 8 s118777: back at the T below the exit, the node
        recorded west of the gap, PICO turned south and explored the rest of the maze first)."""
        if not self._awaiting or self._loop_uturn or self._room_pass or not self._nodes:
            return
        node = self._nodes[-1]
        if node.room or direction not in SLOT or direction == "back":
            return
        d = absolute(node.frame, SLOT[direction])
        if node.cells[d] == WALL:
            node.cells[d] = OPEN
            self._choice = None
            log.debug("mapper: open space seen %s at %s: open", direction, node.code())

    def unexplored(self) -> list[str]:
        """The unexplored openings (right / ahead / left) of the crossing arrived at."""
        if not self._awaiting or self._loop_uturn or self._room_pass or not self._nodes:
            return []
        code = self._nodes[-1].code()
        return [SLOTS[s] for s in (1, 2, 3) if code[s] == OPEN]

    def dead_seen(self, direction: str) -> bool:
        """At the crossing arrived at, the laser shows the unexplored opening ``direction``
        (right / ahead / left) closed: its far wall near, its side walls unbroken up to it
        (:func:`pico_fsm.behaviour.arms.closed_arm`). It is a dead end (4) at once, as if
        driven in and back. Returns whether the opening was so recorded."""
        if not self._awaiting or self._loop_uturn or self._room_pass or not self._nodes:
            return False
        node = self._nodes[-1]
        if node.room or direction not in SLOT or direction == "back":
            return False
        d = absolute(node.frame, SLOT[direction])
        if node.cells[d] != OPEN:
            return False
        node.cells[d] = DEAD_END
        self._choice = None
        log.debug("mapper: dead end seen %s at %s", direction, node.code())
        return True

    def choose(self, strategy: str | None = None, prefer: Sequence[str] = ()) -> str:
        """The direction to take at the current node: an unexplored opening, else back.

        An unexplored opening in ``prefer`` (e.g. one the laser sees open space through: the
        exit) is taken before the strategy's choice (of several, the strategy's among them)."""
        if self._loop_uturn:
            return "back"
        if self._room_pass:
            return self._room_pass
        if not self._awaiting:
            raise RuntimeError("Mapper.choose() called away from a crossing (call arrive first)")
        name = strategy or self.strategy
        if self._choice is not None and self._choice_by == name:
            return self._choice  # asked again at the same crossing: the same answer
        code = self._nodes[-1].code()
        options = [SLOTS[s] for s in (1, 2, 3) if code[s] == OPEN]
        preferred = [d for d in options if d in prefer]
        if len(preferred) == 1:
            choice = preferred[0]
        elif preferred:  # open space through more than one: the strategy among those
            choice = self._strategy(name).choose(preferred)
        elif options:
            choice = self._strategy(name).choose(options)
        else:  # backtracking: the way it first came
            choice = next((SLOTS[s] for s in range(4) if code[s] == CAME_FROM), "back")
        self._choice, self._choice_by = choice, name
        return choice

    def turned(self, direction: str) -> None:
        """The turn was made: rewrite the node in the new frame, or pop it when backtracking."""
        self._turned(direction)
        self.graph.leave(self._heading)

    def _turned(self, direction: str) -> None:
        if direction not in SLOT:
            raise ValueError(f"unknown direction '{direction}'; expected one of {list(SLOTS)}")
        if self._loop_uturn:
            if direction != "back":
                log.warning("mapper: turned %s at a recognised crossing, expected back", direction)
            self._heading = (self._heading + 2) % 4
            self._loop_uturn, self._returning = False, True
            return
        if self._room_pass:  # still returning: back in the room, the mouth's branch ends (4)
            self._room_pass, self._awaiting, self._choice = "", False, None
            return
        if not self._awaiting:
            raise RuntimeError("Mapper.turned() called away from a crossing (call arrive first)")
        node = self._nodes[-1]
        taken = absolute(node.frame, SLOT[direction])
        self._heading = taken
        self._awaiting, self._choice = False, None
        for strat in self._strategies.values():
            strat.taken(direction)
        if node.cells[taken] == CAME_FROM:
            self._pop()
            return
        if node.cells[taken] in (WALL, DEAD_END):
            log.warning("mapper: turned %s into a branch marked %d", direction, node.cells[taken])
        node.cells[taken] = CURRENT
        node.frame = (taken + 2) % 4  # as if arriving back along the branch taken
        log.debug("mapper: turned %s, node now %s", direction, node.code())

    def dead_end(self, position_xy: XY | None = None, heading_rad: float | None = None) -> None:
        """A corridor ended: the branch being explored is a dead end (3 -> 4); PICO turns back."""
        self._settle()
        self.graph.dead_end()
        if heading_rad is not None:
            self._heading = heading_index(heading_rad)
        if self._returning:
            log.warning("mapper: dead end at %s while already returning; ignored", position_xy)
            return
        self._heading = (self._heading + 2) % 4
        if self._nodes and self._nodes[-1].room:
            if self._nodes[-1].current_mouth is None:  # in the room itself (in_room_pocket)
                self._nodes[-1].pocket_turns += 1
            self.room_branch_dead(self._nodes[-1], position_xy)
        elif self._nodes:
            node = self._nodes[-1]
            node.cells[node.behind()] = DEAD_END
            self._drive_back()
        log.debug("mapper: dead end at %s, map %s", position_xy, self.nodes)

    # -- the mapped graph: fed from the events above, read by nothing in here ----------------

    def _graph_arrive(self, code: Sequence[int]) -> None:
        # The crossing PICO is at now: the one a loop closed into, else the top node.
        if tuple(code[1:]) == (WALL, OPEN, WALL):
            return  # a straight corridor is not a node
        node = self._uturn_node if self._loop_uturn and self._uturn_node else self._nodes[-1]
        if node.room:  # on the way back into a room: no crossing of the graph
            self.graph.through_room()
            return
        self._graph_node = self.graph.arrive(
            node.position, self._heading, code, node.start, self.loop_tolerance_m
        )

    def enter_room(self, entry_xy: XY, heading_rad: float | None = None) -> None:
        """In a room (see :meth:`RoomMapping.enter_room`), heading ``heading_rad`` (odometry
        yaw; without it the last known heading): the graph gets the room's mouth."""
        top = self._nodes[-1] if self._nodes else None
        start = top is not None and len(self._nodes) == 1 and top.start and self._awaiting
        heading = self._heading if heading_rad is None else heading_index(heading_rad)
        super().enter_room(entry_xy, heading)
        self.graph.enter_room(entry_xy, heading, self.loop_tolerance_m, start)

    def leave_room(self, mouth_xy: XY, heading_rad: float | None = None) -> None:
        """Out of the room (see :meth:`RoomMapping.leave_room`) heading ``heading_rad``: the
        graph's passage on starts at the mouth."""
        heading = self._heading if heading_rad is None else heading_index(heading_rad)
        super().leave_room(mouth_xy, heading)
        self.graph.leave_room(mouth_xy, heading, self.loop_tolerance_m)

    def mouth_blocked(self, xy: XY) -> bool:
        """See :meth:`RoomMapping.mouth_blocked`: the graph's passage turned back too."""
        blocked = super().mouth_blocked(xy)
        if blocked:
            self.graph.dead_end()
        return blocked

    def at_dead_mouth(
        self, xy: XY, tolerance_m: float | None = None, heading_rad: float | None = None
    ) -> bool:
        """See :meth:`RoomMapping.at_dead_mouth`; ``heading_rad`` odometry yaw."""
        heading = None if heading_rad is None else heading_index(heading_rad)
        return super().at_dead_mouth(xy, tolerance_m, heading)

    def into_dead_mouth(
        self,
        xy: XY,
        heading_rad: float,
        tolerance_m: float | None = None,
        path_rooms: bool = True,
        max_turns: int = 2,
        own_mouths: bool = False,
    ) -> bool:
        """See :meth:`RoomMapping.into_dead_mouth`; ``heading_rad`` odometry yaw."""
        heading = heading_index(heading_rad)
        return super().into_dead_mouth(xy, heading, tolerance_m, path_rooms, max_turns, own_mouths)

    def skip_mouth(self, xy: XY, heading_rad: float, tolerance_m: float | None = None) -> None:
        """See :meth:`RoomMapping.skip_mouth`; ``heading_rad`` odometry yaw."""
        super().skip_mouth(xy, heading_index(heading_rad), tolerance_m)

    def trace(self, xy: XY, sample_m: float = 0.25, join_m: float = 0.0) -> None:
        """PICO is at ``xy`` in a room: the graph's room passage gets the point (tracks
        ``join_m`` apart are joined: :meth:`MapGraph.trace`); the room on top keeps it too, a
        point every ``sample_m``, to be recognised by when entered again by another way."""
        self.graph.trace(xy, sample_m, join_m)
        top = self._nodes[-1] if self._nodes else None
        if top is not None and top.room:
            point = (float(xy[0]), float(xy[1]))
            if not top.track or math.dist(top.track[-1], point) >= sample_m:
                top.track.append(point)

    @property
    def room_target(self) -> None:
        """Exploring crosses rooms along their walls: no mouth to make for."""
        return None

    # -- internals -------------------------------------------------------------------------

    def _strategy(self, name: str) -> Strategy:
        if name not in self._strategies:
            self._strategies[name] = make_strategy(check_strategy(name), self.rng)
        return self._strategies[name]

    def _settle(self) -> None:
        # The runtime moved on without reporting the turn: apply the one decided (or due).
        if self._loop_uturn:
            self.turned("back")
        elif self._awaiting:
            self.turned(self._choice or self.choose())

    def _at_start_crossing(self, xy: XY) -> bool:
        start = self._nodes[0] if len(self._nodes) == 1 else None
        return (
            start is not None
            and start.start
            and self._awaiting
            and start.position is not None
            and math.dist(xy, start.position) <= self.loop_tolerance_m
        )

    def _replace_start(self, arrival: tuple[int, int, int, int], heading_rad: float | None) -> None:
        # PICO spawned in a crossing: the start node is that crossing (e.g. a start 4-way).
        if heading_rad is not None:
            self._heading = heading_index(heading_rad)
        node = self._nodes[0]
        node.cells = [WALL] * 4
        for s in (1, 2, 3):
            node.cells[absolute(self._heading, s)] = arrival[s]
        node.cells[absolute(self._heading, SLOT["back"])] = CAME_FROM
        node.frame = self._heading
        self._choice = None

    def _push(
        self, arrival: tuple[int, int, int, int], xy: XY, back: int, ahead: int | None = None
    ) -> None:
        cells = [WALL] * 4
        for s in (1, 2, 3):
            cells[absolute(self._heading, s)] = arrival[s]
        cells[absolute(self._heading, SLOT["back"])] = back
        if ahead is not None:
            cells[absolute(self._heading, SLOT["ahead"])] = ahead
        self._nodes.append(_Node(cells, self._heading, xy))
        self._awaiting = True

    def _passed_on_the_way_back(self, arrival: tuple[int, int, int, int], xy: XY) -> bool:
        # Returning to the node on top, PICO arrives at a crossing deeper on the path: the way
        # back to it leads through the node on top, so PICO drove past that one unnoticed (Safety
        # in its entry, a corridor of another width driven on through). Turn back to it, still
        # returning — else the crossing was taken for one missed on the way out, and everything
        # beyond it explored again while the node on top kept its unexplored openings.
        top = self._nodes[-1]
        if top.room or top.position is None or self._turned_at_deeper:
            # Once per way back: at a second deeper crossing the way back did not lead through
            # the node on top after all (EMC pick 5 s807940 s0 turned back and forth between
            # two such crossings for 300 s).
            return False
        if math.dist(xy, top.position) <= self.return_tolerance_m:
            return False
        below = len(self._nodes) - 1
        known = self._closable(arrival, lambda i, n: i >= below or n.start)
        closure = find_revisit(xy, known, self.loop_tolerance_m)
        if closure is None:
            return False
        deeper = self._nodes[closure.node_index].position
        if deeper is not None and math.dist(deeper, top.position) < 2 * self.return_tolerance_m:
            # So near the node on top that odometry cannot tell them apart (crossings a small
            # cell apart): taken for one missed on the way out, as before.
            return False
        self._loop_uturn, self._uturn_node = True, self._nodes[closure.node_index]
        self._turned_at_deeper = True
        log.debug(
            "mapper: at node %d returning to the one on top, passed unnoticed: turn back",
            closure.node_index,
        )
        return True

    def _missed_on_the_way_out(self, arrival: tuple[int, int, int, int], xy: XY) -> bool:
        # Returning from a dead end, PICO meets a crossing far from the node it returns to: one
        # it drove through unnoticed on the way out. Straight on leads back to that node (every
        # bend is a node), so it is pushed with ahead = came from, back = dead end; its other
        # openings are explored before returning further. Without a way ahead it cannot be
        # placed: taken for the node returned to, as before.
        top = self._nodes[-1]
        if top.position is None or arrival[SLOT["ahead"]] != OPEN:
            return False
        return math.dist(xy, top.position) > self.return_tolerance_m

    def _same_openings(self, node: _Node, arrival: tuple[int, int, int, int]) -> bool:
        # A crossing popped before, reached again by a loop: entered by one of its openings, and
        # the openings seen are exactly the stored ones (a node recorded wrong is explored again).
        entered = (self._heading + 2) % 4
        seen = {entered} | {absolute(self._heading, s) for s in (1, 2, 3) if arrival[s] == OPEN}
        return seen == {d for d in range(4) if node.cells[d] != WALL}

    def _into_done(self, node: _Node) -> None:
        # A loop into a crossing already popped: everything beyond it led to dead ends, and the
        # way it was first reached by leads back along the path. The passage just driven is a
        # dead end (for a room's mouth: that mouth); PICO turns back.
        top = self._nodes[-1]
        if top.room:
            self.room_branch_dead(top)
        else:
            top.cells[top.behind()] = DEAD_END
        self._loop_uturn, self._uturn_node = True, node
        self._turned_at_deeper = False  # a new way back
        log.debug(
            "mapper: back at the explored crossing %s: turn back, map %s", node.position, self.nodes
        )

    def _closable(
        self, arrival: tuple[int, int, int, int], skip: Callable[[int, _Node], bool]
    ) -> list[XY | None]:
        # The positions of the path's nodes a loop can close into (None for the others): not
        # rooms, not ``skip``-ped, and one of their openings matching what PICO sees.
        return [
            None if n.room or skip(i, n) or not self._could_close(i, arrival) else n.position
            for i, n in enumerate(self._nodes)
        ]

    def _could_close(self, index: int, arrival: tuple[int, int, int, int]) -> bool:
        # A loop closes into a known node only through one of its openings, and the openings
        # seen must match the stored ones (one misread allowed): a new crossing that merely lies
        # near a known one by drifted odometry is not a revisit.
        node = self._nodes[index]
        entered = (self._heading + 2) % 4
        if node.cells[entered] == WALL:
            return False
        seen = {entered} | {absolute(self._heading, s) for s in (1, 2, 3) if arrival[s] == OPEN}
        stored = {d for d in range(4) if node.cells[d] != WALL}
        return len(seen ^ stored) <= 1

    def _arrive_back(self, arrival: tuple[int, int, int, int]) -> None:
        node = self._nodes[-1]
        node.frame = self._heading
        self._returning, self._awaiting, self._choice = False, True, None
        seen = [arrival[s] != WALL for s in (1, 2, 3)]
        stored = [node.cells[absolute(node.frame, s)] != WALL for s in (1, 2, 3)]
        if seen != stored:
            log.warning("mapper: returned to %s but see openings %s", node.code(), arrival)
        log.debug("mapper: back at node %s", node.code())

    def _close_loop(self, closure: LoopClosure) -> None:
        top = self._nodes[-1]
        node = self._nodes[closure.node_index]
        entered = (self._heading + 2) % 4  # the branch of the known node PICO came in by
        between = self._nodes[closure.node_index + 1 : -1]
        if (
            top.room
            and node.cells[entered] == CURRENT
            and all(not n.room and OPEN not in n.cells for n in between)
        ):
            # Out of the room on top back to a node below it by the branch that led there, past
            # the nodes between (none with a way left to explore): the room was left by the way
            # it was entered, its entry recorded where it was not met again (a room beginning
            # right at a corner: EMC pick 9 s721014, the wall track drove back through the
            # corner and the crossing before it). Done with them all, as by the room's
            # came-from mouth; back at that node, its branch 4.
            for n in between:
                if not n.start and n.position is not None:
                    self._done.append(n)
            del self._nodes[closure.node_index + 1 :]
            node.cells[entered] = DEAD_END
            node.frame = self._heading
            self._returning, self._awaiting, self._choice = False, True, None
            log.debug("mapper: room left by the way it was entered: back at %s", node.code())
            return
        # The passage just driven closes a loop: a dead end at this end — for a room on top, the
        # mouth it left by (else that mouth stayed "being explored", and leaving the room by it
        # again closed the same loop again, for ever).
        if top.room:
            self.room_branch_dead(top)
        else:
            top.cells[top.behind()] = DEAD_END
        if node.cells[entered] == OPEN:
            node.cells[entered] = DEAD_END
        elif node is not top:
            log.warning(
                "mapper: loop into branch marked %d of %s", node.cells[entered], node.code()
            )
        self.loops.append(closure)
        self._uturn_node = node
        self._turned_at_deeper = False  # a new way back
        if node is top:  # back where it left: carry on from here as if returned
            node.frame = self._heading
            self._awaiting, self._choice = True, None
        else:
            self._loop_uturn = True
        log.debug("mapper: loop closed at node %d, map %s", closure.node_index, self.nodes)

    def _pop(self) -> None:
        popped = self._nodes.pop()
        log.debug("mapper: popped %s", popped.code())
        if not popped.room and not popped.start and popped.position is not None:
            self._done.append(popped)
        if self._nodes and self._nodes[-1].room:
            self.room_branch_dead(self._nodes[-1])
        elif self._nodes:
            prev = self._nodes[-1]
            prev.cells[prev.behind()] = DEAD_END  # everything beyond it was a dead end
            self._drive_back()
        else:
            self._returning = False  # left through the start's back: explore afresh

    def _drive_back(self) -> None:
        top = self._nodes[-1]
        back = (top.frame + 2) % 4  # abs direction of the dead branch = the way PICO came
        behind_start = (back + 2) % 4
        if top.start and top.is_corridor() and top.cells[behind_start] == CAME_FROM:
            # PICO will drive straight through the start corridor (no crossing to stop at) and
            # on behind the spawn: the start's back is the branch now explored.
            top.cells[behind_start] = CURRENT
            top.frame = back
            self._returning = False
            log.debug("mapper: start corridor turned round, %s", top.code())
            return
        self._returning, self._turned_at_deeper = True, False
