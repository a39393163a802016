"""Scenario files: one crossing type and one option, checked in closed loop.

A scenario (``mazes/scenarios/*.yaml``) is a small text-grid maze, a spawn, the choice to take at
the crossing, sensor settings and expectations. It is run once per corridor width and seed; the
grid's cell is ``width + wall_thickness``, so the same drawing serves 0.8, 1.0 and 1.2 m.
``maze.column_scale`` / ``maze.row_scale`` (one multiple of the width per column / row, top row
first) give corridors of different widths in one maze: each column is then
``width × scale + wall_thickness`` wide, e.g. ``column_scale: [0.5, 1, 0.5]`` at 1.4 m makes
0.7 m side branches off a 1.4 m stem.

    name: t_crossing_left
    maze: {grid: "...", wall_thickness_m: 0.1}
    widths_m: [0.8, 1.0, 1.2]
    choice: left                  # the direction to take at the crossing (sets the strategy)
    expect:
      crossing: t_crossing        # the type detected at the (first) crossing
      states: [DriveSafe_Normal, DriveSafe_EnterCrossing, Turn, DriveSafe_ExitCrossing]
      exit_cell: [0, 0]           # (row, col) of the drawing whose outer gap PICO leaves by
      no_contact: true
      time_limit_s: 40
"""

from __future__ import annotations

import functools
import math
from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Literal

from pico_fsm.config import Doc, Override, build, load_yaml, parse_override
from pico_fsm.errors import InputError, Location
from pico_fsm.messages import Pose
from pico_fsm.paths import MACHINES_DIR, SCENARIOS_DIR
from pico_fsm.sim.maze import Maze
from pico_fsm.sim.textgrid import CellGeometry, grid_location, maze_from_grid, parse_grid

Choice = Literal["left", "right", "ahead", "back"]

# The choice at the crossing is made by the Decision Making strategy that prefers it.
STRATEGY_FOR_CHOICE = {
    "left": "left_first",
    "right": "right_first",
    "ahead": "straight_first",
    "back": "right_first",
}


# Where decision_making.yaml names the strategy (a --set key).
STRATEGY_KEY = "decision_making.states.AtCrossing.on_enter.choose_direction.params.strategy"


@dataclass(frozen=True)
class ScenarioMaze:
    """The drawing; every column (row) is ``width × scale + wall_thickness_m`` grid line to grid
    line for the case's corridor width, scale 1 where no list is given."""

    grid: str
    wall_thickness_m: float = field(default=0.1, metadata={"min": 0.01, "max": 1.0})
    column_scale: tuple[float, ...] | None = None  # multiples of the width, left column first
    row_scale: tuple[float, ...] | None = None  # multiples of the width, top row first
    # Arrow signs on the drawing's walls: [{cell: [row, col], wall, points, size_m}]
    # (pico_fsm.sim.signs); they need the camera: set: [robot.camera.enabled=true].
    signs: Any = None


@dataclass(frozen=True)
class SpawnOffset:
    """Where PICO starts relative to the start marker's cell centre and heading."""

    lateral_m: float = 0.0  # + = to the left of the heading
    forward_m: float = 0.0
    heading_deg: float = field(default=0.0, metadata={"min": -180.0, "max": 180.0})  # + = left
    # instead of lateral_m: this far from the right wall
    wall_distance_m: float | None = field(default=None, metadata={"min": 0.0})


@dataclass(frozen=True)
class Centring:
    """Expectations on the lateral offset from the start corridor's centre line."""

    settle_s: float = 6.0  # after this much simulated time...
    tolerance_m: float = 0.03  # ...|offset| stays within this
    max_overshoot_m: float = 0.01  # crossing the centre line by more than this is overshoot
    until_s: float | None = None  # only judge up to this time (before the crossing)


@dataclass(frozen=True)
class Sensors:
    noise: bool = True
    dust: bool = True


