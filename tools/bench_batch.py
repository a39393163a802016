"""Benchmark: the same batch sweep on 1 job (in this process) and on 2 worker processes.

Default sweep: both corridor mazes × 4 seeds, each run capped at 30 simulated seconds. The ratio
is measured in the same run (the machine is noisy); best of ``--repeats``, with the spread. The
2-job time includes starting the pool, as a user of ``pico-fsm batch --jobs 2`` pays it.

    .venv/bin/python tools/bench_batch.py [MAZE…] [--seeds 0-3] [--max-time S] [--repeats N]
                                          [--json]
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

from pico_fsm.batch import (
    WALL_CLOCK_KEYS,
    make_jobs,
    parse_seeds,
    process_pool,
    run_batch,
    validate,
)
from pico_fsm.paths import MAZES_DIR

DEFAULT_MAZES = [MAZES_DIR / "corridor_left.yaml", MAZES_DIR / "corridor_right.yaml"]


def _cpu_s() -> float:
    t = os.times()  # this process and its finished workers
    return t.user + t.system + t.children_user + t.children_system


def _timed(jobs: list, workers: int) -> tuple[float, float, list[dict]]:
    """(wall s, CPU s, rows): CPU over wall tells the overhead from other load on the machine."""
    start, cpu = time.perf_counter(), _cpu_s()
    if workers == 1:
        rows = run_batch(jobs)
    else:
        with process_pool(workers) as pool:
            rows = run_batch(jobs, pool)
    return time.perf_counter() - start, _cpu_s() - cpu, rows


def _behaviour(rows: list[dict]) -> list[dict]:
    return [{k: v for k, v in r.items() if k not in WALL_CLOCK_KEYS} for r in rows]


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("mazes", nargs="*", type=Path, default=DEFAULT_MAZES)
    p.add_argument("--seeds", default="0-3")
    p.add_argument("--max-time", type=float, default=30.0, help="simulated s per run")
    p.add_argument("--repeats", type=int, default=3, help="best of N (the machine is noisy)")
    p.add_argument("--json", action="store_true", help="last line: one JSON object")
    args = p.parse_args(argv)
    jobs = make_jobs(args.mazes, parse_seeds(args.seeds), max_time_s=args.max_time)
    validate(jobs)  # also imports everything: neither timing pays the imports
    one: list[float] = []
    two: list[float] = []
    cpu: list[tuple[float, float]] = []
    same = True
    for _ in range(max(1, args.repeats)):
        t1, c1, rows1 = _timed(jobs, 1)
        t2, c2, rows2 = _timed(jobs, 2)
        one.append(t1)
        two.append(t2)
        cpu.append((c1, c2))
        same = same and _behaviour(rows1) == _behaviour(rows2)
    ratios = [a / b for a, b in zip(one, two, strict=True)]
    out = {
        "runs": len(jobs),
        "sim_time_s": round(sum(r.get("sim_time_s") or 0.0 for r in rows1), 2),
        "errors": sorted({r["error"] for r in rows1 if r.get("error")}),
        "seconds_1_job": round(min(one), 3),
        "seconds_2_jobs": round(min(two), 3),
        "speedup": round(min(one) / min(two), 3),
        "speedup_per_repeat": [round(r, 3) for r in ratios],
        # CPU seconds of the 2-job sweep over the 1-job one: the price of processes (1.0: none)
        "cpu_overhead": round(min(c2 / c1 for c1, c2 in cpu), 3),
        "same_results": same,
        "repeats": len(one),
    }
    print(
        f"{out['runs']} runs ({out['sim_time_s']} s simulated): 1 job {out['seconds_1_job']} s, "
        f"2 jobs {out['seconds_2_jobs']} s → {out['speedup']}x (best of {out['repeats']}; "
        f"per repeat {min(ratios):.2f}–{max(ratios):.2f}x); CPU 2 jobs / 1 job "
        f"{out['cpu_overhead']}; same results: {same}"
    )
    if args.json:
        print(json.dumps(out))
    sys.stdout.flush()
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
