"""``pico-fsm perceive``: the seed's perception plots, raw / smoothed / averaged with the extrema.

PNG: the last tick. GIF: one frame every ``--every`` laser ticks, while PICO stands at ``--pose``
(one second), drives straight for ``--drive`` seconds, or replays ``--keys`` as teleop does.
``--set`` takes ``perception.*`` (machines/perception.yaml) and ``robot.*`` (machines/robot.yaml).
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

from pico_fsm.commands import _motion as motion
from pico_fsm.commands._common import add_maze_argument, add_seed_argument, add_set_argument
from pico_fsm.errors import InputError, Location

HELP = "raw, smoothed and averaged ranges with the minima marked, as PNG or GIF"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_maze_argument(parser)
    motion.add_motion_arguments(
        parser,
        pose_help="PICO stands here: metres, metres, radians (default: the spawn)",
        drive_help="drive straight ahead from the spawn for this many simulated seconds",
        keys_help="replay teleop keystrokes (W/S/A/D, space stops) from the spawn",
    )
    add_seed_argument(parser)
    add_set_argument(parser, "perception.averaging.method=median")
    parser.add_argument(
        "--every",
        type=int,
        default=2,
        metavar="TICKS",
        help="GIF: one frame every this many laser ticks (default 2)",
    )
    parser.add_argument(
        "-o", "--output", type=Path, required=True, help="picture to write: FILE.png or FILE.gif"
    )


def run(args: argparse.Namespace) -> int:
    import numpy as np

    from pico_fsm.perception.params import load_perception_params
    from pico_fsm.perception.pipeline import Pipeline
    from pico_fsm.sim.maze import load_maze
    from pico_fsm.sim.simconfig import load_sim_config
    from pico_fsm.sim.world import World
    from pico_fsm.viz.perception_plot import save_perception_gif, save_perception_png

    kind = motion.output_kind(args.output)
    if args.every < 1:
        raise InputError(Location("--every"), f"expected a positive integer, got {args.every}")
    overrides = motion.split_overrides(args.overrides)
    params = load_perception_params(overrides=overrides)
    config = load_sim_config(overrides=overrides)
    maze = load_maze(args.maze)
    pose = motion.start_pose(args, maze, config)
    held = motion.commands(args, config)
    if kind == "png" and not motion.moving(args):
        held = held[: params.averaging.scans]  # enough ticks to fill the averaging

    world = World(maze, config, np.random.default_rng(args.seed), pose=pose)
    pipeline = Pipeline(params)
    pipeline.reset()
    frames, titles = [], []
    result = pipeline.process(world.scan())
    for tick, cmd in enumerate(held, start=1):
        world.step(cmd, config.laser.period_s)
        result = pipeline.process(world.scan())
        if kind == "gif" and (tick % args.every == 0 or tick == len(held)):
            p = world.pose
            frames.append(result)
            titles.append(
                f"{maze.name}  t={world.time:5.2f} s  pose ({p.x:.2f}, {p.y:.2f},"
                f" {math.degrees(p.yaw):.0f}°)"
            )
    p = world.pose
    title = (
        f"{maze.name}  t={world.time:.2f} s  pose ({p.x:.2f}, {p.y:.2f},"
        f" {math.degrees(p.yaw):.0f}°)"
    )
    range_max = config.laser.range_max_m
    if kind == "gif":
        out = save_perception_gif(
            args.output, frames, range_max, titles, fps=config.laser.rate_hz / args.every
        )
    else:
        out = save_perception_png(args.output, result, range_max, title)
    minima = (
        ", ".join(f"{m.angle_deg:+.0f}° {m.distance:.2f} m" for m in result.extrema.minima)
        or "none"
    )
    frames_text = f", {len(frames)} frames" if kind == "gif" else ""
    print(f"perceive: {len(held) + 1} scans{frames_text}; last minima: {minima} -> {out}")
    return 0