@dataclass(frozen=True)
class ReplayExpect:
    """A second run on the same maze and seed that drives the shortest way over the first
    run's mapped graph, no exploration (``pico-fsm run --replay``): it must get out by the same
    exit, without contact as the first run must, through ``states`` in order, driving at most
    ``max_ratio`` × the maze's shortest path."""

    states: tuple[str, ...] = ()
    max_ratio: float | None = field(default=None, metadata={"min": 1.0})
    # The maze changed since exploring (a way walled off, a pillar put up): the replay runs in
    # this drawing instead, of the same rows, columns and start as ``maze.grid`` (its widths,
    # scales, wall thickness and signs too). The plan no longer fits everywhere: the replay
    # must find that out and get out all the same (decision_making.yaml's Lost* transitions).
    grid: str | None = None
    exit_cell: tuple[int, int] | None = None  # the replay's exit when it differs from exploring's


@dataclass(frozen=True)
class Expect:
    crossing: str | None = None
    states: tuple[str, ...] = ()  # a subsequence of the states visited, in order
    exit_cell: tuple[int, int] | None = None  # (row, col) whose outer gap PICO leaves through
    no_contact: bool = True
    time_limit_s: float = field(default=60.0, metadata={"min": 0.1, "max": 3600.0})
    centring: Centring | None = None
    replay: ReplayExpect | None = None  # also replay the way found (the case runs twice)


@dataclass(frozen=True)
class Scenario:
    name: str
    maze: ScenarioMaze
    expect: Expect
    description: str = ""
    widths_m: tuple[float, ...] = (1.0,)
    choice: Choice | None = None
    seeds: tuple[int, ...] = (0,)
    sensors: Sensors = Sensors()
    spawn: SpawnOffset = SpawnOffset()
    set: tuple[str, ...] = ()
    # The root machine to run, relative to the scenario file (default: PICO's behaviour) and
    # libraries besides those it names.
    machine: str | None = None
    library: tuple[str, ...] = ()
    file: str = field(default="", metadata={"internal": True})
    grid_at: tuple[int, int] = field(default=(1, 1), metadata={"internal": True})
    replay_grid_at: tuple[int, int] = field(default=(1, 1), metadata={"internal": True})
    # Where the overrides the scenario makes are written: its choice, then each set: entry.
    choice_at: tuple[int, int] = field(default=(0, 0), metadata={"internal": True})
    set_at: tuple[tuple[int, int], ...] = field(default=(), metadata={"internal": True})


@dataclass(frozen=True)
class Case:
    """One run of a scenario: a width and a seed."""

    scenario: Scenario
    width_m: float
    seed: int

    @property
    def name(self) -> str:
        return f"{self.scenario.name}@{self.width_m:g}m"


@dataclass
class CaseResult:
    case: Case
    passed: bool
    failures: list[str]
    detected: str | None
    states: list[str]
    sim_time_s: float
    collisions: int
    min_clearance_m: float | None
    transitions_fired: dict[str, int]  # both runs' counts with a replay
    replay_states: list[str] | None = None

    def row(self) -> dict[str, Any]:
        return {
            "name": self.case.name,
            "scenario": self.case.scenario.name,
            "width_m": self.case.width_m,
            "seed": self.case.seed,
            "passed": self.passed,
            "detected": self.detected,
            "collisions": self.collisions,
            "sim_time_s": round(self.sim_time_s, 3),
            "min_clearance_m": self.min_clearance_m,
            "states": self.states,
            "failures": self.failures,
            **({} if self.replay_states is None else {"replay_states": self.replay_states}),
        }


# -- loading ---------------------------------------------------------------------------------


