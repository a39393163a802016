"""The model the state machines run on: what PICO knows at this tick.

The transitions machine is built on one ``Pico`` (a :class:`pico_fsm.fsm.model.Model`); the
conditions, actions and controllers of PICO's library (:mod:`pico_fsm.behaviour.library`) read it
and write only its ``memory`` and ``command``. It holds no
simulator object: the same model runs on any source of ``Percept`` values.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from pico_fsm.fsm.model import Model
from pico_fsm.messages import Percept, Situation

if TYPE_CHECKING:
    from pico_fsm.behaviour.mapping import CrossingMap


@dataclass
class Memory:
    """What the behaviour remembers between ticks (the seed keeps these in its nodes)."""

    corridor_width_m: float | None = None  # remembered width for one-wall centring
    turn_choice: str | None = None  # "left" / "right" / "ahead" / "back" chosen at a crossing
    crossing: str | None = None  # crossing type found at the last centre
    turn_start_yaw: float | None = None  # odometry yaw when the turn began
    # The heading reference (pico_fsm.behaviour.compass): odometry's yaw drift off the maze axes,
    # once measured between walls.
    yaw_drift_rad: float | None = None
    last_progress_t: float = 0.0  # for stuck detection
    last_progress_xy: tuple[float, float] = (0.0, 0.0)
    last_progress_yaw: float | None = None  # odometry yaw at the last progress (a turn is progress)
    crossing_xy: tuple[float, float] | None = None  # odometry position of the last crossing centre
    # The crossing's own depth (the far wall ahead, seen where the corridor ended): the width the
    # crossing patterns are scaled by there, when the crossing's arms are narrower or wider
    # than the corridor PICO came by. None: the corridor's width.
    crossing_depth_m: float | None = None
    counts: dict[str, int] = field(default_factory=dict)  # the ``count`` action's counters
    # Where and when Enter Crossing began (the corridor's end: ``mark_entry``), m and s.
    entry_xy: tuple[float, float] | None = None
    entry_t: float | None = None
    # The maze axis PICO drove along there (drift-corrected yaw, a multiple of π/2; None before
    # the heading reference): Enter Crossing holds it, so a Safety escape that turned PICO more
    # than 45° does not make it enter (and record) the crossing facing another arm.
    entry_axis_rad: float | None = None
    # The maze axis a turn (or a crossing gone straight through) ended on (``mark_exit_axis``):
    # Exit Crossing holds it, back from Safety too (not the nearest axis the escape left PICO
    # nearer to: it drove off down the wrong arm, or back).
    exit_axis_rad: float | None = None
    # Room's wall track (``track_room``: a point every sample) and whether it closed on itself.
    room_track: list[tuple[float, float]] | None = None
    circling: bool = False
    # Room is rounding the end of its wall (``follow_wall``: held until the end is well ahead).
    rounding: bool = False
    view_unusable_t: float | None = None  # last tick the laser's view was unusable, simulated s
    # When the replay began crossing a room to its mouth (``start_shortcut``), simulated s:
    # Safety interrupting ToMouth does not restart ShortcutFailed's clock.
    shortcut_since_t: float | None = None
    shortcut_safety: int = 0  # ... and how often Safety has interrupted it since
    shortcut_order: int | None = None  # ... and the hop of the way it leaves the room at
    # Why the replay's plan could no longer be followed, once it could not (``explore_instead``:
    # an exploring Mapper took its place); "" while replaying on plan, or exploring.
    replay_lost: str = ""
    time_limit_s: float | None = None  # the run's limit (set by the episode), simulated s
    # Arrow signs (pico_fsm.behaviour.signs): those that decided at a crossing (a key each, so
    # none decides twice) and what happened there (the run summary's signs.obeyed).
    signs_used: set[tuple[str, float, float]] = field(default_factory=set)
    signs_decided: list[dict[str, Any]] = field(default_factory=list)
    # What a condition found and when (simulated s), by the condition's name: the same tick's
    # action of its transition takes it (``found_now``) rather than searching again with its
    # own copy of the parameters (room_sign -> aim_at_sign, planned_turn, planned_room).
    found: dict[str, tuple[float, Any]] = field(default_factory=dict)
    # A sign that decided in a room (``aim_at_sign``): the point to drive to, odometry m, and
    # the way to go from there (odometry yaw, rad); where and when PICO last looked round.
    sign_goal_xy: tuple[float, float] | None = None
    sign_way_rad: float | None = None
    looked_round_xy: tuple[float, float] | None = None
    looked_round_t: float | None = None  # simulated s
    # The look going on (RoomLook): when it began, less the time Blind interrupted it, and the
    # state it began from (Blind's history brings PICO back into it, not anew).
    look_t: float | None = None  # simulated s
    look_from: str = ""
    blind_t: float | None = None  # when Blind last began (``mark_blind``), simulated s
    # Strategy objects used without a mapper (``choose_direction``), one per strategy name.
    strategies: dict[str, Any] = field(default_factory=dict)
    rng: Any = None  # the run's seeded numpy Generator (set by the runtime)
    extra: dict[str, Any] = field(default_factory=dict)  # anything a new callable needs

    @property
    def pattern_width_m(self) -> float | None:
        """The width the crossing patterns are scaled by: the crossing's depth in a crossing,
        else the remembered corridor width."""
        return self.crossing_depth_m or self.corridor_width_m


def remember_found(pico: Pico, condition: str, value: Any) -> None:
    """Keep what ``condition`` found this tick for its transition's action."""
    pico.memory.found[condition] = (pico.t, value)


def found_now(pico: Pico, condition: str) -> Any:
    """What ``condition`` found on this tick (None: nothing, or on an earlier tick)."""
    seen = pico.memory.found.get(condition)
    return seen[1] if seen is not None and seen[0] == pico.t else None


@dataclass(repr=False)
class Pico(Model):
    """The transitions model. ``state`` is set by the machine."""

    percept: Percept | None = None
    situation: Situation = field(default_factory=Situation)
    memory: Memory = field(default_factory=Memory)
    mapper: CrossingMap | None = None  # the exploring Mapper, or a replay plan
    crossings: Any = None  # the crossing patterns loaded from machines/crossings.yaml
