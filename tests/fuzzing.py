"""The fuzz campaign's parts (issue 14): mutations of the bundled files and the oracle.

An input is one bundled machine, maze or scenario file, mutated. The oracle (:func:`judge`)
asks of it what the README promises: ``pico-fsm check`` either rejects it — exit 2, every line
``file:line:col: message`` — or accepts it, and then a 5-s run (and, for machine files, a 5-s
scenario case) ends without an exception, within a time limit, in bounded memory.

Not a test module itself: ``tests/test_fuzz_inputs.py`` drives it with hypothesis, and
``tests/test_fuzz_regressions.py`` replays the inputs it found.
"""

from __future__ import annotations

import contextlib
import io
import json
import re
import resource
import shutil
import signal
import tempfile
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from pico_fsm.paths import MACHINES_DIR, MAZES_DIR, SCENARIOS_DIR

# A rejection line: "file:line:col: message" (check prints it bare, other commands after
# "pico-fsm: "); line and column are 1-based.
LOCATED = re.compile(r"^(?:pico-fsm: )?.+?:([1-9]\d*):([1-9]\d*): \S.*$")
CHECK_SUMMARY = re.compile(r"^\d+ error\(s\) in \d+ file\(s\)$")

MACHINE_FILES = ["decision_making.yaml", "drive_safe.yaml", "crossings.yaml", "robot.yaml"]
MACHINE_FILES += ["perception.yaml", "run.yaml"]
MAZE_FILES = ["corridor_left.yaml", "grid_t.yaml"]  # a map_server maze and a text grid
SCENARIO_FILES = ["t_crossing_left.yaml", "room_with_pillar.yaml", "corridor_offset_start.yaml"]
SCENARIO_FILES += ["t_crossing_mixed_widths.yaml", "fault_all_t_left.yaml"]

# A text-grid maze file (the bundled mazes are map_server files): the T of t_crossing_left.
GRID_T = """\
name: grid_t
cell_size_m: 1.0
wall_thickness_m: 0.1
grid: |
  o---o---o---o---o---o
    .
  o---o---o   o---o---o
          |   |
          o   o
          |   |
          o   o
          | ^ |
          o---o
"""

# Values a careless or hostile user writes where a value is expected.
HOSTILE = [
    ".nan",
    ".inf",
    "-.inf",
    "1e308",
    "1e999",
    "-1",
    "0",
    "-0.0",
    "1e9",
    "1e-12",
    "3",
    "99999999999999999999999",
    "!!int abc",
    "!!bool maybe",
    "!!timestamp nottime",
    "!!binary '%%%'",
    "!foo 1",
    "*nope",
    "[]",
    "{}",
    "[1, 2]",
    "[.nan, 0, 0]",
    "[0, .inf, 0]",
    "[1e9, 1e9, 0]",
    "~",
    "null",
    "yes",
    "''",
    '"a\\0b"',
    "x" * 300,
    "[[[[[[[[1]]]]]]]]",
    "2001-12-14",
    "<<",
    "=",
    "true",
    "-5",
    "0.001",
    "1000",
    "[0, 0, 0]",
    "[-1e6, 1e6, 1]",
    "{a: 1}",
    "&r [*r]",
    "&s {k: *s}",
    "!!float x",
    '"\\x07"',
    "0x1F",
    "1_000",
    "0o17",
    "[1, [2, [3]]]",
    "[-135, 0.25]",
    "left",
    "right",
    "median",
    "nope_name",
    "'on'",
]
# Whole lines inserted somewhere: YAML features and blow-ups.
HOSTILE_LINES = [
    "x: &a [1, 2, 3]",
    "y: *a",
    "<<: {zz: 1}",
    "<<: *undefined",
    "bomb0: &b0 [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]\nbomb1: &b1 [*b0, *b0, *b0, *b0, *b0, *b0, *b0,"
    " *b0, *b0, *b0]\nbomb2: &b2 [*b1, *b1, *b1, *b1, *b1, *b1, *b1, *b1, *b1, *b1]\nbomb3: "
    "&b3 [*b2, *b2, *b2, *b2, *b2, *b2, *b2, *b2, *b2, *b2]\nbomb4: [*b3, *b3, *b3, *b3, *b3, "
    "*b3, *b3, *b3, *b3, *b3]",
    "deep: " + "[" * 200 + "]" * 200,
    "rec: &r {a: *r}",
    "%YAML 1.1",
    "--- !!map",
    "\t- tab",
    "key: 'unterminated",
    "\x00",
    "\x07bell: 1",
    "? [complex, key]\n: 1",
    "!!python/object:os.system {}",
    "include: ../machines/robot.yaml",
    'include: "a\\0b.yaml"',
    "include: drive_safe.yaml",
    "library: [no_such_module]",
    "image: /dev/zero",
    "image: .",
    "resolution: 10",
    "exit: [1e6, 1e6, 1]",
    "spawn: [.nan, 0, 0]",
    "origin: [-1e8, -1e8, 0]",
    "set: ['robot.noise.range_sigma_m=.inf']",
    "set: ['expect.time_limit_s=.inf']",
    "set: ['run.episode.max_time_s=-1']",
    "set: ['nofile.x=1']",
    "widths_m: [.nan]",
    "spawn: {heading_deg: .inf}",
    "spawn: {lateral_m: 100}",
    "spawn: {wall_distance_m: -3}",
    "wall_thickness_m: 1e9",
    "cell_size_m: 1e-9",
]


