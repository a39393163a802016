"""Benchmark: one closed-loop run (laser 1081 beams at 40 Hz, perception, machine, physics).

Real-time factor = simulated seconds per wall second; the split says where a tick's time goes.
Default: the T-crossing scenario (1.0 m, seed 0); ``--maze`` runs a whole maze instead.
``cpu_time_s`` is the process's CPU time for the same runs (session build included): on a busy
machine it moves less than the wall time. ``--numpy-baseline`` also runs the same episode with
the compiled kernels swapped for their numpy references (``RayCaster.cast_numpy``,
``Pipeline.process_numpy``, ``geometry.safety_ranges_numpy``, ``RayCaster.noisy_cast_numpy``) in
the same process, prints the speed-up and whether both summaries are identical (they must be:
the kernels are bit-exact).
``--fsm-baseline`` likewise runs the episode with the machine ticked by transitions' own dispatch
on every tick (``BuiltMachine.tick_by_transitions``: no guard pre-check, no per-tick condition
memo) and prints the fsm stage's ratio and whether the summaries are identical.

    .venv/bin/python tools/bench_run.py [--scenario FILE --width W | --maze FILE] [--seed N]
                                        [--max-time S] [--repeats N] [--numpy-baseline]
                                        [--fsm-baseline] [--json]
"""

from __future__ import annotations

import argparse
import contextlib
import json
import sys
import time
from collections.abc import Iterator
from pathlib import Path

from pico_fsm.batch import WALL_CLOCK_KEYS
from pico_fsm.paths import SCENARIOS_DIR
from pico_fsm.run import Session, run_episode
from pico_fsm.scenarios import Case, load_scenario, run_case
from pico_fsm.sim.maze import load_maze


@contextlib.contextmanager
def numpy_references() -> Iterator[None]:
    """The per-tick kernels replaced by their numpy references, for a same-process baseline."""
    from pico_fsm.behaviour import geometry
    from pico_fsm.perception.pipeline import Pipeline
    from pico_fsm.sim.laser import RayCaster

    saved = (RayCaster.cast, RayCaster.noisy_cast, Pipeline.process, geometry.safety_ranges)
    RayCaster.cast = RayCaster.cast_numpy  # type: ignore[method-assign]
    RayCaster.noisy_cast = RayCaster.noisy_cast_numpy  # type: ignore[method-assign]
    Pipeline.process = Pipeline.process_numpy  # type: ignore[method-assign]
    geometry.safety_ranges = geometry.safety_ranges_numpy
    try:
        yield
    finally:
        RayCaster.cast, RayCaster.noisy_cast, Pipeline.process, geometry.safety_ranges = saved  # type: ignore[method-assign]


@contextlib.contextmanager
def transitions_dispatch() -> Iterator[None]:
    """Every tick through transitions' trigger (the reference of the guard pre-check)."""
    from pico_fsm.fsm.builder import BuiltMachine

    saved = BuiltMachine.tick
    BuiltMachine.tick = BuiltMachine.tick_by_transitions  # type: ignore[method-assign]
    try:
        yield
    finally:
        BuiltMachine.tick = saved  # type: ignore[method-assign]


def _once(args: argparse.Namespace) -> dict:
    cpu0 = time.process_time()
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
        "cpu_time_s": time.process_time() - cpu0,
        "summary": {k: v for k, v in ep.summary().items() if k not in WALL_CLOCK_KEYS},
    }


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--scenario", type=Path, default=SCENARIOS_DIR / "t_crossing_left.yaml")
    p.add_argument("--width", type=float, default=1.0)
    p.add_argument("--maze", type=Path, default=None)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--max-time", type=float, default=None)
    p.add_argument("--repeats", type=int, default=3, help="best of N runs (the machine is noisy)")
    p.add_argument(
        "--numpy-baseline",
        action="store_true",
        help="also run with the numpy references of the kernels; print the ratio",
    )
    p.add_argument(
        "--fsm-baseline",
        action="store_true",
        help="also run with transitions' dispatch on every tick; print the fsm stage's ratio",
    )
    p.add_argument("--json", action="store_true")
    args = p.parse_args(argv)
    _once(args)  # warm-up: numba's import and the kernels' load, the YAML parser, the caches
    runs = [_once(args) for _ in range(max(1, args.repeats))]
    fsm_base: list[dict] = []
    if args.fsm_baseline:
        for _ in range(max(1, args.repeats)):  # interleaved: the load moves between runs
            with transitions_dispatch():
                fsm_base.append(_once(args))
            runs.append(_once(args))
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
        "cpu_time_s": round(best["cpu_time_s"], 3),
        "repeats": len(runs),
    }
    if args.numpy_baseline:
        with numpy_references():
            base = [_once(args) for _ in range(max(1, args.repeats))]
        slow = min(base, key=lambda r: r["wall_time_s"] / max(r["sim_time_s"], 1e-9))
        out["numpy_baseline"] = {
            "wall_time_s": round(slow["wall_time_s"], 3),
            "cpu_time_s": round(slow["cpu_time_s"], 3),
            "split_ms_per_tick": slow["stages"],
            "ratio": round(slow["wall_time_s"] / best["wall_time_s"], 2),
            "identical": all(r["summary"] == best["summary"] for r in base + runs),
        }
    if args.fsm_baseline:
        slow_fsm = min(r["stages"]["fsm"] for r in fsm_base)
        best_fsm = min(r["stages"]["fsm"] for r in runs)
        slow_run = min(fsm_base, key=lambda r: r["wall_time_s"] / max(r["sim_time_s"], 1e-9))
        out["fsm_baseline"] = {
            "wall_time_s": round(slow_run["wall_time_s"], 3),
            "whole_run_ratio": round(slow_run["wall_time_s"] / best["wall_time_s"], 2),
            "cpu_ratio": round(
                min(r["cpu_time_s"] for r in fsm_base) / min(r["cpu_time_s"] for r in runs), 2
            ),
            "fsm_ms_per_tick": slow_fsm,
            "ratio": round(slow_fsm / max(best_fsm, 1e-9), 2),
            "identical": all(r["summary"] == best["summary"] for r in fsm_base + runs),
        }
    split = ", ".join(f"{k} {v:.3f}" for k, v in out["split_ms_per_tick"].items())
    print(
        f"{out['run']}: {out['sim_time_s']} s simulated in {out['wall_time_s']} s wall = "
        f"{out['real_time_factor']}x real time; {ms_per_tick:.3f} ms/tick ({split} ms)"
    )
    if args.numpy_baseline:
        nb = out["numpy_baseline"]
        split = ", ".join(f"{k} {v:.3f}" for k, v in nb["split_ms_per_tick"].items())
        print(
            f"numpy references: {nb['wall_time_s']} s wall ({split} ms/tick); kernels"
            f" {nb['ratio']}x faster; summaries identical: {nb['identical']}"
        )
    if args.fsm_baseline:
        fb = out["fsm_baseline"]
        print(
            f"transitions' dispatch every tick: fsm {fb['fsm_ms_per_tick']:.3f} ms/tick,"
            f" {fb['wall_time_s']} s wall; guards first: fsm {fb['ratio']}x, whole run"
            f" {fb['whole_run_ratio']}x (CPU time {fb['cpu_ratio']}x) faster; summaries identical:"
            f" {fb['identical']}"
        )
    if args.json:
        print(json.dumps(out))
    sys.stdout.flush()
    return 0


if __name__ == "__main__":
    sys.exit(main())
