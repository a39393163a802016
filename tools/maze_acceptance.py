"""Issues 6 and 11's acceptance: PICO gets out of whole mazes, laser noise and dust on.

``--kind grid`` (the default): the bundled ``emc2013`` and the two corridor-challenge mazes, plus
20 mazes of ``tools/gen_maze.py`` (rows and columns 3–7, cell 0.8–1.2 m, walls 0.05–0.15 m, 5
with loops). ``--kind emc``: the bundled ``emc_rooms`` plus 20 EMC-like mazes of
``gen_maze.py --emc`` (rows and columns 3–6, clear widths 0.7–1.6 m per column and row, walls
0.05–0.2 m per segment, 1–2 rooms, 5 with a pillar, 5 with 1–2 loops, the exit from the second
room or from a corridor); their names give the parameters
(``emc_<rows>x<cols>_r<rooms>_p<pillar 0/1>_e<room|corr>_l<loops>_s<seed>``). The generated
mazes are drawn deterministically from ``--pick-seed``; each is run for every seed of
``--seeds``. Target: >= 95% exit and zero collisions over all runs.

    .venv/bin/python tools/maze_acceptance.py [--kind grid|emc] [--jobs 2] [--json] [--seeds 0-2]
                                              [--max-time S] [--only NAME...] [--set KEY=VALUE]...
                                              [--replay]

Prints one row per run (maze, seed, solved, reason, sim time, distance, shortest path — the
maze's graph distance from spawn to exit, along the corridors' middles —, exploration ratio =
distance / shortest, collisions) and the totals; exit code 0 when the target is met, 1
otherwise. The JSON rows also hold ``geodesic_path_m``, the tightest way out for PICO's body.

``--replay``: each run that exited is followed by a second episode on the same maze and seed
that drives the shortest way over its mapped graph, no exploration (target ratio <= 1.1 mean,
<= 1.2 on every maze); the rows and the totals gain the replay columns, and the target also
asks for zero collisions in the replays.
"""

from __future__ import annotations

import argparse
import json
import sys
from concurrent.futures import ProcessPoolExecutor
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any, Literal

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tools"))

from gen_maze import EmcOptions, generate_emc_maze, generate_maze, layout_emc_maze  # noqa: E402

from pico_fsm.config import Override, parse_override  # noqa: E402
from pico_fsm.run import Episode, Session, run_episode  # noqa: E402
from pico_fsm.sim.maze import Maze, load_maze  # noqa: E402

BUNDLED = ("emc2013", "corridor_left", "corridor_right")
GENERATED = 20  # how many generated mazes ...
WITH_LOOPS = 5  # ... of which this many have loops
ROWS_COLS = (3, 7)  # inclusive
CELL_M = (0.8, 1.2)
WALL_M = (0.05, 0.15)
LOOPS = (1, 3)  # walls removed in a maze with loops, inclusive
TARGET_EXIT = 0.95
# The EMC-like set (--kind emc).
EMC_BUNDLED = ("emc_rooms",)
EMC_ROWS_COLS = (3, 6)  # inclusive
EMC_PILLAR_ROWS_COLS = (5, 6)  # inclusive: room for two rooms, one with the pillar
EMC_WIDTHS_M = (0.7, 1.6)  # clear corridor widths
EMC_WALLS_M = (0.05, 0.2)
EMC_LOOPS = (1, 2)  # inclusive
Kind = Literal["grid", "emc"]
SENSORS_ON = ("robot.noise.enabled=true",)  # noise and dust are on by default; make it explicit


