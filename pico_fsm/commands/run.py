"""``pico-fsm run``: one episode in a maze; exit 0 when PICO got out, 1 when not, 2 bad input."""

from __future__ import annotations

import argparse
import contextlib
import json
import sys
import time
from pathlib import Path
from typing import Any

from pico_fsm.commands._common import (
    add_machine_argument,
    add_maze_argument,
    add_set_argument,
    overrides_of,
)
from pico_fsm.errors import InputError, Location

HELP = "run one episode in a maze (default: the bundled EMC-style maze)"


def add_arguments(p: argparse.ArgumentParser) -> None:
    add_maze_argument(p)
    p.add_argument(
        "--seed", type=int, default=0, help="seed of the one random generator (default 0)"
    )
    p.add_argument(
        "--max-time",
        type=float,
        default=None,
        metavar="S",
        help="simulated-time limit in seconds (default: run.episode.max_time_s)",
    )
    p.add_argument("--json", action="store_true", help="print exactly one JSON summary on stdout")
    p.add_argument(
        "--out",
        type=Path,
        default=None,
        metavar="DIR",
        help="where summary.json, ticks.csv and trajectory.png go (default runs/<time>/)",
    )
    p.add_argument(
        "--replay",
        type=Path,
        default=None,
        metavar="SUMMARY.json",
        help="drive the stored solution (final_map of an earlier run), no exploration",
    )
    p.add_argument(
        "--record",
        type=Path,
        default=None,
        metavar="FILE.mcap",
        help="also write an MCAP recording for Foxglove (laser, pose, walls, path, states)",
    )
    p.add_argument(
        "--live",
        action="store_true",
        help="stream the run to Foxglove while it runs (WebSocket server on 127.0.0.1), paced "
        "to real time",
    )
    p.add_argument(
        "--port",
        type=int,
        default=None,
        metavar="N",
        help="with --live: the server's port (default record.live.port, 8765; 0: any free one)",
    )
    p.add_argument(
        "--live-speed",
        type=float,
        default=None,
        metavar="X",
        help="with --live: simulated seconds per wall second (default record.live.speed, 1; "
        "0: as fast as it runs)",
    )
    add_set_argument(p)
    add_machine_argument(p)
    add_picture_arguments(p)


def add_picture_arguments(p: argparse.ArgumentParser) -> None:
    """--gif, --perception-gif, --view (settings in machines/run.yaml, section viz)."""
    p.add_argument("--gif", action="store_true", help="also write run.gif (top-down animation)")
    p.add_argument(
        "--perception-gif",
        action="store_true",
        help="also write perception.gif (raw/smoothed/averaged ranges with the minima)",
    )
    p.add_argument(
        "--view",
        action="store_true",
        help="live window: maze, scan, state diagram; space pause, . one tick, r reload YAML",
    )


def run(args: argparse.Namespace) -> int:
    from pico_fsm.run import Session, run_episode
    from pico_fsm.sim.maze import load_maze

    overrides = overrides_of(args)
    if args.max_time is not None and not 0.0 <= args.max_time <= 86400.0:  # NaN too
        raise InputError(Location("--max-time"), f"must be 0..86400 s, got {args.max_time}")
    _check_live_arguments(args)
    maze = load_maze(args.maze)
    replay, poses, graph = _load_replay(args.replay) if args.replay else (None, None, None)
    session = Session.build(
        maze,
        seed=args.seed,
        overrides=overrides,
        replay=replay,
        replay_poses=poses,
        replay_graph=graph,
        machine=args.machine,
        libraries=args.library,
    )
    out = args.out or Path("runs") / time.strftime("%Y%m%d-%H%M%S")
    progress = None if args.json or not sys.stderr.isatty() else _progress_line
    pictures = Pictures.start(args, session, out, overrides)
    live = bool(getattr(args, "live", False))
    recorder = _open_recorder(args, session, overrides) if args.record or live else None
    pacer = _pacer(args, recorder) if live else None
    # An interrupted run still leaves a valid file, and the live server's port is closed.
    with recorder or contextlib.nullcontext():
        episode = run_episode(
            session,
            max_time_s=args.max_time,
            progress=progress,
            on_tick=chain_ticks(
                recorder.on_tick if recorder is not None else None,
                pictures.on_tick,
                pacer.on_tick if pacer is not None else None,
            ),
        )
        if recorder is not None:
            recorder.finish(episode)
    if progress is not None:
        print(file=sys.stderr)
    summary = episode.summary()
    paths = write_outputs(session.maze, episode, summary, out)
    picture_paths = pictures.finish(session, episode, out)
    if args.json:
        print(json.dumps(summary))
    else:
        print(human_summary(summary, paths))
        print("  also: " + "   ".join(str(p) for p in picture_paths.values()))
        if args.record:
            print(f"  recording: {args.record} (open it in Foxglove)")
    if episode.stopped_by:
        print(f"pico-fsm: interrupted: {episode.error} (log and summary in {out})", file=sys.stderr)
        return 130 if episode.stopped_by == "SIGINT" else 143  # 128 + the signal's number
    if episode.error:
        print(
            f"pico-fsm: run failed mid-way: {episode.error} (log and summary in {out})",
            file=sys.stderr,
        )
    return 0 if episode.solved else 1


