"""Rooms in the seed's Mapper: an open area PICO crosses by following a wall is one node.

Course mazes have rooms — open areas with walls in view but no corridor pair and no crossing
pattern. Drive Safe's ``Room`` state follows the wall on the strategy's side there, which brings
PICO past every mouth (a corridor leaving the room) in the order they lie along the walls, and
into each one. The Mapper keeps the room as one node whose branches are its mouths, found as PICO
reaches them, each with the seed's codes: 2 the mouth it came in by, 3 the one being explored,
4 one that led to dead ends.

    m.enter_room(entry_xy)      # Drive Safe found itself in a room (entered by entry_xy)
    m.leave_room(mouth_xy)      # ... and left it into a corridor at mouth_xy
    m.dead_end(...)             # that corridor ended: the mouth is 4, PICO drives back
    m.enter_room(mouth_xy)      # back in the room: on along the wall to the next mouth

Following the wall, the mouth PICO came in by is the last one it meets: leaving by it, every
other mouth has been explored, so the room is popped like a crossing with nothing left and the
branch that led to it becomes 4 — dead ends propagate back through rooms as the seed's rules say.
A room entered by a corridor that ends at a mouth of a room still on the path is that room again
(a loop through it): that mouth is marked 4, as a loop's closing passage is at a crossing.
In ``final_map`` a room is written ``[3, 0, 1, 0]`` (a stretch PICO drives through, not a
decision point): a replay drives through it by following the wall again.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

from pico_fsm.behaviour.loops import XY, LoopClosure

if TYPE_CHECKING:
    from pico_fsm.behaviour.mapper import _Node

log = logging.getLogger(__name__)

CAME_FROM, CURRENT, DEAD_END = 2, 3, 4
ROOM_CODE = [3, 0, 1, 0]  # a room in final_map: driven through, not a decision point


@dataclass
class Mouth:
    """A corridor leaving a room: where PICO passed it (odometry) and its seed code."""

    xy: XY
    state: int  # CAME_FROM, CURRENT or DEAD_END
    axis: int | None = None  # its corridor's axis: 0 along odometry's x, 1 along y; None unknown
    end: XY | None = None  # where its corridor ended, when straight on from the mouth (a dead end)
    heading: int | None = None  # the way PICO left the room by it (quarter turns); None unknown


def mouth_distance(
    mouth: Mouth, xy: XY, tolerance_m: float, axis: int | None, along_m: float
) -> float:
    """How far ``xy`` is from ``mouth``, in units where ``tolerance_m`` is a match.

    Both on the same corridor axis (and ``along_m`` > ``tolerance_m``): the offset across the
    axis counts in metres, the offset along it scaled by ``tolerance_m / along_m`` — where a
    corridor pair shows up in a mouth depends on how far off its middle PICO drives (a wide
    corridor's pair is only seen near its middle), so the same mouth is met up to ``along_m``
    apart along its corridor, never far across it. A mouth whose corridor ended straight on
    (``end``) is met anywhere along it up to that dead end: PICO following the wall into it
    sees the wall pair only deep inside. Else the straight distance."""
    dx, dy = xy[0] - mouth.xy[0], xy[1] - mouth.xy[1]
    if axis is None or mouth.axis != axis or along_m <= tolerance_m:
        return math.hypot(dx, dy)
    along, across = (abs(dx), abs(dy)) if axis == 0 else (abs(dy), abs(dx))
    if mouth.end is not None:  # anywhere along its corridor up to the dead end is the mouth
        depth = mouth.end[axis] - mouth.xy[axis]
        into = xy[axis] - mouth.xy[axis]
        if depth * into > 0.0:
            along = max(0.0, abs(into) - abs(depth))
    if across > tolerance_m or along > along_m:
        return math.inf
    return math.hypot(across, along * tolerance_m / along_m)


def nearest_mouth(
    mouths: list[Mouth],
    xy: XY,
    tolerance_m: float,
    axis: int | None = None,
    along_m: float = 0.0,
) -> int | None:
    """The index of the mouth matching ``xy`` best (:func:`mouth_distance` within
    ``tolerance_m``), or None."""
    best, best_d = None, tolerance_m
    for i, m in enumerate(mouths):
        d = mouth_distance(m, xy, tolerance_m, axis, along_m)
        if d <= best_d:
            best, best_d = i, d
    return best


class RoomMapping:
    """The room events of :class:`~pico_fsm.behaviour.mapper.Mapper` (a mixin: it works on the
    Mapper's node stack, ``_nodes``, and its ``_returning`` / ``_awaiting`` flags)."""

    _nodes: list[_Node]
    _returning: bool
    _awaiting: bool
    loops: list[LoopClosure]
    loop_tolerance_m: float
    # A mouth met again is matched up to this far along its corridor (``mouth_distance``), m;
    # the room's callables set it from the YAML (``leave_room``, ``at_dead_mouth``).
    mouth_along_m: float = 0.0
    # A room entered by a way none of its mouths was recorded at is that room again when its
    # track (where PICO drove in it) passes this near the entry, m (0: by its mouths only).
    track_tolerance_m: float = 0.0

    @property
    def returning_to_room(self) -> bool:
        """Driving back from a mouth that led to dead ends only, into the room on top."""
        return self._returning and bool(self._nodes) and self._nodes[-1].room

    def in_room_pocket(self, max_turn_backs: int = 1) -> bool:
        """In the room on top, none of its mouths being explored and not driving back from one,
        having turned back at dead ends in it ``max_turn_backs`` times already: a dead end met
        now is a pocket of the room itself (a corridor no wall pair was seen in, wider than
        twice ``max_distance_m``), not a branch. Following the wall leads round it and out
        again; turning back there reverses the wall followed, whose other end may lead into the
        pocket again (EMC pick 10 s825332: turned back in the same pocket for 450 s). The first
        turn back is kept: it often is the shorter way on (pick 11 s542743)."""
        top = self._nodes[-1] if self._nodes else None
        return (
            top is not None
            and top.room
            and top.current_mouth is None
            and not self._returning
            and top.pocket_turns >= max_turn_backs
        )

    def _mouth_of(
        self, node: _Node, xy: XY, tolerance_m: float | None, axis: int | None
    ) -> int | None:
        # The mouth of room ``node`` PICO at ``xy`` is in (``nearest_mouth``; the loop
        # tolerance across unless ``tolerance_m``), None: none.
        tol = self.loop_tolerance_m if tolerance_m is None else tolerance_m
        at = (float(xy[0]), float(xy[1]))
        return nearest_mouth(node.mouths, at, tol, axis, self.mouth_along_m)

    def at_dead_mouth(
        self, xy: XY, tolerance_m: float | None = None, heading: int | None = None
    ) -> bool:
        """Whether ``xy`` lies at a mouth of the room on top that led to dead ends only (the
        corridor just driven back out of: Room follows the wall on past it); ``heading`` (quarter
        turns) the way PICO faces there, for the mouth's axis."""
        top = self._nodes[-1] if self._nodes else None
        if top is None or not top.room:
            return False
        i = self._mouth_of(top, xy, tolerance_m, None if heading is None else heading % 2)
        return i is not None and top.mouths[i].state == DEAD_END

    def into_dead_mouth(
        self,
        xy: XY,
        heading: int,
        tolerance_m: float | None = None,
        path_rooms: bool = True,
        max_turns: int = 2,
        own_mouths: bool = False,
    ) -> bool:
        """Whether PICO, at ``xy`` heading ``heading`` (quarter turns), is driving out of the
        room on top into a corridor it need not explore: with ``own_mouths``, a mouth of that
        room that led to dead ends only, entered the way it was left by (not the corridor just
        driven back out of), or — with ``path_rooms``, the room on top having no mouth there —
        a mouth of a room lower on the path, the way that room was left by it or entered by it:
        the room on top is that room again, entered by a way neither its mouths nor its track
        were recorded at, and the corridor leads round a loop back onto the path (explored when
        it is popped down to). Following the wall into it would drive the loop or the dead ends
        again. At most ``max_turns`` times per room node (``skip_mouth`` counts them): a room
        whose way back was recorded where it is not met again (every mouth dead, none the one it
        came in by) would be circled for ever; after that the wall is followed into such mouths
        again."""
        top = self._nodes[-1] if self._nodes else None
        if top is None or not top.room or top.mouth_turns >= max_turns:
            return False
        axis = heading % 2
        i = self._mouth_of(top, xy, tolerance_m, axis)
        if i is not None:
            mouth = top.mouths[i]
            return own_mouths and mouth.state == DEAD_END and mouth.heading == heading
        if not path_rooms:
            return False
        for node in self._nodes[:-1]:
            if not node.room:
                continue
            j = self._mouth_of(node, xy, tolerance_m, axis)
            if j is None:
                continue
            mouth = node.mouths[j]
            # entered by it (came from: on its axis, either way), or left by it the same way
            came_in = mouth.state == CAME_FROM
            if (came_in and mouth.axis == axis) or (not came_in and mouth.heading == heading):
                return True
        return False

    def skip_mouth(self, xy: XY, heading: int, tolerance_m: float | None = None) -> None:
        """PICO turns back at ``xy`` (``into_dead_mouth``): the room on top keeps the mouth as
        one that led to dead ends, so that driving out of it again is no new mouth either."""
        top = self._nodes[-1] if self._nodes else None
        if top is None or not top.room:
            return
        top.mouth_turns += 1
        if self._mouth_of(top, xy, tolerance_m, heading % 2) is None:
            at = (float(xy[0]), float(xy[1]))
            top.mouths.append(Mouth(at, DEAD_END, heading % 2, heading=heading))
            log.debug("mapper: mouth at %s leads round a loop onto the path: skipped", at)

    def enter_room(self, entry_xy: XY, heading: int | None = None) -> None:
        """Drive Safe is in a room, entered by ``entry_xy`` (where the corridor ended) heading
        ``heading`` (quarter turns; the entry mouth's axis)."""
        entry = (float(entry_xy[0]), float(entry_xy[1]))
        axis = None if heading is None else heading % 2
        top = self._nodes[-1] if self._nodes else None
        if top is not None and top.room:
            self._back_in_room(top)
            return
        if top is not None and len(self._nodes) == 1 and top.start and self._awaiting:
            # Spawned in a room: the start node is the room (no mouth came from).
            top.room, top.mouths, top.position = True, [], entry
            self._awaiting = False
            log.debug("mapper: the start is a room")
            return
        if self._returning:
            log.warning("mapper: entered a room at %s while returning to a crossing", entry)
            self._returning = False
        known = self._recognise_room(entry, axis)
        from pico_fsm.behaviour.mapper import _Node

        mouths = [Mouth(entry, CAME_FROM, axis)]
        if known is not None:
            # That room again (a loop through it), entered by a new way: a room of its own on
            # top, but with every mouth the known one has, each a dead end from here — those
            # led to dead ends, or back onto the path (explored when it is popped down to).
            # Else each was explored again.
            mouths += [Mouth(m.xy, DEAD_END, m.axis, m.end, m.heading) for m in known.mouths]
        room = _Node([0, 0, 0, 0], 0, entry, room=True, mouths=mouths)
        self._nodes.append(room)
        self._awaiting = False
        log.debug("mapper: room entered at %s", entry)

    def leave_room(self, mouth_xy: XY, heading: int | None = None) -> None:
        """Out of the room into the corridor at ``mouth_xy`` heading ``heading`` (quarter
        turns): a new mouth is explored; by the mouth it came in by, the room is done and popped
        (``_pop``: its branch becomes 4)."""
        top = self._nodes[-1] if self._nodes else None
        if top is None or not top.room:
            log.debug("mapper: left a room that is not on the path at %s", mouth_xy)
            return
        xy = (float(mouth_xy[0]), float(mouth_xy[1]))
        axis = None if heading is None else heading % 2
        i = nearest_mouth(top.mouths, xy, self.loop_tolerance_m, axis, self.mouth_along_m)
        if i is not None and top.mouths[i].state == CAME_FROM:
            log.debug("mapper: room left by the mouth it was entered by: done")
            self._pop()  # type: ignore[attr-defined]
            return
        if i is None:
            top.mouths.append(Mouth(xy, CURRENT, axis, heading=heading))
            i = len(top.mouths) - 1
        else:  # a mouth met before (the walls walked round again): explore it again
            top.mouths[i].state = CURRENT
        top.current_mouth = i
        top.position = top.mouths[i].xy  # returning: the node to come back to is this mouth
        log.debug("mapper: room left by mouth %d at %s", i, xy)

    def mouth_blocked(self, xy: XY) -> bool:
        """A wall across the corridor of the mouth being explored, at ``xy`` (Drive Safe's
        BlockedAhead: it follows the wall from here, round the corridor's end and back out): the
        mouth led to a dead end, its corridor ending at ``xy``. Before, back in the room by the
        mouth just left the Mapper took it for no corridor at all, and out of it again for a new
        one: a short dead end off a room was entered, rounded and left again for ever (EMC pick
        11 s135119). Returns whether the room on top had a mouth being explored."""
        top = self._nodes[-1] if self._nodes else None
        if top is None or not top.room or self._returning or top.current_mouth is None:
            return False
        mouth = top.mouths[top.current_mouth]
        if mouth.state != CURRENT:
            return False
        mouth.state, mouth.end = DEAD_END, (float(xy[0]), float(xy[1]))
        top.current_mouth = None
        log.debug("mapper: the corridor of mouth %s is blocked at %s: a dead end", mouth.xy, xy)
        return True

    def room_branch_dead(self, node: _Node, end_xy: XY | None = None) -> None:
        """The mouth being explored led to dead ends only (called for a room on top); its
        corridor ended at ``end_xy`` straight on from it, if given."""
        if node.current_mouth is not None:
            node.mouths[node.current_mouth].state = DEAD_END
            if end_xy is not None:
                node.mouths[node.current_mouth].end = (float(end_xy[0]), float(end_xy[1]))
            node.current_mouth = None
        self._returning = True

    def _back_in_room(self, room: _Node) -> None:
        if self._returning:  # back from a mouth that led to dead ends only
            self._returning = False
            return
        i = room.current_mouth
        if i is not None and room.mouths[i].state == CURRENT:
            # Re-entered by the mouth just left, with no dead end on the way: no corridor.
            del room.mouths[i]
            room.current_mouth = None

    def _recognise_room(self, entry: XY, axis: int | None = None) -> _Node | None:
        # A corridor that ends at a mouth of a room on the path: that room again (a loop).
        for index, node in enumerate(self._nodes):
            if not node.room:
                continue
            i = nearest_mouth(node.mouths, entry, self.loop_tolerance_m, axis, self.mouth_along_m)
            if i is None or node.mouths[i].state == CAME_FROM:
                continue
            node.mouths[i].state = DEAD_END
            d = math.dist(node.mouths[i].xy, entry)
            self.loops.append(LoopClosure(index, entry, d))
            log.debug("mapper: room %d entered again by mouth %d (a loop)", index, i)
            return node
        # ... or beside its track, by a way none of its mouths was recorded at.
        if self.track_tolerance_m <= 0.0:
            return None
        for index, node in enumerate(self._nodes):
            if not node.room or not node.track:
                continue
            d = min(math.dist(p, entry) for p in node.track)
            if d <= self.track_tolerance_m:
                self.loops.append(LoopClosure(index, entry, d))
                log.debug("mapper: room %d entered again beside its track (a loop)", index)
                return node
        return None
