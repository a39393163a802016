"""PICO's base: the pymunk body and shape, and the drive limits applied to a velocity command."""

from __future__ import annotations

import math
from dataclasses import dataclass

import pymunk

from pico_fsm.messages import Pose, Twist
from pico_fsm.sim.simconfig import RobotParams

ROBOT_COLLISION_TYPE = 1
WALL_COLLISION_TYPE = 2


@dataclass(frozen=True)
class Drive:
    """The velocity the base actually runs at (robot frame): m/s, m/s, rad/s."""

    linear_x: float = 0.0
    linear_y: float = 0.0
    angular_z: float = 0.0


def _clamp(value: float, limit: float) -> float:
    return max(-limit, min(limit, value))


def _toward(current: float, target: float, max_step: float) -> float:
    return current + _clamp(target - current, max_step)


def capped(cmd: Twist, params: RobotParams) -> Drive:
    """The command with the speed caps applied (linear_y dropped unless holonomic)."""
    return Drive(
        linear_x=_clamp(cmd.linear_x, params.max_linear_mps),
        linear_y=_clamp(cmd.linear_y, params.max_linear_mps) if params.holonomic else 0.0,
        angular_z=_clamp(cmd.angular_z, params.max_angular_rps),
    )


def accelerate(current: Drive, target: Drive, params: RobotParams, dt: float) -> Drive:
    """One step from ``current`` toward ``target`` within the acceleration limits."""
    dv = params.max_linear_accel_mps2 * dt
    dw = params.max_angular_accel_rps2 * dt
    return Drive(
        linear_x=_toward(current.linear_x, target.linear_x, dv),
        linear_y=_toward(current.linear_y, target.linear_y, dv),
        angular_z=_toward(current.angular_z, target.angular_z, dw),
    )


def make_body(params: RobotParams, pose: Pose) -> tuple[pymunk.Body, pymunk.Circle]:
    """PICO as a dynamic disc: driven by setting its velocity, stopped by the walls."""
    moment = pymunk.moment_for_circle(params.mass_kg, 0.0, params.radius_m)
    body = pymunk.Body(params.mass_kg, moment)
    body.position = (pose.x, pose.y)
    body.angle = pose.yaw
    shape = pymunk.Circle(body, params.radius_m)
    shape.friction = 0.0  # slides along a wall it grazes instead of sticking to it
    shape.elasticity = 0.0
    shape.collision_type = ROBOT_COLLISION_TYPE
    return body, shape


def wrap_angle(a: float) -> float:
    """``a`` in [-pi, pi]."""
    return math.remainder(a, 2.0 * math.pi)
