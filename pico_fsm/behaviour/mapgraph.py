"""The mapped graph: every crossing PICO has seen and the passages it drove between them.

The Mapper's node array is a stack: a crossing with nothing left to explore is popped, so after
the exit it holds the tree path exploring found, which in a maze with loops is not the shortest
way. The graph keeps everything: nodes are crossing positions (odometry x, y — a revisit is the
same node), edges are the passages driven between two nodes, and the passage from the last node
to where PICO got out is the exit edge. ``shortest_way`` is Dijkstra over it.

Directions are absolute quarter turns counter-clockwise of the odometry frame's x axis (the
Mapper's ``heading_index``): an edge is left heading ``leaves`` and its far node is arrived at
heading ``enters``, so the node's branch it attaches to is ``(enters + 2) % 4``. Driven the other
way, it is left heading ``(enters + 2) % 4`` and arrived at heading ``(leaves + 2) % 4``.

    g = MapGraph(start_heading=1)           # PICO at the start (node 0), driving off north
    g.arrive((0.0, 2.0), 1, [3, 1, 1, 0])   # a crossing reached heading north: node 1
    g.leave(0)                              # ... left east (its right)
    g.arrive((2.0, 2.0), 0, [3, 0, 0, 1])   # a left corner: node 2, edge 1 -> 2 of 2.0 m
    g.leave(1)                              # ... left north
    g.exit_at((2.0, 4.0))                   # PICO got out: the exit edge, 2.0 m
    way = g.shortest_way()                  # hops (node, heading left by): (0, 1) (1, 0) (2, 1)

Rooms (open areas PICO crosses by following a wall, ``pico_fsm.behaviour.rooms``): each mouth
PICO entered or left a room by is a node of that room (its odometry position at the corridor's
end, and ``out``, the heading a corridor leaves the room by there), as is the spawn of a start
in a room. What PICO drove between entering and leaving (``trace``: a point every so often) is a
room passage between the two nodes, with that track: free space a replay can drive again,
cutting its corners where the laser shows them free (:attr:`Way.room_crossings`), instead of
following the wall.

    g.enter_room((2.0, 2.0), 0)             # the corridor east ends in a room: mouth node 3
    g.trace((2.5, 2.2)); g.trace((3.0, 2.6))  # along its wall
    g.leave_room((3.5, 3.0), 1)             # ... left by a mouth north: node 4, passage 3 - 4

A passage on which PICO was back in a room before it reached a crossing (returning from a
mouth's dead ends) is recorded with ``via_room`` and is on no shortest way.

Passages exploring saw but did not drive (:meth:`MapGraph.see`, fed by ``record_view`` at each
crossing centre): each opening keeps how far the laser showed it free, and two crossings the
views show a way between get a ``seen`` edge — straight down an opening into one facing it, round
a corner where two openings' views meet, or into the middle of a straight passage driven across
the view (a crossing exploring drove through uncounted). A corner or such a crossing is a node of
its own, ``only_seen``, which a replay turns at by odometry (``planned_turn``). A crossing met
near a room passage's track, away from its ends, gets room passages from both ends along the
track: exploring passed it while following the room's wall. A seen edge through a known room is
on no shortest way.

Lengths come from the node positions (the Mapper's events carry no odometry distance): straight
passages (left and entered by the same heading) are the distance between the ends, bent ones
the sum of the axis distances. The start is a node without a position when the Mapper was not
told where PICO spawned; a replay always drives off the start the way exploring first did, so
the plan does too and the length of that first passage does not matter.
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Collection, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from pico_fsm.behaviour.loops import XY

__all__ = [
    "ACROSS",
    "RoomCrossing",
    "Edge",
    "Exit",
    "GraphNode",
    "Hop",
    "MapGraph",
    "RoomPassage",
    "Way",
]

START = 0  # the start node's index


@dataclass
class GraphNode:
    xy: XY | None  # odometry position at the first visit, m (None: the start, unplaced)
    open: set[int] = field(default_factory=set)  # absolute directions seen open
    start: bool = False
    room: int | None = None  # the room this node is a mouth (or the spawn) of
    out: int | None = None  # a mouth: the heading its corridor leaves the room by
    seen: dict[int, float] = field(default_factory=dict)  # direction -> free depth seen, m
    only_seen: bool = False  # a corner the laser showed where two seen corridors meet


@dataclass(frozen=True)
class Edge:
    """A passage driven between two nodes (either way round)."""

    a: int
    leaves: int  # the heading PICO left ``a`` by
    b: int
    enters: int  # the heading PICO arrived at ``b`` with
    length_m: float
    via_room: bool = False  # it crossed a room: not a passage a replay can drive as one
    seen: bool = False  # not driven: the laser showed it free from its ends (:meth:`see`)


@dataclass(frozen=True)
class Exit:
    """The passage from the last node to where PICO got out."""

    node: int
    leaves: int
    length_m: float
    xy: XY


@dataclass(frozen=True)
class Hop:
    """One node on a way: arrived at heading ``enters`` (None: the start), left ``leaves``."""

    node: int
    enters: int | None
    leaves: int


@dataclass(frozen=True)
class RoomPassage:
    """What PICO drove inside a room from node ``a`` (a mouth, or the spawn) to node ``b``."""

    a: int
    b: int
    track: tuple[XY, ...]  # odometry points from a's position to b's, m
    length_m: float

    def from_(self, node: int) -> tuple[XY, ...]:
        """The track driven from ``node`` (one of its ends)."""
        return self.track if node == self.a else tuple(reversed(self.track))


@dataclass(frozen=True)
class RoomCrossing:
    """A room crossed on a way: through ``nodes`` (the mouth entered by, or the spawn, to the
    mouth left by, heading ``out`` into its corridor), along the room passages between them."""

    nodes: tuple[int, ...]
    out: int


ROOM_PAD_M = 0.3  # a room reaches this far beyond where PICO drove in it (a seen edge avoids it)
ACROSS = -1  # a Hop's heading across a room (left by / arrived with): no corridor


@dataclass(frozen=True)
class Way:
    """The shortest way out: its nodes from the start to the exit node, and its length. A hop
    left (or arrived at) ``ACROSS`` crosses a room; ``room_crossings`` lists those."""

    hops: tuple[Hop, ...]
    length_m: float

    @property
    def room_crossings(self) -> tuple[RoomCrossing, ...]:
        """The rooms crossed, in order (hops straight on across one room are one crossing)."""
        out: list[RoomCrossing] = []
        through: list[int] = []
        for hop in self.hops:
            if hop.leaves == ACROSS:
                through.append(hop.node)
            elif through:
                out.append(RoomCrossing((*through, hop.node), hop.leaves))
                through = []
        return tuple(out)


@dataclass
class _Departure:
    node: int
    leaves: int
    turned_back: bool = False  # a dead end turned PICO round on this passage
    via_room: bool = False  # PICO crossed a room on it
    off_spawn: bool = False  # the first passage, off the start: a replay drives it as exploring


def _opposite(heading: int) -> int:
    return (heading + 2) % 4


def _back_along(dep: _Departure, mouth: XY, xy: XY, heading: int, tolerance_m: float) -> bool:
    # Turned round by a dead end on the corridor a room was left by, PICO is back at the room
    # heading the other way, within ``tolerance_m`` of that corridor's line: the same room and
    # mouth, wherever along the line it is taken to begin this time (a wide corridor is seen as
    # room some way into it). Else the room would be a new one behind a mouth reached heading
    # away from it, a way no replay can drive.
    rel = (xy[0] - mouth[0], xy[1] - mouth[1])
    across = abs(_along(rel, (dep.leaves + 1) % 4))
    return dep.turned_back and heading == _opposite(dep.leaves) and across <= tolerance_m


def passage_length_m(a: XY | None, b: XY | None, straight: bool) -> float:
    """The length of a passage between node positions: straight, or with bends (the sum of the
    axis distances); 0 m when an end has no position."""
    if a is None or b is None:
        return 0.0
    if straight:
        return math.dist(a, b)
    return abs(b[0] - a[0]) + abs(b[1] - a[1])


class MapGraph:
    """The graph of crossings PICO has seen, fed as it drives (see the module docstring).

    Events: ``arrive`` at a crossing centre (``at`` the position it is known by), ``leave`` by a
    heading, ``dead_end`` on the passage being driven, ``exit_at`` when PICO got out.
    """

    def __init__(self, start_xy: XY | None = None, start_heading: int = 0) -> None:
        self.nodes: list[GraphNode] = [GraphNode(start_xy, {start_heading % 4}, start=True)]
        self._edges: dict[frozenset[tuple[int, int]], Edge] = {}
        self.exit: Exit | None = None
        self.start_leaves = start_heading % 4  # the way PICO first drove off the start
        self._left_start = False
        self._start_is_crossing = False  # PICO spawned in a crossing (arrived at the start)
        self._known: dict[XY, int] = {}  # position a node was reported at -> node
        self._at: int | None = START
        self._departure: _Departure | None = _Departure(START, self.start_leaves, off_spawn=True)
        self._in_room: int | None = None  # the room PICO is in (its id), between enter and leave
        self._rooms = 0  # room ids given out
        self._last_room: int | None = None  # the room last left
        self.passages: dict[frozenset[int], RoomPassage] = {}
        self._track: list[XY] | None = None  # driven in the room since ...
        self._track_from: int | None = None  # ... this node
        self._tolerance_m = 0.5  # the last tolerance an event was given: a node on a track
        self._join_m = 0.0  # tracks this near are joined (the last trace's ``join_m``; 0: never)
        self._view_params: tuple[float, float, float] | None = None  # the last see's

    @property
    def edges(self) -> list[Edge]:
        return list(self._edges.values())

    # -- events ----------------------------------------------------------------------------

    def arrive(
        self,
        at: XY | None,
        heading: int,
        code: Sequence[int],
        start: bool = False,
        tolerance_m: float = 0.5,
    ) -> int:
        """PICO is at a crossing centre, heading ``heading``, seeing ``code`` (``[3, right,
        ahead, left]``). ``at`` is the position the crossing is known by (the Mapper's node
        position); a position reported before is that node, one within ``tolerance_m`` of a
        node with the same openings (one misread allowed) is that node again, else a new one.
        ``start``: the crossing is the start node. Returns the node's index."""
        seen = {_opposite(heading)} | {(heading + 2 + s) % 4 for s in (1, 2, 3) if code[s]}
        node = START if start else self._node_at(at, heading, seen, tolerance_m)
        if start:
            self._start_is_crossing = True
            if self.nodes[START].xy is None and at is not None:
                self.nodes[START].xy = (float(at[0]), float(at[1]))
        self.nodes[node].open |= seen
        self.nodes[node].only_seen = False
        self._tolerance_m = tolerance_m
        if node == len(self.nodes) - 1 and self.nodes[node].xy is not None:  # a new crossing
            for passage in list(self.passages.values()):
                self._track_link(passage, node)
        dep, self._departure, self._at = self._departure, None, node
        if dep is not None:
            self._add_passage(dep, node, heading)
        return node

    def leave(self, heading: int) -> None:
        """PICO drives off the crossing it is at, heading ``heading``."""
        if self._at is None:
            return
        first = self._at == START and not self._left_start
        if first:
            self.start_leaves = heading % 4
        self._left_start = self._left_start or self._at == START
        self._departure, self._at = _Departure(self._at, heading % 4, off_spawn=first), None

    def dead_end(self) -> None:
        """The passage being driven ended: PICO turns round on it."""
        if self._departure is not None:
            self._departure.turned_back = True

    def through_room(self) -> None:
        """PICO was in a room on the passage being driven without entering it by a mouth (back
        into it from a dead end, crossings on the way): the passage is recorded, but no shortest
        way takes it."""
        if self._departure is not None and not self._departure.off_spawn:
            self._departure.via_room = True

    def enter_room(
        self,
        at: XY,
        heading: int,
        tolerance_m: float = 0.5,
        start: bool = False,
    ) -> int:
        """The corridor being driven (heading ``heading``) ends in a room at ``at``: the mouth's
        node. Within twice ``tolerance_m`` of the mouth PICO last left a room by, that mouth
        (back from its dead ends, or it was no corridor); else a known mouth within
        ``tolerance_m`` whose corridor leaves by the opposite heading; else a new mouth of a
        new room. ``start``: PICO spawned in this room, the spawn is its node. Already in a
        room: nothing. Returns the node (-1: none)."""
        if self._in_room is not None:
            return -1
        xy = (float(at[0]), float(at[1]))
        dep, self._departure, self._at = self._departure, None, None
        left_by = None if dep is None or self.nodes[dep.node].room is None else dep.node
        left_xy = None if left_by is None else self.nodes[left_by].xy
        if start:
            node = START
            self.nodes[START].room = self._new_room()
            if self.nodes[START].xy is None:
                self.nodes[START].xy = xy
        elif (
            left_by is not None
            and left_xy is not None
            and dep is not None
            and (
                math.dist(xy, left_xy) <= 2 * tolerance_m
                or _back_along(dep, left_xy, xy, heading, tolerance_m)
            )
        ):
            node = left_by  # back into the room by the mouth it left by: no passage
        else:
            found = self._mouth_at(xy, _opposite(heading), None, tolerance_m)
            node = (
                self._add_mouth(xy, _opposite(heading), self._new_room())
                if found is None
                else found
            )
            if dep is not None:
                self._add_passage(dep, node, heading)
        self._in_room = self.nodes[node].room
        self._track, self._track_from = [xy], node
        return node

    def trace(self, at: XY, sample_m: float = 0.25, join_m: float = 0.0) -> None:
        """PICO is at ``at`` in the room it is in: a point of the room passage's track when
        ``sample_m`` or more from the last. Where two passages' tracks come within ``join_m``
        of each other, PICO can go from one to the other there (:meth:`_join_tracks`)."""
        if self._in_room is None or self._track is None:
            return
        self._join_m = join_m
        xy = (float(at[0]), float(at[1]))
        if math.dist(self._track[-1], xy) >= sample_m:
            self._track.append(xy)

    def leave_room(self, at: XY, heading: int, tolerance_m: float = 0.5) -> int:
        """Out of the room PICO is in into a corridor at ``at``, heading ``heading``: the
        mouth's node (known within ``tolerance_m``, else new); the passage driven on starts
        there. Not in a room: nothing. Returns the node."""
        room = self._in_room
        if room is None:
            return -1
        self._tolerance_m = tolerance_m
        xy = (float(at[0]), float(at[1]))
        node = self._mouth_at(xy, heading % 4, room, tolerance_m)
        if node is None:
            node = self._add_mouth(xy, heading % 4, room)
        self._end_passage(node, xy)
        self._in_room, self._last_room, self._at = None, room, None
        self._departure = _Departure(node, heading % 4)
        return node

    def see(
        self,
        node: int,
        depths: Mapping[int, float],
        from_xy: XY,
        lateral_m: float = 0.35,
        short_m: float = 0.15,
        max_link_m: float = 8.0,
    ) -> None:
        """At crossing ``node`` the laser, at ``from_xy``, shows the way free ``depths[d]``
        metres along absolute direction ``d``. Each opening keeps the longest depth seen from
        the node's position; passages the laser shows between this node and another that
        exploring did not drive become seen edges (:meth:`_infer_seen`): straight, along an
        opening of one to an opening of the other facing it, or round a corner where two such
        openings' views meet (a node of its own, ``only_seen``). A view must reach to within
        ``short_m`` of the far node (or the corner), a node lie within ``lateral_m`` of the
        line, a link be at most ``max_link_m`` long."""
        n = self.nodes[node]
        if n.xy is None or n.room is not None or n.only_seen:
            return
        for d, depth in depths.items():
            if d % 4 in n.open:
                from_node = depth + _along((from_xy[0] - n.xy[0], from_xy[1] - n.xy[1]), d)
                n.seen[d % 4] = max(n.seen.get(d % 4, 0.0), from_node)
        self._view_params = (lateral_m, short_m, max_link_m)
        for other in range(len(self.nodes)):
            if other != node:
                self._infer_seen(node, other, lateral_m, short_m, max_link_m)
                self._infer_seen(other, node, lateral_m, short_m, max_link_m)
        for d in list(n.seen):
            for edge in list(self._edges.values()):
                self._view_meets_edge(node, d, edge)

    def exit_at(self, xy: XY, heading: int | None = None) -> None:
        """PICO got out at ``xy`` (odometry) on the passage it drives: the exit edge. Out of a
        room through a gap (``heading``: the way it went out): the exit is a mouth of the room
        there, with no corridor beyond."""
        if self._in_room is not None and heading is not None:
            end = (float(xy[0]), float(xy[1]))
            node = self._add_mouth(end, heading % 4, self._in_room)
            self._end_passage(node, end)
            self._in_room = None
            self.exit = Exit(node, heading % 4, 0.0, self.nodes[node].xy or (0.0, 0.0))
            return
        dep = self._departure
        if dep is None or dep.turned_back:
            return
        a = self.nodes[dep.node].xy
        end = (float(xy[0]), float(xy[1]))
        self.exit = Exit(dep.node, dep.leaves, passage_length_m(a, end, straight=False), end)

    # -- the shortest way ------------------------------------------------------------------

    def shortest_way(
        self,
        start: int = START,
        arrives: int | None = None,
        blocked: Collection[tuple[int, int]] = (),
    ) -> Way | None:
        """Dijkstra from ``start`` to the exit edge: off the start node the way exploring first
        did; from another node (a replay planning again where it is), any way but a ``blocked``
        (node, heading left by) pair — its first hop arrived with ``arrives`` (None: PICO is
        there already, in a room). None without an exit edge or a way to it."""
        if self.exit is None:
            return None
        links = self._links()
        best: dict[int, float] = {start: 0.0}
        prev: dict[int, tuple[int, int, int]] = {}  # node -> (previous, left by, arrived with)
        queue = [(0.0, start)]
        done: set[int] = set()
        while queue:
            dist, node = heapq.heappop(queue)
            if node in done:
                continue
            done.add(node)
            if node == self.exit.node:
                break
            for leaves, other, enters, length, via_room in links.get(node, ()):
                if via_room or (node, leaves) in blocked:
                    continue
                if node == start == START and leaves not in (self.start_leaves, ACROSS):
                    continue  # a replay starts driving the way exploring did
                if dist + length < best.get(other, math.inf):
                    best[other] = dist + length
                    prev[other] = (node, leaves, enters)
                    heapq.heappush(queue, (dist + length, other))
        if self.exit.node not in done or (self.exit.node, self.exit.leaves) in blocked:
            return None
        hops, node, leaves = [], self.exit.node, self.exit.leaves
        while node != start:
            before, left_by, enters = prev[node]
            hops.append(Hop(node, enters, leaves))
            node, leaves = before, left_by
        hops.append(Hop(start, None if start == START else arrives, leaves))
        return Way(tuple(reversed(hops)), best[self.exit.node] + self.exit.length_m)

    def nearest_node(self, xy: XY, within_m: float, room: bool | None = None) -> int | None:
        """The placed node nearest ``xy``, at most ``within_m`` away (``room`` True: a room's
        mouth or spawn only, False: no room node); None: none."""
        best: tuple[float, int] | None = None
        for i, n in enumerate(self.nodes):
            if n.xy is None or (room is not None and (n.room is not None) != room):
                continue
            d = math.dist(n.xy, xy)
            if d <= within_m and (best is None or d < best[0]):
                best = (d, i)
        return None if best is None else best[1]

    # -- the summary -----------------------------------------------------------------------

    def to_dict(self) -> dict[str, Any]:
        """The summary's ``mapped_graph``: JSON-friendly, read back by :meth:`from_dict`."""
        return {
            "nodes": [
                {
                    "xy": None if n.xy is None else [round(n.xy[0], 3), round(n.xy[1], 3)],
                    "open": sorted(n.open),
                    **({"start": True} if n.start else {}),
                    **({"room": n.room} if n.room is not None else {}),
                    **({"out": n.out} if n.out is not None else {}),
                    **(
                        {"seen": {str(d): round(v, 3) for d, v in sorted(n.seen.items())}}
                        if n.seen
                        else {}
                    ),
                    **({"only_seen": True} if n.only_seen else {}),
                }
                for n in self.nodes
            ],
            "edges": [
                {
                    "from": e.a,
                    "leaves": e.leaves,
                    "to": e.b,
                    "enters": e.enters,
                    "length_m": round(e.length_m, 3),
                    **({"via_room": True} if e.via_room else {}),
                    **({"seen": True} if e.seen else {}),
                }
                for e in self._edges.values()
            ],
            **(
                {
                    "room_passages": [
                        {
                            "from": r.a,
                            "to": r.b,
                            "length_m": round(r.length_m, 3),
                            "track": [[round(x, 3), round(y, 3)] for x, y in r.track],
                        }
                        for r in self.passages.values()
                    ]
                }
                if self.passages
                else {}
            ),
            "start_leaves": self.start_leaves,
            "exit": None
            if self.exit is None
            else {
                "from": self.exit.node,
                "leaves": self.exit.leaves,
                "length_m": round(self.exit.length_m, 3),
                "xy": [round(self.exit.xy[0], 3), round(self.exit.xy[1], 3)],
            },
        }

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> MapGraph:
        """A graph from :meth:`to_dict`'s dict; ValueError when it is not one."""
        try:
            nodes = [
                GraphNode(
                    _xy(n["xy"]),
                    {_heading(d) for d in n["open"]},
                    bool(n.get("start")),
                    _room(n.get("room")),
                    None if n.get("out") is None else _heading(n["out"]),
                    {_heading(int(d)): _depth(v) for d, v in n.get("seen", {}).items()},
                    bool(n.get("only_seen")),
                )
                for n in data["nodes"]
            ]
            if not nodes or not nodes[START].start:
                raise ValueError("mapped_graph: its first node is not the start")
            g = cls(nodes[START].xy, _heading(data.get("start_leaves", 0)))
            g.nodes, g._at, g._departure = nodes, None, None  # a stored graph is not driven
            for e in data["edges"]:
                a, b = _index(e["from"], len(nodes)), _index(e["to"], len(nodes))
                leaves, enters = _heading(e["leaves"]), _heading(e["enters"])
                edge = Edge(
                    a, leaves, b, enters, _length(e), bool(e.get("via_room")), bool(e.get("seen"))
                )
                g._edges[_key(edge.a, edge.leaves, edge.b, edge.enters)] = edge
            for r in data.get("room_passages", ()):
                a, b = _index(r["from"], len(nodes)), _index(r["to"], len(nodes))
                track = tuple(_point(xy) for xy in r["track"])
                g.passages[frozenset({a, b})] = RoomPassage(a, b, track, _length(r))
            ex = data.get("exit")
            if ex is not None:
                node, leaves = _index(ex["from"], len(nodes)), _heading(ex["leaves"])
                x, y = ex["xy"]
                g.exit = Exit(node, leaves, _length(ex), (float(x), float(y)))
        except (KeyError, TypeError) as exc:
            msg = f"mapped_graph: not a mapped graph ({type(exc).__name__}: {exc})"
            raise ValueError(msg) from None
        return g

    # -- internals -------------------------------------------------------------------------

    def _driven(self, node: int, heading: int) -> bool:
        # Whether a passage (driven or seen) leaves ``node`` by ``heading``.
        return any(
            (e.a == node and e.leaves == heading)
            or (e.b == node and _opposite(e.enters) == heading)
            for e in self._edges.values()
        )

    def _crossing(self, i: int) -> bool:
        n = self.nodes[i]
        return n.xy is not None and n.room is None and not n.only_seen

    def _on_line(self, a: XY, d: int, length: float, lateral_m: float, skip: set[int]) -> bool:
        # Whether a crossing lies on the stretch of ``length`` from ``a`` along ``d``.
        for i, n in enumerate(self.nodes):
            if i in skip or n.xy is None:
                continue
            rel = (n.xy[0] - a[0], n.xy[1] - a[1])
            if 0.0 < _along(rel, d) < length and abs(_along(rel, d + 1)) <= lateral_m:
                return True
        return False

    def _infer_seen(
        self, a: int, b: int, lateral_m: float, short_m: float, max_link_m: float
    ) -> None:
        # Seen passages from a's openings to b (see :meth:`see`).
        if not (self._crossing(a) and self._crossing(b)):
            return
        na, nb = self.nodes[a], self.nodes[b]
        assert na.xy is not None and nb.xy is not None
        rel = (nb.xy[0] - na.xy[0], nb.xy[1] - na.xy[1])
        for d, depth in list(na.seen.items()):
            if self._driven(a, d):
                continue
            along, across = _along(rel, d), _along(rel, d + 1)
            back = _opposite(d)
            if (  # straight on to b, its opening facing a
                back in nb.open
                and abs(across) <= lateral_m
                and lateral_m < along <= max_link_m
                and max(depth, nb.seen.get(back, 0.0)) >= along - short_m
                and not self._driven(b, back)
                and not self._on_line(na.xy, d, along, lateral_m, {a, b})
            ):
                self._add_seen(a, d, b, d, along)
                continue
            for turn in (d + 1) % 4, (d + 3) % 4:  # b's opening whose view meets a's
                toward = _opposite(turn)  # b's opening towards a's line
                if toward not in nb.seen or self._driven(b, toward):
                    continue
                t = along  # a to the corner along d ...
                s = _along(rel, turn)  # ... and the corner to b along turn
                corner = (na.xy[0] + t * _unit(d)[0], na.xy[1] + t * _unit(d)[1])
                if not (
                    t > lateral_m
                    and s > lateral_m
                    and t + s <= max_link_m
                    and depth >= t - short_m
                    and nb.seen[toward] >= s - short_m
                    and not any(
                        n.xy is not None and math.dist(n.xy, corner) <= lateral_m
                        for n in self.nodes
                    )
                    and not self._on_line(na.xy, d, t, lateral_m, {a, b})
                    and not self._on_line(nb.xy, toward, s, lateral_m, {a, b})
                ):
                    continue
                self.nodes.append(GraphNode(corner, {_opposite(d), turn}, only_seen=True))
                c = len(self.nodes) - 1
                self._add_seen(a, d, c, d, t)
                self._add_seen(c, turn, b, turn, s)

    def _add_seen(self, a: int, leaves: int, b: int, enters: int, length: float) -> None:
        key = _key(a, leaves, b, enters)
        if key not in self._edges:
            self._edges[key] = Edge(a, leaves, b, enters, length, seen=True)

    def _node_at(self, at: XY | None, heading: int, seen: set[int], tolerance_m: float) -> int:
        if at is None:
            self.nodes.append(GraphNode(None))
            return len(self.nodes) - 1
        xy = (float(at[0]), float(at[1]))
        if xy in self._known:
            return self._known[xy]
        near = [
            (math.dist(xy, n.xy), i)
            for i, n in enumerate(self.nodes)
            if n.xy is not None
            and n.out is None  # a room's mouth is no crossing
            and _opposite(heading) in n.open
            and len(seen ^ n.open) <= 1
            and math.dist(xy, n.xy) <= tolerance_m
        ]
        if near:
            node = min(near)[1]
        else:
            self.nodes.append(GraphNode(xy))
            node = len(self.nodes) - 1
        self._known[xy] = node
        return node

    def _add_passage(self, dep: _Departure, node: int, heading: int) -> None:
        room = dep.via_room
        if not dep.turned_back:
            self._add_edge(dep.node, dep.leaves, node, heading, room)
        elif node == dep.node:
            pass  # back from a dead end where it left: a spur, no edge
        elif dep.node == START and not self._start_is_crossing:
            # The start corridor is no crossing: turned round ahead of it, PICO drove through
            # it and on behind the spawn to this node.
            self._add_edge(START, _opposite(dep.leaves), node, heading, room)
        else:
            # A crossing met on the way back from a dead end lies on the passage driven out:
            # exploring drove through it unnoticed, heading away from where it is heading now.
            self._add_edge(dep.node, dep.leaves, node, _opposite(heading), room)

    def _add_edge(self, a: int, leaves: int, b: int, enters: int, via_room: bool) -> None:
        if a == b:
            return  # a passage round into the same crossing is never on a shortest way
        key = _key(a, leaves, b, enters)
        known = self._edges.get(key)
        # Driven without a room beats one driven through a room, and one only seen: a seen
        # edge near a room (its box) is off every way, the driven one is not (EMC pick 11
        # s467073: the corridor beside a room seen first, then driven, kept its seen flag, and
        # the replay had no way out at all).
        if known is None or ((known.via_room or known.seen) and not via_room):
            length = passage_length_m(self.nodes[a].xy, self.nodes[b].xy, leaves == enters)
            self._edges[key] = Edge(a, leaves, b, enters, length, via_room)
            if self._view_params is not None:  # a view seen before may meet it
                for i, n in enumerate(list(self.nodes)):
                    for d in list(n.seen):
                        if key in self._edges:
                            self._view_meets_edge(i, d, self._edges[key])

    def _view_meets_edge(self, a: int, d: int, e: Edge) -> None:
        # A's view along d meets the middle of a straight passage driven across it: the
        # passage passed a crossing there (driven through uncounted), a node of its own now,
        # and the view a seen edge to it.
        assert self._view_params is not None
        lateral_m, short_m, max_link_m = self._view_params
        na, xa, xb = self.nodes[a], self.nodes[e.a].xy, self.nodes[e.b].xy
        h = e.leaves
        if (
            na.xy is None
            or xa is None
            or xb is None
            or not self._crossing(a)
            or a in (e.a, e.b)
            or e.seen
            or e.via_room
            or e.enters != h
            or h % 2 == d % 2
            or self._driven(a, d)
        ):
            return
        t = 0.5 * (
            _along((xa[0] - na.xy[0], xa[1] - na.xy[1]), d)
            + _along((xb[0] - na.xy[0], xb[1] - na.xy[1]), d)
        )
        q = (na.xy[0] + t * _unit(d)[0], na.xy[1] + t * _unit(d)[1])
        before = _along((q[0] - xa[0], q[1] - xa[1]), h)
        after = _along((xb[0] - q[0], xb[1] - q[1]), h)
        if not (
            lateral_m < t <= max_link_m
            and na.seen[d] >= t - short_m
            and before > lateral_m
            and after > lateral_m
            and not self._on_line(na.xy, d, t, lateral_m, {a})
            and not any(n.xy is not None and math.dist(n.xy, q) <= lateral_m for n in self.nodes)
        ):
            return
        del self._edges[_key(e.a, e.leaves, e.b, e.enters)]
        self.nodes.append(GraphNode(q, {h, _opposite(h), _opposite(d)}, only_seen=True))
        c = len(self.nodes) - 1
        self._edges[_key(e.a, h, c, h)] = Edge(e.a, h, c, h, before)
        self._edges[_key(c, h, e.b, h)] = Edge(c, h, e.b, h, after)
        self._add_seen(a, d, c, d, t)

    def _links(self) -> dict[int, list[tuple[int, int, int, float, bool]]]:
        # node -> (heading left by, other node, heading arrived with, length, via a room)
        links: dict[int, list[tuple[int, int, int, float, bool]]] = {}
        rooms = self._room_boxes()
        for e in self._edges.values():
            # a seen edge through a room (known by now) is no corridor a replay can drive
            off = e.via_room or (e.seen and self._through_room(e, rooms))
            links.setdefault(e.a, []).append((e.leaves, e.b, e.enters, e.length_m, off))
            links.setdefault(e.b, []).append(
                (_opposite(e.enters), e.a, _opposite(e.leaves), e.length_m, off)
            )
        for r in self.passages.values():  # across a room, along what exploring drove
            links.setdefault(r.a, []).append((ACROSS, r.b, ACROSS, r.length_m, False))
            links.setdefault(r.b, []).append((ACROSS, r.a, ACROSS, r.length_m, False))
        return links

    def _room_boxes(self, pad_m: float = ROOM_PAD_M) -> list[tuple[float, float, float, float]]:
        # Per room: the box round its nodes and the tracks driven in it, ``pad_m`` wider.
        points: dict[int, list[XY]] = {}
        for n in self.nodes:
            if n.room is not None and n.xy is not None:
                points.setdefault(n.room, []).append(n.xy)
        for r in self.passages.values():
            room = (
                self.nodes[r.a].room if self.nodes[r.a].room is not None else self.nodes[r.b].room
            )
            if room is not None:
                points.setdefault(room, []).extend(r.track)
        return [
            (
                min(x for x, _ in pts) - pad_m,
                min(y for _, y in pts) - pad_m,
                max(x for x, _ in pts) + pad_m,
                max(y for _, y in pts) + pad_m,
            )
            for pts in points.values()
        ]

    def _through_room(self, e: Edge, boxes: list[tuple[float, float, float, float]]) -> bool:
        a, b = self.nodes[e.a].xy, self.nodes[e.b].xy
        if a is None or b is None:
            return False
        lo_x, hi_x, lo_y, hi_y = min(a[0], b[0]), max(a[0], b[0]), min(a[1], b[1]), max(a[1], b[1])
        return any(
            lo_x <= x1 and x0 <= hi_x and lo_y <= y1 and y0 <= hi_y for x0, y0, x1, y1 in boxes
        )

    def _end_passage(self, node: int, xy: XY) -> None:
        # Out of the room at ``node``: what was driven since entering is a passage (the shorter
        # of two between the same nodes).
        start, track = self._track_from, self._track
        self._track, self._track_from = None, None
        if start is None or track is None or start == node:
            return
        points = (*track, xy)
        length = sum(math.dist(a, b) for a, b in zip(points, points[1:], strict=False))
        key = frozenset({start, node})
        known = self.passages.get(key)
        if known is None or length < known.length_m:
            self.passages[key] = RoomPassage(start, node, points, length)
            for other in range(len(self.nodes)):
                self._track_link(self.passages[key], other)
            self._join_tracks()

    def _join_tracks(self, rounds: int = 3) -> None:
        # Two room passages whose tracks come within ``_join_m`` of each other (PICO drove
        # the same free space twice, e.g. round a room and back along part of its wall, or into
        # the same room again by another mouth): a passage from an end of one, along it to the
        # nearest point of the other, along that to one of its ends, where that is shorter than
        # any known between the two ends. Else a replay drives both whole tracks, the long way
        # round (up to 13 m in a 5 x 5 maze, 1.6 x its shortest way).
        if self._join_m <= 0.0:
            return
        for _ in range(rounds):
            changed = False
            passages = list(self.passages.values())
            for p in passages:
                for q in passages:
                    if p is not q:
                        changed |= self._join(p, q)
            if not changed:
                return

    def _join(self, p: RoomPassage, q: RoomPassage) -> bool:
        changed = False
        for start in (p.a, p.b):
            first = np.array(p.from_(start), dtype=float)
            along = np.concatenate(([0.0], np.cumsum(np.hypot(*np.diff(first, axis=0).T))))
            for end in (q.a, q.b):
                if start == end:
                    continue
                second = np.array(q.from_(q.a if end == q.b else q.b), dtype=float)  # to end
                steps = np.hypot(*np.diff(second, axis=0).T)
                rest = np.concatenate((np.cumsum(steps[::-1])[::-1], [0.0]))
                gap = np.hypot(
                    first[:, None, 0] - second[None, :, 0], first[:, None, 1] - second[None, :, 1]
                )
                cost = np.where(gap <= self._join_m, along[:, None] + gap + rest[None, :], np.inf)
                i, j = np.unravel_index(int(np.argmin(cost)), cost.shape)
                length = float(cost[i, j])
                key = frozenset({start, end})
                known = self.passages.get(key)
                if math.isinf(length) or (known is not None and length >= known.length_m - 1e-6):
                    continue
                track = tuple((float(x), float(y)) for x, y in (*first[: i + 1], *second[j:]))
                self.passages[key] = RoomPassage(start, end, track, length)
                changed = True
        return changed

    def _track_link(self, passage: RoomPassage, node: int) -> None:
        # A crossing within tolerance of a room passage's track, farther along it from both
        # its ends than it is off it, was passed on it (a room's edge PICO followed through a
        # crossing): passages from both ends to it, along the track. (Farther than tolerance
        # from both ends, a T 0.43 m on from a mouth was not linked, and the replay drove on
        # past the T to a corner and back through it: EMC pick 13 s853060, 1.32 x.)
        n = self.nodes[node]
        if not self._crossing(node) or node in (passage.a, passage.b) or n.xy is None:
            return
        track, xy = passage.track, n.xy
        if len(track) < 2:
            return
        gaps = [math.dist(p, q) for p, q in zip(track, track[1:], strict=False)]
        # the nearest point of the track's polyline (its points lie up to 1.5 m apart where
        # PICO was in another state on the way)
        near, k, before = math.inf, 0, 0.0
        for i, (p, q) in enumerate(zip(track, track[1:], strict=False)):
            dx, dy = q[0] - p[0], q[1] - p[1]
            dot = (xy[0] - p[0]) * dx + (xy[1] - p[1]) * dy
            t = 0.0 if gaps[i] == 0.0 else min(1.0, max(0.0, dot / gaps[i] ** 2))
            d = math.dist((p[0] + t * dx, p[1] + t * dy), xy)
            if d < near:
                near, k, before = d, i, sum(gaps[:i]) + t * gaps[i]
        after = sum(gaps) - before
        tol = self._tolerance_m
        if near > tol or before < near or after < near:
            return
        for end, points, length in (
            (passage.a, (*track[: k + 1], xy), before + near),
            (passage.b, (*reversed(track[k + 1 :]), xy), after + near),
        ):
            key = frozenset({end, node})
            known = self.passages.get(key)
            if known is None or length < known.length_m:
                self.passages[key] = RoomPassage(end, node, points, length)

    def _new_room(self) -> int:
        self._rooms += 1
        return self._rooms - 1

    def _add_mouth(self, xy: XY, out: int, room: int) -> int:
        self.nodes.append(GraphNode(xy, {out}, room=room, out=out))
        return len(self.nodes) - 1

    def _mouth_at(self, xy: XY, out: int, room: int | None, tolerance_m: float) -> int | None:
        # The known mouth (of ``room``, or of any room) within tolerance, its corridor the same.
        near = [
            (math.dist(xy, n.xy), i)
            for i, n in enumerate(self.nodes)
            if n.xy is not None
            and n.out == out
            and (room is None or n.room == room)
            and math.dist(xy, n.xy) <= tolerance_m
        ]
        return min(near)[1] if near else None