def load_scenario(path: str | Path) -> Scenario:
    doc = load_yaml(path)
    if not isinstance(doc.data, dict):
        raise doc.error((), "a scenario is a mapping with name, maze and expect")
    scenario = build(Scenario, doc)
    scenario = replace(
        scenario,
        file=str(path),
        grid_at=grid_location(doc, ("maze", "grid")),
        replay_grid_at=grid_location(doc, ("expect", "replay", "grid"))
        if scenario.expect.replay is not None and scenario.expect.replay.grid is not None
        else (1, 1),
        choice_at=doc.where(("choice",)).line_col,
        set_at=tuple(doc.where(("set", i)).line_col for i in range(len(scenario.set))),
    )
    from pico_fsm.fsm.libraries import LibraryError, load_library

    for i, ref in enumerate(scenario.library):  # blamed here, not on --library at run time
        try:
            load_library(ref, Path(path).parent)
        except LibraryError as exc:
            raise doc.error(("library", i), str(exc)) from None
    for i, text in enumerate(scenario.set):
        try:
            parse_override(text)
        except InputError as exc:
            raise doc.error(("set", i), exc.message) from None
        problem = _set_problem(text)
        if problem is not None:  # blamed here, not on the machine file it retunes
            raise doc.error(("set", i), f"'{text}': {problem}")
    for key in ("widths_m", "seeds"):
        if not getattr(scenario, key):
            raise doc.error((key,), f"{key} is empty: the scenario would run no case")
    for i, width in enumerate(scenario.widths_m):
        if width <= 2 * PICO_RADIUS_M:
            raise doc.error(("widths_m", i), f"corridor width {width} m is too narrow for PICO")
        if width > MAX_WIDTH_M:
            raise doc.error(("widths_m", i), f"corridor width {width} m is over {MAX_WIDTH_M} m")
    _check_scales(doc, scenario)
    for width in scenario.widths_m:
        maze = maze_for(scenario, width, doc.sub(("maze",)))  # grid and sign errors point here
        _check_spawn(doc, scenario, maze, width)
    _check_replay_grid(doc, scenario)
    _check_states(doc, scenario)
    return scenario


PICO_RADIUS_M = 0.2  # PICO's footprint, for the checks of widths and spawns
MAX_WIDTH_M = 10.0


@functools.lru_cache(maxsize=256)
def _set_problem(text: str) -> str | None:
    """What is wrong with the ``--set`` entry ``text`` applied to the bundled machine files."""
    from pico_fsm.commands.check import check_file

    ov = parse_override(text)
    target = MACHINES_DIR / f"{ov.file}.yaml"
    if not target.is_file():
        from pico_fsm.config import did_you_mean

        names = sorted(p.stem for p in MACHINES_DIR.glob("*.yaml"))
        return f"no machine file '{ov.file}'{did_you_mean(ov.file, names)}"
    errors = check_file(target, [ov])
    return errors[0].message if errors else None


def _check_spawn(doc: Doc, scenario: Scenario, maze: Maze, width_m: float) -> None:
    """The spawn offsets leave PICO inside the maze and clear of its walls."""
    pose = spawn_pose(maze, scenario.spawn, start_width(scenario, width_m, maze.spawn))
    key = ("spawn",) if "spawn" in (doc.data or {}) else ("maze", "grid")
    xmin, ymin, xmax, ymax = maze.bounds
    inside = xmin < pose.x < xmax and ymin < pose.y < ymax
    if not inside or maze.in_wall(pose.x, pose.y, PICO_RADIUS_M) or maze.is_out(pose.x, pose.y):
        raise doc.error(
            key,
            f"at {width_m:g} m PICO would start at ({pose.x:.2f}, {pose.y:.2f}): "
            "in or against a wall, or outside the maze",
        )


def _check_replay_grid(doc: Doc, scenario: Scenario) -> None:
    """``expect.replay.grid`` is the scenario's maze changed: the same rows, columns and start."""
    changed = replay_scenario(scenario)
    if changed is scenario:
        return
    key = ("expect", "replay", "grid")
    source = scenario.file or scenario.name
    first = parse_grid(scenario.maze.grid, source, *scenario.grid_at)
    second = parse_grid(changed.maze.grid, source, *changed.grid_at)
    if (second.rows, second.cols) != (first.rows, first.cols):
        raise doc.error(
            key,
            f"the replay's grid is {second.rows} × {second.cols} cells, the maze's "
            f"{first.rows} × {first.cols}: draw the same maze with the change",
        )
    if second.start != first.start:
        raise doc.error(key, "the replay's grid must have the maze's start marker, in its cell")
    for width in scenario.widths_m:
        maze = maze_for(changed, width, doc.sub(("maze",)))
        _check_spawn(doc, changed, maze, width)


