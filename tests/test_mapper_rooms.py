"""The Mapper's rooms: one node whose branches are the mouths met along the followed wall."""

from __future__ import annotations

import math

from pico_fsm.behaviour.mapper import Mapper
from pico_fsm.behaviour.rooms import CAME_FROM, CURRENT, DEAD_END, ROOM_CODE

UP, LEFT, DOWN, RIGHT = math.pi / 2, math.pi, -math.pi / 2, 0.0


def corridor_into_a_room() -> Mapper:
    """PICO drives up its start corridor, meets a T at (0, 2), turns right, and the branch ends
    in a room it enters at (2, 2)."""
    m = Mapper("right_first")
    m.reset(start_xy=(0.0, 0.0), start_yaw_rad=UP)
    m.arrive([3, 1, 0, 1], (0.0, 2.0), heading_rad=UP)
    assert m.choose() == "right"
    m.turned("right")
    m.enter_room((2.0, 2.0))
    return m


def test_a_room_entered_from_a_corridor_is_one_node_written_as_driven_through() -> None:
    m = corridor_into_a_room()
    assert m.nodes == [[3, 0, 2, 0], [3, 0, 1, 2], ROOM_CODE]
    room = m._nodes[-1]
    assert [(mo.xy, mo.state) for mo in room.mouths] == [((2.0, 2.0), CAME_FROM)]


def test_each_mouth_is_explored_and_a_dead_one_marked_4() -> None:
    m = corridor_into_a_room()
    m.leave_room((4.0, 3.0))  # the first mouth along the wall
    room = m._nodes[-1]
    assert room.mouths[-1].state == CURRENT
    m.dead_end((4.0, 4.0), heading_rad=UP)  # its corridor ends at once
    assert room.mouths[-1].state == DEAD_END and m.returning
    m.enter_room((4.0, 3.0))  # back in the room: on along the wall
    assert not m.returning
    m.leave_room((3.0, 5.0))  # the next mouth
    assert room.mouths[-1].state == CURRENT and len(room.mouths) == 3


def test_dead_ends_beyond_a_mouth_propagate_back_to_the_room() -> None:
    m = corridor_into_a_room()
    m.leave_room((4.0, 3.0))
    m.arrive([3, 0, 0, 1], (4.0, 5.0), heading_rad=UP)  # a left corner beyond the mouth
    m.turned(m.choose())
    m.dead_end((2.0, 5.0), heading_rad=LEFT)  # ... and a dead end behind it
    m.arrive([3, 1, 0, 0], (4.0, 5.0), heading_rad=RIGHT)  # back at the corner: popped
    assert m.choose() == "right"  # the way it came
    m.turned("right")
    room = m._nodes[-1]
    assert room.mouths[-1].state == DEAD_END and m.returning
    m.enter_room((4.0, 3.0))
    assert not m.returning and m.nodes[-1] == ROOM_CODE


def test_leaving_by_the_mouth_it_came_in_by_pops_the_room_and_marks_its_branch_4() -> None:
    m = corridor_into_a_room()
    m.leave_room((4.0, 3.0))
    m.dead_end((4.0, 4.0), heading_rad=UP)
    m.enter_room((4.0, 3.0))
    m.leave_room((2.1, 2.05))  # all round the walls, back at the entry: nothing found
    assert m.returning
    # The T's branch into the room is now a dead end (current 4, the seed's rule) ...
    assert m.nodes == [[3, 0, 2, 0], [4, 0, 1, 2]]
    m.arrive([3, 0, 1, 1], (0.0, 2.05), heading_rad=LEFT)
    assert m.choose() == "ahead"  # ... back at the T, on into its other arm


def test_spawned_in_a_room_the_start_node_is_the_room() -> None:
    m = Mapper("right_first")
    m.reset(start_xy=(1.0, 1.0), start_yaw_rad=0.3)
    m.enter_room((1.0, 1.0))
    assert m.nodes == [ROOM_CODE] and m._nodes[0].room and m._nodes[0].start
    m.leave_room((3.0, 1.0))
    m.arrive([3, 1, 0, 1], (5.0, 1.0), heading_rad=RIGHT)
    assert len(m.nodes) == 2


def test_re_entered_by_the_mouth_just_left_with_no_dead_end_it_was_no_mouth() -> None:
    m = corridor_into_a_room()
    m.leave_room((4.0, 3.0))
    m.enter_room((4.0, 3.02))
    assert len(m._nodes[-1].mouths) == 1 and m._nodes[-1].current_mouth is None


