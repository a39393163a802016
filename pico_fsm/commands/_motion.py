"""How ``perceive`` and ``vision`` place and move PICO: ``--pose`` (stand there), ``--drive S``
(straight on for S simulated seconds), ``--keys K`` (replay teleop keystrokes), optionally
``--from`` (where driving starts), and their ``-o FILE.{png,gif}`` and ``--set`` checks."""

from __future__ import annotations

import argparse
import math
from pathlib import Path
from typing import TYPE_CHECKING

from pico_fsm.commands.scan import check_free, parse_pose
from pico_fsm.errors import InputError, Location

if TYPE_CHECKING:  # the config, numpy and the sim are imported when the command runs
    from pico_fsm.config import Override
    from pico_fsm.messages import Pose, Twist
    from pico_fsm.sim.maze import Maze
    from pico_fsm.sim.simconfig import SimConfig

STEMS = ("perception", "robot")  # the files these commands read
STILL_S = 1.0  # standing still covers this much simulated time


def add_motion_arguments(
    parser: argparse.ArgumentParser,
    pose_help: str,
    drive_help: str,
    keys_help: str,
    from_help: str | None = None,
) -> None:
    """``--pose`` | ``--drive`` | ``--keys`` (one of them), and ``--from`` when ``from_help``."""
    motion = parser.add_mutually_exclusive_group()
    motion.add_argument("--pose", default=None, metavar="X,Y,YAW", help=pose_help)
    motion.add_argument("--drive", type=float, default=None, metavar="SECONDS", help=drive_help)
    motion.add_argument("--keys", default=None, metavar="STRING", help=keys_help)
    if from_help is not None:
        parser.add_argument("--from", dest="start", default=None, metavar="X,Y,YAW", help=from_help)


def moving(args: argparse.Namespace) -> bool:
    return args.drive is not None or args.keys is not None


def start_pose(args: argparse.Namespace, maze: Maze, config: SimConfig) -> Pose:
    """Where PICO stands or starts: ``--pose``, else ``--from`` (only with ``--drive`` or
    ``--keys``), else the maze's spawn; checked free of the walls."""
    start = getattr(args, "start", None)
    if start is not None and not moving(args):
        raise InputError(Location("--from"), "--from goes with --drive or --keys")
    given = args.pose if args.pose is not None else start
    pose = parse_pose(given) if given is not None else maze.spawn
    flag = "--pose" if args.pose is not None else "--from"
    check_free(maze, pose, config.robot.radius_m, flag if given else maze.source or maze.name)
    return pose


def output_kind(path: Path) -> str:
    """``png`` or ``gif`` from ``-o``'s suffix, else an InputError."""
    kind = path.suffix.lower().lstrip(".")
    if kind not in ("png", "gif"):
        raise InputError(Location("-o"), f"'{path}': expected a .png or .gif file")
    return kind


def split_overrides(texts: list[str]) -> list[Override]:
    """The ``--set`` overrides, each of perception.* or robot.*, else an InputError."""
    from pico_fsm.config import parse_override

    overrides = [parse_override(t) for t in texts]
    for ov in overrides:
        if ov.file not in STEMS:
            raise InputError(
                Location("--set"),
                f"'{ov.text}': this command reads only perception.* and robot.* settings",
            )
    return overrides


def commands(args: argparse.Namespace, config: SimConfig) -> list[Twist]:
    """The command held at each laser tick: ``--drive``'s straight on, ``--keys``' teleop
    replay, or ``STILL_S`` standing still."""
    from pico_fsm.commands.teleop import command_for
    from pico_fsm.messages import STOP, Twist

    rate = config.laser.rate_hz
    if args.drive is not None:
        if not (math.isfinite(args.drive) and args.drive > 0):
            raise InputError(Location("--drive"), f"expected a positive number, got {args.drive}")
        return [Twist(config.teleop.forward_mps, 0.0)] * max(1, round(args.drive * rate))
    if args.keys is not None:
        per_key = max(1, round(config.teleop.seconds_per_key * rate))
        cmds: list[Twist] = []
        cmd = STOP
        for key in args.keys:
            if key.lower() == "q":
                break
            cmd = command_for(key, cmd, config.teleop)
            cmds += [cmd] * per_key
        if not cmds:
            raise InputError(Location("--keys"), "no keystrokes to replay")
        return cmds
    return [STOP] * max(1, round(STILL_S * rate))
