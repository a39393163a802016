"""The seed's Mapper update rules, the strategies and the replay plan, call by call."""

from __future__ import annotations

import json

import numpy as np
import pytest

from pico_fsm.behaviour.loops import find_revisit
from pico_fsm.behaviour.map_summary import replay_from_summary
from pico_fsm.behaviour.mapper import Mapper, MapperParams
from pico_fsm.behaviour.replay import ReplayError, ReplayPlan
from pico_fsm.behaviour.strategies import STRATEGIES, make_strategy
from pico_fsm.config import build, load_yaml_text
from pico_fsm.errors import InputError


def crossing(code: list[int], xy: tuple[float, float] = (0.0, 2.0)) -> Mapper:
    """A mapper that has driven from the start to one crossing."""
    m = Mapper("right_first")
    m.reset(start_xy=(0.0, 0.0))
    m.arrive(code, xy)
    return m


# -- the seed's examples -----------------------------------------------------------------------


def test_map_starts_with_the_start_corridor_node() -> None:
    m = Mapper()
    assert m.nodes == [[3, 0, 1, 0]]
    assert m.choose() == "ahead"


def test_start_node_is_passed_ahead_when_the_first_crossing_is_reached() -> None:
    m = crossing([3, 1, 0, 1])
    assert m.nodes == [[3, 0, 2, 0], [3, 1, 0, 1]]


def test_right_corner_passed_becomes_3002() -> None:
    m = crossing([3, 1, 0, 0])
    assert m.choose() == "right"
    m.turned("right")
    assert m.nodes[-1] == [3, 0, 0, 2]


def test_left_turn_at_4way_becomes_3211() -> None:
    m = crossing([3, 1, 1, 1])
    m.turned("left")
    assert m.nodes[-1] == [3, 2, 1, 1]


def test_right_turn_at_3110_becomes_3102() -> None:
    m = crossing([3, 1, 1, 0])
    m.turned("right")
    assert m.nodes[-1] == [3, 1, 0, 2]


def test_left_corner_passed_becomes_3200() -> None:
    m = crossing([3, 0, 0, 1])
    assert m.choose() == "left"
    m.turned("left")
    assert m.nodes[-1] == [3, 2, 0, 0]


def test_going_ahead_at_a_t_keeps_the_sides_and_marks_behind() -> None:
    m = crossing([3, 1, 1, 1])
    m.turned("ahead")
    # arriving back from ahead: the old left is now right, the old right is now left
    assert m.nodes[-1] == [3, 1, 2, 1]


def test_dead_end_turns_current_3_into_4() -> None:
    m = crossing([3, 1, 1, 0])
    m.turned("right")
    m.dead_end((2.0, 2.0))
    assert m.nodes[-1] == [4, 1, 0, 2]
    assert m.returning


def test_returning_node_offers_the_remaining_option_then_marks_the_dead_branch() -> None:
    m = crossing([3, 1, 1, 0])
    m.turned("right")
    m.dead_end((2.0, 2.0))
    m.arrive([3, 1, 0, 1], (0.05, 2.0))  # back at the node, seen from the dead branch
    assert not m.returning
    assert m.nodes[-1] == [4, 1, 0, 2]
    assert m.choose() == "right"  # the original 'ahead'
    m.turned("right")
    assert m.nodes[-1] == [3, 0, 2, 4]


def test_unlucky_start_4way_ends_as_4241_then_takes_the_last_option() -> None:
    # The seed: a 4-way at the very start, [3111], "if we are not so lucky ... [4241]".
    m = Mapper("right_first")
    m.reset(start_xy=(0.0, 0.0))
    m.arrive([3, 1, 1, 1], (0.02, -0.01))  # PICO spawned in the crossing: it is the start node
    assert m.nodes == [[3, 1, 1, 1]]
    m.turned(m.choose())  # right
    m.dead_end((2.0, 0.0))
    m.arrive([3, 1, 1, 1], (0.0, 0.0))
    assert m.nodes == [[4, 1, 1, 2]]
    m.turned("ahead")  # the runtime may take any open branch (here: the start's left)
    assert m.nodes == [[3, 2, 4, 1]]
    m.dead_end((-2.0, 0.0))
    m.arrive([3, 1, 1, 1], (0.0, 0.0))
    assert m.nodes == [[4, 2, 4, 1]]  # 2: the start on the right; 4: a dead end ahead
    assert m.choose() == "left"  # the start's straight ahead, "could have saved us time"
    m.turned("left")
    assert m.nodes == [[3, 4, 2, 4]]
    assert ReplayPlan(m.nodes).choose(openings={"right", "ahead", "left"}) == "ahead"


