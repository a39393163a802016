"""Issue 15's acceptance: PICO follows the arrow signs out of generated mazes (camera on).

The first ``--mazes`` (default 10) generated mazes of ``tools/maze_acceptance.py``'s grid set
(rows and columns 3–7, cells 0.8–1.2 m, walls 0.05–0.15 m; the first 5 with loops) get signs
from ``tools/gen_maze.py``'s ``place_signs`` at every crossing of the shortest way out (a
crossing without a wall to carry its sign gets none), then each runs once per seed with the
camera and the Vision node on, laser noise and dust on, the strategy right_first.

Targets: with every sign right, exploration ratio (distance / the maze's graph distance) <= 1.1
on every maze; with ``--misleading 0.2`` (that share of the signs points another way: a dead end
or a detour), 100 % exit and zero contacts.

    .venv/bin/python tools/sign_acceptance.py [--misleading F] [--mazes N] [--seeds 0-0]
                                              [--jobs 2] [--max-time S] [--json]
"""

from __future__ import annotations

import argparse
import json
import sys
from concurrent.futures import ProcessPoolExecutor
from dataclasses import replace
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tools"))

from gen_maze import SignOptions, generate_maze  # noqa: E402
from maze_acceptance import (  # noqa: E402
    MazeSpec,
    describe_error,
    episode_row,
    failed_row,
    loops_closed,
    pick_grid_mazes,
)

from pico_fsm.config import parse_override  # noqa: E402
from pico_fsm.run import Episode, Session, run_episode  # noqa: E402
from pico_fsm.sim.maze import Maze  # noqa: E402

CAMERA_ON = (
    "robot.camera.enabled=true",
    "robot.noise.enabled=true",
    "decision_making.states.AtCrossing.on_enter.choose_direction.params.strategy=right_first",
)
TARGET_RATIO = 1.1


def maze_specs(count: int, pick_seed: int = 0) -> list[MazeSpec]:
    return [s for s in pick_grid_mazes(pick_seed) if not s.bundled][:count]


def run_one(spec: MazeSpec, seed: int, misleading: float, max_time_s: float | None) -> dict:
    """One run's row: ``maze_acceptance``'s columns and the signs' (in the maze, seen, that
    decided, obeyed), the real-time factor and the Vision node's cost per tick."""
    options = SignOptions(fraction=1.0, misleading=misleading)
    maze = generate_maze(
        spec.rows, spec.cols, spec.cell_m, spec.wall_m, spec.loops, spec.seed, options
    )
    maze = replace(maze, name=spec.name)
    try:
        session = Session.build(maze, seed=seed, overrides=[parse_override(t) for t in CAMERA_ON])
        ep = run_episode(session, max_time_s=max_time_s)
    except Exception as exc:  # one broken run must not lose the table (nor the worker pool)
        return {**failed_row(spec, seed, describe_error(exc)), **_sign_columns(maze, None)}
    return {**episode_row(spec, seed, ep, loops_closed(session)), **_sign_columns(maze, ep)}


def _sign_columns(maze: Maze, ep: Episode | None) -> dict[str, Any]:
    signs: dict[str, Any] = (ep.signs if ep is not None else None) or {}
    return {
        "real_time_factor": None if ep is None else round(ep.real_time_factor, 1),
        "signs": len(maze.signs),
        "seen": len(signs.get("seen", [])),
        "decided": len(signs.get("decided", [])),
        "obeyed": signs.get("obeyed", 0),
        "vision_ms_per_tick": None if ep is None else ep.stage_ms_per_tick.get("vision"),
    }


def _run(args: tuple) -> dict:
    row = run_one(*args)
    print(
        f"  {row['maze']} seed {row['seed']}: {row['reason']} ratio {row['exploration_ratio']}"
        f" signs {row['signs']} seen {row['seen']} obeyed {row['obeyed']}"
        f" ({row['wall_time_s']} s wall)",
        file=sys.stderr,
        flush=True,
    )
    return row


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--misleading", type=float, default=0.0)
    p.add_argument("--mazes", type=int, default=10)
    p.add_argument("--seeds", default="0-0")
    p.add_argument("--pick-seed", type=int, default=0)
    p.add_argument("--jobs", type=int, default=2)
    p.add_argument("--max-time", type=float, default=None)
    p.add_argument("--json", action="store_true")
    args = p.parse_args(argv)
    lo, _, hi = args.seeds.partition("-")
    seeds = range(int(lo), int(hi or lo) + 1)
    work = [
        (spec, seed, args.misleading, args.max_time)
        for spec in maze_specs(args.mazes, args.pick_seed)
        for seed in seeds
    ]
    with ProcessPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        rows = list(pool.map(_run, work))
    solved = sum(r["solved"] for r in rows)
    contacts = sum(r["collisions"] for r in rows)
    ratios = [r["exploration_ratio"] for r in rows if r["exploration_ratio"] is not None]
    worst = max(ratios, default=None)
    if args.misleading > 0:
        met = solved == len(rows) and contacts == 0
    else:
        met = solved == len(rows) and worst is not None and worst <= TARGET_RATIO
    totals = {
        "runs": len(rows),
        "exit_rate": round(solved / len(rows), 3) if rows else 0.0,
        "collisions": contacts,
        "mean_ratio": round(sum(ratios) / len(ratios), 3) if ratios else None,
        "worst_ratio": worst,
        "signs": sum(r["signs"] for r in rows),
        "obeyed": sum(r["obeyed"] for r in rows),
        "misleading": args.misleading,
        "target_met": met,
    }
    if args.json:
        print(json.dumps({"rows": rows, "totals": totals}))
    else:
        cols = ("maze", "seed", "reason", "exploration_ratio", "collisions", "signs", "obeyed")
        print("  ".join(f"{c:>18s}" for c in cols))
        for r in rows:
            print("  ".join(f"{r[c]!s:>18s}" for c in cols))
        print(json.dumps(totals))
    return 0 if met else 1


if __name__ == "__main__":
    raise SystemExit(main())