def _check_live_arguments(args: argparse.Namespace) -> None:
    live = getattr(args, "live", False)
    port, speed = getattr(args, "port", None), getattr(args, "live_speed", None)
    for flag, value in (("--port", port), ("--live-speed", speed)):
        if value is not None and not live:
            raise InputError(Location(flag), "needs --live")
    if port is not None and not 0 <= port <= 65535:
        raise InputError(Location("--port"), f"{port} is not a port (0-65535)")
    if speed is not None and not speed >= 0:  # also NaN
        raise InputError(Location("--live-speed"), f"{speed} is not >= 0")


def _open_recorder(args: argparse.Namespace, session: Any, overrides: list) -> Any:
    """The SDK's MCAP writer (--record) and/or WebSocket server (--live) on one recorder."""
    try:
        from pico_fsm.recording import Recorder  # lazy: the Foxglove SDK is an optional extra
    except ModuleNotFoundError:
        from pico_fsm.recording import INSTALL_HINT

        flag = "--record" if args.record else "--live"
        raise InputError(
            Location(flag), f"needs the Foxglove SDK ('foxglove-sdk'): {INSTALL_HINT}"
        ) from None
    live = bool(getattr(args, "live", False))
    port = getattr(args, "port", None)
    recorder = Recorder.for_session(args.record, session, overrides, live=live, port=port)
    if live:
        print(
            f"pico-fsm: live on {recorder.url} - in Foxglove: Open connection, Foxglove "
            f"WebSocket, {recorder.url} (or {recorder.app_url()})",
            file=sys.stderr,
            flush=True,
        )
    return recorder


def _pacer(args: argparse.Namespace, recorder: Any) -> Any:
    from pico_fsm.recording.live import Pacer

    speed = getattr(args, "live_speed", None)
    return Pacer(recorder.params.live.speed if speed is None else speed)


def _progress_line(t: float, state: str, crossings: int) -> None:
    print(f"\r  t={t:7.1f} s  {state:<28} crossings={crossings}", end="", file=sys.stderr)


def _load_replay(path: Path) -> tuple[list[list[int]], list | None, dict | None]:
    """The summary's ``final_map`` and, when it has them, its ``final_map_poses`` and its
    ``mapped_graph``."""
    from pico_fsm.config.yamldoc import read_text

    text = read_text(path, "a JSON run summary")  # size, encoding: one located line
    try:
        data = json.loads(text, parse_constant=_no_constant)
    except json.JSONDecodeError as exc:
        raise InputError(
            Location(str(path), exc.lineno, exc.colno), f"not a JSON run summary: {exc.msg}"
        ) from None
    except (ValueError, RecursionError) as exc:
        raise InputError(Location(str(path), 1, 1), f"not a JSON run summary: {exc}") from None
    nodes = data.get("final_map") if isinstance(data, dict) else None
    if not isinstance(nodes, list) or not all(
        isinstance(n, list) and len(n) == 4 and all(isinstance(v, int) for v in n) for n in nodes
    ):
        raise InputError(
            Location(str(path), 1, 1), "has no 'final_map' list of 4-int nodes to replay"
        )
    poses, graph = data.get("final_map_poses"), data.get("mapped_graph")
    from pico_fsm.behaviour.replay import ReplayPlan

    try:
        ReplayPlan(nodes, poses, graph=graph)
    except (TypeError, ValueError, KeyError, IndexError, AttributeError, OverflowError) as exc:
        raise InputError(
            Location(str(path), 1, 1), f"cannot replay its final_map: {type(exc).__name__}: {exc}"
        ) from None
    return nodes, poses, graph


def _no_constant(name: str) -> Any:
    raise ValueError(f"{name} is not a number a run summary holds")