def test_dead_ends_propagate_back_and_nodes_are_popped_on_the_way() -> None:
    m = Mapper("right_first")
    m.reset(start_xy=(0.0, 0.0))
    m.arrive([3, 1, 1, 0], (0.0, 2.0))  # A
    m.turned(m.choose())  # right, east
    m.arrive([3, 0, 0, 1], (2.0, 2.0))  # B: left corner
    m.turned(m.choose())  # left, north
    m.arrive([3, 1, 0, 1], (2.0, 4.0))  # C: a T, both branches dead
    m.turned(m.choose())  # right
    m.dead_end((4.0, 4.0))
    m.arrive([3, 0, 1, 1], (2.0, 4.0))  # facing west now
    assert m.nodes[-1] == [4, 0, 1, 2]
    assert m.choose() == "ahead"  # the T's other side
    m.turned("ahead")
    m.dead_end((0.0, 4.0))
    m.arrive([3, 1, 1, 0], (2.0, 4.0))
    assert m.nodes[-1] == [4, 2, 4, 0]
    assert m.choose() == "right"  # nothing left: back the way it came (code 2)
    m.turned("right")
    assert len(m.nodes) == 3  # C popped
    assert m.nodes[-1] == [4, 2, 0, 0]  # B: everything beyond it is a dead end
    assert m.returning
    m.arrive([3, 1, 0, 0], (2.0, 2.0))
    assert m.choose() == "right"  # B's came-from
    m.turned("right")
    assert len(m.nodes) == 2  # B popped
    m.arrive([3, 1, 0, 1], (0.0, 2.0))
    assert m.nodes == [[3, 0, 2, 0], [4, 1, 0, 2]]  # A: the east branch is dead
    assert m.choose() == "right"  # A's original ahead
    m.turned("right")
    assert m.nodes == [[3, 0, 2, 0], [3, 0, 2, 4]]


def test_a_crossing_with_no_opening_is_left_back_and_popped_like_a_dead_end() -> None:
    m = crossing([3, 1, 0, 0])
    m.turned("right")
    m.arrive([3, 0, 0, 0], (2.0, 2.0))
    assert m.choose() == "back"
    m.turned("back")
    assert m.nodes[-1] == [4, 0, 0, 2]


def test_runtime_that_skips_turned_gets_the_decided_turn_applied() -> None:
    m = crossing([3, 1, 1, 0])
    assert m.choose() == "right"
    m.dead_end((2.0, 2.0))  # no turned(): the decided right is applied first
    assert m.nodes[-1] == [4, 1, 0, 2]


def test_start_corridor_whose_ahead_is_dead_is_left_through_its_back() -> None:
    m = Mapper()
    m.reset(start_xy=(0.0, 0.0))
    m.dead_end((0.0, 3.0))
    assert m.nodes == [[3, 0, 4, 0]]
    assert not m.returning  # no crossing to stop at: it explores behind the spawn
    m.arrive([3, 1, 0, 1], (0.0, -3.0))
    assert len(m.nodes) == 2
    assert ReplayPlan([[3, 0, 4, 0], [3, 2, 0, 0]]).start_direction == "back"


# -- contract errors -----------------------------------------------------------------------------


def test_bad_strategy_name_lists_the_valid_ones() -> None:
    with pytest.raises(ValueError) as err:
        Mapper("rihgt_first")
    assert "did you mean 'right_first'" in str(err.value)
    for name in STRATEGIES:
        assert name in str(err.value)


def test_random_strategy_needs_a_generator() -> None:
    with pytest.raises(ValueError, match="Generator"):
        Mapper("random")


def test_bad_codes_and_directions_are_value_errors() -> None:
    m = Mapper()
    with pytest.raises(ValueError):
        m.arrive([3, 1, 2], (0.0, 0.0))
    with pytest.raises(ValueError):
        m.arrive([3, 1, 5, 0], (0.0, 0.0))
    with pytest.raises(ValueError):
        m.turned("up")
    with pytest.raises(ValueError):
        Mapper(loop_tolerance_m=-1.0)


def test_choose_away_from_a_crossing_is_an_error() -> None:
    m = crossing([3, 1, 0, 0])
    m.turned("right")
    with pytest.raises(RuntimeError):
        m.choose()