@dataclass
class Workspace:
    """Scratch copies of the bundled files that mutations are written into."""

    root: Path
    machines: Path = field(init=False)
    mazes: Path = field(init=False)
    scenarios: Path = field(init=False)

    def __post_init__(self) -> None:
        self.machines = self.root / "machines"
        self.mazes = self.root / "mazes"
        self.scenarios = self.root / "scenarios"
        shutil.copytree(MACHINES_DIR, self.machines, dirs_exist_ok=True)
        self.mazes.mkdir(exist_ok=True)
        self.scenarios.mkdir(exist_ok=True)
        for name in ("corridor_left.yaml", "corridor_left.pgm"):
            shutil.copy(MAZES_DIR / name, self.mazes / name)
        (self.mazes / "grid_t.yaml").write_text(GRID_T, encoding="utf-8")
        for name in SCENARIO_FILES:
            shutil.copy(SCENARIOS_DIR / name, self.scenarios / name)
        self.originals = {p: p.read_bytes() for p in self.files()}

    def files(self) -> list[Path]:
        return [
            *(self.machines / n for n in MACHINE_FILES),
            *(self.mazes / n for n in (*MAZE_FILES, "corridor_left.pgm")),
            *(self.scenarios / n for n in SCENARIO_FILES),
        ]

    def restore(self) -> None:
        for p, data in self.originals.items():
            p.write_bytes(data)


@contextlib.contextmanager
def workspace() -> Iterator[Workspace]:
    root = Path(tempfile.mkdtemp(prefix="pico-fuzz-"))
    try:
        yield Workspace(root)
    finally:
        shutil.rmtree(root, ignore_errors=True)


# -- mutations ---------------------------------------------------------------------------------

_VALUE_LINE = re.compile(r"^(\s*(?:- )?[A-Za-z_][\w]*:\s)(\S.*?)(\s+#.*)?$")


