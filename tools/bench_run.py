"""Benchmark: one closed-loop run (laser 1081 beams at 40 Hz, perception, machine, physics).

Real-time factor = simulated seconds per wall second; the split says where a tick's time goes.
Default: the T-crossing scenario (1.0 m, seed 0); ``--maze`` runs a whole maze instead.

    .venv/bin/python tools/bench_run.py [--scenario FILE --width W | --maze FILE] [--seed N]
                                        [--max-time S] [--repeats N] [--json]
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from pico_fsm.paths import SCENARIOS_DIR
from pico_fsm.run import Session, run_episode
from pico_fsm.scenarios import Case, load_scenario, run_case
from pico_fsm.sim.maze import load_maze


def _once(args: argparse.Namespace) -> dict:
    if args.maze:
        session = Session.build(load_maze(args.maze), seed=args.seed)
        ep = run_episode(session, max_time_s=args.max_time)
        name = str(args.maze)
    else:
        sc = load_scenario(args.scenario)
        _, ep = run_case(Case(sc, args.width, args.seed))
        name = f"{sc.name}@{args.width:g}m"
    return {
        "run": name,
        "solved": ep.solved,
        "sim_time_s": ep.sim_time_s,
        "wall_time_s": ep.wall_time_s,
        "ticks": ep.ticks,
        "stages": ep.stage_ms_per_tick,
    }


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--scenario", type=Path, default=SCENARIOS_DIR / "t_crossing_left.yaml")
    p.add_argument("--width", type=float, default=1.0)
    p.add_argument("--maze", type=Path, default=None)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--max-time", type=float, default=None)
    p.add_argument("--repeats", type=int, default=3, help="best of N runs (the machine is noisy)")
    p.add_argument("--json", action="store_true")
    args = p.parse_args(argv)
    runs = [_once(args) for _ in range(max(1, args.repeats))]
    best = min(runs, key=lambda r: r["wall_time_s"] / max(r["sim_time_s"], 1e-9))
    ms_per_tick = 1000 * best["wall_time_s"] / max(best["ticks"], 1)
    out = {
        "run": best["run"],
        "solved": best["solved"],
        "sim_time_s": round(best["sim_time_s"], 3),
        "wall_time_s": round(best["wall_time_s"], 3),
        "real_time_factor": round(best["sim_time_s"] / best["wall_time_s"], 2),
        "ms_per_tick": round(ms_per_tick, 4),
        "split_ms_per_tick": best["stages"],
        "repeats": len(runs),
    }
    split = ", ".join(f"{k} {v:.3f}" for k, v in out["split_ms_per_tick"].items())
    print(
        f"{out['run']}: {out['sim_time_s']} s simulated in {out['wall_time_s']} s wall = "
        f"{out['real_time_factor']}x real time; {ms_per_tick:.3f} ms/tick ({split} ms)"
    )
    if args.json:
        print(json.dumps(out))
    sys.stdout.flush()
    return 0


if __name__ == "__main__":
    sys.exit(main())