def write_outputs(maze: Any, episode: Any, summary: dict, out: Path) -> dict[str, Path]:
    """summary.json, ticks.csv (the per-tick log) and trajectory.png; each written even when the
    episode ended in an error."""
    import csv
    import dataclasses

    from pico_fsm.viz.trajectory import plot_trajectory

    out.mkdir(parents=True, exist_ok=True)
    paths = {
        "summary": out / "summary.json",
        "log": out / "ticks.csv",
        "trajectory": out / "trajectory.png",
    }
    # The log first, the summary last (each via a temporary file): a summary.json present means
    # a complete ticks.csv beside it, even when the run was killed while writing.
    log_tmp = paths["log"].with_suffix(".csv.tmp")
    with log_tmp.open("w", newline="", encoding="utf-8") as fh:
        names = (
            [f.name for f in dataclasses.fields(episode.trajectory[0])]
            if episode.trajectory
            else []
        )
        writer = csv.writer(fh)
        writer.writerow(names)
        for rec in episode.trajectory:
            writer.writerow([getattr(rec, n) for n in names])
    log_tmp.replace(paths["log"])
    summary_tmp = paths["summary"].with_suffix(".json.tmp")
    summary_tmp.write_text(json.dumps(summary, indent=2) + "\n", encoding="utf-8")
    summary_tmp.replace(paths["summary"])
    plot_trajectory(maze, episode, paths["trajectory"])
    return paths


def human_summary(s: dict, paths: dict[str, Path]) -> str:
    verdict = "SOLVED: PICO is out of the maze" if s["solved"] else f"NOT SOLVED ({s['reason']})"
    lines = [
        f"{s['maze']} (seed {s['seed']}): {verdict}",
        f"  simulated {s['sim_time_s']:.1f} s in {s['wall_time_s']:.1f} s wall "
        f"({s['real_time_factor']:.0f}x real time), driven {s['distance_m']:.1f} m, "
        f"{len(s['collisions'])} wall contacts, closest {s['min_clearance_m']} m",
        f"  crossings: {len(s['crossings'])}"
        + "".join(
            f"\n    t={c['t']:6.1f} s  {c['type']:<15} → {c['choice']}" for c in s["crossings"][:20]
        ),
        f"  final map: {s['final_map']}",
        f"  picture: {paths['trajectory']}   summary: {paths['summary']}   log: {paths['log']}",
    ]
    return "\n".join(lines)


def chain_ticks(*hooks: Any) -> Any:
    """One ``on_tick`` calling each given hook (None entries skipped); None when there is none."""
    calls = [h for h in hooks if h is not None]
    if not calls:
        return None
    if len(calls) == 1:
        return calls[0]

    def each(session: Any, percept: Any, twist: Any) -> None:
        for call in calls:
            call(session, percept, twist)

    return each


class Pictures:
    """The optional pictures of a run (--gif, --perception-gif), the live view (--view) and the
    states.png written after every run."""

    def __init__(self, hooks: dict[str, Any]) -> None:
        self.hooks = hooks  # name -> object with on_tick(session, percept, twist)

    @classmethod
    def start(cls, args: argparse.Namespace, session: Any, out: Path, overrides: list) -> Pictures:
        """Raises InputError (before the episode starts) for --view without a display."""
        hooks: dict[str, Any] = {}
        if getattr(args, "view", False):
            from pico_fsm.viz.live import LiveView, open_window, reload_session

            hooks["view"] = LiveView(
                session, open_window(), reload=lambda: reload_session(session, overrides=overrides)
            )
        if getattr(args, "gif", False):
            from pico_fsm.viz.animation import RunGif

            hooks["gif"] = RunGif.for_session(out / "run.gif", session)
        if getattr(args, "perception_gif", False):
            from pico_fsm.viz.run_perception import PerceptionGif

            hooks["perception_gif"] = PerceptionGif.for_session(out / "perception.gif", session)
        return cls(hooks)

    @property
    def on_tick(self) -> Any:
        return chain_ticks(*(h.on_tick for h in self.hooks.values()))

    def finish(self, session: Any, episode: Any, out: Path) -> dict[str, Path]:
        """Close the GIFs and the window; write states.png. Returns the files written."""
        from pico_fsm.viz.states_timeline import plot_states_timeline

        view = self.hooks.pop("view", None)
        if view is not None:
            view.close()
        paths = {
            "states": plot_states_timeline(episode, out / "states.png", session.behaviour.spec)
        }
        for name, hook in self.hooks.items():
            if hook.frames:
                paths[name] = hook.close()
        return paths
