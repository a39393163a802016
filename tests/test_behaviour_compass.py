"""The heading reference: odometry's yaw drift measured between walls, used at crossings."""

from __future__ import annotations

import dataclasses
import math

import pytest
from test_behaviour_scene import corridor_walls, crossing_walls, percept_at

from pico_fsm.behaviour import actions as a
from pico_fsm.behaviour import compass
from pico_fsm.behaviour import conditions as c
from pico_fsm.behaviour import controllers as ctl
from pico_fsm.behaviour.crossings import CrossingPatterns
from pico_fsm.behaviour.model import Pico
from pico_fsm.messages import Pose
from pico_fsm.paths import MACHINES_DIR

DEG = math.radians


def test_off_quarter_and_axis_error_wrap_at_every_quarter() -> None:
    for axis in (0.0, 0.5 * math.pi, math.pi, -0.5 * math.pi, 2.0 * math.pi):
        assert compass.off_quarter(axis + DEG(7.0)) == pytest.approx(DEG(7.0))
        assert compass.off_quarter(axis - DEG(44.0)) == pytest.approx(DEG(-44.0))
    assert compass.axis_error(DEG(93.0), DEG(2.0)) == pytest.approx(DEG(1.0))
    assert compass.axis_of(DEG(100.0), DEG(2.0)) == pytest.approx(0.5 * math.pi)
    assert compass.error_to(DEG(-178.0), DEG(1.0), math.pi) == pytest.approx(DEG(1.0))


def test_drift_average_takes_the_first_sample_and_wraps_across_45_degrees() -> None:
    assert compass.update_drift(None, DEG(3.0), 0.1) == pytest.approx(DEG(3.0))
    assert compass.update_drift(DEG(3.0), DEG(5.0), 0.5) == pytest.approx(DEG(4.0))
    # 44° and -44° are 2° apart on the quarter circle, not 88°
    assert compass.update_drift(DEG(44.0), DEG(-44.0), 0.5) == pytest.approx(DEG(45.0))


def drifted(percept, drift_deg: float):
    o = percept.odometry
    return dataclasses.replace(percept, odometry=Pose(o.x, o.y, o.yaw + DEG(drift_deg)))


@pytest.mark.parametrize("yaw_deg", [0.0, 4.0, -6.0])
def test_calibrate_heading_measures_the_drift_between_walls(yaw_deg: float) -> None:
    p = percept_at(corridor_walls(1.0), 0.0, 0.1, DEG(yaw_deg), noise_sigma_m=0.01)
    pico = Pico(percept=drifted(p, 3.0))
    a.calibrate_heading(pico)
    assert pico.memory.yaw_drift_rad == pytest.approx(DEG(3.0), abs=DEG(1.0))


def test_calibrate_heading_ignores_steep_views_and_crossings() -> None:
    steep = Pico(percept=percept_at(corridor_walls(1.0), 0.0, 0.0, DEG(20.0)))
    a.calibrate_heading(steep)
    assert steep.memory.yaw_drift_rad is None
    crossing = Pico(percept=percept_at(crossing_walls({"left", "right"}, 1.0), 0.0, 0.0, 0.0))
    a.calibrate_heading(crossing)
    assert crossing.memory.yaw_drift_rad is None


def test_start_turn_aims_at_the_maze_axis_not_the_crooked_start() -> None:
    pico = Pico(percept=percept_at(crossing_walls({"left", "right"}, 1.0), 0.0, 0.0, DEG(8.0)))
    pico.memory.turn_choice, pico.memory.yaw_drift_rad = "left", DEG(2.0)
    a.start_turn(pico)
    # the target is the maze axis at 90° (drift-corrected heading 6° now): 84° to go
    assert ctl.turn_target_error(pico) == pytest.approx(DEG(6.0) - 0.5 * math.pi)
    pico.memory.yaw_drift_rad = None
    a.start_turn(pico)
    assert ctl.turn_target_error(pico) is None