def test_a_room_entered_again_by_a_loop_is_recognised_and_its_mouth_marked_4() -> None:
    m = corridor_into_a_room()
    room = m._nodes[-1]
    m.leave_room((4.0, 3.0))  # mouth A: its corridor ends
    m.dead_end((4.0, 4.0), heading_rad=UP)
    m.enter_room((4.0, 3.0))
    m.leave_room((3.0, 5.0))  # mouth B: a corner beyond it ...
    m.arrive([3, 1, 0, 0], (3.0, 6.0), heading_rad=UP)
    m.turned(m.choose())
    m.arrive([3, 1, 0, 0], (5.0, 6.0), heading_rad=RIGHT)
    m.turned(m.choose())
    m.enter_room((5.0, 3.0))  # ... and a room at a mouth not met yet: a new room node
    assert len(m.loops) == 0 and m.nodes[-1] == ROOM_CODE
    m.leave_room((6.0, 2.0))
    m.arrive([3, 1, 0, 0], (6.0, 1.0), heading_rad=DOWN)
    m.turned(m.choose())
    m.enter_room((4.05, 3.02))  # this corridor ends at the first room's mouth A: a loop
    assert len(m.loops) == 1 and m.loops[0].node_index == 2
    assert room.mouths[1].state == DEAD_END and room.mouths[2].state == CURRENT


def test_a_wide_mouth_met_again_farther_along_its_corridor_is_the_same_mouth() -> None:
    # A 1.5 m corridor leaves the room north: its wall pair shows where PICO drives near its
    # middle, so PICO leaves by it at y 3.0 and, back in the room, meets it again at y 3.7.
    m = corridor_into_a_room()
    m.mouth_along_m = 1.2
    m.leave_room((4.0, 3.0), heading_rad=UP)
    m.dead_end((4.0, 5.0), heading_rad=UP)
    m.enter_room((4.0, 3.8), heading_rad=DOWN)
    assert m.at_dead_mouth((4.05, 3.3), heading_rad=DOWN)  # driving back out: the same, dead
    assert m.at_dead_mouth((4.05, 3.7), heading_rad=UP)  # round the walls again: still it
    assert not m.at_dead_mouth((4.6, 3.7), heading_rad=UP)  # a parallel corridor beside it
    assert not m.at_dead_mouth((4.6, 3.2), heading_rad=RIGHT)  # one leaving east there
    m.mouth_along_m = 0.0  # without the along tolerance: 0.7 m away is another mouth
    assert not m.at_dead_mouth((4.05, 3.7), heading_rad=UP)


def test_a_crossing_already_popped_reached_again_by_another_mouth_turns_pico_back() -> None:
    # The room's mouth at (4, 3) leads north to a left corner at (4, 5) and a dead end: the
    # corner is popped, the mouth dead. A second mouth at (5, 3.5) joins the same corridor:
    # PICO reaches the corner again, turns back there, and that mouth is dead too.
    m = corridor_into_a_room()
    m.leave_room((4.0, 3.0), heading_rad=UP)
    m.arrive([3, 0, 0, 1], (4.0, 5.0), heading_rad=UP)
    m.turned(m.choose())  # left
    m.dead_end((2.0, 5.0), heading_rad=LEFT)
    m.arrive([3, 1, 0, 0], (4.0, 5.0), heading_rad=RIGHT)
    m.turned(m.choose())  # right: the way it came; the corner is popped
    m.enter_room((4.0, 3.0), heading_rad=DOWN)
    room = m._nodes[-1]
    assert room.mouths[1].state == DEAD_END
    m.leave_room((5.0, 3.5), heading_rad=UP)
    depth = len(m.nodes)
    m.arrive([3, 0, 0, 1], (4.1, 5.05), heading_rad=UP)  # the corner again
    assert len(m.nodes) == depth and m.choose() == "back"
    m.turned("back")
    assert m.returning and room.mouths[2].state == DEAD_END
    # A crossing whose openings differ from the popped one's is explored (a node misread).
    m2 = corridor_into_a_room()
    m2._done = list(m._done)
    m2.leave_room((5.0, 3.5), heading_rad=UP)
    m2.arrive([3, 1, 0, 1], (4.1, 5.05), heading_rad=UP)
    assert len(m2.nodes) == 4 and m2.choose() == "right"