def mutate_text(text: str, draw: Callable[[Any], Any], st: Any) -> str:
    """One to three random edits of a YAML text (hypothesis draws them)."""
    lines = text.split("\n")
    for _ in range(draw(st.integers(1, 2))):
        op = draw(
            st.sampled_from(
                [
                    "value",
                    "value",
                    "value",
                    "line",
                    "delete",
                    "dup",
                    "swap",
                    "indent",
                    "truncate",
                    "chars",
                    "structure",
                ]
            )
        )
        n = len(lines)
        i = draw(st.integers(0, max(n - 1, 0)))
        if op == "value":
            candidates = [k for k, line in enumerate(lines) if _VALUE_LINE.match(line)]
            if candidates:
                k = candidates[draw(st.integers(0, len(candidates) - 1))]
                m = _VALUE_LINE.match(lines[k])
                assert m is not None
                lines[k] = m.group(1) + draw(st.sampled_from(HOSTILE))
        elif op == "line":
            indent = re.match(r"\s*", lines[i]).group(0) if lines else ""  # type: ignore[union-attr]
            extra = draw(st.sampled_from(HOSTILE_LINES))
            lines.insert(i, "\n".join(indent + e for e in extra.split("\n")))
        elif op == "delete" and n > 1:
            del lines[i]
        elif op == "dup" and n:
            lines.insert(i, lines[i])
        elif op == "swap" and n > 1:
            j = draw(st.integers(0, n - 1))
            lines[i], lines[j] = lines[j], lines[i]
        elif op == "indent" and n:
            lines[i] = draw(st.sampled_from(["", " ", "  ", "\t", "    "])) + lines[i].lstrip()
        elif op == "truncate":
            joined = "\n".join(lines)
            lines = joined[: draw(st.integers(0, len(joined)))].split("\n")
        elif op == "chars" and n:
            s = lines[i]
            k = draw(st.integers(0, len(s)))
            lines[i] = s[:k] + draw(st.text(min_size=1, max_size=4)) + s[k:]
        elif op == "structure":
            lines = mutate_structure("\n".join(lines), draw, st).split("\n")
    return "\n".join(lines)


_PY_HOSTILE: list[Any] = [
    float("nan"),
    float("inf"),
    -float("inf"),
    1e308,
    -1,
    0,
    1e9,
    1e-12,
    10**30,
    "",
    "x",
    None,
    True,
    [],
    {},
    [1, 2],
    {"a": 1},
    [[[]]],
    "a" * 500,
    -1e9,
    0.5,
    2,
    [0.0, 0.0, 0.0],
]


def mutate_structure(text: str, draw: Callable[[Any], Any], st: Any) -> str:
    """Replace, delete or add one value somewhere in the parsed document (comments are lost)."""
    try:
        data = yaml.safe_load(text)
    except Exception:
        return text
    if not isinstance(data, dict | list):
        return text
    node: Any = data
    for _ in range(draw(st.integers(0, 6))):
        children = list(node.items()) if isinstance(node, dict) else list(enumerate(node))
        nested = [(k, v) for k, v in children if isinstance(v, dict | list) and v]
        if not nested or draw(st.booleans()):
            break
        node = nested[draw(st.integers(0, len(nested) - 1))][1]
    keys = list(node.keys()) if isinstance(node, dict) else list(range(len(node)))
    op = draw(st.sampled_from(["replace", "replace", "delete", "add"]))
    if op == "add" or not keys:
        if isinstance(node, dict):
            node[draw(st.sampled_from(["zzz", "name", "params", "include", "x", "set"]))] = draw(
                st.sampled_from(_PY_HOSTILE)
            )
        else:
            node.append(draw(st.sampled_from(_PY_HOSTILE)))
    else:
        key = keys[draw(st.integers(0, len(keys) - 1))]
        if op == "delete":
            del node[key]
        else:
            node[key] = draw(st.sampled_from(_PY_HOSTILE))
    try:
        return yaml.safe_dump(data, sort_keys=False, allow_unicode=True)
    except Exception:
        return text