def _unit(heading: int) -> XY:
    angle = (heading % 4) * 0.5 * math.pi
    return (round(math.cos(angle)), round(math.sin(angle)))


def _along(rel: XY, heading: int) -> float:
    """The component of ``rel`` along absolute direction ``heading`` (quarter turns)."""
    u = _unit(heading)
    return rel[0] * u[0] + rel[1] * u[1]


def _key(a: int, leaves: int, b: int, enters: int) -> frozenset[tuple[int, int]]:
    # A passage is the same driven either way: (node, branch) at both ends.
    return frozenset({(a, leaves), (b, _opposite(enters))})


def _room(value: Any) -> int | None:
    if value is None:
        return None
    if not isinstance(value, int) or value < 0:
        raise ValueError(f"mapped_graph: a room is a number >= 0, got {value!r}")
    return value


def _point(value: Any) -> XY:
    x, y = value
    return (float(x), float(y))


def _xy(value: Any) -> XY | None:
    if value is None:
        return None
    x, y = value
    return (float(x), float(y))


def _heading(value: Any) -> int:
    if not isinstance(value, int) or not 0 <= value <= 3:
        raise ValueError(f"mapped_graph: a direction is a quarter turn 0..3, got {value!r}")
    return value


def _index(value: Any, n: int) -> int:
    if not isinstance(value, int) or not 0 <= value < n:
        raise ValueError(f"mapped_graph: node index {value!r} is not one of its {n} nodes")
    return value


def _depth(value: Any) -> float:
    depth = float(value)
    if not depth >= 0.0:
        raise ValueError(f"mapped_graph: a seen depth must be >= 0 m, got {depth}")
    return depth


def _length(entry: Mapping[str, Any]) -> float:
    length = float(entry["length_m"])
    if not length >= 0.0:
        raise ValueError(f"mapped_graph: a length must be >= 0 m, got {length}")
    return length
