"""The Mapper checks positions and openings: missed crossings and false loop closures."""

from __future__ import annotations

from pico_fsm.behaviour.mapper import Mapper


def test_a_crossing_missed_on_the_way_out_becomes_a_node_when_returning() -> None:
    m = Mapper("right_first", loop_tolerance_m=0.5, return_tolerance_m=0.5)
    m.reset(start_xy=(0.0, -2.0))
    m.arrive([3, 1, 1, 0], (0.0, 0.0))  # A, arriving north
    assert m.choose() == "right"
    m.turned("right")  # east, along a corridor with an unnoticed T at (2, 0)
    m.dead_end((4.0, 0.0))  # the corridor ends: drive back west
    assert m.returning
    m.arrive([3, 1, 1, 0], (2.0, 0.0))  # the T, seen now: 2 m from A, ahead (west) open
    assert not m.returning
    assert len(m.nodes) == 3 and m.nodes[-1] == [4, 1, 2, 0]  # back = dead end, ahead = A
    assert m.choose() == "right"  # its unexplored opening (north) comes first
    m.turned("right")
    m.dead_end((2.0, 2.0))
    m.arrive([3, 1, 0, 1], (2.0, 0.0))  # back at the T, arriving south
    assert m.choose() == "right"  # only the way to A (came from) is left: pop
    m.turned("right")
    m.arrive([3, 1, 0, 1], (0.0, 0.0))  # A, arriving from the east
    assert m.nodes[-1] == [4, 1, 0, 2]  # A's north (right) still unexplored, east a dead end


def test_returning_near_the_node_is_that_node() -> None:
    m = Mapper("right_first", return_tolerance_m=0.5)
    m.reset(start_xy=(0.0, -2.0))
    m.arrive([3, 1, 1, 0], (0.0, 0.0))
    m.turned("right")
    m.dead_end((2.0, 0.0))
    m.arrive([3, 1, 0, 1], (0.2, 0.1))  # A again, with drift
    assert len(m.nodes) == 2 and m.nodes[-1] == [4, 1, 0, 2]


def test_a_new_crossing_near_a_known_one_with_other_openings_is_not_a_loop() -> None:
    m = Mapper("left_first", loop_tolerance_m=0.5)
    m.reset(start_xy=(0.0, -2.0))
    m.arrive([3, 0, 0, 1], (0.0, 0.0))  # A: a left corner, arriving north
    m.turned("left")  # west
    m.arrive([3, 1, 0, 1], (-0.3, 0.2))  # B: a T open N and S, its odometry drifted near A
    assert not m.loops and len(m.nodes) == 3
    # ... while arriving at A through a branch A never had open is not A either
    m2 = Mapper("left_first", loop_tolerance_m=0.5)
    m2.reset(start_xy=(0.0, -2.0))
    m2.arrive([3, 1, 0, 1], (0.0, 0.0))  # A: a T, right (east) and left (west) open
    m2.turned("left")  # west
    m2.arrive([3, 0, 0, 1], (-1.0, 0.0))  # B: left corner, now heading south
    m2.turned("left")  # south
    m2.arrive([3, 1, 1, 0], (0.2, -0.3))  # near A, but arriving from the north of A (a wall)
    assert not m2.loops


def test_a_crossing_of_the_path_met_returning_means_the_node_returned_to_was_passed() -> None:
    m = Mapper("right_first", loop_tolerance_m=0.5, return_tolerance_m=0.5)
    m.reset(start_xy=(0.0, -2.0))
    m.arrive([3, 1, 1, 0], (0.0, 0.0))  # A, arriving north
    m.turned("ahead")  # north
    m.arrive([3, 0, 1, 1], (0.0, 3.0))  # B: a T, its left (west) open too
    m.turned("ahead")  # north again
    m.dead_end((0.0, 5.0))  # drive back south to B ...
    m.arrive([3, 0, 1, 1], (0.05, 0.1))  # ... but B went unnoticed: at A, arriving south
    assert m.choose() == "back" and len(m.nodes) == 3  # not a new node: back north to B
    m.turned("back")
    assert m.returning
    m.arrive([3, 0, 1, 1], (0.0, 2.9))  # B, arriving north now
    assert m.nodes[-1] == [3, 0, 4, 1]  # north a dead end, its west still unexplored
    assert m.choose() == "left"


def test_a_crossing_of_the_path_next_to_the_node_returned_to_is_not_taken_for_passing_it() -> None:
    # Crossings a small cell apart: within twice the return tolerance odometry cannot tell the
    # node on top from the deeper one, so it is taken for one missed on the way out, as before.
    m = Mapper("right_first", loop_tolerance_m=0.5, return_tolerance_m=0.5)
    m.reset(start_xy=(0.0, -2.0))
    m.arrive([3, 1, 1, 0], (0.0, 0.0))  # A, arriving north
    m.turned("ahead")
    m.arrive([3, 0, 1, 1], (0.0, 0.8))  # B, 0.8 m on
    m.turned("ahead")
    m.dead_end((0.0, 3.0))
    m.arrive([3, 0, 1, 1], (0.05, 0.1))  # at A (or B, drifted), arriving south
    assert m.choose() != "back" and len(m.nodes) == 4  # a node pushed, not a turn back


def test_turning_back_at_a_deeper_crossing_happens_once_per_way_back() -> None:
    # At a second deeper crossing of the path on the same way back, the way back did not lead
    # through the node on top after all: no second turn (EMC pick 5 s807940 turned back and
    # forth between two such crossings for 300 s).
    m = Mapper("right_first", loop_tolerance_m=0.5, return_tolerance_m=0.5)
    m.reset(start_xy=(0.0, -2.0))
    m.arrive([3, 1, 1, 0], (0.0, 0.0))  # A, arriving north
    m.turned("ahead")
    m.arrive([3, 0, 1, 1], (0.0, 1.5))  # C
    m.turned("ahead")
    m.arrive([3, 0, 1, 1], (0.0, 4.0))  # B
    m.turned("ahead")
    m.dead_end((0.0, 6.0))  # back south to B ...
    m.arrive([3, 1, 1, 0], (0.0, 1.5))  # ... at C instead: B passed unnoticed, turn back
    assert m.choose() == "back"
    m.turned("back")
    m.arrive([3, 1, 1, 0], (0.05, 0.05))  # heading north at A's place: not a second turn
    assert m.choose() != "back"