@pytest.fixture(scope="module")
def patterns() -> CrossingPatterns:
    return CrossingPatterns.load(MACHINES_DIR / "crossings.yaml")


def turned_at_t(patterns: CrossingPatterns, yaw_deg: float, reference: bool) -> Pico:
    walls = crossing_walls({"left", "right"}, 1.0)
    pico = Pico(percept=percept_at(walls, 0.0, 0.0, DEG(yaw_deg), 0.01), crossings=patterns)
    pico.memory.turn_choice, pico.memory.crossing = "left", "t_crossing"
    pico.memory.turn_start_yaw, pico.memory.corridor_width_m = 0.0, 1.0
    if reference:
        pico.memory.yaw_drift_rad = 0.0  # the turn from 0° aims at the axis at 90°
    return pico


def test_turn_complete_with_a_reference_waits_for_the_maze_axis(
    patterns: CrossingPatterns,
) -> None:
    # 80°: the minima are already in the seed's regions, 10° short of the axis
    assert c.turn_complete(turned_at_t(patterns, 80.0, reference=False))
    assert not c.turn_complete(turned_at_t(patterns, 80.0, reference=True))
    assert c.turn_complete(turned_at_t(patterns, 87.0, reference=True))
    assert c.turn_complete(turned_at_t(patterns, 91.0, reference=True))


def test_turn_in_place_slows_down_towards_the_maze_axis() -> None:
    walls = crossing_walls({"left", "right"}, 1.0)
    pico = Pico(percept=percept_at(walls, 0.0, 0.0, DEG(75.0)))
    pico.memory.turn_choice, pico.memory.turn_start_yaw = "left", DEG(-20.0)  # odometry: 95°
    fast = ctl.turn_in_place(pico).angular_z
    pico.memory.yaw_drift_rad = 0.0  # the turn from -20° aims at the axis at 90°
    slow = ctl.turn_in_place(pico).angular_z
    assert slow > 0.0 and fast == pytest.approx(0.25)  # odometry thinks it overshot
    assert slow == pytest.approx(0.8 * 15.0 / 25.0)  # 15° to go of the 25° slow-down


@pytest.mark.parametrize("controller", [ctl.enter_crossing, ctl.exit_crossing])
def test_crossing_controllers_turn_back_to_the_axis_when_far_off_it(controller) -> None:
    walls = crossing_walls({"left", "right", "ahead"}, 1.2)
    pico = Pico(percept=percept_at(walls, -0.3, 0.0, DEG(20.0)))
    pico.memory.corridor_width_m = 1.2
    pico.memory.yaw_drift_rad = 0.0
    assert controller(pico).angular_z < 0.0  # 20° left of the axis: turn right
    assert ctl.hold_axis(pico, 25.0, 2.0, 0.2, 0.8, 0.5) is None  # within the guard: the law


def test_straight_on_holds_the_axis_once_known() -> None:
    pico = Pico(percept=percept_at(corridor_walls(40.0), 0.0, 0.0, DEG(5.0)))
    assert ctl.straight_on(pico, 2.0, 0.2, 0.8).angular_z == 0.0
    pico.memory.yaw_drift_rad = 0.0
    assert ctl.straight_on(pico, 2.0, 0.2, 0.8).angular_z == pytest.approx(-2.0 * DEG(5.0))


def test_enter_crossing_turns_back_to_the_axis_it_entered_by_not_the_nearest() -> None:
    # A Safety escape off a corner left PICO 55° left of the corridor it came along: the nearest
    # axis is now the left arm's, but the crossing must be entered (and recorded) facing ahead.
    walls = crossing_walls({"left", "right", "ahead"}, 1.2)
    pico = Pico(percept=percept_at(walls, -0.3, 0.0, DEG(55.0)))
    pico.memory.corridor_width_m, pico.memory.yaw_drift_rad = 1.2, 0.0
    pico.memory.entry_axis_rad = 0.0  # mark_entry: along x
    assert ctl.enter_crossing(pico).angular_z < 0.0  # back right, towards 0°
    pico.memory.entry_axis_rad = None
    assert ctl.enter_crossing(pico).angular_z > 0.0  # the nearest axis (90°): on left
    pico.memory.entry_axis_rad = 0.0
    assert ctl.enter_crossing(pico, hold_entry_axis=False).angular_z > 0.0