def test_a_loop_closed_from_a_rooms_mouth_marks_that_mouth_4() -> None:
    # The mouth at (3, 3) leads round to the T at (0, 2) the room was reached from, entering it
    # by its unexplored west branch: a loop. Both ends are dead ends — the T's west branch and
    # the room's mouth, so back in the room Room follows the wall on past it (before, the mouth
    # stayed "being explored" and PICO closed the same loop again and again).
    m = corridor_into_a_room()
    room = m._nodes[-1]
    m.leave_room((3.0, 3.0), heading_rad=UP)
    m.arrive([3, 1, 1, 0], (0.05, 2.0), heading_rad=RIGHT)  # the T again, from the west
    assert len(m.loops) == 1 and m.loops[0].node_index == 1
    assert room.mouths[1].state == DEAD_END
    assert m.choose() == "back"
    m.turned("back")
    m.enter_room((3.0, 3.0), heading_rad=DOWN)
    assert m.at_dead_mouth((3.0, 3.1), heading_rad=UP)
    assert m._nodes[1].cells[2] == DEAD_END  # the T's west branch (absolute: 2 = west)


def test_a_room_entered_again_beside_its_track_is_known_by_its_dead_mouths() -> None:
    # A room re-entered by a way none of its mouths was recorded at: where PICO drove in it
    # (its track) passes the entry, so the new room node knows the old one's mouths, each a
    # dead end from here (not explored again).
    m = corridor_into_a_room()
    m.track_tolerance_m = 0.5
    for x in (2.0, 2.5, 3.0, 3.5, 4.0):
        m.trace((x, 2.4))  # along the room's wall
    m.leave_room((4.0, 3.0), heading_rad=UP)  # a mouth up: its corridor ...
    m.arrive([3, 1, 0, 0], (4.0, 5.0), heading_rad=UP)  # ... to a corner
    m.turned(m.choose())  # east, and round into the room again by another way
    m.enter_room((3.0, 2.7), heading_rad=DOWN)  # beside the track, at no recorded mouth
    room = m._nodes[-1]
    assert room.room and len(m.loops) == 1
    assert [mo.state for mo in room.mouths] == [CAME_FROM, DEAD_END, DEAD_END]
    # ... without the track (tolerance 0: by mouths only) a room of its own, knowing nothing
    m2 = corridor_into_a_room()
    for x in (2.0, 2.5, 3.0, 3.5, 4.0):
        m2.trace((x, 2.4))
    m2.leave_room((4.0, 3.0), heading_rad=UP)
    m2.arrive([3, 1, 0, 0], (4.0, 5.0), heading_rad=UP)
    m2.turned(m2.choose())
    m2.enter_room((3.0, 2.7), heading_rad=DOWN)
    assert [mo.state for mo in m2._nodes[-1].mouths] == [CAME_FROM] and not m2.loops


def test_a_dead_mouth_is_met_anywhere_along_its_corridor_up_to_its_end() -> None:
    # Following the wall into a mouth, the wall pair shows up only deep inside: the mouth whose
    # corridor ended straight on is that one anywhere up to its dead end, not a new one.
    m = corridor_into_a_room()
    m.mouth_along_m = 1.2
    m.leave_room((4.0, 3.0), heading_rad=UP)
    m.dead_end((4.0, 6.0), heading_rad=UP)  # 3 m on, straight
    m.enter_room((4.0, 3.0), heading_rad=DOWN)
    assert m.at_dead_mouth((4.1, 5.5), heading_rad=UP)  # 2.5 m in: the same mouth
    assert not m.at_dead_mouth((4.1, 7.5), heading_rad=UP)  # beyond its end: not
    assert not m.at_dead_mouth((5.0, 5.5), heading_rad=UP)  # another corridor beside it


def test_driving_into_a_dead_mouth_the_way_it_was_left_by_is_not_worth_following() -> None:
    # Room's wall track into a mouth that led to dead ends only: turn back (MouthTurn); driving
    # out of it (the corridor just driven back out of) is no such mouth.
    m = corridor_into_a_room()
    m.mouth_along_m = 1.2
    m.leave_room((4.0, 3.0), heading_rad=UP)
    m.dead_end((4.0, 4.0), heading_rad=UP)
    m.enter_room((4.0, 3.0), heading_rad=DOWN)
    assert m.into_dead_mouth((4.0, 3.2), heading_rad=UP, own_mouths=True)  # in, as left by
    assert not m.into_dead_mouth((4.0, 3.2), heading_rad=DOWN, own_mouths=True)  # back out
    assert not m.into_dead_mouth((6.0, 3.2), heading_rad=UP, own_mouths=True)  # not met yet
    assert not m.into_dead_mouth((4.0, 3.2), heading_rad=UP)  # own mouths off (the YAML's)