def mutate_pgm(data: bytes, draw: Callable[[Any], Any], st: Any) -> bytes:
    """A PGM with a lying header, truncated data or flipped bytes."""
    op = draw(st.sampled_from(["header", "truncate", "flip", "empty"]))
    if op == "header":
        w, h = draw(st.sampled_from([(65535, 65535), (0, 0), (1, 1), (100000, 2), (3, 2)]))
        maxval = draw(st.sampled_from([255, 65535, 0, 1]))
        parts = data.split(b"\n", 3)
        body = parts[3] if len(parts) == 4 else b""
        return b"P5\n%d %d\n%d\n" % (w, h, maxval) + body
    if op == "truncate":
        return data[: draw(st.integers(0, len(data)))]
    if op == "flip":
        b = bytearray(data)
        for _ in range(draw(st.integers(1, 20))):
            k = draw(st.integers(0, len(b) - 1))
            b[k] = draw(st.integers(0, 255))
        return bytes(b)
    return b""


# -- the oracle --------------------------------------------------------------------------------


class Hang(BaseException):
    """The input took longer than its time limit."""


WALL_BACKSTOP = 10.0  # × the CPU budget: a wait that burns no CPU is a hang too


@contextlib.contextmanager
def time_limit(seconds: float, wall_factor: float = WALL_BACKSTOP) -> Iterator[None]:
    """A hang is more than ``seconds`` of this process's CPU time (ITIMER_PROF: the same verdict
    on an idle machine and on one loaded by other work), or ``wall_factor`` × that of wall
    time."""

    def on_limit(signum: int, frame: Any) -> None:
        what = "CPU" if signum == signal.SIGPROF else "wall-clock"
        raise Hang(f"more than {seconds:g} s of {what} time")

    old_prof = signal.signal(signal.SIGPROF, on_limit)
    old_alarm = signal.signal(signal.SIGALRM, on_limit)
    signal.setitimer(signal.ITIMER_PROF, seconds)
    signal.setitimer(signal.ITIMER_REAL, wall_factor * seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_PROF, 0)
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGPROF, old_prof)
        signal.signal(signal.SIGALRM, old_alarm)


@contextlib.contextmanager
def memory_limit(max_bytes: int) -> Iterator[None]:
    """Address-space limit: a blow-up is a MemoryError (a finding), not a swapping machine."""
    soft, hard = resource.getrlimit(resource.RLIMIT_AS)
    limit = max_bytes if hard == resource.RLIM_INFINITY else min(max_bytes, hard)
    resource.setrlimit(resource.RLIMIT_AS, (limit, hard))
    try:
        yield
    finally:
        resource.setrlimit(resource.RLIMIT_AS, (soft, hard))


@dataclass
class Verdict:
    ok: bool
    outcome: str  # "rejected", "accepted", or what broke: traceback, hang, unlocated, crash…
    detail: str = ""
    seconds: float = 0.0


def _cli(argv: list[str]) -> tuple[int, str]:
    from pico_fsm.cli import main

    err, out = io.StringIO(), io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(out):
        code = main(argv)
    return code, err.getvalue()


def _located(stderr: str) -> str | None:
    """None when every line is located (and there is one); else the first bad line."""
    lines = [ln for ln in stderr.splitlines() if ln.strip()]
    errors = [ln for ln in lines if not CHECK_SUMMARY.match(ln)]
    if not errors:
        return "(no error line)"
    for ln in errors:
        if not LOCATED.match(ln):
            return ln
    return None


def check_paths(ws: Workspace, mutated: Path) -> list[Path]:
    """What ``check`` is asked about for a mutation of ``mutated``: the file, and the root
    machine when an included or companion machine file changed."""
    paths = [mutated.with_suffix(".yaml") if mutated.suffix == ".pgm" else mutated]
    if mutated.parent == ws.machines and mutated.name == "drive_safe.yaml":
        paths.append(ws.machines / "decision_making.yaml")  # it is included there
    return paths