def test_mark_entry_stores_the_axis_of_the_corridor_once_the_reference_is_known() -> None:
    pico = Pico(percept=percept_at(corridor_walls(1.0), 0.0, 0.0, DEG(93.0)))
    a.mark_entry(pico)
    assert pico.memory.entry_axis_rad is None  # no heading reference yet
    pico.memory.yaw_drift_rad = DEG(2.0)
    a.mark_entry(pico)
    assert pico.memory.entry_axis_rad == pytest.approx(0.5 * math.pi)


def test_mark_entry_stores_no_axis_when_pico_is_far_off_every_axis() -> None:
    # 132°: after a Safety turn, nearer 90° than 180° but neither is the corridor's for sure
    pico = Pico(percept=percept_at(corridor_walls(1.0), 0.0, 0.0, DEG(132.0)))
    pico.memory.yaw_drift_rad = 0.0
    a.mark_entry(pico)
    assert pico.memory.entry_axis_rad is None
    a.mark_entry(pico, axis_within_deg=45.0)
    assert pico.memory.entry_axis_rad == pytest.approx(0.5 * math.pi)


def test_exit_crossing_holds_the_axis_its_turn_ended_on_back_from_safety() -> None:
    # The turn ended facing along x (0°); a Safety escape off a wall end then left PICO 50°
    # right of it, nearer the axis at -90°: Exit Crossing turns back left to 0°, not on right
    # down the other arm (and round back the way it came: EMC pick 1 s424599, replay 2.37 x).
    walls = crossing_walls({"left", "right", "ahead"}, 1.2)
    pico = Pico(percept=percept_at(walls, 0.3, 0.0, DEG(0.0)))
    pico.memory.yaw_drift_rad = 0.0
    a.mark_exit_axis(pico)  # Turning -> Exit Crossing
    assert pico.memory.exit_axis_rad == pytest.approx(0.0)
    pico.percept = percept_at(walls, 0.3, 0.0, DEG(-50.0))
    pico.previous_state = "DriveSafe_Safety"
    a.mark_exit_axis(pico)  # back from Safety: the same exit
    assert pico.memory.exit_axis_rad == pytest.approx(0.0)
    assert ctl.exit_crossing(pico).angular_z > 0.0  # back left, towards 0°
    assert ctl.exit_crossing(pico, hold_exit_within_deg=45.0).angular_z < 0.0  # the nearest
    pico.memory.exit_axis_rad = None
    assert ctl.exit_crossing(pico).angular_z < 0.0


def test_turn_complete_without_a_reference_ends_at_its_target_when_the_view_never_agrees(
    patterns: CrossingPatterns,
) -> None:
    # A left turn whose view the left corner's regions never match (a box: the crossing was a
    # wide one, misread): before, it ran on to the 30° overshoot and PICO left on a 30° slant
    # with no axis to hold (EMC pick 10 s149414 s0: replay 1.34 x; 1.04 ended at the target).
    walls = crossing_walls(set(), 1.5)
    pico = Pico(percept=percept_at(walls, 0.0, 0.0, DEG(95.0), 0.01), crossings=patterns)
    pico.memory.turn_choice, pico.memory.crossing = "left", "left_corner"
    pico.memory.turn_start_yaw, pico.memory.corridor_width_m = 0.0, 1.0
    assert not c.turn_complete(pico, unreferenced_overshoot_deg=30.0)
    assert c.turn_complete(pico)  # the YAML's (and default) 0°
    pico.memory.yaw_drift_rad = 0.0  # with a reference: the axis decides, not odometry alone
    assert not c.turn_complete(pico, axis_exact_deg=2.0, axis_tolerance_deg=2.0)