def test_mapper_params_validate_from_yaml() -> None:
    doc = load_yaml_text("mapper:\n  strategy: balanced\n  loop_tolerance_m: 0.4\n", "m.yaml")
    params = build(MapperParams, doc, ("mapper",))
    assert params == MapperParams("balanced", 0.4)
    assert Mapper.from_params(params).strategy == "balanced"
    bad = load_yaml_text("mapper:\n  strategy: left_frist\n", "m.yaml")
    with pytest.raises(InputError, match=r"m\.yaml:2:\d+: .*did you mean 'left_first'"):
        build(MapperParams, bad, ("mapper",))


# -- strategies ----------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("name", "options", "expected"),
    [
        ("right_first", ("left", "ahead", "right"), "right"),
        ("right_first", ("left", "ahead"), "ahead"),
        ("right_first", ("left",), "left"),
        ("left_first", ("right", "ahead", "left"), "left"),
        ("left_first", ("right", "ahead"), "ahead"),
        ("left_first", ("right",), "right"),
        ("straight_first", ("right", "ahead", "left"), "ahead"),
        ("straight_first", ("left", "right"), "right"),
        ("straight_first", ("left",), "left"),
    ],
)
def test_fixed_order_strategies(name: str, options: tuple[str, ...], expected: str) -> None:
    assert make_strategy(name).choose(options) == expected


def test_each_strategy_drives_the_mapper_choice_at_a_4way() -> None:
    rng = np.random.default_rng(3)
    expected = {"right_first": "right", "left_first": "left", "straight_first": "ahead"}
    for name, direction in expected.items():
        m = Mapper(name, rng)
        m.arrive([3, 1, 1, 1], (0.0, 2.0))
        assert m.choose() == direction
        assert m.choose("left_first") == "left"  # per-call override, as choose_direction(strategy)


def test_balanced_alternates_sides_and_prefers_evening_out() -> None:
    s = make_strategy("balanced")
    picks = []
    for _ in range(4):
        d = s.choose(("left", "right"))
        s.taken(d)
        picks.append(d)
    assert picks == ["right", "left", "right", "left"]
    assert s.choose(("left", "ahead", "right")) == "ahead"  # balanced: ahead keeps it so
    s.taken("left")  # one left ahead of the rights
    assert s.choose(("left", "ahead", "right")) == "right"
    assert s.choose(("left", "ahead")) == "ahead"


def test_random_is_deterministic_for_a_seed_and_covers_all_options() -> None:
    def draws(seed: int) -> list[str]:
        s = make_strategy("random", np.random.default_rng(seed))
        return [s.choose(("left", "ahead", "right")) for _ in range(60)]

    assert draws(7) == draws(7)
    assert draws(7) != draws(8)
    assert set(draws(7)) == {"left", "ahead", "right"}
    # the draw does not depend on the order the caller lists the options in
    a = make_strategy("random", np.random.default_rng(1))
    b = make_strategy("random", np.random.default_rng(1))
    assert [a.choose(("left", "right")) for _ in range(20)] == [
        b.choose(("right", "left")) for _ in range(20)
    ]


def test_strategy_rejects_empty_or_unknown_options() -> None:
    with pytest.raises(ValueError):
        make_strategy("right_first").choose(())
    with pytest.raises(ValueError):
        make_strategy("right_first").choose(("back",))


# -- replay --------------------------------------------------------------------------------------


def test_replay_takes_the_solution_branch_of_each_node() -> None:
    plan = ReplayPlan([[3, 0, 2, 0], [3, 0, 0, 2], [3, 2, 1, 1], [3, 4, 2, 4], [4, 2, 4, 1]])
    assert plan.remaining == 4  # the start corridor is not a crossing
    assert plan.choose({"right", "back"}) == "right"
    assert plan.choose() == "left"
    assert plan.choose({"left", "ahead", "right"}) == "ahead"
    assert plan.choose({"left", "ahead", "right"}) == "ahead"
    assert plan.done
    with pytest.raises(ReplayError):
        plan.choose()


HALF_PI = np.pi / 2
# The start corridor heading north (frame 1), then a right corner at (0, 2) left eastwards:
# rewritten as if arriving back from the east, i.e. heading west (frame 2).
CORNER_MAP = [[3, 0, 2, 0], [3, 0, 0, 2]]
CORNER_POSES = [[0.0, 0.0, 1], [0.0, 2.0, 2]]