@dataclass(frozen=True)
class MazeSpec:
    """A maze of the acceptance set: a bundled file (``rows == 0``), gen_maze's grid parameters
    (``cell_m``, ``wall_m``), or with ``emc`` an EMC-like maze of ``generate_emc_maze``."""

    name: str
    rows: int = 0
    cols: int = 0
    cell_m: float = 0.0
    wall_m: float = 0.0
    loops: int = 0
    seed: int = 0
    emc: EmcOptions | None = None

    @property
    def bundled(self) -> bool:
        return self.rows == 0

    @property
    def kind(self) -> Literal["bundled", "grid", "emc"]:
        return "bundled" if self.bundled else ("grid" if self.emc is None else "emc")

    def build(self) -> Maze:
        if self.bundled:
            return load_maze(ROOT / "mazes" / f"{self.name}.yaml")
        if self.emc is not None:
            return generate_emc_maze(
                self.seed,
                self.rows,
                self.cols,
                loops=self.loops,
                name=self.name,
                **asdict(self.emc),
            )
        return generate_maze(self.rows, self.cols, self.cell_m, self.wall_m, self.loops, self.seed)


def pick_mazes(pick_seed: int = 0, kind: Kind = "grid") -> list[MazeSpec]:
    """The acceptance set of ``kind``: ``grid`` (:func:`pick_grid_mazes`) or ``emc``
    (:func:`pick_emc_mazes`)."""
    return pick_emc_mazes(pick_seed) if kind == "emc" else pick_grid_mazes(pick_seed)


def pick_emc_mazes(pick_seed: int = 0) -> list[MazeSpec]:
    """The bundled emc_rooms and 20 EMC-like mazes: every fourth from the first has a pillar
    (and two rooms), every fourth from the second 1–2 loops; a maze with two rooms leaves by
    the second room or by a corridor, one with one room by a corridor."""
    rng = np.random.default_rng(pick_seed)
    specs = [MazeSpec(name) for name in EMC_BUNDLED]
    while len(specs) < 1 + GENERATED:
        i = len(specs) - 1
        pillar = i % 4 == 0
        low, high = EMC_PILLAR_ROWS_COLS if pillar else EMC_ROWS_COLS
        rows, cols = (int(v) for v in rng.integers(low, high + 1, size=2))
        rooms = 2 if pillar else int(rng.integers(1, 3))
        if max(rows, cols) < 5:  # two rooms that do not touch need 5 cells one way
            rooms = 1
        exit_from = "room" if rooms == 2 and rng.integers(2) else "corridor"
        loops = int(rng.integers(EMC_LOOPS[0], EMC_LOOPS[1] + 1)) if i % 4 == 1 else 0
        seed = int(rng.integers(1_000_000))
        options = EmcOptions(EMC_WIDTHS_M, EMC_WALLS_M, (rooms, rooms), pillar, exit_from)
        name = f"emc_{rows}x{cols}_r{rooms}_p{int(pillar)}_e{exit_from[:4]}_l{loops}_s{seed}"
        spec = MazeSpec(name, rows, cols, loops=loops, seed=seed, emc=options)
        if _has_its_rooms(spec):  # else draw again: the name must say what the maze is
            specs.append(spec)
    return specs


def _has_its_rooms(spec: MazeSpec) -> bool:
    assert spec.emc is not None
    try:
        layout = layout_emc_maze(
            spec.seed, spec.rows, spec.cols, loops=spec.loops, **asdict(spec.emc)
        )
    except ValueError:
        return False
    return len(layout.rooms) == spec.emc.rooms[0]


def pick_grid_mazes(pick_seed: int = 0) -> list[MazeSpec]:
    """The 3 bundled mazes and the 20 generated ones (the first WITH_LOOPS have loops)."""
    rng = np.random.default_rng(pick_seed)
    specs = [MazeSpec(name) for name in BUNDLED]
    for i in range(GENERATED):
        rows, cols = (int(v) for v in rng.integers(ROWS_COLS[0], ROWS_COLS[1] + 1, size=2))
        cell = round(float(rng.uniform(*CELL_M)), 2)
        wall = round(float(rng.uniform(*WALL_M)), 3)
        loops = int(rng.integers(LOOPS[0], LOOPS[1] + 1)) if i < WITH_LOOPS else 0
        seed = int(rng.integers(1_000_000))
        name = f"gen_{rows}x{cols}_c{cell:g}_w{wall:g}_l{loops}_s{seed}"
        specs.append(MazeSpec(name, rows, cols, cell, wall, loops, seed))
    return specs