def accepted_run(ws: Workspace, mutated: Path, run_s: float = 5.0) -> str | None:
    """A 5-s run (and for machine files a 5-s scenario case) of an accepted input; None when it
    went well, else what went wrong."""
    from dataclasses import replace

    from pico_fsm.errors import InputError, InputErrors
    from pico_fsm.run import Session, run_episode
    from pico_fsm.scenarios import (
        STRATEGY_KEY,
        cases,
        load_scenario,
        maze_for,
        overrides_for,
        spawn_pose,
        start_width,
    )
    from pico_fsm.sim.maze import load_maze

    runs: list[tuple[Any, list, Path]] = []
    try:
        if mutated.parent == ws.scenarios:
            scenario_file = mutated
        else:
            scenario_file = SCENARIOS_DIR / "t_crossing_left.yaml"
        if mutated.parent == ws.mazes:  # the maze itself; a scenario would not read it
            runs.append((load_maze(mutated.with_suffix(".yaml")), [], MACHINES_DIR))
        else:
            if mutated.parent == ws.machines:
                runs.append((load_maze(ws.mazes / "grid_t.yaml"), [], ws.machines))
            sc = load_scenario(scenario_file)
            case = next(iter(cases([sc])), None)
            if case is None:
                return "accepted by check, but it has no case to run"
            maze = maze_for(sc, case.width_m)
            width = start_width(sc, case.width_m, maze.spawn)
            started = replace(maze, spawn=spawn_pose(maze, sc.spawn, width))
            overrides = overrides_for(case)
            machines = MACHINES_DIR
            if mutated.parent == ws.machines:
                machines = ws.machines
                # A scenario's ``choice`` sets the strategy of the bundled AtCrossing's
                # choose_direction (STRATEGY_KEY): a valid machine may do without it, and then the
                # bundled scenario does not apply to it (that error is located, one line). The
                # machine is judged by its own runs.
                overrides = [o for o in overrides if not o.text.startswith(STRATEGY_KEY + "=")]
            runs.append((started, overrides, machines))
        for maze, overrides, machines_dir in runs:
            session = Session.build(maze, overrides=overrides, machines_dir=machines_dir)
            episode = run_episode(session, max_time_s=run_s)
            if episode.error:
                return f"crash in the run: {episode.error}"
            json.dumps(episode.summary())  # the summary must be writable
    except (InputError, InputErrors) as exc:
        return f"accepted by check, rejected by run: {str(exc).splitlines()[0]}"
    return None


def judge(
    ws: Workspace,
    mutated: Path,
    check_s: float = 30.0,
    run_s: float = 5.0,
    memory_bytes: int = 6 << 30,
) -> Verdict:
    """The oracle for one mutated file (already written into the workspace)."""
    start = time.perf_counter()
    paths = [str(p) for p in check_paths(ws, mutated)]
    try:
        with memory_limit(memory_bytes):
            with time_limit(check_s):
                code, stderr = _cli(["check", *paths])
            if code == 2:
                bad = _located(stderr)
                if bad is not None:
                    return Verdict(False, "unlocated", bad[:300], time.perf_counter() - start)
                return Verdict(
                    True, "rejected", stderr.splitlines()[0][:300], time.perf_counter() - start
                )
            if code != 0:
                return Verdict(
                    False, "exit", f"check exit {code}: {stderr[:300]}", time.perf_counter() - start
                )
            with time_limit(check_s + 10 * run_s):
                problem = accepted_run(ws, mutated, run_s)
    except Hang as exc:
        return Verdict(False, "hang", str(exc), time.perf_counter() - start)
    except MemoryError:
        return Verdict(False, "memory", "MemoryError", time.perf_counter() - start)
    except Exception as exc:  # noqa: BLE001 - a traceback is the finding
        return Verdict(
            False,
            "traceback",
            f"{type(exc).__name__}: {str(exc)[:300]}",
            time.perf_counter() - start,
        )
    if problem is not None:
        return Verdict(False, "crash", problem[:300], time.perf_counter() - start)
    return Verdict(True, "accepted", "", time.perf_counter() - start)