def replay_scenario(scenario: Scenario) -> Scenario:
    """The scenario as its replay sees it: in ``expect.replay.grid``'s maze when it has one."""
    replay = scenario.expect.replay
    if replay is None or replay.grid is None:
        return scenario
    return replace(
        scenario,
        maze=replace(scenario.maze, grid=replay.grid),
        grid_at=scenario.replay_grid_at,
        expect=replace(scenario.expect, exit_cell=replay.exit_cell or scenario.expect.exit_cell),
    )


def _check_scales(doc: Doc, scenario: Scenario) -> None:
    """column_scale / row_scale: one value per column / row, no corridor narrower than PICO."""
    m = scenario.maze
    if m.column_scale is None and m.row_scale is None:
        return
    grid = parse_grid(m.grid, scenario.file or scenario.name, *scenario.grid_at)
    for key, scales, count, what in (
        ("column_scale", m.column_scale, grid.cols, "columns"),
        ("row_scale", m.row_scale, grid.rows, "rows"),
    ):
        if scales is None:
            continue
        if len(scales) != count:
            raise doc.error(
                ("maze", key), f"{key} has {len(scales)} values but the grid has {count} {what}"
            )
        for i, scale in enumerate(scales):
            for width in scenario.widths_m:
                if not width * scale > 2 * 0.2:
                    raise doc.error(
                        ("maze", key, i),
                        f"{key}[{i}] = {scale}: the {width:g} m corridor becomes "
                        f"{width * scale:g} m, too narrow for PICO",
                    )


def _check_states(doc: Doc, scenario: Scenario) -> None:
    """Expected states (of the run and of its replay) must exist in the machine run
    (did-you-mean on a typo)."""
    replay = scenario.expect.replay
    lists: dict[tuple[str, ...], tuple[str, ...]] = {("expect", "states"): scenario.expect.states}
    if replay is not None:
        lists[("expect", "replay", "states")] = replay.states
    if not any(lists.values()):
        return
    from pico_fsm.config import did_you_mean
    from pico_fsm.fsm.loader import load_machine

    root = machine_of(scenario) or MACHINES_DIR / "decision_making.yaml"
    spec = load_machine(root, (), libraries_of(scenario))
    names = [s.full_name for s in spec.iter_states()]
    for key, states in lists.items():
        for i, state in enumerate(states):
            if state not in names:
                raise doc.error((*key, i), f"unknown state '{state}'{did_you_mean(state, names)}")


def machine_of(scenario: Scenario) -> Path | None:
    """The scenario's root machine file (``machine:``, relative to the scenario file)."""
    if scenario.machine is None:
        return None
    return Path(scenario.file).parent / scenario.machine


def libraries_of(scenario: Scenario) -> list[str]:
    """``library:`` entries that are files, made relative to the scenario file."""
    base = Path(scenario.file).parent
    return [str(base / r) if r.endswith(".py") else r for r in scenario.library]


def scenario_files(paths: Iterable[str | Path]) -> list[Path]:
    files: list[Path] = []
    for p in map(Path, paths):
        if p.is_dir():
            files.extend(sorted(p.glob("*.yaml")))
        else:
            files.append(p)
    return files


def load_scenarios(paths: Iterable[str | Path] = (SCENARIOS_DIR,)) -> list[Scenario]:
    return [load_scenario(p) for p in scenario_files(paths)]


def cases(scenarios: Iterable[Scenario], seeds: Iterable[int] | None = None) -> Iterator[Case]:
    for sc in scenarios:
        for width in sc.widths_m:
            for seed in seeds if seeds is not None else sc.seeds:
                yield Case(sc, width, seed)


# -- running ---------------------------------------------------------------------------------


def _sizes(scales: tuple[float, ...] | None, width_m: float, wall_m: float) -> list[float] | None:
    return None if scales is None else [width_m * s + wall_m for s in scales]


