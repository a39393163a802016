"""``pico-fsm vision``: PICO's camera frame with the Vision node's detections drawn.

PNG: PICO stands at ``--pose`` (default the spawn) for as many frames as the N-of-M
confirmation needs and the last frame is written. GIF: one frame per camera period while PICO
drives straight for ``--drive`` seconds (or replays ``--keys`` as teleop does). The camera is
switched on for this command whatever ``robot.camera.enabled`` says; ``--set`` takes
``robot.*`` (the camera, the laser, the noise) and ``perception.*`` (the Vision node's
``perception.vision.*``).
"""

from __future__ import annotations

import argparse
import dataclasses
import math
from pathlib import Path

from pico_fsm.commands import _motion as motion
from pico_fsm.commands._common import add_maze_argument, add_seed_argument, add_set_argument

HELP = "the camera frame with the detected arrow signs, as PNG or GIF"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_maze_argument(parser)
    motion.add_motion_arguments(
        parser,
        pose_help="PICO stands here (default: the spawn)",
        drive_help="drive straight ahead from the spawn (or --from) for this many simulated"
        " seconds",
        keys_help="replay teleop keystrokes (W/S/A/D)",
        from_help="with --drive/--keys: start here instead of the spawn",
    )
    add_seed_argument(parser)
    add_set_argument(parser, "robot.camera.hfov_deg=75")
    parser.add_argument(
        "-o", "--output", type=Path, required=True, help="picture to write: FILE.png or FILE.gif"
    )


def run(args: argparse.Namespace) -> int:
    import numpy as np

    from pico_fsm.perception.params import load_perception_params
    from pico_fsm.perception.pipeline import Pipeline
    from pico_fsm.perception.vision import VisionStage
    from pico_fsm.sim.camera import Camera
    from pico_fsm.sim.maze import load_maze
    from pico_fsm.sim.simconfig import load_sim_config
    from pico_fsm.sim.world import World
    from pico_fsm.viz.vision_frames import annotate, save_gif, save_png

    kind = motion.output_kind(args.output)
    overrides = motion.split_overrides(args.overrides)
    params = load_perception_params(overrides=overrides)
    config = load_sim_config(overrides=overrides)
    config = dataclasses.replace(config, camera=dataclasses.replace(config.camera, enabled=True))
    maze = load_maze(args.maze)
    pose = motion.start_pose(args, maze, config)
    every = max(1, round(config.laser.rate_hz / config.camera.rate_hz))
    held = motion.commands(args, config)
    if not motion.moving(args):  # standing: enough frames for the confirmation, then the last one
        held = held[:1] * (every * params.vision.confirm_m)

    world = World(maze, config, np.random.default_rng(args.seed), pose=pose)
    camera = Camera(config.camera, world.caster, maze.signs)
    stage = VisionStage(params.vision, camera.info)
    pipeline = Pipeline(params)
    pipeline.reset()
    pictures, signs = [], None
    for tick, cmd in enumerate(held):
        perceived = pipeline.process(world.scan())
        if tick % every == 0:
            frame = camera.render(world.pose, stamp=world.time, rng=world.rng)
            signs = stage.process(frame, perceived.raw, perceived.angles, world.odometry)
            if kind == "gif":
                pictures.append(annotate(frame, signs, scale=1))
        world.step(cmd, config.laser.period_s)
    assert signs is not None and signs.frame is not None
    if kind == "gif":
        out = save_gif(args.output, pictures, config.camera.rate_hz)
    else:
        out = save_png(args.output, annotate(signs.frame, signs))
    found = (
        ", ".join(
            f"{d.points} {d.bearing_deg:+.0f}° "
            + (f"{d.distance:.2f} m" if math.isfinite(d.distance) else "? m")
            for d in signs.detections
        )
        or "none"
    )
    confirmed = ", ".join(f"{c.points} at ({c.x:.2f}, {c.y:.2f})" for c in signs.confirmed)
    frames = f"{len(pictures)} frames, " if kind == "gif" else ""
    print(
        f"vision: {frames}last frame: {found}; confirmed: {confirmed or 'none'}"
        f" ({len(maze.signs)} sign(s) in the maze) -> {out}"
    )
    return 0