# The replay columns of a row that was not replayed (no --replay, or the run did not exit).
NOT_REPLAYED: dict[str, Any] = {
    "replay_solved": None,
    "replay_distance_m": None,
    "replay_ratio": None,
    "replay_collisions": None,
    "replay_error": None,
}


def run_one(
    spec: MazeSpec,
    seed: int,
    max_time_s: float | None,
    sets: tuple[str, ...],
    replay: bool = False,
) -> dict:
    """One episode's row of the table; with ``replay``, an exited run also drives its solution."""
    overrides = [parse_override(s) for s in (*SENSORS_ON, *sets)]
    try:
        session = Session.build(spec.build(), seed=seed, overrides=overrides)
        ep = run_episode(session, max_time_s=max_time_s)
    except Exception as exc:  # one broken run must not lose the table (nor the worker pool)
        return failed_row(spec, seed, describe_error(exc))
    row = episode_row(spec, seed, ep, loops_closed(session))
    if replay and ep.solved:
        row.update(replay_columns(spec, seed, overrides, ep, max_time_s))
    return row


def replay_columns(
    spec: MazeSpec,
    seed: int,
    overrides: list[Override],
    explored: Episode,
    max_time_s: float | None,
) -> dict[str, Any]:
    """Drive the stored solution (an exploration's ``final_map``, its node poses and its mapped
    graph: the shortest way over it) on the same maze and seed, as ``pico-fsm run --replay
    summary.json`` does."""
    try:
        session = Session.build(
            spec.build(),
            seed=seed,
            overrides=overrides,
            replay=explored.final_map,
            replay_poses=explored.final_map_poses,
            replay_graph=explored.mapped_graph,
        )
        ep = run_episode(session, max_time_s=max_time_s)
    except Exception as exc:  # a broken replay must not lose its exploration's row
        return {**NOT_REPLAYED, "replay_solved": False, "replay_error": describe_error(exc)}
    return {
        "replay_solved": ep.solved,
        "replay_distance_m": round(ep.distance_m, 2),
        "replay_ratio": _round2(ep.exploration_ratio),  # the replay's distance / shortest path
        "replay_collisions": len(ep.collisions),
        "replay_error": ep.error,
    }


def describe_error(exc: Exception) -> str:
    return f"{type(exc).__name__}: {exc}"


def _round2(value: float | None) -> float | None:
    return None if value is None else round(value, 2)


def episode_row(spec: MazeSpec, seed: int, ep: Episode, loops: int) -> dict:
    """One run's row of the acceptance tables (this one and ``tools/sign_acceptance.py``'s,
    which adds its sign columns): ``loops`` is how many loops the Mapper closed."""
    return {
        "maze": spec.name,
        "seed": seed,
        "solved": ep.solved,
        "reason": ep.reason,
        "sim_time_s": round(ep.sim_time_s, 2),
        "wall_time_s": round(ep.wall_time_s, 2),
        "distance_m": round(ep.distance_m, 2),
        "shortest_path_m": _round2(ep.shortest_path_m),
        "exploration_ratio": _round2(ep.exploration_ratio),
        "geodesic_path_m": _round2(ep.geodesic_path_m),
        "collisions": len(ep.collisions),
        "crossings": len(ep.crossings),
        "loops_closed": loops,
        "error": ep.error,
        **NOT_REPLAYED,
    }


