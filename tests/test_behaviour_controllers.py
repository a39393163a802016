"""Drive Safe controllers: signs, bounds, and the Normal Driving law in closed loop."""

from __future__ import annotations

import math

import numpy as np
import pytest
from test_behaviour_scene import Eye, corridor_walls, crossing_walls, percept_at

from pico_fsm.behaviour.controllers import (
    back_off,
    enter_crossing,
    exit_crossing,
    follow_corridor,
    safety_escape,
    stop,
    turn_in_place,
)
from pico_fsm.behaviour.model import Pico
from pico_fsm.messages import STOP, Extrema, Extremum, Percept, Pose

DT = 1.0 / 40.0


def pico_seeing(segments, x: float = 0.0, y: float = 0.0, yaw: float = 0.0, **memory) -> Pico:
    pico = Pico(percept=percept_at(segments, x, y, yaw))
    for key, value in memory.items():
        setattr(pico.memory, key, value)
    return pico


def pico_with_minima(*minima: tuple[float, float], yaw: float = 0.0) -> Pico:
    """A Pico whose percept holds just these (angle_deg, distance) minima."""
    ext = tuple(Extremum(0, math.radians(a), d) for a, d in minima)
    angles = np.linspace(-2.35, 2.35, 1081)
    percept = Percept(0.0, Extrema(ext, ()), np.full(1081, 5.0), angles, Pose(0.0, 0.0, yaw))
    return Pico(percept=percept)


# --- Normal Driving ---------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("y", "yaw_deg", "turn"),
    [
        (0.15, 0.0, -1),  # left of the middle, parallel: turn right
        (-0.15, 0.0, +1),  # right of the middle: turn left
        (0.0, 10.0, -1),  # in the middle, nose turned left: turn back right
        (0.0, -10.0, +1),
    ],
)
def test_follow_corridor_steers_towards_the_middle(y: float, yaw_deg: float, turn: int) -> None:
    twist = follow_corridor(pico_seeing(corridor_walls(1.0), 0.0, y, math.radians(yaw_deg)))
    assert np.sign(twist.angular_z) == turn
    assert 0.0 < twist.linear_x <= 0.3


def test_follow_corridor_respects_its_caps() -> None:
    pico = pico_seeing(corridor_walls(1.0), 0.0, 0.3, math.radians(25.0))
    twist = follow_corridor(pico, gain=50.0, max_angular_rps=0.7, speed_mps=0.25)
    assert twist.angular_z == pytest.approx(-0.7)
    assert twist.linear_x == pytest.approx(0.25 * 0.5)  # slowed to half at full turn rate


def test_follow_corridor_in_the_middle_drives_straight() -> None:
    twist = follow_corridor(pico_seeing(corridor_walls(0.9), 0.0, 0.0, 0.0))
    assert abs(twist.angular_z) < 0.02
    assert twist.linear_x == pytest.approx(0.3, abs=0.01)


def _drive_corridor(y0: float, yaw0: float, width: float, noise: float = 0.0) -> np.ndarray:
    """Unicycle with the robot's acceleration limits, the real perception, 14 s at 40 Hz."""
    eye = Eye(corridor_walls(width, 30.0), noise, seed=3)
    x, y, yaw, v, w = -25.0, y0, yaw0, 0.0, 0.0
    pico = Pico()
    ys = []
    for _ in range(int(14.0 / DT)):
        pico.percept = eye.see(x, y, yaw)
        cmd = follow_corridor(pico)  # the defaults (= drive_safe.yaml)
        v += float(np.clip(cmd.linear_x - v, -1.0 * DT, 1.0 * DT))
        w += float(np.clip(cmd.angular_z - w, -4.0 * DT, 4.0 * DT))
        x, y, yaw = x + v * math.cos(yaw) * DT, y + v * math.sin(yaw) * DT, yaw + w * DT
        ys.append(y)
    return np.array(ys)


@pytest.mark.parametrize("y0", [0.2, -0.2])
@pytest.mark.parametrize("yaw_deg", [15.0, -15.0])
@pytest.mark.parametrize("width", [0.8, 1.2])
def test_normal_driving_reaches_the_middle_without_overshoot(
    y0: float, yaw_deg: float, width: float
) -> None:
    ys = _drive_corridor(y0, math.radians(yaw_deg), width)
    reached = np.flatnonzero(np.abs(ys) < 0.03)
    assert reached.size and reached[0] * DT < 8.0  # within 3 cm after a few seconds
    assert np.all(np.abs(ys[reached[0] :]) < 0.03)  # and stays there
    assert (-np.sign(y0) * ys).max() < 0.01  # never more than 1 cm past the middle


