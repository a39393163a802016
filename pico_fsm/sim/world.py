"""The simulated world: a pymunk space with the maze's static walls and PICO as a dynamic disc.

``World.step(twist, dt)`` holds a velocity command for ``dt`` simulated seconds (in fixed physics
substeps), ``World.scan()`` is the laser at the current time. The world also keeps the ground
truth a run is judged by: collisions (contact events with walls), the smallest clearance, the
distance driven, and PICO's own noisy wheel odometry.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pymunk

from pico_fsm.messages import LaserScan, Pose, Twist
from pico_fsm.sim import robot as base
from pico_fsm.sim.faults import FaultStage
from pico_fsm.sim.laser import RayCaster, beam_angles, make_scan
from pico_fsm.sim.maze import Maze, Rect
from pico_fsm.sim.simconfig import SimConfig


@dataclass(frozen=True)
class Collision:
    """PICO started touching a wall: when and where (its centre)."""

    t: float
    x: float
    y: float


def clearance_at(walls: Sequence[Rect], x: float, y: float, radius: float) -> float:
    """Distance from a disc's edge to the nearest wall (negative: the disc overlaps a wall)."""
    if not walls:
        return math.inf
    b = np.array([(r.x0, r.y0, r.x1, r.y1) for r in walls], dtype=float)
    dx = np.maximum(np.maximum(b[:, 0] - x, x - b[:, 2]), 0.0)
    dy = np.maximum(np.maximum(b[:, 1] - y, y - b[:, 3]), 0.0)
    return float(np.hypot(dx, dy).min()) - radius


def _wall_shape(space_body: pymunk.Body, r: Rect) -> pymunk.Poly:
    shape = pymunk.Poly(space_body, [(r.x0, r.y0), (r.x1, r.y0), (r.x1, r.y1), (r.x0, r.y1)])
    shape.friction = 0.0
    shape.elasticity = 0.0
    shape.collision_type = base.WALL_COLLISION_TYPE
    return shape


class _Direct:
    """pymunk's own C calls for the per-substep work (``cpSpaceStep``, the body's pose and
    velocity, the nearest-wall query), without the Python wrappers round them: the same calls
    with the same arguments, so the same numbers. None when this pymunk's internals differ
    (then the public API is used)."""

    def __init__(self, space: pymunk.Space, body: pymunk.Body, walls_only: object) -> None:
        from pymunk._chipmunk_cffi import ffi, lib

        self.lib, self.ffi = lib, ffi
        self.space, self.body = space._space, body._body
        self.walls_only = walls_only
        self.info = ffi.new("cpPointQueryInfo *")
        self.owner = space
        for name in (
            "_locked",
            "_add_later",
            "_remove_later",
            "_post_step_callbacks",
            "_bodies_to_check",
            "_removed_shapes",
            "_remove",
        ):
            getattr(space, name)  # (AttributeError: not the pymunk this was written for)

    def ready(self) -> bool:
        """Whether a substep may skip ``Space.step``'s Python bookkeeping: nothing queued for
        it to add, remove, check or call back after the step."""
        sp = self.owner
        return not (
            sp._bodies_to_check or sp._add_later or sp._remove_later or sp._post_step_callbacks
        )

    @staticmethod
    def make(space: pymunk.Space, body: pymunk.Body, walls_only: object) -> _Direct | None:
        try:
            return _Direct(space, body, walls_only)
        except (ImportError, AttributeError):
            return None


def _finish_step(space: pymunk.Space) -> None:
    """The end of ``pymunk.Space.step`` (pymunk 7): shapes and bodies added or removed by a
    callback during the step, then the post-step callbacks."""
    space.add(*space._add_later)
    space._add_later.clear()
    removed = set()
    while space._remove_later:
        to_remove, _ = space._remove_later.popitem()
        if to_remove not in removed:
            removed.add(to_remove)
            space._remove(to_remove)
    for key in space._post_step_callbacks:
        space._post_step_callbacks[key](space)
    space._post_step_callbacks.clear()


# Clearance kept to every wall, beyond the farthest PICO can move in a tick, for that tick's
# substeps to skip contact detection (World._contact_free). Not a tuning value: it only has to
# keep free ticks away from where chipmunk could still hold an arbiter (a contact, or one cached
# for 3 steps after it ends, whose impulses would warm-start the next contact). 5 cm is 20
# substeps at full speed from touching, so free ticks change nothing (a test checks).
FREE_MARGIN_M = 0.05