def failed_row(spec: MazeSpec, seed: int, error: str) -> dict:
    """The row of a run that raised (``error``: what), so the table keeps it."""
    return {
        "maze": spec.name,
        "seed": seed,
        "solved": False,
        "reason": "error",
        "sim_time_s": 0.0,
        "wall_time_s": 0.0,
        "distance_m": 0.0,
        "shortest_path_m": None,
        "exploration_ratio": None,
        "geodesic_path_m": None,
        "collisions": 0,
        "crossings": 0,
        "loops_closed": 0,
        "error": error,
        **NOT_REPLAYED,
    }


def loops_closed(session: Session) -> int:
    """How many loops the session's Mapper closed."""
    mapper = getattr(getattr(session.behaviour, "pico", None), "mapper", None)
    return len(getattr(mapper, "loops", []))


def _progress(row: dict) -> dict:
    # One line per finished run on stderr: a full acceptance takes minutes.
    print(
        f"  {row['maze']} seed {row['seed']}: {row['reason']} at {row['sim_time_s']} s,"
        f" {row['collisions']} collisions ({row['wall_time_s']} s wall){_replay_note(row)}",
        file=sys.stderr,
        flush=True,
    )
    return row


def _replay_note(row: dict) -> str:
    if row.get("replay_solved") is None:
        return ""
    if row.get("replay_error"):
        return f"; replay {row['replay_error']}"
    verdict = "exit" if row["replay_solved"] else "NOT out"
    return f"; replay {verdict}, ratio {row['replay_ratio']}, {row['replay_collisions']} collisions"


def was_replayed(row: dict) -> bool:
    return row.get("replay_solved") is not None


def totals(rows: list[dict]) -> dict[str, Any]:
    n = len(rows)
    solved = sum(r["solved"] for r in rows)
    ratios = [r["exploration_ratio"] for r in rows if r["solved"] and r["exploration_ratio"]]
    collisions = sum(r["collisions"] for r in rows)
    rate = solved / n if n else 0.0
    tot: dict[str, Any] = {
        "runs": n,
        "solved": solved,
        "exit_rate": round(rate, 4),
        "collisions": collisions,
        "runs_with_collisions": sum(1 for r in rows if r["collisions"]),
        "mean_exploration_ratio": _mean(ratios),
    }
    replayed = [r for r in rows if was_replayed(r)]
    if replayed:
        tot.update(replay_totals(replayed))
    tot["passed"] = rate >= TARGET_EXIT and collisions == 0 and not tot.get("replay_collisions")
    return tot


def replay_totals(replayed: list[dict]) -> dict[str, Any]:
    """The replay part of the totals, over the rows that were replayed."""
    ratios = [r["replay_ratio"] for r in replayed if r["replay_solved"] and r["replay_ratio"]]
    return {
        "replay_runs": len(replayed),
        "replay_solved": sum(1 for r in replayed if r["replay_solved"]),
        "mean_replay_ratio": _mean(ratios),
        "replay_collisions": sum(r["replay_collisions"] or 0 for r in replayed),
    }


def _mean(values: list[float]) -> float | None:
    return round(float(np.mean(values)), 3) if values else None


def parse_seeds(text: str) -> list[int]:
    """``0-2`` or ``0,3,5`` → a list of seeds."""
    seeds: list[int] = []
    for part in text.split(","):
        lo, _, hi = part.partition("-")
        seeds += list(range(int(lo), int(hi or lo) + 1))
    return seeds


REPLAY_HEAD = f" {'r_out':>5} {'r_dist':>7} {'r_ratio':>7} {'r_coll':>6}"