def test_positioned_replay_leaves_each_node_by_the_same_absolute_way() -> None:
    plan = ReplayPlan(CORNER_MAP, CORNER_POSES)
    plan.arrive([3, 0, 1, 1], (0.05, 1.0), heading_rad=HALF_PI)  # a crossing exploring missed
    assert plan.choose() == "ahead" and not plan.done
    plan.turned("ahead")
    plan.arrive([3, 1, 0, 0], (0.1, 2.1), heading_rad=HALF_PI)  # the corner, within 0.5 m
    assert plan.choose() == "right" and plan.done  # east, from heading north
    plan.reset()
    plan.arrive([3, 0, 1, 1], (0.0, 2.0), heading_rad=-HALF_PI)  # same node, heading south
    assert plan.choose() == "left"  # still east


def test_positioned_replay_errors_where_it_cannot_go_on() -> None:
    plan = ReplayPlan(CORNER_MAP, CORNER_POSES)
    plan.arrive([3, 1, 0, 0], (3.0, 3.0), heading_rad=0.0)  # not a stored node: a bend
    assert plan.choose() == "right" and not plan.done
    plan.turned("right")
    plan.arrive([3, 1, 0, 1], (3.0, 3.0), heading_rad=0.0)  # not stored, and a real choice
    with pytest.raises(ReplayError, match="not in the stored solution"):
        plan.choose()
    plan.arrive([3, 0, 0, 1], (0.0, 2.0), heading_rad=HALF_PI)  # the node, but east is a wall
    with pytest.raises(ReplayError, match="should open right"):
        plan.choose()
    with pytest.raises(ValueError, match="2 nodes"):
        ReplayPlan(CORNER_MAP, CORNER_POSES[:1])


def test_a_start_node_without_a_way_in_is_not_a_replay_stop() -> None:
    # Loops closed round the start can leave its back rewritten: PICO starts there anyway.
    assert ReplayPlan([[3, 4, 0, 4], [3, 0, 0, 2]]).remaining == 1
    with pytest.raises(ValueError, match="node 1"):
        ReplayPlan([[3, 0, 2, 0], [3, 4, 0, 4]])


def test_replay_mismatch_is_an_error() -> None:
    plan = ReplayPlan([[3, 0, 2, 0], [3, 0, 0, 2]])
    with pytest.raises(ReplayError, match="right"):
        plan.choose(openings={"left", "ahead"})


@pytest.mark.parametrize("bad", [[3, 1, 0], [3, 1, 0, 9], [1, 2, 1, 1], [3, 1, 0, 1], [4, 2, 1, 1]])
def test_replay_rejects_nodes_without_a_solution(bad: list[int]) -> None:
    with pytest.raises(ValueError):
        ReplayPlan([bad])


def test_replay_from_summary_file(tmp_path) -> None:  # type: ignore[no-untyped-def]
    good = tmp_path / "run.json"
    good.write_text(json.dumps({"solved": True, "final_map": [[3, 0, 2, 0], [3, 1, 0, 2]]}))
    assert replay_from_summary(good).choose() == "right"
    broken = tmp_path / "broken.json"
    broken.write_text('{"final_map": [\n  [3, 0, 2, 0],,\n]}')
    with pytest.raises(InputError, match=r"broken\.json:2:\d+: not JSON"):
        replay_from_summary(broken)
    wrong = tmp_path / "wrong.json"
    wrong.write_text(json.dumps({"final_map": [[3, 1, 0, 1]]}))
    with pytest.raises(InputError, match="came-from"):
        replay_from_summary(wrong)
    with pytest.raises(InputError, match="cannot read"):
        replay_from_summary(tmp_path / "missing.json")


# -- loop recognition ----------------------------------------------------------------------------


def test_find_revisit_picks_the_nearest_within_tolerance() -> None:
    known = [None, (0.0, 0.0), (2.0, 0.0), (2.3, 0.1)]
    hit = find_revisit((2.2, 0.0), known, 0.5)
    assert hit is not None and hit.node_index == 3
    assert find_revisit((1.0, 1.0), known, 0.5) is None
    assert find_revisit((0.0, 0.0), [None], 0.5) is None


