"""The pymunk world: drive limits, solid walls, contacts, clearance, odometry, determinism."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from pico_fsm.messages import STOP, Pose, Twist
from pico_fsm.sim.maze import Maze, Rect
from pico_fsm.sim.simconfig import SimConfig
from pico_fsm.sim.world import World, clearance_at

TICK = 1.0 / 40.0


def room(w: float, h: float, spawn: Pose) -> Maze:
    t = 0.1
    walls = (
        Rect(-t, -t, w + t, 0.0),
        Rect(-t, h, w + t, h + t),
        Rect(-t, 0.0, 0.0, h),
        Rect(w, 0.0, w + t, h),
    )
    return Maze("room", walls, spawn)


BIG = room(20.0, 20.0, Pose(10.0, 10.0, 0.0))
BOX = room(4.0, 2.0, Pose(1.0, 1.0, 0.0))


def world(maze: Maze = BOX, seed: int = 0, config: SimConfig | None = None, **kw) -> World:  # type: ignore[no-untyped-def]
    return World(maze, config or SimConfig(), np.random.default_rng(seed), **kw)


def drive(w: World, twist: Twist, seconds: float) -> None:
    for _ in range(round(seconds / TICK)):
        w.step(twist, TICK)


def test_time_advances_in_whole_ticks_without_drift() -> None:
    w = world()
    drive(w, STOP, 10.0)
    assert w.time == 10.0


def test_speed_and_turn_rate_are_capped_by_the_robot_limits() -> None:
    w = world(BIG)
    drive(w, Twist(5.0, 0.0), 2.0)  # well past the acceleration phase
    x0 = w.pose.x
    drive(w, Twist(5.0, 0.0), 2.0)
    assert (w.pose.x - x0) / 2.0 == pytest.approx(0.5, rel=1e-6)
    drive(w, Twist(0.0, 9.0), 2.0)
    yaw0 = w.body.angle
    drive(w, Twist(0.0, 9.0), 1.0)
    assert w.body.angle - yaw0 == pytest.approx(1.2, rel=1e-6)


def test_acceleration_is_limited() -> None:
    w = world(BIG)
    drive(w, Twist(0.5, 0.0), 0.2)
    a = SimConfig().robot.max_linear_accel_mps2
    assert w.drive.linear_x == pytest.approx(a * 0.2, abs=1e-9)
    assert w.pose.x - 10.0 <= 0.5 * a * 0.2**2 + 1e-3


def test_sideways_command_ignored_unless_holonomic() -> None:
    w = world(BIG)
    drive(w, Twist(0.0, 0.0, 0.3), 2.0)
    assert w.pose.y == pytest.approx(10.0, abs=1e-9)
    holo = dataclasses.replace(
        SimConfig(), robot=dataclasses.replace(SimConfig().robot, holonomic=True)
    )
    w = world(BIG, config=holo)
    drive(w, Twist(0.0, 0.0, 0.3), 2.0)
    assert w.pose.y > 10.4


@pytest.mark.parametrize("yaw", [0.0, 0.4, -0.9])
def test_driving_into_a_wall_at_full_speed_gives_a_contact_and_no_penetration(yaw: float) -> None:
    w = world(BOX, pose=Pose(2.5, 1.0, yaw))
    worst = math.inf
    for _ in range(round(6.0 / TICK)):
        w.step(Twist(1.0, 0.0), TICK)
        worst = min(worst, w.clearance())
    assert len(w.collisions) >= 1
    first = w.collisions[0]
    assert 0.0 < first.t < 6.0 and clearance_at(BOX.walls, first.x, first.y, 0.2) < 0.01
    assert worst >= -0.01 and w.min_clearance_m >= -0.01
    assert w.min_clearance_m <= 0.001  # it did reach the wall


def test_walls_are_never_pushed_and_pico_stays_inside() -> None:
    w = world(BOX)
    for i in range(round(20.0 / TICK)):
        w.step(Twist(0.5, 1.0 if (i // 80) % 2 else -0.3), TICK)
        p = w.pose
        assert 0.19 < p.x < 3.81 and 0.19 < p.y < 1.81
    assert all(s.body.body_type == s.body.STATIC for s in w.space.shapes if s is not w.shape)


def test_one_contact_episode_is_one_collision_event() -> None:
    w = world(BOX, pose=Pose(3.0, 1.0, 0.0))
    drive(w, Twist(0.5, 0.0), 4.0)  # pushes against the wall the whole time
    assert len(w.collisions) == 1
    drive(w, Twist(-0.5, 0.0), 1.0)
    drive(w, Twist(0.5, 0.0), 2.0)
    assert len(w.collisions) == 2


def test_no_collision_and_clearance_tracked_when_driving_freely() -> None:
    w = world(BOX, pose=Pose(1.0, 1.0, 0.0))
    drive(w, Twist(0.5, 0.0), 2.5)
    assert w.collisions == []
    assert w.min_clearance_m == pytest.approx(0.8, abs=1e-9)  # 1 m from the walls, minus r
    assert w.distance_m == pytest.approx(w.pose.x - 1.0, rel=1e-9)


def test_min_clearance_sees_the_closest_approach() -> None:
    w = world(BOX, pose=Pose(1.0, 1.0, 0.0))
    drive(w, Twist(0.5, 0.0), 4.9)  # stops short of the wall at x = 4
    assert w.collisions == []
    assert w.min_clearance_m == pytest.approx(w.clearance(), abs=1e-9)
    assert 0.0 < w.min_clearance_m < 0.6


def test_odometry_drifts_but_stays_close() -> None:
    w = world(BIG, seed=1)
    for i in range(round(60.0 / TICK)):
        w.step(Twist(0.5, 0.6 if (i // 100) % 2 else -0.6), TICK)
    truth, odo = w.pose, w.odometry
    err = math.hypot(truth.x - odo.x, truth.y - odo.y)
    assert err > 1e-3  # it does drift
    assert err < 0.05 * w.distance_m  # but by a few percent of the distance at most
    assert abs(math.remainder(truth.yaw - odo.yaw, 2 * math.pi)) < 0.3


def test_odometry_equals_ground_truth_when_disabled() -> None:
    cfg = dataclasses.replace(
        SimConfig(), odometry=dataclasses.replace(SimConfig().odometry, enabled=False)
    )
    w = world(BIG, config=cfg)
    for i in range(200):
        w.step(Twist(0.5, 0.8 if i > 100 else 0.0), TICK)
    for a, b in zip(dataclasses.astuple(w.pose), dataclasses.astuple(w.odometry), strict=True):
        assert a == pytest.approx(b, abs=1e-9)


def test_scan_is_stamped_with_the_world_time_and_sees_the_room() -> None:
    cfg = dataclasses.replace(
        SimConfig(), noise=dataclasses.replace(SimConfig().noise, enabled=False)
    )
    w = world(BOX, config=cfg)
    drive(w, STOP, 0.5)
    scan = w.scan()
    assert scan.stamp == 0.5 and scan.size == 1081
    assert scan.ranges[540] == pytest.approx(3.0, abs=1e-9)
    assert scan.ranges[180] == pytest.approx(1.0, abs=1e-9)


def test_laser_mount_offset_moves_the_origin_forward() -> None:
    base = SimConfig()
    cfg = dataclasses.replace(
        base,
        noise=dataclasses.replace(base.noise, enabled=False),
        laser=dataclasses.replace(base.laser, mount_offset_m=0.1),
    )
    assert world(BOX, config=cfg).scan().ranges[540] == pytest.approx(2.9, abs=1e-9)


def _episode(seed: int) -> tuple[list[np.ndarray], list[Pose]]:
    w = world(BOX, seed=seed)
    scans, poses = [], []
    for i in range(120):
        w.step(Twist(0.5, 0.7 if i > 60 else 0.0), TICK)
        scans.append(w.scan().ranges)
        poses.append(w.odometry)
    return scans, poses


def test_same_seed_gives_identical_scans_and_poses_other_seed_other_noise() -> None:
    a, b, c = _episode(5), _episode(5), _episode(6)
    assert all(np.array_equal(x, y) for x, y in zip(a[0], b[0], strict=True))
    assert a[1] == b[1]
    assert not np.array_equal(a[0][-1], c[0][-1])
    assert a[1][-1] != c[1][-1]


def test_clearance_at_is_negative_inside_a_wall() -> None:
    assert clearance_at(BOX.walls, 0.0, 1.0, 0.2) == pytest.approx(-0.2)
    assert clearance_at(BOX.walls, 1.0, 1.0, 0.2) == pytest.approx(0.8)


def test_world_with_a_thousand_beam_two_radian_laser() -> None:
    base = SimConfig()
    laser = dataclasses.replace(
        base.laser,
        beams=1000,
        angle_min_deg=math.degrees(-2.0),
        angle_increment_deg=math.degrees(4 / 999),
    )
    cfg = dataclasses.replace(
        base, laser=laser, noise=dataclasses.replace(base.noise, enabled=False)
    )
    scan = world(BOX, config=cfg).scan()
    assert scan.size == 1000 and scan.angle_of(999) == pytest.approx(2.0)
    assert scan.ranges[scan.index_of(0.0)] == pytest.approx(
        3.0 / math.cos(scan.angle_of(scan.index_of(0.0))), abs=1e-9
    )
    assert scan.ranges[scan.index_of(math.pi / 2)] == pytest.approx(1.0, abs=2e-3)


def test_direct_substeps_equal_pymunks_public_api_bit_for_bit() -> None:
    """``World.step`` runs its substeps through pymunk's C calls (``_Direct``); with them
    switched off (the public ``Space.step``, ``body.position``, ``point_query_nearest``) the
    same drive into a wall and along it gives the same poses, odometry, clearance and contacts."""
    runs = []
    for direct in (True, False):
        w = world(BOX, pose=Pose(2.5, 1.0, 0.3))
        assert w._direct is not None  # the pymunk this was written for
        if not direct:
            w._direct = None
        trace = []
        for i in range(round(8.0 / TICK)):
            w.step(Twist(0.8, 0.0, 0.6 if (i // 60) % 2 else -0.4), TICK)
            trace.append((w.pose, w.odometry, w.min_clearance_m, w.distance_m))
        runs.append((trace, w.collisions))
    assert runs[0][1] and runs[0] == runs[1]


def test_contact_free_substeps_equal_full_pymunk_steps_bit_for_bit(monkeypatch) -> None:
    """Far from every wall a tick's substeps skip contact detection (``World._contact_free``):
    driving about the box, into its walls and along them, gives the same poses, odometry,
    clearance, distance and contacts as with every substep a full ``cpSpaceStep``."""
    runs, free_ticks = [], []
    real = World._contact_free
    for skipping in (True, False):
        count = [0]

        def contact_free(self, *args, on=skipping, count=count):  # type: ignore[no-untyped-def]
            free = on and real(self, *args)
            count[0] += free
            return free

        monkeypatch.setattr(World, "_contact_free", contact_free)
        w = world(BOX, seed=3, pose=Pose(1.0, 1.0, 0.3))
        trace = []
        for i in range(round(12.0 / TICK)):
            w.step(Twist(0.5, 0.9 if (i // 50) % 2 else -0.4), TICK)
            trace.append((w.pose, w.odometry, w.min_clearance_m, w.distance_m, w.in_contact))
        runs.append((trace, w.collisions))
        free_ticks.append(count[0])
    assert runs[0][1], "the drive touches a wall"
    assert 0 < free_ticks[0] < len(runs[0][0]) and free_ticks[1] == 0
    assert runs[0] == runs[1]


def test_no_tick_near_a_wall_is_contact_free() -> None:
    w = world(BOX, pose=Pose(1.0, 1.0, 0.0))
    assert w._direct is not None
    assert w._contact_free(w._direct, 5, 0.5, 0.0)  # 0.8 m from every wall
    near = world(BOX, pose=Pose(0.24, 1.0, 0.0))  # 4 cm from the west wall
    assert not near._contact_free(near._direct, 5, 0.0, 0.0)
    w2 = world(BOX, pose=Pose(3.74, 1.0, 0.0))  # 6 cm from the east wall: 1.25 cm a tick at 0.5 m/s
    assert not w2._contact_free(w2._direct, 5, 0.5, 0.0)
    assert w2._contact_free(w2._direct, 5, 0.0, 0.0)