def print_table(rows: list[dict], tot: dict[str, Any], replay: bool = False) -> None:
    head = (
        f"{'maze':<34} {'seed':>4} {'solved':>6} {'reason':<9} {'sim_s':>7} {'dist_m':>7}"
        f" {'short_m':>7} {'ratio':>6} {'coll':>4}"
    ) + (REPLAY_HEAD if replay else "")
    print(head)
    print("-" * len(head))
    for r in rows:
        ratio = "-" if r["exploration_ratio"] is None else f"{r['exploration_ratio']:.2f}"
        short = "-" if r["shortest_path_m"] is None else f"{r['shortest_path_m']:.1f}"
        print(
            f"{r['maze']:<34} {r['seed']:>4} {('yes' if r['solved'] else 'NO'):>6}"
            f" {r['reason']:<9} {r['sim_time_s']:>7.1f} {r['distance_m']:>7.1f} {short:>7}"
            f" {ratio:>6} {r['collisions']:>4}" + (replay_cells(r) if replay else "")
        )
    print("-" * len(head))
    print(
        f"solved {tot['solved']}/{tot['runs']} ({100 * tot['exit_rate']:.1f}%, target"
        f" {100 * TARGET_EXIT:.0f}%), collisions {tot['collisions']} in"
        f" {tot['runs_with_collisions']} runs, mean exploration ratio"
        f" {tot['mean_exploration_ratio']}{_replay_summary(tot)}"
        f" — {'PASS' if tot['passed'] else 'FAIL'}"
    )
    for r in rows:  # a replay error does not fit in a column
        if r.get("replay_error"):
            print(f"replay of {r['maze']} seed {r['seed']}: {r['replay_error']}")


def replay_cells(row: dict) -> str:
    """The replay columns of one table row; dashes when the run was not replayed."""
    if not was_replayed(row):
        return f" {'-':>5} {'-':>7} {'-':>7} {'-':>6}"
    out = "yes" if row["replay_solved"] else "NO"
    dist = _cell(row["replay_distance_m"], "{:.1f}")
    ratio = _cell(row["replay_ratio"], "{:.2f}")
    coll = _cell(row["replay_collisions"], "{}")
    return f" {out:>5} {dist:>7} {ratio:>7} {coll:>6}"


def _cell(value: Any, fmt: str) -> str:
    return "-" if value is None else fmt.format(value)


def _replay_summary(tot: dict[str, Any]) -> str:
    if "replay_runs" not in tot:
        return ""
    return (
        f"; replays out {tot['replay_solved']}/{tot['replay_runs']}, mean replay ratio"
        f" {tot['mean_replay_ratio']}, replay collisions {tot['replay_collisions']}"
    )


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--jobs", type=int, default=1, help="parallel runs")
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    ap.add_argument("--seeds", default="0-2", help="e.g. 0-2 or 0,3")
    ap.add_argument("--max-time", type=float, default=None, help="simulated s per run")
    ap.add_argument("--pick-seed", type=int, default=0, help="which 20 generated mazes")
    ap.add_argument(
        "--kind", choices=("grid", "emc"), default="grid", help="uniform grids or EMC-like mazes"
    )
    ap.add_argument("--only", nargs="*", default=None, help="maze names (or prefixes) to run")
    ap.add_argument("--set", dest="sets", action="append", default=[], metavar="KEY=VALUE")
    ap.add_argument(
        "--replay", action="store_true", help="also drive each exited run's solution again"
    )
    args = ap.parse_args(argv)
    specs = pick_mazes(args.pick_seed, args.kind)
    if args.only:
        specs = [s for s in specs if any(s.name.startswith(o) for o in args.only)]
    jobs = [(s, seed) for s in specs for seed in parse_seeds(args.seeds)]
    call = (args.max_time, tuple(args.sets), args.replay)
    if args.jobs > 1:
        with ProcessPoolExecutor(args.jobs) as pool:
            futures = [pool.submit(run_one, s, seed, *call) for s, seed in jobs]
            rows = [_progress(f.result()) for f in futures]
    else:
        rows = [_progress(run_one(s, seed, *call)) for s, seed in jobs]
    tot = totals(rows)
    if args.json:
        print(json.dumps({"runs": rows, "totals": tot}, indent=1))
    else:
        print_table(rows, tot, replay=args.replay)
    return 0 if tot["passed"] else 1


if __name__ == "__main__":
    raise SystemExit(main())