def test_revisiting_a_crossing_on_the_path_closes_the_loop_at_both_ends() -> None:
    m = Mapper("right_first", loop_tolerance_m=0.5)
    m.reset(start_xy=(0.0, -2.0))
    m.arrive([3, 1, 1, 0], (0.0, 0.0))  # A, arriving north
    m.turned("right")  # east
    m.arrive([3, 0, 0, 1], (2.0, 0.0))  # B
    m.turned("left")  # north
    m.arrive([3, 0, 0, 1], (2.0, 2.0))  # C
    m.turned("left")  # west
    m.arrive([3, 0, 0, 1], (0.0, 2.0))  # D
    m.turned("left")  # south, back into A from its north
    m.arrive([3, 0, 1, 1], (0.1, -0.12))  # A again from the north, with odometry drift
    assert len(m.loops) == 1 and m.loops[0].node_index == 1
    assert len(m.nodes) == 5  # nothing pushed
    assert m.nodes[-1] == [4, 2, 0, 0]  # D: the closing passage is a dead end
    assert m.nodes[1] == [3, 4, 0, 2]  # A: its north (right in this frame) is closed too
    assert m.choose() == "back"  # PICO turns round at A
    m.turned("back")
    m.arrive([3, 0, 0, 1], (0.0, 2.0))  # back at D
    assert m.choose() == "right"  # D's came-from: pop
    for xy, code in (((2.0, 2.0), [3, 1, 0, 0]), ((2.0, 0.0), [3, 1, 0, 0])):
        m.turned(m.choose())
        m.arrive(code, xy)
    m.turned(m.choose())  # pops B, back to A
    m.arrive([3, 1, 0, 1], (0.0, 0.0))  # A, arriving from the east
    assert m.nodes == [[3, 0, 2, 0], [4, 4, 0, 2]]  # both of A's branches lead nowhere new
    assert m.choose() == "left"  # nothing open: back towards the start


def test_choose_twice_at_one_crossing_gives_the_same_answer() -> None:
    m = Mapper("random", np.random.default_rng(0))
    m.arrive([3, 1, 1, 1], (0.0, 2.0))
    first = m.choose()
    assert all(m.choose() == first for _ in range(10))
    plan = ReplayPlan([[3, 0, 2, 0], [3, 0, 0, 2], [3, 2, 1, 1]])
    plan.arrive([3, 1, 0, 0], (0.0, 2.0))
    assert plan.choose() == plan.choose() == "right"
    plan.turned("right")
    plan.arrive([3, 0, 1, 1], (2.0, 2.0))
    with pytest.raises(ReplayError, match="left"):
        plan.choose(openings={"right", "back"})
    assert plan.choose() == "left"  # the arrival's own openings allow it
    # A dead end is no error: following a room's wall, the replay goes into every mouth too.
    left = plan.remaining
    plan.dead_end()
    assert plan.remaining == left  # nothing of the solution used up


def test_a_straight_corridor_is_not_a_node() -> None:
    m = crossing([3, 1, 0, 0])
    m.turned("right")
    m.arrive([3, 0, 1, 0], (1.0, 2.0))
    assert m.nodes == [[3, 0, 2, 0], [3, 0, 0, 2]]


def test_a_preferred_unexplored_opening_wins_over_the_strategy() -> None:
    m = Mapper("right_first")
    m.arrive([3, 1, 0, 1], (0.0, 2.0))
    assert m.choose(prefer=["left"]) == "left"
    m2 = Mapper("right_first")
    m2.arrive([3, 1, 0, 1], (0.0, 2.0))
    assert m2.choose(prefer=["ahead"]) == "right"  # ahead is a wall: the strategy decides


def test_open_space_through_several_openings_leaves_the_choice_among_them_to_the_strategy() -> None:
    m = Mapper("left_first")
    m.arrive([3, 1, 1, 1], (0.0, 2.0))
    assert m.choose(prefer=["right", "ahead"]) == "ahead"  # left_first's first of those two
    m2 = Mapper("right_first")
    m2.arrive([3, 1, 1, 1], (0.0, 2.0))
    assert m2.choose(prefer=["ahead", "left"]) == "ahead"


def test_open_space_seen_through_a_branch_recorded_as_wall_is_taken_first() -> None:
    # EMC pick 8 s118777: a crossing recorded from a spot the way out was not in view from;
    # back at it from another side the laser sees open space through that branch: take it.
    def back_at_the_crossing() -> Mapper:
        m = Mapper("right_first")
        m.reset(start_xy=(0.0, 0.0), start_yaw_rad=np.pi / 2)
        m.arrive([3, 1, 1, 0], (0.0, 2.0), heading_rad=np.pi / 2)  # right and ahead open
        assert m.choose() == "right"
        m.turned("right")
        m.dead_end((2.0, 2.0), heading_rad=0.0)
        m.arrive([3, 1, 1, 1], (0.3, 2.0), heading_rad=np.pi)  # back, west: the gap ahead
        return m

    m = back_at_the_crossing()
    m.open_seen("ahead")
    assert m.choose(prefer=["ahead"]) == "ahead"
    m2 = back_at_the_crossing()  # without: the recorded wall stays one, the strategy's right
    assert m2.choose(prefer=["ahead"]) == "right"