def test_a_mouth_of_a_room_lower_on_the_path_leads_round_a_loop() -> None:
    # EMC pick 9 s918848: the start room left by its east mouth, the loop through the west part
    # back into the same room by a way none of its mouths nor its track was recorded at — a
    # room of its own on top. Its wall track out by the start room's east mouth again is the
    # loop once more: turn back (skip_mouth keeps it), on along the wall to its other mouth.
    m = Mapper("right_first")
    m.reset(start_xy=(3.4, 1.8), start_yaw_rad=UP)
    m.enter_room((3.4, 1.8), heading_rad=UP)  # spawned in a room
    m.mouth_along_m = 1.2
    m.leave_room((5.1, 0.43), heading_rad=LEFT)  # its east mouth, seen in the corridor west
    m.arrive([3, 0, 0, 1], (5.7, 0.4), heading_rad=RIGHT)  # round the loop ...
    m.turned(m.choose())
    m.arrive([3, 0, 0, 1], (5.7, 1.7), heading_rad=UP)
    m.turned(m.choose())
    m.enter_room((4.2, 2.75), heading_rad=LEFT)  # ... into the same room, far from its track
    assert len(m._nodes) == 4 and m._nodes[-1].room
    assert m.into_dead_mouth((5.04, 0.36), heading_rad=LEFT)  # out by the east mouth again
    assert not m.into_dead_mouth((5.04, 0.36), heading_rad=LEFT, path_rooms=False)
    assert not m.into_dead_mouth((3.5, 3.4), heading_rad=UP)  # its north mouth: explore it
    m.skip_mouth((5.04, 0.36), heading_rad=LEFT)
    top = m._nodes[-1]
    assert [mo.state for mo in top.mouths] == [CAME_FROM, DEAD_END]
    assert m.at_dead_mouth((5.04, 0.36), heading_rad=RIGHT)  # back out of it: on along the wall
    m.leave_room((3.5, 3.4), heading_rad=UP)
    assert top.mouths[-1].state == CURRENT and len(m._nodes) == 4


def test_turning_back_in_known_mouths_is_bounded_per_room() -> None:
    # A room whose way back was recorded where it is not met again (every mouth dead, none the
    # one it came in by) would be circled for ever: after max_turns the wall is followed again.
    m = corridor_into_a_room()
    m.mouth_along_m = 1.2
    m.leave_room((4.0, 3.0), heading_rad=UP)
    m.dead_end((4.0, 4.0), heading_rad=UP)
    m.enter_room((4.0, 3.0), heading_rad=DOWN)
    for _ in range(2):
        assert m.into_dead_mouth((4.0, 3.2), heading_rad=UP, max_turns=2, own_mouths=True)
        m.skip_mouth((4.0, 3.2), heading_rad=UP)
    assert not m.into_dead_mouth((4.0, 3.2), heading_rad=UP, max_turns=2, own_mouths=True)
    assert m.into_dead_mouth((4.0, 3.2), heading_rad=UP, max_turns=3, own_mouths=True)


def test_a_room_left_back_down_the_path_past_nodes_with_nothing_left_is_done() -> None:
    # EMC pick 9 s721014: a room beginning right at a corner (its entry recorded beyond it);
    # the wall track drives back out through the corner and the crossing before it to the
    # node below them, by the branch that led to the room: done with them all (as by the
    # room's came-from mouth), back at that node with its branch 4 — not a loop to turn back
    # from into the room again.
    m = Mapper("right_first")
    m.reset(start_xy=(0.0, 0.0), start_yaw_rad=UP)
    m.arrive([3, 0, 0, 1], (0.0, 2.0), heading_rad=UP)  # a left corner: west
    m.turned(m.choose())
    m.arrive([3, 0, 0, 1], (-2.0, 2.0), heading_rad=LEFT)  # a left corner again: south
    m.turned(m.choose())
    m.arrive([3, 0, 0, 1], (-2.0, 0.0), heading_rad=DOWN)  # and east, into a room at once
    m.turned(m.choose())
    m.enter_room((-1.0, 0.0), heading_rad=RIGHT)
    assert len(m._nodes) == 5
    m.leave_room((-2.0, 0.8), heading_rad=UP)  # out north, through the corner it came by ...
    m.arrive([3, 1, 0, 0], (-1.9, 2.0), heading_rad=UP)  # ... to the corner before it
    assert len(m._nodes) == 3 and not m.loops and not m.returning
    below = m._nodes[-1]
    assert below.cells[3] == DEAD_END  # its south branch (to the room): dead ends only
    assert m.choose() == "right"  # back east, the way it first came