class World:
    """PICO in a maze. Only simulated time; every random draw comes from ``rng``."""

    def __init__(
        self, maze: Maze, config: SimConfig, rng: np.random.Generator, pose: Pose | None = None
    ) -> None:
        self.maze = maze
        self.config = config
        self.rng = rng
        start = pose if pose is not None else maze.spawn
        self.space = pymunk.Space()
        self.space.iterations = config.physics.iterations
        self.space.collision_slop = config.physics.collision_slop_m
        self.space.add(*(_wall_shape(self.space.static_body, r) for r in maze.walls))
        self.body, self.shape = base.make_body(config.robot, start)
        # The drive sets the velocity in pymunk's velocity phase, *before* the contact solver, so
        # the solver can cancel the part that would push PICO into a wall (setting body.velocity
        # between steps instead lets every substep sink v*dt deeper).
        self.body.velocity_func = self._drive_velocity
        self.space.add(self.body, self.shape)
        self._touching = 0
        self.collisions: list[Collision] = []
        self.space.on_collision(
            base.ROBOT_COLLISION_TYPE,
            base.WALL_COLLISION_TYPE,
            begin=self._on_begin,
            separate=self._on_separate,
        )
        self.faults = FaultStage(config.faults, rng)  # after the cast: robot.yaml's faults
        self.caster = RayCaster(maze.walls)
        self.angles = beam_angles(config.laser)
        self._h = 1.0 / config.physics.steps_per_second
        self._substeps = 0
        # What the base runs at now, after caps and ramps (robot frame: m/s, m/s, rad/s).
        self._vx = self._vy = self._wz = 0.0
        self.distance_m = 0.0
        self._odom = [start.x, start.y, start.yaw]
        self.min_clearance_m = clearance_at(maze.walls, start.x, start.y, config.robot.radius_m)
        # Everything but PICO itself, for clearance queries.
        self._walls_only = pymunk.ShapeFilter(
            mask=pymunk.ShapeFilter.ALL_MASKS() ^ 0b1, categories=0b10
        )
        self.shape.filter = pymunk.ShapeFilter(categories=0b1)
        self._direct = _Direct.make(self.space, self.body, self._walls_only)
        odo = config.odometry
        self._odo_sigma = np.array([odo.linear_sigma, odo.angular_sigma])
        self._odo_bias = np.array([odo.linear_bias, odo.angular_bias])
        self._free_state = np.empty(12)  # _step_free's kernel state (_physics_kernel)
        self._free_moves = np.empty((0, 4))

    # --- contacts -----------------------------------------------------------------------------
    def _on_begin(self, arbiter: pymunk.Arbiter, space: pymunk.Space, data: object) -> None:
        # One event per contact episode: touching two wall blocks at a seam is one collision.
        if self._touching == 0:
            x, y = self.body.position
            self.collisions.append(Collision(self.time, float(x), float(y)))
        self._touching += 1

    def _on_separate(self, arbiter: pymunk.Arbiter, space: pymunk.Space, data: object) -> None:
        self._touching = max(0, self._touching - 1)

    def _drive_velocity(
        self, body: pymunk.Body, gravity: object, damping: float, dt: float
    ) -> None:
        vx, vy = self._vx, self._vy
        direct = self._direct
        if direct is not None:  # body.angle and the setters, without pymunk's wrappers
            lib, b = direct.lib, direct.body
            angle = lib.cpBodyGetAngle(b)
            c, s = math.cos(angle), math.sin(angle)
            lib.cpBodySetVelocity(b, (vx * c - vy * s, vx * s + vy * c))
            lib.cpBodySetAngularVelocity(b, self._wz)
            return
        c, s = math.cos(body.angle), math.sin(body.angle)
        body.velocity = (vx * c - vy * s, vx * s + vy * c)
        body.angular_velocity = self._wz

    # --- state --------------------------------------------------------------------------------
    @property
    def time(self) -> float:
        """Simulated seconds (counted in whole substeps, so it never drifts)."""
        return self._substeps / self.config.physics.steps_per_second

    @property
    def pose(self) -> Pose:
        x, y, angle = self._body_xya()
        return Pose(x, y, base.wrap_angle(angle))

    def _body_xya(self) -> tuple[float, float, float]:
        """The body's position and angle: pymunk's ``body.position`` and ``body.angle`` (the
        same C getters, without the wrappers when :class:`_Direct` has them)."""
        direct = self._direct
        if direct is not None:
            p = direct.lib.cpBodyGetPosition(direct.body)
            return p.x, p.y, direct.lib.cpBodyGetAngle(direct.body)
        x, y = self.body.position
        return float(x), float(y), float(self.body.angle)

    @property
    def drive(self) -> base.Drive:
        """What the base runs at now, after the caps and the acceleration ramps."""
        return base.Drive(self._vx, self._vy, self._wz)

    @property
    def odometry(self) -> Pose:
        x, y, yaw = self._odom
        return Pose(x, y, base.wrap_angle(yaw))

    @property
    def in_contact(self) -> bool:
        return self._touching > 0

    def clearance(self) -> float:
        """Distance from PICO's edge to the nearest wall now (negative: overlapping)."""
        x, y = self.body.position
        return clearance_at(self.maze.walls, x, y, self.config.robot.radius_m)

    # --- running ------------------------------------------------------------------------------
    def step(self, twist: Twist, dt: float) -> None:
        """Hold ``twist`` for ``dt`` simulated seconds (rounded to whole substeps, at least one).

        Each substep: the drive ramps toward the command within the acceleration limits
        (``robot.accelerate``), pymunk steps (the drive's velocity set in its velocity phase),
        then distance, wheel odometry and clearance are updated. One loop over plain floats:
        the same arithmetic as ``robot.accelerate`` and the odometry formulas, without a
        ``Drive`` object and two pymunk property reads per substep.
        """
        n = max(1, round(dt / self._h))
        target = base.capped(twist, self.config.robot)
        odo = self.config.odometry
        if odo.enabled:
            # rng.normal(0, 1, (n, 2)) * sigmas + biases: normal(0, 1) is 0 + 1 * the same
            # standard normal draw, and a signed zero vanishes in the bias's sum
            err = self.rng.standard_normal((n, 2))
            err *= self._odo_sigma
            err += self._odo_bias
        else:
            err = np.zeros((n, 2))
        slip = self.faults.odometry_slip(self.time)
        if slip:
            err[:, 0] += slip
        h = self._h
        robot = self.config.robot
        dv = robot.max_linear_accel_mps2 * h
        dw = robot.max_angular_accel_rps2 * h
        tx, ty, tw = target.linear_x, target.linear_y, target.angular_z
        direct = self._direct
        if direct is not None and direct.ready():
            if self._contact_free(direct, n, tx, ty):
                self._step_free(direct, err, tx, ty, tw, dv, dw)
            else:
                self._step_direct(direct, err, tx, ty, tw, dv, dw)
            return
        body, space = self.body, self.space
        cos, sin, hypot = math.cos, math.sin, math.hypot
        x0, y0 = body.position
        heading = body.angle
        for lin_err, ang_err in err.tolist():
            # robot.accelerate, component by component: current + clamp(target - current, step)
            self._vx += max(-dv, min(dv, tx - self._vx))
            self._vy += max(-dv, min(dv, ty - self._vy))
            self._wz += max(-dw, min(dw, tw - self._wz))
            c, s = cos(heading), sin(heading)
            space.step(h)
            self._substeps += 1
            x1, y1 = body.position
            angle = body.angle
            dx, dy, dyaw = x1 - x0, y1 - y0, angle - heading
            self.distance_m += hypot(dx, dy)
            # Wheel odometry: the actual motion in the robot frame, with a relative error per
            # substep, rotated by the odometry heading at the substep's start (as the physics
            # integrates it, so that odometry without noise is exactly the ground truth).
            forward = dx * c + dy * s
            lateral = -dx * s + dy * c
            forward *= 1.0 + lin_err
            lateral *= 1.0 + lin_err
            dyaw *= 1.0 + ang_err
            ox, oy, oyaw = self._odom
            oc, os_ = cos(oyaw), sin(oyaw)
            self._odom = [
                ox + forward * oc - lateral * os_,
                oy + forward * os_ + lateral * oc,
                oyaw + dyaw,
            ]
            self._update_clearance(x1, y1)
            x0, y0, heading = x1, y1, angle

    def _contact_free(self, direct: _Direct, n: int, tx: float, ty: float) -> bool:
        """Whether no wall can be touched in the next ``n`` substeps: not touching now, and no
        wall within the farthest PICO can move in them (at the larger of its speed now and
        the command's, the ramp lying between) plus :data:`FREE_MARGIN_M`. Then contacts
        need not be looked for (see :meth:`_step_direct`)."""
        if self._touching:
            return False
        speed = math.hypot(max(abs(self._vx), abs(tx)), max(abs(self._vy), abs(ty)))
        p = direct.lib.cpBodyGetPosition(direct.body)
        reach = self.config.robot.radius_m + FREE_MARGIN_M + n * self._h * speed
        found = direct.lib.cpSpacePointQueryNearest(
            direct.space, (p.x, p.y), reach, direct.walls_only, direct.info
        )
        return found == direct.ffi.NULL

    def _step_direct(
        self,
        direct: _Direct,
        err: np.ndarray,
        tx: float,
        ty: float,
        tw: float,
        dv: float,
        dw: float,
    ) -> None:
        """:meth:`step`'s substeps through pymunk's C calls (:class:`_Direct`): the same
        arithmetic in the same order, the same ``cpSpaceStep``, the same clearance query."""
        lib, cp_space, cp_body, info = direct.lib, direct.space, direct.body, direct.info
        null = direct.ffi.NULL
        walls_only = direct.walls_only
        radius = self.config.robot.radius_m
        h = self._h
        cos, sin, hypot = math.cos, math.sin, math.hypot
        position, get_angle = lib.cpBodyGetPosition, lib.cpBodyGetAngle
        space_step, nearest = lib.cpSpaceStep, lib.cpSpacePointQueryNearest
        owner = direct.owner
        removed = owner._removed_shapes
        p = position(cp_body)
        x0, y0 = p.x, p.y
        heading = get_angle(cp_body)
        # The running values as locals (written back at the end); the drive's velocities and
        # the substep count stay on self: the velocity callback and a contact read them.
        vx, vy, wz = self._vx, self._vy, self._wz
        ox, oy, oyaw = self._odom
        distance, best = self.distance_m, self.min_clearance_m
        owner._locked = True  # (as Space.step: no add/remove from a callback mid-step)
        try:
            for lin_err, ang_err in err.tolist():
                vx += max(-dv, min(dv, tx - vx))
                vy += max(-dv, min(dv, ty - vy))
                wz += max(-dw, min(dw, tw - wz))
                self._vx, self._vy, self._wz = vx, vy, wz
                c, s = cos(heading), sin(heading)
                space_step(cp_space, h)
                if removed:
                    removed.clear()
                self._substeps += 1
                p = position(cp_body)
                x1, y1 = p.x, p.y
                angle = get_angle(cp_body)
                dx, dy, dyaw = x1 - x0, y1 - y0, angle - heading
                distance += hypot(dx, dy)
                forward = dx * c + dy * s
                lateral = -dx * s + dy * c
                forward *= 1.0 + lin_err
                lateral *= 1.0 + lin_err
                dyaw *= 1.0 + ang_err
                oc, os_ = cos(oyaw), sin(oyaw)
                ox, oy, oyaw = (
                    ox + forward * oc - lateral * os_,
                    oy + forward * os_ + lateral * oc,
                    oyaw + dyaw,
                )
                # _update_clearance, its query as Space.point_query_nearest makes it
                if self._touching:
                    best = min(best, self.clearance())
                else:
                    reach = radius + max(best, 0.0)
                    if nearest(cp_space, (x1, y1), reach, walls_only, info) != null:
                        best = min(best, info.distance - radius)
                x0, y0, heading = x1, y1, angle
                if owner._add_later or owner._remove_later or owner._post_step_callbacks:
                    owner._locked = False  # a callback queued work: what Space.step does
                    _finish_step(owner)
                    owner._locked = True
        finally:
            owner._locked = False
            self._odom = [ox, oy, oyaw]
            self.distance_m, self.min_clearance_m = distance, best

    def _step_free(
        self,
        direct: _Direct,
        err: np.ndarray,
        tx: float,
        ty: float,
        tw: float,
        dv: float,
        dw: float,
    ) -> None:
        """:meth:`_step_direct` for a tick with no wall within reach (:meth:`_contact_free`).

        What ``cpSpaceStep`` does to a lone body that touches nothing is its position phase,
        ``cpBodyUpdatePosition`` (``p += (v + v_bias)·dt``, ``a += (w + w_bias)·dt``; the bias
        velocities are 0 without contacts), then the velocity callback
        (:meth:`_drive_velocity`): the broadphase finds no pair, the solver has nothing to
        solve. That arithmetic, with the ramp and the odometry, runs in one compiled kernel
        (``_physics_kernel``) in the same order; the body's position, angle and velocities are
        written back once at the end. The distance is added up here (``math.hypot``, as in
        :meth:`_step_direct`); the clearance query runs only while a wall could still be
        nearer than the best so far (none comes within ``FREE_MARGIN_M``). The same numbers
        as full steps (a test checks)."""
        from pico_fsm.sim._physics_kernel import free_substeps_kernel

        lib, cp_body = direct.lib, direct.body
        radius = self.config.robot.radius_m
        p, v = lib.cpBodyGetPosition(cp_body), lib.cpBodyGetVelocity(cp_body)
        ox, oy, oyaw = self._odom
        state = self._free_state
        state[:] = (
            p.x,
            p.y,
            lib.cpBodyGetAngle(cp_body),
            v.x,
            v.y,
            lib.cpBodyGetAngularVelocity(cp_body),
            self._vx,
            self._vy,
            self._wz,
            ox,
            oy,
            oyaw,
        )
        n = err.shape[0]
        if self._free_moves.shape[0] < n:
            self._free_moves = np.empty((n, 4))
        moves = self._free_moves
        free_substeps_kernel(err, state, tx, ty, tw, dv, dw, self._h, moves)
        hypot = math.hypot
        distance, best = self.distance_m, self.min_clearance_m
        query = best >= FREE_MARGIN_M - 1e-9  # else no wall can come nearer than best
        for x1, y1, dx, dy in moves[:n].tolist():
            distance += hypot(dx, dy)
            if query:
                reach = radius + max(best, 0.0)
                found = lib.cpSpacePointQueryNearest(
                    direct.space, (x1, y1), reach, direct.walls_only, direct.info
                )
                if found != direct.ffi.NULL:
                    best = min(best, direct.info.distance - radius)
        self._substeps += n
        px, py, a, bvx, bvy, bw, vx, vy, wz, ox, oy, oyaw = state.tolist()
        lib.cpBodySetAngle(cp_body, a)
        lib.cpBodySetPosition(cp_body, (px, py))
        lib.cpBodySetVelocity(cp_body, (bvx, bvy))
        lib.cpBodySetAngularVelocity(cp_body, bw)
        self._vx, self._vy, self._wz = vx, vy, wz
        self._odom = [ox, oy, oyaw]
        self.distance_m, self.min_clearance_m = distance, best

    def _update_clearance(self, x: float, y: float) -> None:
        radius = self.config.robot.radius_m
        if self._touching:
            self.min_clearance_m = min(self.min_clearance_m, self.clearance())
            return
        # Only walls closer than the best so far can lower it: a short, cheap query.
        reach = radius + max(self.min_clearance_m, 0.0)
        hit = self.space.point_query_nearest((x, y), reach, self._walls_only)
        if hit is not None:
            self.min_clearance_m = min(self.min_clearance_m, hit.distance - radius)

    def true_ranges(self) -> np.ndarray:
        """Exact distances along each beam from the laser's origin (``inf``: no wall)."""
        x, y, yaw = self._body_xya()
        off = self.config.laser.mount_offset_m
        origin = (x + off * math.cos(yaw), y + off * math.sin(yaw))
        return self.caster.cast(origin, yaw, self.angles)

    def scan(self) -> LaserScan:
        """The laser at the current time, with the configured noise drawn from ``rng``."""
        laser = self.config.laser
        x, y, yaw = self._body_xya()
        off = laser.mount_offset_m
        origin = (x + off * math.cos(yaw), y + off * math.sin(yaw))
        # add_noise(self.true_ranges(), ...), cast and noise in one compiled call
        ranges = self.caster.noisy_cast(
            origin, yaw, self.angles, laser, self.config.noise, self.rng
        )
        return self.faults.scan(make_scan(ranges, laser, self.time))
