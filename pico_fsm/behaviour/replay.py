"""The replay plan: drive a stored way out again, without exploring (``pico-fsm run --replay``).

A :class:`ReplayPlan` stands in for the exploring Mapper in ``Pico.mapper`` (both follow
``pico_fsm.behaviour.mapping.CrossingMap``): at each crossing Decision Making arrives at, it
answers the direction the stored solution took there. The solution is the shortest way over the
summary's ``mapped_graph`` (``pico_fsm.behaviour.mapgraph``) when it has an exit edge, else the
tree path of ``final_map``; ``pico_fsm.behaviour.map_summary`` reads them from a run summary.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, replace

from pico_fsm.behaviour.geometry import line_offsets
from pico_fsm.behaviour.loops import XY, LoopClosure, find_revisit
from pico_fsm.behaviour.mapgraph import ACROSS, MapGraph, Way
from pico_fsm.behaviour.mapping import (
    CAME_FROM,
    CURRENT,
    DEAD_END,
    OPEN,
    RETURNING,
    SLOTS,
    WALL,
    absolute,
    check_code,
    heading_index,
)

log = logging.getLogger(__name__)

__all__ = ["ReplayError", "ReplayPlan", "ReplayStep", "RoomTarget"]


@dataclass
class RoomTarget:
    """A room to cross, from where PICO comes in to the mouth it leaves by, along what exploring
    drove there (odometry): ``track`` from the mouth entered by (``entry_heading`` into the
    room), a crossing exploring passed on the room's track (``entry_heading``: the way arrives
    at it so) or the spawn (``entry_heading`` None) to the mouth to make for, ``out`` the heading
    its corridor leaves the room by (quarter turns). ``reached``: the track's last point PICO
    has come near, ``aim``: the one it makes for (``drive_to_mouth`` moves them on)."""

    track: tuple[XY, ...]
    entry_heading: int | None
    out: int
    reached: int = 0
    aim: int = 0
    order: int = 0  # the hop of the way it leaves the room at
    mouth: bool = True  # False: the track ends at a crossing it passed (no corridor before it)
    # A mouth whose corridor turns on the way: (where it turns, the heading after the turn, how
    # far the mouth is from there, how much longer the passage to the next node is than that
    # L-shape), for ``bend_mouth``; None: it leads straight on to the next node (or is none).
    bend: tuple[XY, int, float, float] | None = None
    looked: bool = False  # ToMouth has turned to see the way's later rooms from here
    first: int = 0  # the hop of the way it enters the room at
    safeties: int = 0  # Safety interruptions ToMouth has taken into account (its aim reset)

    @property
    def entry_xy(self) -> XY:
        return self.track[0]

    @property
    def xy(self) -> XY:
        return self.track[-1]


class ReplayError(Exception):
    """The crossings met while replaying do not match the stored solution."""


@dataclass(frozen=True)
class ReplayStep:
    direction: str  # the direction the solution took, in the frame of the robot arriving
    openings: frozenset[str]  # the openings the node had (besides the one arrived from)


def _taken_slot(code: Sequence[int]) -> int:
    """The slot of the branch a final-map node's solution leaves by (in the node's frame)."""
    if code[0] == CURRENT:
        return 0  # rewritten after the turn: the branch taken is 'current'
    return next(s for s in (1, 2, 3) if code[s] == OPEN)


def _replay_step(i: int, code: Sequence[int]) -> ReplayStep | None:
    if len(code) != 4 or any(not isinstance(v, int) or not 0 <= v <= 4 for v in code):
        raise ValueError(f"final_map node {i}: expected 4 codes 0..4, got {code!r}")
    if code[0] not in (CURRENT, RETURNING):
        raise ValueError(f"final_map node {i}: current must be 3 or 4, got {list(code)}")
    if code[1] == WALL and code[3] == WALL and code[2] != WALL:
        return None  # the start corridor: not a crossing PICO will stop at
    came = [s for s in (1, 2, 3) if code[s] == CAME_FROM]
    if i == 0 and not came and OPEN not in code[1:]:
        # The start node with neither a way it came by nor an open one (rewritten while loops
        # were closed round it): PICO starts there, never arrives at it: nothing to replay.
        return None
    if len(came) != 1:
        raise ValueError(f"final_map node {i}: {list(code)} has no single came-from (2) branch")
    if code[0] != CURRENT and [code[s] for s in (1, 2, 3)].count(OPEN) != 1:
        raise ValueError(f"final_map node {i}: {list(code)} has no single solution branch")
    target = _taken_slot(code)
    c = came[0]
    openings = frozenset(SLOTS[(s - c) % 4] for s in range(4) if code[s] != WALL and s != c)
    return ReplayStep(SLOTS[(target - c) % 4], openings)


class ReplayPlan:
    """Drive a stored solution: at each successive real crossing, the direction it took.

    ``choose(openings)`` at each crossing gives the next direction. A ReplayPlan follows
    :class:`~pico_fsm.behaviour.mapping.CrossingMap` as the exploring Mapper does, so the
    runtime can swap one for the other: then ``choose`` is the same until the next ``arrive``;
    the room calls are no-ops (rooms are crossed as Drive Safe crosses them).

    With ``poses`` (``Mapper.poses()``, the summary's ``final_map_poses``) and the position and
    heading passed to ``arrive``, a crossing is matched to the node stored within
    ``loop_tolerance_m`` of it, and PICO leaves it by the same absolute direction the solution
    took; a crossing with no node there is one exploring drove through uncounted (it went on
    ahead). Exploring and replaying then need not see exactly the same crossings — a crossing
    missed once, or a detour exploring made, does not throw the sequence out.

    With ``graph`` (``Mapper.graph``, or the summary's ``mapped_graph`` dict) that has an exit
    edge, the positioned steps are those of the shortest way over the graph instead of the
    tree path in ``final_map``: each crossing on it is left by the heading the way leaves it by.

    Where the maze is not as the plan has it (a crossing without the way's opening, a dead end
    or a room off the way, a room's shortcut given up) the plan is ``lost``: Decision Making
    then explores from there (``pico_fsm.behaviour.fallback``).
    """

    def __init__(
        self,
        final_map: Iterable[Sequence[int]],
        poses: Sequence[Sequence[float] | None] | None = None,
        loop_tolerance_m: float = 0.5,
        graph: MapGraph | Mapping[str, object] | None = None,
    ) -> None:
        codes = [list(code) for code in final_map]
        self.final_map = codes
        self.loop_tolerance_m = float(loop_tolerance_m)
        self.return_tolerance_m = 0.5  # CrossingMap's; a replay never returns
        self.mouth_along_m = 0.0  # CrossingMap's; a replay knows no dead mouths
        self.track_tolerance_m = 0.0  # CrossingMap's; a replay recognises rooms by its plan
        if not (graph is None or isinstance(graph, Mapping | MapGraph)):
            raise ValueError(f"mapped_graph: expected a dict, got {type(graph).__name__}")
        self.graph = MapGraph.from_dict(graph) if isinstance(graph, Mapping) else graph
        self.way = self.graph.shortest_way() if self.graph is not None else None
        self.start_direction = "ahead"
        self.rooms: list[RoomTarget] = []  # the rooms the way crosses, in order
        self._stops: list[tuple[int, XY]] = []  # (hop, position) the way passes, in order
        self._by_position: list[_PositionedStep] | None = None
        self.steps: list[ReplayStep] = []
        self.blocked: set[tuple[int, int]] = set()  # (node, heading left by) found shut
        self.replans = 0  # times the way was planned again from where PICO was (``replan``)
        self.since_t = 0.0  # when the way being driven was planned, simulated s
        self._planned_round: list[XY] = []  # dead ends the way was planned again at
        self._ways: list[tuple[int, ...]] = []  # the nodes of every way followed
        if self.graph is not None and self.way is not None:  # the tree path is not needed
            self._follow(self.graph, self.way)
        else:
            if self.graph is not None:
                log.debug("replay: the mapped graph has no way to an exit; the tree path instead")
            steps = [_replay_step(i, code) for i, code in enumerate(codes)]
            self.steps = [s for s in steps if s is not None]
            self._by_position = (
                _positioned_steps(codes, steps, poses) if poses is not None else None
            )
            # A start corridor whose ahead was a dead end was left through its back.
            if codes and steps[0] is None and codes[0][2] == DEAD_END:
                self.start_direction = "back"
        self.loops: list[LoopClosure] = []  # a replay explores nothing
        self.reset()

    def reset(self, start_xy: XY | None = None, start_yaw_rad: float | None = None) -> None:
        self._next = 0
        self._arrived: frozenset[str] | None = None  # openings of the crossing arrived at
        self._shown: frozenset[str] | None = None  # ... and of the last one, after the turn
        self._arrived_at: tuple[XY, int] | None = None  # where, and heading (quarter turns)
        self._used: set[int] = set()  # positioned steps already driven
        self._current: ReplayStep | None = None
        self._rooms_used: set[int] = set()  # rooms crossed (or given up)
        self._progress = -1  # the last hop of the way driven (matched or crossed)
        self._room_target: RoomTarget | None = None
        self._lost = ""  # why the plan cannot be followed any more ("": it can)
        self.lost_at = ""  # ... at a "crossing", a "dead end" or in a "room"
        self._straight: set[int] = set()  # hops a room on the passage to was crossed straight to

    def _follow(self, graph: MapGraph, way: Way) -> None:
        self.way = way
        self._ways.append(tuple(h.node for h in way.hops))
        self._by_position = _way_steps(graph, way)
        self.rooms = _room_targets(graph, way)
        self._stops = _way_stops(graph, way)
        self.steps = [p.step for p in self._by_position]

    def replan(
        self,
        xy: XY,
        heading_rad: float,
        within_m: float,
        room_within_m: float,
        t: float,
        room_shuts_passage: bool = False,
    ) -> bool:
        """Lost (``lost_at``), plan the way again over the mapped graph from where PICO is, at
        ``xy`` heading ``heading_rad`` (simulated time ``t``): from the crossing's node (its
        headings the laser does not show open now are shut), the node the dead end's passage
        left (that passage is shut), both at most ``within_m`` away (off the passage's line), or
        in a room from its node nearest PICO, at most ``room_within_m`` away (to the way's mouth
        at once; ``room_shuts_passage``: the way's corridor passage PICO was on when it came
        into the room is shut — it leads through that room, not as exploring recorded it).
        False (the plan stays lost): no such node, or no way out from it that avoids what was
        found shut."""
        if self.graph is None or not self._lost:
            return False
        g, heading, at = self.graph, heading_index(heading_rad), self.lost_at
        arrives: int | None = heading
        if at == "crossing":
            node = g.nearest_node(xy, within_m, room=False)
            if node is not None and self._shown is not None:
                open_now = {absolute(heading, SLOTS.index(d)) for d in self._shown if d != "back"}
                self.blocked.update((node, d) for d in range(4) if d not in open_now)
                self.blocked.discard((node, (heading + 2) % 4))  # back the way it came is open
        elif at == "dead end":
            node = self._behind(xy, heading, within_m)
            if node is not None:
                self.blocked.add((node, heading))
                arrives = (heading + 2) % 4
        else:
            node, arrives = g.nearest_node(xy, room_within_m, room=True), None
            # The corridor passage of the way PICO was driving led into a room off the way:
            # that passage runs through the room (exploring drove it round the room, or its
            # ends' positions are off). Planned again with it open, the way was the rest of the
            # one that got lost, refused, and the replay explored afresh from the room (EMC
            # pick 1 s502258 s0: 1.78 x; 1.56 with it shut).
            on = self._passage_on()
            if room_shuts_passage and on is not None:
                self.blocked.add(on)
        way = None if node is None else g.shortest_way(node, arrives, frozenset(self.blocked))
        if way is None:
            log.debug("replay: no way out from %s avoiding %s", _fmt(xy), sorted(self.blocked))
            return False
        nodes = tuple(h.node for h in way.hops)
        if any(old[len(old) - len(nodes) :] == nodes for old in self._ways):
            # the rest of a way driven already, where the plan got lost: lost the same way again
            # (a room off the way shuts nothing; EMC pick 1 s502258 s0: round the same loop
            # into the same room twice more, 1.78 -> 2.90 x)
            log.debug("replay: the way from node %d is one that got lost already", nodes[0])
            return False
        arrived, arrived_at, shown = self._arrived, self._arrived_at, self._shown
        self._follow(g, way)
        self.reset()
        self._arrived, self._arrived_at, self._shown = arrived, arrived_at, shown
        self.replans += 1
        self.since_t = t  # (reset() has cleared why it was lost)
        if at == "dead end":
            self._planned_round.append(xy)
        if arrives is None:  # in the room: from here to the way's mouth (or along the room) now
            mouth = g.nodes[way.hops[0].node].xy
            assert mouth is not None
            if self.rooms and self.rooms[0].first == 0:
                self.cross_room(0)
                assert self._room_target is not None
                track = (xy, *self._room_target.track)
                self._room_target = replace(self._room_target, track=track)
            else:
                hop = way.hops[0]
                self._room_target = RoomTarget((xy, mouth), None, hop.leaves, order=0)
        log.debug("replay: planned again from node %d at %s, %.1f m", node, _fmt(xy), way.length_m)
        return True

    def _passage_on(self) -> tuple[int, int] | None:
        # (node, heading left by) of the way's corridor passage being driven: from the last hop
        # driven, reached by a corridor (None: none yet, or a room's crossing to or from it —
        # its mouth's corridor, not a passage between two crossings).
        if self.way is None or not 0 <= self._progress < len(self.way.hops):
            return None
        hop = self.way.hops[self._progress]
        if ACROSS in (hop.leaves, hop.enters) or self._progress == 0:
            return None
        return hop.node, hop.leaves

    def _behind(self, xy: XY, heading: int, within_m: float) -> int | None:
        # The placed node nearest behind ``xy`` on the line of ``heading`` (at most
        # ``within_m`` off it): the node the passage that ended in a dead end left.
        assert self.graph is not None
        best: tuple[float, int] | None = None
        for i, n in enumerate(self.graph.nodes):
            if n.xy is None:
                continue
            along, across = line_offsets(n.xy, xy, heading * (0.5 * math.pi))
            if along < 0.0 and abs(across) <= within_m and (best is None or -along < best[0]):
                best = (-along, i)
        return None if best is None else best[1]

    @property
    def lost(self) -> str:
        """Why the plan can no longer be followed ("" while it can): a crossing without the
        way's opening, a dead end or a room off the way, the shortcut across a room given up.
        Decision Making then explores from where PICO is (``replay_lost``)."""
        return self._lost

    def lose(self, why: str, at: str = "crossing") -> None:
        """The plan cannot be followed any more (the first reason is kept), ``at`` a
        "crossing", a "dead end" or in a "room" (``lost_at``, where ``replan`` plans from)."""
        if not self._lost:
            log.debug("replay: lost, %s", why)
            self._lost = why
            self.lost_at = at

    @property
    def way_length_m(self) -> float | None:
        """The length of the way over the mapped graph (None: the tree path is driven)."""
        return None if self.way is None or self._by_position is None else self.way.length_m

    @property
    def nodes(self) -> list[list[int]]:
        return [list(code) for code in self.final_map]

    @property
    def returning(self) -> bool:
        return False

    @property
    def returning_to_room(self) -> bool:
        return False

    def in_room_pocket(self, max_turn_backs: int = 1) -> bool:
        return False  # a replay's dead end is its way lost (LostAtDeadEnd), wherever it is

    @property
    def done(self) -> bool:
        return self._next >= len(self.steps)

    @property
    def remaining(self) -> int:
        return len(self.steps) - self._next

    def arrive(
        self,
        code: tuple[int, int, int, int] | list[int],
        position_xy: XY | None = None,
        heading_rad: float | None = None,
    ) -> None:
        arrival = check_code(code)
        self._arrived = frozenset({"back"} | {SLOTS[s] for s in (1, 2, 3) if arrival[s]})
        self._shown = self._arrived  # (kept past ``turned``: what ``replan`` finds shut)
        self._arrived_at = None
        if position_xy is not None and heading_rad is not None:
            xy = (float(position_xy[0]), float(position_xy[1]))
            self._arrived_at = (xy, heading_index(heading_rad))
        self._current = None

    def see(self, depths: Mapping[int, float], from_xy: XY, **params: float) -> None:
        """A replay maps nothing."""

    def open_seen(self, direction: str) -> None:
        """A replay follows its plan (open space ahead of it ends the run anyway)."""

    def mouth_blocked(self, xy: XY) -> bool:
        """A replay explores no mouths."""
        return False

    def choose(
        self,
        strategy: str | None = None,
        openings: Iterable[str] | None = None,
        prefer: Sequence[str] = (),
    ) -> str:
        """The next direction; ``openings`` (if given) must contain it, else ReplayError.

        Same call as :meth:`Mapper.choose` (strategy and prefer are ignored: the plan decides)."""
        if self._current is not None:
            return self._current.direction
        seen = set(openings) if openings is not None else self._arrived
        if self._by_position is not None and self._arrived_at is not None:
            return self._choose_by_position(seen)
        if self.done:
            raise ReplayError(f"replay: more crossings than the {len(self.steps)} stored")
        step = self.steps[self._next]
        if seen is not None and step.direction not in seen:
            raise ReplayError(
                f"replay: crossing {self._next + 1} should open {step.direction},"
                f" but the openings are {sorted(seen)}"
            )
        self._next += 1
        if self._arrived is not None:
            self._current = step
        return step.direction

    def _choose_by_position(self, seen: set[str] | frozenset[str] | None) -> str:
        assert self._by_position is not None and self._arrived_at is not None
        xy, heading = self._arrived_at
        unused = [None if i in self._used else p.xy for i, p in enumerate(self._by_position)]
        found = find_revisit(xy, unused, self.loop_tolerance_m)  # as exploring recognises nodes
        if found is None:
            toward = next((p for order, p in self._stops if order > self._progress), None)
            return self._take(ReplayStep(_way_on(xy, seen, heading, toward), frozenset()))
        i = found.node_index
        self._used.add(i)
        self._next = len(self._used)
        self._progress = max(self._progress, self._by_position[i].order)
        direction = SLOTS[(self._by_position[i].taken - heading - 2) % 4]
        if seen is not None and direction not in seen:
            raise ReplayError(
                f"replay: the crossing at ({xy[0]:.2f}, {xy[1]:.2f}) m should open {direction},"
                f" but the openings are {sorted(seen)}"
            )
        return self._take(ReplayStep(direction, self._by_position[i].step.openings))

    def turn_due(
        self,
        xy: XY,
        heading_rad: float,
        reach_m: float,
        ahead_m: float = 0.02,
        only_seen: bool = True,
    ) -> tuple[int, str] | None:
        """(step, direction) of the way's next turn at a node only seen (where exploring drove
        through a crossing uncounted, which a replay may not stop at either) when PICO, heading
        ``heading_rad``, is at it: at most ``ahead_m`` short of it along the heading, at most
        ``reach_m`` past it or off to the side; None: none. (By straight distance a turn began up
        to ``reach_m`` early, off the new corridor's middle: in a 0.8 m corridor, into its wall.)
        ``only_seen`` False: at any node of the way it turns at (Enter Crossing found no centre
        where the plan has one)."""
        if self._by_position is None:
            return None
        heading = heading_index(heading_rad)
        cos_h, sin_h = math.cos(heading_rad), math.sin(heading_rad)
        for i, p in enumerate(self._by_position):
            if i in self._used or (only_seen and not p.by_position):
                continue
            dx, dy = p.xy[0] - xy[0], p.xy[1] - xy[1]
            along, across = dx * cos_h + dy * sin_h, abs(dy * cos_h - dx * sin_h)
            if along > ahead_m or along < -reach_m or across > reach_m:
                continue
            direction = SLOTS[(p.taken - heading - 2) % 4]
            if direction != "ahead":
                return i, direction
        return None

    def take_turn(self, step: int) -> None:
        """The turn of ``turn_due`` is being made."""
        assert self._by_position is not None
        self._used.add(step)
        self._next = len(self._used)
        self._progress = max(self._progress, self._by_position[step].order)

    def _take(self, step: ReplayStep) -> str:
        if self._arrived is not None:
            self._current = step
        return step.direction

    def turned(self, direction: str) -> None:
        if self._current is not None and direction != self._current.direction:
            log.warning("replay: turned %s, the plan says %s", direction, self._current.direction)
        self._current = None
        self._arrived = None

    def dead_end(self, position_xy: XY | None = None, heading_rad: float | None = None) -> None:
        # The solution has no dead end: PICO is off the way (a room crossed along its wall
        # since its shortcut failed, a turn taken wrong) or misread a crossing. One the way was
        # planned again at (TurnBack begins again with the new way) is no news.
        if position_xy is not None and find_revisit(
            (float(position_xy[0]), float(position_xy[1])),
            self._planned_round,
            self.loop_tolerance_m,
        ) is not None:
            self._current = None
            return
        self.lose(f"a dead end at {_fmt(position_xy)}, off the way", at="dead end")
        self._current = None

    @property
    def room_target(self) -> RoomTarget | None:
        """The room being crossed and the mouth to make for (None: follow the wall)."""
        return self._room_target

    def enter_room(self, entry_xy: XY, heading_rad: float | None = None) -> None:
        """In a room: the way's next room entered within twice ``loop_tolerance_m`` of
        ``entry_xy`` is crossed straight to its mouth; on a straight passage of the way,
        straight on across it to the passage's far node; else the plan is lost."""
        if self._room_target is not None:
            return  # still crossing it (back from Safety)
        xy = (float(entry_xy[0]), float(entry_xy[1]))
        unused = [None if i in self._rooms_used else r.entry_xy for i, r in enumerate(self.rooms)]
        found = find_revisit(xy, unused, 2.0 * self.loop_tolerance_m)
        if found is not None:
            self.cross_room(found.node_index)
        elif not self._straight_on(xy, heading_rad):
            self.lose(f"a room at {_fmt(xy)} the way does not cross", at="room")

    def _straight_on(self, xy: XY, heading_rad: float | None) -> bool:
        # A room on a straight passage of the way (one exploring only saw, down an opening's
        # view, through an open area it never entered): straight across it to the passage's
        # far node, as a room's track ending at a crossing is driven (else lost in it, and the
        # replay explored from there: EMC pick 1 s276891, 1.9-3.0 x).
        if heading_rad is None or self.way is None or self._by_position is None:
            return False
        toward = next(((o, p) for o, p in self._stops if o > self._progress), None)
        if toward is None or toward[0] >= len(self.way.hops):
            return False
        order, stop = toward
        hop, before = self.way.hops[order], self.way.hops[order - 1]
        if order in self._straight or before.leaves != hop.enters:
            return False  # once per passage, and a corridor's (not after a room given up)
        heading = heading_index(heading_rad)
        if hop.enters != heading:
            return False
        # On to the far end of the straight run the stop begins: the way's next stops it goes
        # straight through on this line, up to the one it turns at (or its last before the
        # exit). Enter Crossing passed them unresolved before it took this for a room: the
        # first one lay behind PICO by then, and ToMouth turned back to it and round the
        # crossing's side branch until its shortcut failed (EMC pick 4 s607355 s1, not out).
        run: list[tuple[int, XY]] = []
        stops = dict(self._stops)
        while order < len(self.way.hops) and order in stops:
            hop = self.way.hops[order]
            along, across = line_offsets(stops[order], xy, heading * (0.5 * math.pi))
            if hop.enters != heading or abs(across) > self.loop_tolerance_m:
                break
            run.append((order, stops[order]))
            if hop.leaves != heading:
                break  # it turns here (or crosses a room from here)
            order += 1
        if not run:
            return False
        order, stop = run[-1]
        if line_offsets(stop, xy, heading * (0.5 * math.pi))[0] <= 0.0:
            return False
        hop = self.way.hops[order]
        out = heading if hop.leaves == ACROSS else hop.leaves
        orders = {o for o, _ in run}
        self._straight.update(orders)
        self._room_target = RoomTarget((xy, stop), None, out, order=order, mouth=False)
        self._progress = max(self._progress, order)
        for i, p in enumerate(self._by_position):
            if p.order in orders:
                self._used.add(i)  # passed on the way across; its turn is made at its end
        log.debug("replay: straight across the room at %s to %s", _fmt(xy), _fmt(stop))
        return True

    def room_due(
        self,
        xy: XY,
        heading_rad: float,
        past_m: float,
        max_along_m: float,
        max_off_m: float,
        max_heading_deg: float,
        near_m: float = 0.0,
    ) -> int | None:
        """The way's room (index) PICO, heading ``heading_rad``, has come into by the mouth
        exploring entered it by — ``past_m`` to ``max_along_m`` past that mouth along the way
        in, within ``max_off_m`` of its line and ``max_heading_deg`` of its heading, or within
        ``near_m`` of the mouth heading any way (turned in a bend there) — and not crossed
        yet, with no turn of the way before it still to make; None: none (a start room, whose
        spawn is no mouth, never is). Asked from the corridor states only: a room being crossed
        then is one ToMouth was left for BackOff, not out by its mouth (EMC pick 5 s652369:
        backed off twice in the start room, that room stayed the target, the way's next room
        was never due, and the replay drove round a loop beside it: 1.51 x)."""
        for i, room in enumerate(self.rooms):
            if i in self._rooms_used or room.entry_heading is None or self._turns_before(room):
                continue
            axis = room.entry_heading * 0.5 * math.pi
            off = math.remainder(heading_rad - axis, 2.0 * math.pi)
            dx, dy = xy[0] - room.entry_xy[0], xy[1] - room.entry_xy[1]
            along = dx * math.cos(axis) + dy * math.sin(axis)
            across = -dx * math.sin(axis) + dy * math.cos(axis)
            if math.hypot(dx, dy) <= near_m or (
                past_m <= along <= max_along_m
                and abs(across) <= max_off_m
                and abs(off) <= math.radians(max_heading_deg)
            ):
                return i
        return None

    def _turns_before(self, room: RoomTarget) -> bool:
        # The way turns (or crosses a room) at a hop after the last one driven and before the
        # one it enters ``room`` at: PICO is not on the way into it yet, whatever its position
        # says. Straight after a corner, 1.2 m past a crossing of the way (a room's entry)
        # five turns further on, through the wall between: ToMouth drove at the wall, Safety
        # four times, ShortcutFailed, lost (EMC pick 8 s987299 s0: 3.20 x).
        if self.way is None:
            return False
        for hop in self.way.hops[self._progress + 1 : room.first]:
            if hop.enters is not None and (hop.leaves != hop.enters or hop.leaves == ACROSS):
                return True
        return False

    def cross_room(self, index: int) -> None:
        """Cross the way's room ``index`` (``room_due``) to its mouth now."""
        self._rooms_used.add(index)
        self._room_target = replace(self.rooms[index], reached=0, aim=0)
        self._progress = max(self._progress, self._room_target.order)
        log.debug("replay: across the room at %s to its mouth", self._room_target.entry_xy)

    def room_ahead(self) -> list[tuple[int, int, XY]]:
        """(room, track index, point) of the way's next room when the next place the way
        passes is where it is entered (no crossing to turn at before it; not the start room):
        what ``cross_room_from`` can cut across to (its first point, the node entered by, and
        its mouth end not included). Asked from the corridor states only (a room being crossed
        then was left for BackOff: ``room_due``)."""
        toward = next((o for o, _ in self._stops if o > self._progress), None)
        for i, room in enumerate(self.rooms):
            if i in self._rooms_used or room.first != toward or room.first == 0:
                continue
            return [(i, j, xy) for j, xy in enumerate(room.track[1:-1], start=1)]
        return []

    def cross_room_from(self, room: int, point: int) -> None:
        """Cross the way's room ``room`` (``room_ahead``) now, straight to its point ``point``
        and on along its track to its mouth."""
        self.cross_room(room)
        assert self._room_target is not None
        self._room_target.reached = self._room_target.aim = point

    def later_points(self) -> list[tuple[int, int, XY]]:
        """(room, track index, point) of the way's rooms after the one being crossed, not
        crossed yet, in the way's order: what ``jump_to`` can cut across to (their first point,
        the mouth entered by, and their mouth end not included)."""
        target = self._room_target
        if target is None:
            return []
        return [
            (i, j, xy)
            for i, room in enumerate(self.rooms)
            if i not in self._rooms_used and room.order > target.order
            for j, xy in enumerate(room.track[1:-1], start=1)
        ]

    def later_rays(self, step_m: float, margin_m: float) -> list[tuple[int, int, XY]]:
        """(positioned step, k, point) of the crossings of the way after the room being
        crossed, not passed yet, that the way goes straight on through: each crossing (k 0),
        and every ``step_m`` along what exploring saw free from it down each opening (k 1, 2,
        ...: up to ``margin_m`` short of the depth seen), in the way's order — what
        ``jump_to_node`` can cut across to (straight there, then along the view to the
        crossing: free, as exploring's laser showed it)."""
        target = self._room_target
        if target is None or self._by_position is None or self.graph is None or self.way is None:
            return []
        out: list[tuple[int, int, XY]] = []
        for i, p in enumerate(self._by_position):
            if i in self._used or p.order <= target.order or p.by_position:
                continue
            if p.step.direction != "ahead":
                # a crossing the way turns at: handed over to Normal on it, heading the new way
                # before Drive Safe had seen the crossing, EnterCrossing misread it and the
                # replay went round a loop (EMC pick 5 s527980 s0: 1.99 x; 1.00 without)
                continue
            node = self.graph.nodes[self.way.hops[p.order].node]
            out.append((i, 0, p.xy))
            for d, depth in sorted(node.seen.items()):
                c, s = math.cos(d * 0.5 * math.pi), math.sin(d * 0.5 * math.pi)
                for k in range(1, int((depth - margin_m) / step_m) + 1):
                    out.append((i, k, (p.xy[0] + k * step_m * c, p.xy[1] + k * step_m * s)))
        return out

    def step_order(self, step: int) -> int:
        """The hop of the way positioned step ``step`` is at."""
        assert self._by_position is not None
        return self._by_position[step].order

    def _skip_to(self, order: int, rooms_before: int, steps_through: int) -> None:
        # A cut across to hop ``order`` of the way: its rooms of hops before ``rooms_before``
        # and its positioned steps of hops up to ``steps_through`` are done (hops are ints).
        assert self._by_position is not None
        self._rooms_used.update(i for i, r in enumerate(self.rooms) if r.order < rooms_before)
        self._used.update(i for i, p in enumerate(self._by_position) if p.order <= steps_through)
        self._progress = max(self._progress, order)
        self._next = len(self._used)

    def jump_to_node(self, step: int, point: XY, from_xy: XY) -> None:
        """Straight on from the room being crossed to ``point`` (``later_rays``), then to the
        crossing of positioned step ``step`` and on out of it the way the way leaves it; what
        the way passes before it is done (its turn is made at the end of the way across)."""
        assert self._by_position is not None
        node = self._by_position[step]
        self._skip_to(node.order, rooms_before=node.order, steps_through=node.order)
        track = (from_xy, point, node.xy) if point != node.xy else (from_xy, node.xy)
        self._room_target = RoomTarget(track, None, node.taken, order=node.order, mouth=False)
        log.debug("replay: across to %s and on to the crossing at %s", _fmt(point), _fmt(node.xy))

    def jump_to(self, room: int, point: int) -> None:
        """Straight on from the room being crossed to point ``point`` of the way's later room
        ``room`` (``later_points``), the way between cut off: what it passes is done."""
        later = self.rooms[room]
        self._skip_to(later.order, rooms_before=later.order + 1, steps_through=later.order - 1)
        self._room_target = replace(later, reached=point, aim=point)
        log.debug(
            "replay: across to %s, in the way's room at %s",
            _fmt(later.track[point]),
            _fmt(later.entry_xy),
        )

    def bend_mouth(self, within_m: float, slack_m: float) -> None:
        """The room's mouth leads into a corridor that turns within ``within_m`` of it (the
        passage to the next node at most ``slack_m`` longer than that L): make for where it
        turns instead, and leave heading the way after the turn (else ToMouth drove on out of
        the mouth into the wall the corridor turns at, Safety again and again, and its
        shortcut given up: EMC pick 6 s275983, 2.0-2.4 x)."""
        target = self._room_target
        if target is None or target.bend is None:
            return
        corner, heading, to_corner, longer = target.bend
        if to_corner <= within_m and longer <= slack_m:
            track = (*target.track[:-1], corner)
            self._room_target = replace(target, track=track, out=heading, mouth=False, bend=None)
            log.debug("replay: the mouth's corridor turns at %s: make for there", _fmt(corner))
        else:
            self._room_target = replace(target, bend=None)

    def leave_room(self, mouth_xy: XY, heading_rad: float | None = None) -> None:
        """Out of the room (or the crossing given up): no mouth to make for any more."""
        self._room_target = None

    def trace(self, xy: XY, sample_m: float = 0.25, join_m: float = 0.0) -> None:
        """A replay records no room passages."""

    def at_dead_mouth(
        self, xy: XY, tolerance_m: float | None = None, heading_rad: float | None = None
    ) -> bool:
        return False  # a replay knows no dead mouths: its way has none

    def into_dead_mouth(
        self,
        xy: XY,
        heading_rad: float,
        tolerance_m: float | None = None,
        path_rooms: bool = True,
        max_turns: int = 2,
        own_mouths: bool = False,
    ) -> bool:
        return False  # (as at_dead_mouth)

    def skip_mouth(self, xy: XY, heading_rad: float, tolerance_m: float | None = None) -> None:
        """A replay keeps no mouths."""

    def poses(self) -> list[list[float] | None]:
        return []  # the summary's final_map_poses are exploring's


def _fmt(xy: XY | None) -> str:
    return "?" if xy is None else f"({xy[0]:.2f}, {xy[1]:.2f}) m"


TOWARD_AHEAD = 0.3  # cosine: a next stop this much ahead or more keeps a replay straight on


def _way_on(
    xy: XY,
    seen: set[str] | frozenset[str] | None,
    heading: int | None = None,
    toward: XY | None = None,
) -> str:
    """At a crossing the stored solution does not list: straight on, as exploring went when it
    drove through uncounted, or round a bend, where there is no other way on. Knowing where the
    way goes next (``toward``, arrived ``heading``): the opening that points most that way
    unless straight on does too (exploring crossed a room there along its wall, not stopping)."""
    ways_on = sorted(set(seen) - {"back"}) if seen is not None else ["ahead"]
    if toward is not None and heading is not None and len(ways_on) > 1:
        dx, dy = toward[0] - xy[0], toward[1] - xy[1]
        norm = math.hypot(dx, dy) or 1.0
        turn = {"right": -1, "ahead": 0, "left": 1}

        def score(way: str) -> float:
            a = (heading + turn[way]) * 0.5 * math.pi
            return (math.cos(a) * dx + math.sin(a) * dy) / norm

        if "ahead" not in ways_on or score("ahead") < TOWARD_AHEAD:
            best = max(ways_on, key=score)
            log.debug(
                "replay: crossing at %s not in the solution; %s, towards %s", xy, best, toward
            )
            return best
    if "ahead" in ways_on:
        log.debug("replay: crossing at %s not in the solution; straight on", xy)
        return "ahead"
    if len(ways_on) == 1:
        log.debug("replay: bend at %s not in the solution; %s", xy, ways_on[0])
        return ways_on[0]
    raise ReplayError(
        f"replay: a crossing at ({xy[0]:.2f}, {xy[1]:.2f}) m is not in the stored solution and"
        f" has no single way on (openings {sorted(seen or ())})"
    )


@dataclass(frozen=True)
class _PositionedStep:
    xy: XY
    taken: int  # the absolute direction (quarter turns) the solution left by
    step: ReplayStep
    order: int = 0  # its hop on the way
    by_position: bool = False  # a node only seen (exploring drove through it uncounted)


def _positioned_steps(
    codes: list[list[int]],
    steps: list[ReplayStep | None],
    poses: Sequence[Sequence[float] | None],
) -> list[_PositionedStep]:
    if len(poses) != len(codes):
        raise ValueError(f"final_map_poses has {len(poses)} entries for {len(codes)} nodes")
    out = []
    for i, (code, step, pose) in enumerate(zip(codes, steps, poses, strict=True)):
        if step is None or pose is None:
            continue
        if len(pose) != 3:
            raise ValueError(f"final_map_poses entry {i}: expected [x, y, frame], got {pose!r}")
        x, y, frame = pose
        taken = absolute(int(frame), _taken_slot(code))
        out.append(_PositionedStep((float(x), float(y)), taken, step))
    return out


def _way_steps(graph: MapGraph, way: Way) -> list[_PositionedStep]:
    """The positioned steps of a way over the mapped graph: every placed crossing after the
    start (a room's mouths are no crossings: :func:`_room_targets`)."""
    out = []
    for hop in way.hops:
        node = graph.nodes[hop.node]
        if hop.enters is None or node.xy is None:
            continue  # the start: PICO drives off it, never arrives at it
        if node.room is not None or ACROSS in (hop.enters, hop.leaves):
            continue
        came = (hop.enters + 2) % 4
        direction = SLOTS[(hop.leaves - came) % 4]
        openings = frozenset(SLOTS[(d - came) % 4] for d in node.open if d != came)
        step = ReplayStep(direction, openings)
        order = way.hops.index(hop)
        out.append(_PositionedStep(node.xy, hop.leaves, step, order, node.only_seen))
    return out


def _way_stops(graph: MapGraph, way: Way) -> list[tuple[int, XY]]:
    """(hop, position) of every placed node of a way after the start, and of where exploring
    got out: the places a replay passes, in order."""
    stops = [(i, xy) for i, hop in enumerate(way.hops) if i and (xy := graph.nodes[hop.node].xy)]
    if graph.exit is not None:
        stops.append((len(way.hops), graph.exit.xy))
    return stops


def _arrival(way: Way, node: int, then: int) -> int | None:
    # The heading the way arrives at ``node`` by a corridor before it crosses a room to ``then``.
    for hop, after in zip(way.hops, way.hops[1:], strict=False):
        if hop.node == node and after.node == then and hop.leaves == ACROSS:
            return None if hop.enters in (None, ACROSS) else hop.enters
    return None


def _room_targets(graph: MapGraph, way: Way) -> list[RoomTarget]:
    """The rooms a way over the mapped graph crosses: from the node entered by to the mouth
    left by, with their positions and headings."""
    out = []
    for c in way.room_crossings:
        first, last = graph.nodes[c.nodes[0]], graph.nodes[c.nodes[-1]]
        track: list[XY] = []
        for a, b in zip(c.nodes, c.nodes[1:], strict=False):
            passage = graph.passages.get(frozenset({a, b}))
            if passage is not None:
                points = passage.from_(a)
                track.extend(points[1:] if track and points[0] == track[-1] else points)
        if len(track) < 2:
            continue
        entry = None if first.out is None else (first.out + 2) % 4
        if entry is None and not first.start:
            # a crossing passed on the room's track: the way arrives at it by a corridor, and
            # the room is crossed from there (else the replay took it for a crossing the way
            # does not turn at, and drove on round a loop: EMC pick 2 s332986, 1.70 x)
            entry = _arrival(way, c.nodes[0], c.nodes[1])
        order = max(i for i, h in enumerate(way.hops) if h.node == c.nodes[-1])
        # A room's mouth, or a crossing exploring passed on the room's track: left the way goes.
        heading = c.out if last.out is None else last.out
        bend = _bend(graph, way, order, heading) if last.out is not None else None
        entered = max(
            i for i, h in enumerate(way.hops[:order]) if h.node == c.nodes[0] and h.leaves == ACROSS
        )
        out.append(
            RoomTarget(
                tuple(track),
                entry,
                heading,
                order=order,
                mouth=last.out is not None,
                bend=bend,
                first=entered,
            )
        )
    return out


def _bend(graph: MapGraph, way: Way, order: int, out: int) -> tuple[XY, int, float, float] | None:
    # The way leaves a room's mouth (hop ``order``) by a corridor heading ``out`` that it
    # arrives at the next node by turned a quarter: where the two lines meet (RoomTarget.bend).
    if order + 1 >= len(way.hops):
        return None
    mouth, after = graph.nodes[way.hops[order].node], way.hops[order + 1]
    node = graph.nodes[after.node]
    if after.enters is None or after.enters == ACROSS or (after.enters - out) % 2 == 0:
        return None
    if mouth.xy is None or node.xy is None:
        return None
    ends = {way.hops[order].node, after.node}
    lengths = [e.length_m for e in graph.edges if {e.a, e.b} == ends and not e.via_room]
    if not lengths:
        return None
    vertical = out % 2 == 1
    corner = (mouth.xy[0], node.xy[1]) if vertical else (node.xy[0], mouth.xy[1])
    to_corner, on = math.dist(mouth.xy, corner), math.dist(corner, node.xy)
    if after.leaves != after.enters and on <= to_corner:
        return None  # the next node is where it turns, and the way turns on there
    return corner, after.enters, to_corner, min(lengths) - to_corner - on