def maze_for(scenario: Scenario, width_m: float, doc: Doc | None = None) -> Maze:
    """The scenario's maze at corridor width ``width_m``, its signs placed on the drawing
    (``doc``: the ``maze:`` section, for errors at the sign's line)."""
    m = scenario.maze
    wall = m.wall_thickness_m
    line, col = scenario.grid_at
    maze = _grid_maze(scenario, width_m)
    if not m.signs:
        return maze
    from pico_fsm.sim.signs import grid_face_locator, parse_signs, with_signs

    doc = doc or Doc(scenario.file or scenario.name, {"signs": m.signs}, {})
    grid = parse_grid(m.grid, scenario.file or scenario.name, line, col)
    face = grid_face_locator(grid, geometry_for(scenario, width_m), wall)
    return with_signs(maze, parse_signs(doc, maze, face))


def _grid_maze(scenario: Scenario, width_m: float) -> Maze:
    m = scenario.maze
    wall = m.wall_thickness_m
    line, col = scenario.grid_at
    return maze_from_grid(
        m.grid,
        width_m + wall,
        wall,
        name=scenario.name,
        source=scenario.file or scenario.name,
        first_line=line,
        first_col=col,
        column_widths_m=_sizes(m.column_scale, width_m, wall),
        row_heights_m=_sizes(m.row_scale, width_m, wall),
    )


def geometry_for(scenario: Scenario, width_m: float) -> CellGeometry:
    """Where the grid lines of the scenario's maze are at corridor width ``width_m``."""
    m = scenario.maze
    grid = parse_grid(m.grid)
    return CellGeometry.of(
        grid.rows,
        grid.cols,
        width_m + m.wall_thickness_m,
        _sizes(m.column_scale, width_m, m.wall_thickness_m),
        _sizes(m.row_scale, width_m, m.wall_thickness_m),
    )


def start_width(scenario: Scenario, width_m: float, spawn: Pose) -> float:
    """The clear width (m) of the corridor the spawn marker's cell is in, across its heading:
    ``width_m`` without scales, else its column's (heading along y) or row's (along x)."""
    m = scenario.maze
    along_x = abs(math.cos(spawn.yaw)) > abs(math.sin(spawn.yaw))
    scales = m.row_scale if along_x else m.column_scale
    cell = geometry_for(scenario, width_m).cell_at(spawn.x, spawn.y)
    if scales is None or cell is None:
        return width_m
    row, col = cell
    return width_m * scales[row if along_x else col]


def spawn_pose(maze: Maze, offset: SpawnOffset, width_m: float) -> Pose:
    s = maze.spawn
    lateral = offset.lateral_m
    if offset.wall_distance_m is not None:  # distance from the laser to the right-hand wall
        lateral = offset.wall_distance_m - width_m / 2
    c, si = math.cos(s.yaw), math.sin(s.yaw)
    x = s.x + offset.forward_m * c - lateral * si
    y = s.y + offset.forward_m * si + lateral * c
    return Pose(x, y, s.yaw + math.radians(offset.heading_deg))


def overrides_for(case: Case) -> list[Override]:
    sc = case.scenario
    texts = [
        f"robot.noise.enabled={str(sc.sensors.noise).lower()}",
        f"run.episode.max_time_s={sc.expect.time_limit_s}",
    ]
    if not sc.sensors.dust:
        texts.append("robot.noise.dust_probability=0.0")
    if sc.choice is not None:
        texts.append(_choice_override(sc.choice))
    return [parse_override(t) for t in (*texts, *sc.set)]


def _choice_override(choice: Choice) -> str:
    return f"{STRATEGY_KEY}={STRATEGY_FOR_CHOICE[choice]}"