def test_normal_driving_converges_under_sensor_noise() -> None:
    ys = _drive_corridor(0.2, math.radians(15.0), 1.0, noise=0.01)
    assert np.all(np.abs(ys[-100:]) < 0.03)
    assert (-ys).max() < 0.01


def test_follow_corridor_without_walls_goes_straight_slowly() -> None:
    twist = follow_corridor(pico_with_minima((30.0, 0.8)))
    assert twist.angular_z == 0.0
    assert 0.0 < twist.linear_x < 0.3


# --- Enter Crossing ---------------------------------------------------------------------------


def test_enter_crossing_keeps_the_wall_ahead_at_zero_degrees() -> None:
    # A T ahead, PICO's nose 8° to the right: the wall's minimum is at +8°, so turn left.
    t_walls = crossing_walls({"left", "right"}, 1.0)
    left = enter_crossing(pico_seeing(t_walls, -0.2, 0.0, math.radians(-8.0)))
    right = enter_crossing(pico_seeing(t_walls, -0.2, 0.0, math.radians(8.0)))
    assert left.angular_z > 0.1 and right.angular_z < -0.1
    assert 0.0 < left.linear_x <= 0.2


def test_enter_crossing_centres_on_the_one_side_wall_with_the_remembered_width() -> None:
    # Left + straight: only the right wall remains. 0.1 m right of the middle: steer left.
    walls = crossing_walls({"left", "ahead"}, 1.0)
    right_of_middle = enter_crossing(pico_seeing(walls, -0.25, -0.1, corridor_width_m=1.0))
    left_of_middle = enter_crossing(pico_seeing(walls, -0.25, 0.1, corridor_width_m=1.0))
    assert right_of_middle.angular_z > 0.05
    assert left_of_middle.angular_z < -0.05
    centred = enter_crossing(pico_seeing(walls, -0.25, 0.0, corridor_width_m=1.0))
    assert abs(centred.angular_z) < 0.05


def test_enter_crossing_equalises_the_front_corners_when_both_sides_open() -> None:
    walls = crossing_walls({"left", "right", "ahead"}, 1.0)
    to_left = enter_crossing(pico_seeing(walls, -0.2, -0.1))  # right of the middle
    to_right = enter_crossing(pico_seeing(walls, -0.2, 0.1))
    centred = enter_crossing(pico_seeing(walls, -0.2, 0.0))
    assert to_left.angular_z > 0.05 and to_right.angular_z < -0.05
    assert abs(centred.angular_z) < 0.05
    turned = enter_crossing(pico_seeing(walls, -0.2, 0.0, math.radians(10.0)))
    assert turned.angular_z < -0.1  # nose left: turn back right


# --- Turning, Exit, Safety, Stop ---------------------------------------------------------------


@pytest.mark.parametrize(("choice", "sign"), [("left", 1), ("right", -1), ("back", 1)])
def test_turn_in_place_turns_towards_the_choice_without_driving(choice: str, sign: int) -> None:
    pico = pico_with_minima((0.0, 0.5))
    pico.memory.turn_choice = choice
    pico.memory.turn_start_yaw = 0.0
    twist = turn_in_place(pico, angular_speed_rps=0.8)
    assert twist.linear_x == 0.0
    assert twist.angular_z == pytest.approx(sign * 0.8)


def test_turn_in_place_slows_near_the_target_but_never_stops() -> None:
    pico = pico_with_minima((0.0, 0.5), yaw=math.radians(80.0))
    pico.memory.turn_choice, pico.memory.turn_start_yaw = "left", 0.0
    near = turn_in_place(pico, angular_speed_rps=0.8, min_angular_rps=0.25, slow_within_deg=20.0)
    assert near.angular_z == pytest.approx(0.8 * 10.0 / 20.0)
    past = pico_with_minima((0.0, 0.5), yaw=math.radians(100.0))
    past.memory.turn_choice, past.memory.turn_start_yaw = "left", 0.0
    assert turn_in_place(past, min_angular_rps=0.25).angular_z == pytest.approx(0.25)