def test_a_dead_end_in_the_room_itself_is_a_pocket_of_it_after_one_turn_back() -> None:
    # EMC pick 10 s825332: following the start room's wall into a 1.5 m wide pocket (no wall
    # pair: no mouth), the dead-end pattern matched there. Turned back, the wall followed the
    # other way led into the same pocket again, for 450 s. Decision Making's DeadEnd is not
    # taken where no mouth is being explored once PICO turned back in that room max_turn_backs
    # times (in_room_pocket): the wall leads round the pocket.
    m = corridor_into_a_room()
    assert not m.in_room_pocket(1)  # no turn back in this room yet: the first one is taken
    assert m.in_room_pocket(0)
    m.dead_end((2.5, 4.0), heading_rad=UP)  # a dead end in the room itself (Decision Making)
    m.enter_room((2.5, 3.5), heading_rad=DOWN)  # back along the wall (BackInRoom)
    assert m._nodes[-1].pocket_turns == 1
    assert m.in_room_pocket(1) and not m.in_room_pocket(2)
    m.leave_room((4.0, 3.0), heading_rad=UP)
    assert not m.in_room_pocket(0)  # in a mouth's corridor: a dead end there is the mouth's
    m.dead_end((4.0, 4.0), heading_rad=UP)
    assert not m.in_room_pocket(0)  # driving back from it
    m.enter_room((4.0, 3.0), heading_rad=DOWN)
    assert m.in_room_pocket(1)  # back in the room: on along the wall
    assert m._nodes[-1].pocket_turns == 1  # the mouth's dead end is not the room's
    assert not Mapper("right_first").in_room_pocket(0)  # in no room


def test_a_mouth_whose_corridor_is_blocked_ahead_led_to_a_dead_end() -> None:
    # EMC pick 11 s135119: a 1 m wide nook 1.4 m deep off the start room. Into it as a mouth,
    # the wall ahead came nearer than a dead end's centre (BlockedAhead: Room follows the wall
    # round its end and back out). Back in the room by the mouth just left, the Mapper took it
    # for no corridor and deleted it; out of the nook the wall pair made it a new mouth, and
    # round the room into it again, for ever. Blocked, the mouth is a dead end that ended there:
    # coming back out of it is the corridor just driven back out of (on along the wall).
    m = corridor_into_a_room()
    m.mouth_along_m = 1.2
    m.leave_room((4.0, 3.0), heading_rad=UP)
    assert m.mouth_blocked((4.0, 3.5))
    room = m._nodes[-1]
    assert room.mouths[-1].state == DEAD_END and room.mouths[-1].end == (4.0, 3.5)
    assert not m.returning  # PICO follows the wall from here: no turning back to the room
    m.enter_room((4.0, 3.0), heading_rad=UP)  # Room again, in the nook
    assert [mo.state for mo in room.mouths] == [CAME_FROM, DEAD_END]
    assert m.at_dead_mouth((4.0, 3.3), heading_rad=DOWN)  # out of it: on along the wall
    assert not m.mouth_blocked((4.0, 3.5))  # no mouth being explored now


def test_blocked_ahead_marks_a_room_mouth_and_dead_end_skips_a_room_pocket() -> None:
    # The YAML uses both: BlockedAhead tells the Mapper (mouth_blocked), DeadEnd is not taken
    # in a room's pocket (in_room_pocket).
    import yaml

    from pico_fsm.paths import MACHINES_DIR

    ds = yaml.safe_load((MACHINES_DIR / "drive_safe.yaml").read_text())
    dm = yaml.safe_load((MACHINES_DIR / "decision_making.yaml").read_text())
    blocked = next(t for t in ds["transitions"] if t["name"] == "BlockedAhead")
    assert "mouth_blocked" in blocked["before"]
    dead_end = next(t for t in dm["transitions"] if t["name"] == "DeadEnd")
    assert [u["name"] for u in dead_end["unless"]] == ["in_room_pocket"]