def _blamed_on_scenario(scenario: Scenario, exc: InputError) -> InputError:
    """An override the scenario makes (its ``choice``, a ``set:`` entry) that the machine run
    has no place for (``--machine``, the scenario's ``machine:``): blamed on the scenario's line
    that makes it, not on a ``--set`` the user never typed."""
    if exc.location.file != "--set":
        return exc
    made: list[tuple[str, tuple[int, int], str]] = [
        (text, at, "set:") for text, at in zip(scenario.set, scenario.set_at, strict=False)
    ]
    if scenario.choice is not None:
        what = f"choice: {scenario.choice} sets the strategy of AtCrossing's choose_direction;"
        made.insert(0, (_choice_override(scenario.choice), scenario.choice_at, what))
    for text, (line, col), what in made:
        if exc.message.startswith(f"'{text}'"):
            where = Location(scenario.file or scenario.name, line, col)
            return InputError(where, f"{what} the machine run has no place for it: {exc.message}")
    return exc


def run_case(
    case: Case,
    extra: list[Override] = (),  # type: ignore[assignment]
    machine: Path | None = None,
    libraries: Sequence[str] = (),
) -> tuple[CaseResult, Any]:
    """Run one case; ``machine`` / ``libraries`` (``--machine``, ``--library``) replace the
    scenario's own."""
    from pico_fsm.run import Session, run_episode

    sc = case.scenario
    maze = maze_for(sc, case.width_m)  # its spawn is the marker: the centre line to judge by

    def started(sc: Scenario, maze: Maze) -> Maze:
        width = start_width(sc, case.width_m, maze.spawn)
        return replace(maze, spawn=spawn_pose(maze, sc.spawn, width))

    def session(maze: Maze, **replay: Any) -> Session:
        try:
            return Session.build(
                maze,
                seed=case.seed,
                overrides=[*overrides_for(case), *extra],
                machine=machine or machine_of(sc),
                libraries=[*libraries_of(sc), *libraries],
                **replay,
            )
        except InputError as exc:
            raise _blamed_on_scenario(sc, exc) from None

    episode = run_episode(session(started(sc, maze)))
    failures = judge(case, maze, episode)
    fired = dict(episode.transitions_fired)
    replay_states = None
    if sc.expect.replay is not None and episode.solved:
        changed = replay_scenario(sc)
        replay_case = replace(case, scenario=changed)
        maze = maze_for(changed, case.width_m) if changed is not sc else maze
        replayed = run_episode(
            session(
                started(changed, maze),
                # the summary's values (not episode.summary(): it would also find the maze's
                # shortest ways, which exploring's judgement does not need)
                replay=episode.final_map,
                replay_poses=episode.final_map_poses,
                replay_graph=episode.mapped_graph,
            )
        )
        failures += [f"replay: {f}" for f in judge_replay(replay_case, maze, replayed)]
        for k, v in replayed.transitions_fired.items():
            fired[k] = fired.get(k, 0) + v
        replay_states = replayed.states_visited
    detected = episode.crossings[0]["type"] if episode.crossings else None
    result = CaseResult(
        case=case,
        passed=not failures,
        failures=failures,
        detected=detected,
        states=episode.states_visited,
        sim_time_s=episode.sim_time_s,
        collisions=len(episode.collisions),
        min_clearance_m=round(episode.min_clearance_m, 4)
        if math.isfinite(episode.min_clearance_m)
        else None,
        transitions_fired=fired,
        replay_states=replay_states,
    )
    return result, episode


def judge(case: Case, maze: Maze, episode: Any) -> list[str]:
    """What went wrong, as short sentences (empty: the case passed)."""
    ex = case.scenario.expect
    out: list[str] = []
    if episode.error:
        out.append(f"error: {episode.error}")
    if ex.crossing is not None:
        detected = episode.crossings[0]["type"] if episode.crossings else None
        if detected != ex.crossing:
            out.append(f"detected {detected}, expected {ex.crossing}")
    if ex.states and not _is_subsequence(ex.states, episode.states_visited):
        out.append(f"states {episode.states_visited} do not contain {list(ex.states)} in order")
    if ex.no_contact and episode.collisions:
        out.append(f"{len(episode.collisions)} wall contacts")
    if ex.exit_cell is not None:
        if not episode.solved:
            out.append(f"did not leave the maze ({episode.reason}, t={episode.sim_time_s:.1f} s)")
        else:
            want = _exit_disc(maze, case, ex.exit_cell)
            last = episode.trajectory[-1]
            if (last.x - want.x) ** 2 + (last.y - want.y) ** 2 > want.radius**2:
                out.append(f"left by the wrong exit (at {last.x:.2f}, {last.y:.2f})")
    if ex.centring is not None:
        out.extend(_judge_centring(ex.centring, maze, episode))
    return out