def test_turn_in_place_ahead_is_a_stop() -> None:
    pico = pico_with_minima((0.0, 0.5))
    pico.memory.turn_choice = "ahead"
    assert turn_in_place(pico) == STOP


def test_exit_crossing_keeps_the_right_wall_at_minus_90() -> None:
    # After a left turn at a T: the old wall ahead is on the right. Nose 6° towards it: its
    # minimum is at -84° (the seed's index 200 instead of 180), so turn left.
    walls = crossing_walls({"left", "right"}, 1.0)
    towards = exit_crossing(pico_seeing(walls, 0.0, 0.0, math.radians(90.0 - 6.0)))
    away = exit_crossing(pico_seeing(walls, 0.0, 0.0, math.radians(90.0 + 6.0)))
    assert towards.angular_z > 0.05 and away.angular_z < -0.05
    assert towards.linear_x > 0.0


def test_exit_crossing_equalises_the_minima_near_45_degrees() -> None:
    # After a left turn at left + straight: both corners of the new path at ±45°.
    walls = crossing_walls({"left", "ahead"}, 1.0)
    turned_short = exit_crossing(pico_seeing(walls, 0.0, 0.0, math.radians(80.0)))
    turned_far = exit_crossing(pico_seeing(walls, 0.0, 0.0, math.radians(100.0)))
    assert turned_short.angular_z > 0.05 and turned_far.angular_z < -0.05
    assert abs(exit_crossing(pico_seeing(walls, 0.0, 0.0, math.radians(90.0))).angular_z) < 0.05


@pytest.mark.parametrize(
    ("angle", "v_sign", "w_sign"),
    [(0.0, -1, -1), (45.0, -1, -1), (-45.0, -1, 1), (90.0, 0, -1), (135.0, 1, 1), (-120.0, 1, 0)],
)
def test_safety_escape_moves_away_from_the_closest_wall(
    angle: float, v_sign: int, w_sign: int
) -> None:
    pico = pico_with_minima((angle, 0.2), (angle + 180.0 if angle < 0 else angle - 180.0, 0.9))
    twist = safety_escape(pico, speed_mps=0.05, angular_rps=0.4)
    assert np.sign(round(twist.linear_x, 9)) == v_sign
    assert np.sign(round(twist.angular_z, 9)) == w_sign
    assert abs(twist.linear_x) <= 0.05 and abs(twist.angular_z) <= 0.4


def test_back_off_reverses_only_where_the_rear_beams_see_room() -> None:
    # In a 1 m corridor with nothing behind: creep backwards.
    free = back_off(pico_seeing(corridor_walls(1.0)), speed_mps=0.1, angular_rps=0.4)
    assert free.linear_x == -0.1
    # A wall across the corridor 0.3 m behind the centre: the beams near ±135° see it in the
    # lane the body would back into, so PICO only turns (a disc turning touches nothing).
    walls = [*corridor_walls(1.0), (-0.3, -0.5, -0.3, 0.5)]
    blocked = back_off(pico_seeing(walls), speed_mps=0.1, angular_rps=0.4)
    assert blocked.linear_x == 0.0 and abs(blocked.angular_z) == 0.4


def test_stop_is_a_zero_twist() -> None:
    assert stop(Pico()) == STOP
    assert safety_escape(pico_with_minima()) == STOP


# --- Exit: drive out of the mouth -------------------------------------------------------------


def test_drive_out_drives_straight_into_open_space() -> None:
    from pico_fsm.behaviour.controllers import drive_out

    twist = drive_out(pico_with_minima(), speed_mps=0.25)  # every range reads 5 m
    assert twist.linear_x == pytest.approx(0.25)
    assert twist.angular_z == 0.0


def test_drive_out_stops_before_something_ahead() -> None:
    from pico_fsm.behaviour.controllers import drive_out

    pico = pico_with_minima()
    ranges = pico.percept.ranges.copy()
    ranges[540] = 0.25  # one beam straight ahead sees a wall 25 cm away
    pico.percept = Percept(0.0, pico.percept.extrema, ranges, pico.percept.angles, Pose(0, 0, 0))
    assert drive_out(pico, stop_distance_m=0.3) == STOP
    assert drive_out(pico, stop_distance_m=0.2).linear_x > 0.0  # nearer than that: fine
