"""A lost replay explores: when the stored way can no longer be followed, Decision Making goes
on as a first run does (``machines/decision_making.yaml``'s ``LostAtCrossing``,
``LostAtDeadEnd``, ``LostInRoom``).

The replay plan (``pico_fsm.behaviour.replay.ReplayPlan``) says when it is lost
(``ReplayPlan.lost``): a crossing without the opening the way leaves by, a dead end or a room the
way does not cross (a room crossed along its wall after its shortcut failed is one), or — the
net under everything else — the replay has taken far longer than its way's length needs
(``replay_lost``'s ``seconds_per_m`` and ``margin_s``). ``explore_instead`` then puts a fresh
exploring Mapper in the plan's place, its start where PICO is: the strategy and the Mapper's
rules (dead ends, loops, rooms) take it out from there, never wandering to the time limit on a
plan that no longer fits the maze.
"""

from __future__ import annotations

import logging

from pico_fsm.behaviour.mapper import Mapper
from pico_fsm.behaviour.model import Pico, found_now, remember_found
from pico_fsm.behaviour.registry import library
from pico_fsm.behaviour.replay import ReplayPlan

log = logging.getLogger(__name__)


def lost_reason(pico: Pico, seconds_per_m: float, margin_s: float) -> str:
    """Why the replay PICO drives cannot be followed any more ("": it can, or no replay)."""
    plan = pico.mapper
    if not isinstance(plan, ReplayPlan):
        return ""
    if plan.lost:
        return plan.lost
    length = plan.way_length_m
    if length is not None and pico.t - plan.since_t > margin_s + seconds_per_m * length:
        return f"{pico.t - plan.since_t:.1f} s on a way of {length:.1f} m"
    return ""


@library.condition("replay_lost")
def replay_lost(pico: Pico, seconds_per_m: float = 12.0, margin_s: float = 60.0) -> bool:
    """Replaying, the plan can no longer be followed: it says so (a crossing without the way's
    opening, a dead end or a room off the way), or the run has taken longer than ``margin_s``
    plus ``seconds_per_m`` per metre of the way (a replay drives about 4 s a metre)."""
    why = lost_reason(pico, seconds_per_m, margin_s)
    remember_found(pico, "replay_lost", why)
    return bool(why)


@library.action("explore_instead")
def explore_instead(pico: Pico) -> None:
    """The replay is lost (what ``replay_lost`` found this tick): a fresh exploring Mapper takes
    its place, its start where PICO is now, heading as it heads (the strategy is
    ``choose_direction``'s at the next crossing)."""
    why = found_now(pico, "replay_lost")
    if not why:
        return
    mapper = Mapper(rng=pico.memory.rng)
    if pico.percept is not None:
        pose = pico.percept.odometry
        mapper.reset(start_xy=(pose.x, pose.y), start_yaw_rad=pose.yaw)
    pico.mapper = mapper
    pico.memory.replay_lost = why
    log.info("t=%.3f replay lost (%s): exploring from here", pico.t, why)


@library.action("replan_or_explore")
def replan_or_explore(
    pico: Pico,
    max_replans: int = 2,
    within_m: float = 0.6,
    room_within_m: float = 3.0,
    room_shuts_passage: bool = True,
) -> None:
    """The replay is lost (what ``replay_lost`` found this tick): plan the way again over the
    mapped graph from where PICO is (``ReplayPlan.replan``: at a crossing from its node, at a
    dead end from the node its passage left, both within ``within_m``; in a room from its node
    nearest PICO, within ``room_within_m``, and with ``room_shuts_passage`` the corridor
    passage that led into the room avoided; what was found shut avoided), at most
    ``max_replans`` times a run; else (no such node, no way out from there, or overdue on the
    way) explore from here (``explore_instead``). Before, every lost replay explored with a
    Mapper that knew nothing of the map (EMC pick 9 s901741 s2: lost at a dead end at 77 s, it
    timed out at 600 s)."""
    why = found_now(pico, "replay_lost")
    plan = pico.mapper
    if not why or not isinstance(plan, ReplayPlan):
        return
    if pico.percept is not None and plan.replans < max_replans:
        pose = pico.percept.odometry
        xy = (pose.x, pose.y)
        if plan.replan(xy, pose.yaw, within_m, room_within_m, pico.t, room_shuts_passage):
            log.info("t=%.3f replay lost (%s): planned again from here", pico.t, why)
            return
    explore_instead(pico)