def judge_replay(case: Case, maze: Maze, replayed: Any) -> list[str]:
    """What went wrong in the replay of a case that got out (``expect.replay``)."""
    ex = case.scenario.expect
    want = ex.replay or ReplayExpect()
    out = judge(
        replace(case, scenario=replace(case.scenario, expect=_replay_expect(ex))), maze, replayed
    )
    if not replayed.solved and ex.exit_cell is None:
        out.append(f"did not leave the maze ({replayed.reason}, t={replayed.sim_time_s:.1f} s)")
    if want.states and not _is_subsequence(want.states, replayed.states_visited):
        out.append(f"states {replayed.states_visited} do not contain {list(want.states)} in order")
    # (the ratio finds the maze's shortest ways: only where a limit asks for it)
    ratio = replayed.exploration_ratio if want.max_ratio is not None and replayed.solved else None
    if want.max_ratio is not None and ratio is not None and ratio > want.max_ratio:
        out.append(f"drove {ratio:.2f} × the shortest way, over {want.max_ratio}")
    return out


def _replay_expect(ex: Expect) -> Expect:
    # The first run's exit and contact expectations; its crossing, states and centring are
    # exploring's own.
    return Expect(exit_cell=ex.exit_cell, no_contact=ex.no_contact, time_limit_s=ex.time_limit_s)


def _is_subsequence(wanted: Iterable[str], seen: list[str]) -> bool:
    it = iter(seen)
    return all(any(s == w for s in it) for w in wanted)


def _exit_disc(maze: Maze, case: Case, cell: tuple[int, int]) -> Any:
    cx, cy = geometry_for(case.scenario, case.width_m).centre(*cell)
    return min(maze.exits, key=lambda d: (d.x - cx) ** 2 + (d.y - cy) ** 2)


def lateral_offsets(maze: Maze, trajectory: list[Any]) -> list[tuple[float, float]]:
    """(t, offset) of PICO from the start corridor's centre line (+ = left of the heading)."""
    s = maze.spawn
    c, si = math.cos(s.yaw), math.sin(s.yaw)
    return [(r.t, -(r.x - s.x) * si + (r.y - s.y) * c) for r in trajectory]


def _judge_centring(cfg: Centring, maze: Maze, episode: Any) -> list[str]:
    offs = [
        (t, o)
        for t, o in lateral_offsets(maze, episode.trajectory)
        if cfg.until_s is None or t <= cfg.until_s
    ]
    if not offs:
        return ["no trajectory to judge centring"]
    out = []
    side = math.copysign(1.0, offs[0][1]) if abs(offs[0][1]) > 1e-9 else 0.0
    overshoot = max((-side * o for _, o in offs), default=0.0) if side else 0.0
    if overshoot > cfg.max_overshoot_m:
        out.append(f"overshoot {overshoot * 100:.1f} cm past the centre line")
    late = [abs(o) for t, o in offs if t >= cfg.settle_s]
    if not late:
        out.append(f"run ended before the settling time {cfg.settle_s} s")
    elif max(late) > cfg.tolerance_m:
        out.append(
            f"offset {max(late) * 100:.1f} cm after {cfg.settle_s} s "
            f"(> {cfg.tolerance_m * 100:.0f} cm)"
        )
    return out


def coverage(results: Iterable[CaseResult], declared: list[str]) -> dict[str, int]:
    """How often each declared transition fired across the results."""
    counts = dict.fromkeys(declared, 0)
    for r in results:
        for k, v in r.transitions_fired.items():
            counts[k] = counts.get(k, 0) + v
    return counts
