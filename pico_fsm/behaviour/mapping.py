"""What Decision Making asks of its map: the seed's node codes and the ``CrossingMap`` protocol.

Two objects answer Decision Making's map calls: the exploring
:class:`~pico_fsm.behaviour.mapper.Mapper` (the seed's node array, built as PICO drives) and the
:class:`~pico_fsm.behaviour.replay.ReplayPlan` (a stored way out, driven again on the second
run). The runtime puts one of them in ``Pico.mapper``; the actions and conditions of
``pico_fsm.behaviour`` call only what :class:`CrossingMap` lists, so either can stand in.

Every crossing is a node ``[current, right, ahead, left]`` (counter-clockwise, in the frame of
the robot arriving at it). ``current`` is 3 (arriving) or 4 (returning from a dead end); the
others are 0 wall, 1 open and unexplored, 2 came from there, 4 open but leads to dead end(s).
Directions are absolute quarter turns counter-clockwise of the odometry frame's x axis.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Protocol

from pico_fsm.behaviour.loops import XY, LoopClosure

if TYPE_CHECKING:
    from pico_fsm.behaviour.mapgraph import MapGraph
    from pico_fsm.behaviour.replay import RoomTarget

__all__ = ["SLOT", "SLOTS", "CrossingMap", "absolute", "check_code", "heading_index"]

WALL, OPEN, CAME_FROM, CURRENT, DEAD_END = 0, 1, 2, 3, 4
RETURNING = 4  # the value of ``current`` when PICO returns from a dead end
SLOTS = ("back", "right", "ahead", "left")  # index in the node = slot, counter-clockwise
SLOT = {name: i for i, name in enumerate(SLOTS)}


def absolute(frame: int, slot: int) -> int:
    """The absolute direction of ``slot`` in a node written in ``frame`` (robot heading)."""
    return (frame + 2 + slot) % 4


def heading_index(yaw_rad: float) -> int:
    """Odometry yaw quantised to quarter turns (maze corridors are axis-aligned)."""
    return round(yaw_rad / (math.pi / 2)) % 4


def check_code(code: Sequence[int]) -> tuple[int, int, int, int]:
    """An arrival code ``[3, right, ahead, left]`` with 0/1 openings, else ValueError."""
    values = tuple(int(v) for v in code)
    if len(values) != 4 or any(v not in (WALL, OPEN) for v in values[1:]):
        raise ValueError(f"a crossing code is [3, right, ahead, left] with 0 or 1, got {code!r}")
    return values[0], values[1], values[2], values[3]


class CrossingMap(Protocol):
    """The calls Decision Making's actions and conditions (and the run summary) make on the map
    in ``Pico.mapper``: the exploring Mapper and the replay plan both follow it.

    Positions are odometry metres, ``heading_rad`` odometry yaw; directions are the seed's
    ``back``/``right``/``ahead``/``left`` in the frame of the robot arriving at the crossing.
    """

    loop_tolerance_m: float  # a crossing within this of a known node is that node, m
    return_tolerance_m: float  # returning: farther than this from the node, a missed crossing

    @property
    def nodes(self) -> list[list[int]]:
        """The node array (the summary's ``final_map``)."""

    @property
    def returning(self) -> bool:
        """True while PICO drives back towards the last node after a dead end."""

    @property
    def returning_to_room(self) -> bool:
        """Driving back from a room's mouth that led to dead ends only, into the room."""

    def in_room_pocket(self, max_turn_backs: int = 1) -> bool:
        """In a room with none of its mouths being explored, turned back at dead ends in it
        ``max_turn_backs`` times already: a dead end is a pocket of it."""

    @property
    def loops(self) -> list[LoopClosure]:
        """The loops closed so far (a replay closes none)."""

    @property
    def graph(self) -> MapGraph | None:
        """The mapped graph (the summary's ``mapped_graph``), if there is one."""

    def reset(self, start_xy: XY | None = None, start_yaw_rad: float | None = None) -> None:
        """Forget the run driven so far; PICO stands at the start."""

    def arrive(
        self,
        code: tuple[int, int, int, int] | list[int],
        position_xy: XY,
        heading_rad: float | None = None,
    ) -> None:
        """PICO is at a crossing centre and sees ``code`` (``[3, right, ahead, left]``)."""

    def see(self, depths: Mapping[int, float], from_xy: XY, **params: float) -> None:
        """At the crossing just arrived at, the laser shows the way free ``depths[d]`` m along
        absolute direction ``d`` (quarter turns), seen from ``from_xy``."""

    def mouth_blocked(self, xy: XY) -> bool:
        """A wall across the corridor of the room's mouth being explored, at ``xy``: a dead
        end. Returns whether there was such a mouth."""

    def open_seen(self, direction: str) -> None:
        """At the crossing arrived at, the laser sees open space through ``direction``, an
        opening of the crossing now: open, whatever was recorded there before."""

    def choose(self, strategy: str | None = None, *, prefer: Sequence[str] = ()) -> str:
        """The direction to take at the crossing arrived at (the same until the next arrive)."""

    def turned(self, direction: str) -> None:
        """The turn chosen was made."""

    def dead_end(self, position_xy: XY | None = None, heading_rad: float | None = None) -> None:
        """The corridor being driven ended: PICO turns back."""

    @property
    def room_target(self) -> RoomTarget | None:
        """In a room: the mouth to make for straight across it (a replay); None: follow the
        wall (exploring)."""

    def enter_room(self, entry_xy: XY, heading_rad: float | None = None) -> None:
        """Drive Safe is in a room, entered by ``entry_xy`` (where the corridor ended),
        heading ``heading_rad``."""

    track_tolerance_m: float  # a room's track this near a new entry: that room again, m

    def leave_room(self, mouth_xy: XY, heading_rad: float | None = None) -> None:
        """Out of a room into the corridor at ``mouth_xy``, heading ``heading_rad``."""

    mouth_along_m: float  # a mouth met again matches up to this far along its corridor, m

    def at_dead_mouth(
        self, xy: XY, tolerance_m: float | None = None, heading_rad: float | None = None
    ) -> bool:
        """Whether ``xy`` lies at a mouth of the room PICO is in that led to dead ends only
        (PICO heading ``heading_rad``, odometry yaw: the mouth's axis)."""

    def into_dead_mouth(
        self,
        xy: XY,
        heading_rad: float,
        tolerance_m: float | None = None,
        path_rooms: bool = True,
        max_turns: int = 2,
        own_mouths: bool = False,
    ) -> bool:
        """Whether PICO at ``xy`` heading ``heading_rad`` drives out of the room it is in into a
        corridor that led to dead ends, or round a loop onto the path (a room lower on it)."""

    def skip_mouth(self, xy: XY, heading_rad: float, tolerance_m: float | None = None) -> None:
        """PICO turns back at ``xy`` (``into_dead_mouth``): the room keeps it as a dead mouth."""

    def trace(self, xy: XY, sample_m: float = 0.25, join_m: float = 0.0) -> None:
        """PICO is at ``xy`` in a room (every tick there): what exploring drove across it."""

    def poses(self) -> list[list[float] | None]:
        """Per node ``[x, y, frame]`` (the summary's ``final_map_poses``); none for a replay."""
