"""The tick loop: one episode of PICO in a maze, and its summary.

One tick is one laser period (1/40 s of simulated time):

    world.scan() ─▶ pipeline.process() ─▶ Percept ─▶ behaviour.step() ─▶ Twist ─▶ world.step()

Nothing here sleeps or reads the wall clock for behaviour; the wall clock only measures speed.
"""

from __future__ import annotations

import functools
import logging
import math
import signal
import threading
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from pico_fsm.config import Override, apply_overrides, build, load_yaml
from pico_fsm.messages import Percept, Pose, Twist
from pico_fsm.paths import MACHINES_DIR
from pico_fsm.sim.faults import dropout_fraction
from pico_fsm.sim.maze import Maze

log = logging.getLogger(__name__)

STAGES = ("laser", "perception", "fsm", "physics")


@dataclass(frozen=True)
class EpisodeParams:
    max_time_s: float = field(default=600.0, metadata={"min": 0.0, "max": 86400.0})
    stop_on_collision: bool = False
    progress_interval_s: float = field(default=2.0, metadata={"min": 0.0})
    trajectory_every_ticks: int = field(default=1, metadata={"min": 1})


@dataclass(frozen=True)
class VizParams:
    """Pictures of a run (``run.gif``, ``perception.gif``) and the live view."""

    gif_every_ticks: int = field(default=8, metadata={"min": 1})  # a run.gif frame per n ticks
    gif_fps: float = field(default=10.0, metadata={"min": 1.0, "max": 100.0})  # playback
    gif_dpi: int = field(default=50, metadata={"min": 20, "max": 300})
    gif_size_in: float = field(default=6.0, metadata={"min": 2.0, "max": 20.0})  # figure, inch
    perception_gif_every_ticks: int = field(default=40, metadata={"min": 1})
    perception_gif_fps: float = field(default=10.0, metadata={"min": 1.0, "max": 100.0})
    perception_gif_dpi: int = field(default=60, metadata={"min": 20, "max": 300})
    perception_gif_y_max_m: float = field(default=4.0, metadata={"min": 0.2})  # range axis top
    view_every_ticks: int = field(default=4, metadata={"min": 1})  # live view redraw period


@dataclass(frozen=True)
class RunParams:
    episode: EpisodeParams = EpisodeParams()
    viz: VizParams = VizParams()


def load_run_params(machines_dir: Path = MACHINES_DIR, overrides: list[Override] = ()) -> RunParams:  # type: ignore[assignment]
    doc = load_yaml(Path(machines_dir) / "run.yaml")
    apply_overrides(doc, list(overrides), "run")
    return build(RunParams, doc)


@dataclass(frozen=True)
class TickRecord:
    """One row of the per-tick log."""

    t: float
    x: float
    y: float
    yaw: float
    state: str
    drive: int
    linear_x: float
    angular_z: float
    min_range_m: float


@dataclass
class Episode:
    """Everything one run produced: the summary keys of docs/summary.md plus the per-tick log."""

    maze: str
    seed: int
    solved: bool = False
    reason: str = "timeout"
    sim_time_s: float = 0.0
    wall_time_s: float = 0.0
    distance_m: float = 0.0
    collisions: list[dict[str, float]] = field(default_factory=list)
    min_clearance_m: float = math.inf
    crossings: list[dict[str, Any]] = field(default_factory=list)
    final_map: list[list[int]] = field(default_factory=list)
    final_map_poses: list[list[float] | None] = field(default_factory=list)  # [x, y, frame]
    mapped_graph: dict[str, Any] | None = None  # MapGraph.to_dict(): every crossing and passage
    states_visited: list[str] = field(default_factory=list)
    transitions_fired: dict[str, int] = field(default_factory=dict)
    stage_ms_per_tick: dict[str, float] = field(default_factory=dict)
    ticks: int = 0
    # The maze's graph distance (corridor middles) and the tightest way out with PICO's body,
    # m: ``shortest_path_m`` / ``geodesic_path_m``, computed when first read (a scenario test
    # judges a run without them), by ``ways_out_of`` (None: both None).
    ways_out_of: Callable[[], tuple[float, float]] | None = field(
        default=None, repr=False, compare=False
    )
    _ways: tuple[float | None, float | None] | None = field(default=None, repr=False, compare=False)
    # The Vision node (camera on): signs in the maze, confirmed (seen) and obeyed at crossings.
    signs: dict[str, Any] | None = None
    error: str | None = None
    stopped_by: str | None = None  # "SIGINT" or "SIGTERM": a signal ended it (reason interrupted)
    trajectory: list[TickRecord] = field(default_factory=list, repr=False)

    def _ways_out(self) -> tuple[float | None, float | None]:
        if self._ways is None:
            self._ways = self.ways_out_of() if self.ways_out_of is not None else (None, None)
        return self._ways

    @property
    def shortest_path_m(self) -> float | None:
        return self._ways_out()[0]

    @shortest_path_m.setter
    def shortest_path_m(self, value: float | None) -> None:
        self._ways = (value, self._ways_out()[1])

    @property
    def geodesic_path_m(self) -> float | None:
        return self._ways_out()[1]

    @geodesic_path_m.setter
    def geodesic_path_m(self, value: float | None) -> None:
        self._ways = (self._ways_out()[0], value)

    @property
    def real_time_factor(self) -> float:
        return self.sim_time_s / self.wall_time_s if self.wall_time_s > 0 else math.inf

    @property
    def exploration_ratio(self) -> float | None:
        """Distance driven over the maze's graph distance to the exit (1.0: no detour at all)."""
        if not self.shortest_path_m or not math.isfinite(self.shortest_path_m):
            return None
        return self.distance_m / self.shortest_path_m

    def summary(self) -> dict[str, Any]:
        """The JSON summary (docs/summary.md: the contract keys first)."""
        return {
            "maze": self.maze,
            "solved": self.solved,
            "reason": self.reason,
            "sim_time_s": round(self.sim_time_s, 4),
            "wall_time_s": round(self.wall_time_s, 4),
            "real_time_factor": round(self.real_time_factor, 2),
            "distance_m": round(self.distance_m, 4),
            "collisions": self.collisions,
            "min_clearance_m": round(self.min_clearance_m, 4)
            if math.isfinite(self.min_clearance_m)
            else None,
            "crossings": self.crossings,
            "final_map": self.final_map,
            "final_map_poses": self.final_map_poses,
            "mapped_graph": self.mapped_graph,
            "states_visited": self.states_visited,
            "transitions_fired": self.transitions_fired,
            "seed": self.seed,
            "shortest_path_m": _rounded(self.shortest_path_m),
            "exploration_ratio": _rounded(self.exploration_ratio),
            "geodesic_path_m": _rounded(self.geodesic_path_m),
            "ticks": self.ticks,
            "ms_per_tick": round(1000 * self.wall_time_s / self.ticks, 4) if self.ticks else None,
            "stage_ms_per_tick": self.stage_ms_per_tick,
            "signs": self.signs,
            "error": self.error,
        }


ProgressHook = Callable[[float, str, int], None]


class Interrupted(BaseException):
    """A signal ended the episode (raised by the tick loop between two ticks)."""

    def __init__(self, name: str) -> None:
        super().__init__(name)
        self.name = name


@dataclass
class StopRequest:
    """What :func:`signals_interrupt`'s handler saw: the signal's name, checked every tick."""

    name: str | None = None


def signals_interrupt() -> tuple[StopRequest, Callable[[], None]]:
    """From now on SIGINT and SIGTERM only note themselves in the returned request; the tick
    loop checks it between ticks and ends as it does on an error, so the summary and per-tick
    log are still written (crash safety). Raising in the handler itself could land inside a
    pymunk callback, where the exception is swallowed. Also returns the function that puts
    the previous handlers back. Main thread only."""
    request = StopRequest()
    if threading.current_thread() is not threading.main_thread():
        return request, lambda: None

    def handler(signum: int, frame: Any) -> None:
        request.name = signal.Signals(signum).name

    old = {s: signal.signal(s, handler) for s in (signal.SIGINT, signal.SIGTERM)}

    def restore() -> None:
        for s, h in old.items():
            signal.signal(s, h)

    return request, restore


@dataclass
class Session:
    """The parts of one episode, built once (construction separate from running)."""

    maze: Maze
    seed: int
    world: Any
    pipeline: Any
    behaviour: Any
    params: RunParams
    last_perception: Any = None  # this tick's PerceptionResult (raw, smoothed, averaged)
    last_scan: Any = None  # this tick's raw LaserScan (read by the MCAP recorder)
    camera: Any = None  # pico_fsm.sim.camera.Camera when robot.camera.enabled
    vision: Any = None  # pico_fsm.perception.vision.VisionStage with the camera
    last_signs: Any = None  # the Vision node's latest Signs (its frame too)
    # Render every camera frame (a live view shows them); else a frame in which no sign can be
    # (pico_fsm.sim.camera.signs_maybe_in_view) is not drawn: Vision sees nothing in it anyway.
    every_frame: bool = False

    @classmethod
    def build(
        cls,
        maze: Maze,
        seed: int = 0,
        overrides: list[Override] = (),  # type: ignore[assignment]
        machines_dir: Path = MACHINES_DIR,
        behaviour_factory: Callable[..., Any] | None = None,
        replay: list[list[int]] | None = None,
        replay_poses: list | None = None,
        replay_graph: dict[str, Any] | None = None,
        machine: Path | None = None,
        libraries: Sequence[str] = (),
    ) -> Session:
        """``machine``: a root machine file anywhere (default: the bundled PICO behaviour in
        ``machines_dir``), with ``libraries`` besides its own (``--library``). The simulator's
        and perception's settings always come from ``machines_dir``."""
        from pico_fsm.behaviour.runtime import Behaviour
        from pico_fsm.perception.params import load_perception_params
        from pico_fsm.perception.pipeline import Pipeline
        from pico_fsm.sim.simconfig import load_sim_config
        from pico_fsm.sim.world import World

        overrides = list(overrides)
        rng = np.random.default_rng(seed)
        params = load_run_params(machines_dir, overrides)
        sim_config = load_sim_config(Path(machines_dir) / "robot.yaml", overrides)
        world = World(maze, sim_config, rng)
        perception_params = load_perception_params(
            Path(machines_dir) / "perception.yaml", overrides
        )
        pipeline = Pipeline(perception_params)
        factory = behaviour_factory or Behaviour.load
        extra: dict[str, Any] = {"laser_geometry": sim_config.laser}
        if replay is not None:  # drive the stored solution instead of exploring
            from pico_fsm.behaviour.replay import ReplayPlan

            extra["mapper_factory"] = lambda: ReplayPlan(replay, replay_poses, graph=replay_graph)
        if machine is not None:
            extra["machine"] = Path(machine)
        if libraries:
            extra["libraries"] = list(libraries)
        behaviour = factory(machines_dir=Path(machines_dir), overrides=overrides, rng=rng, **extra)
        session = cls(maze, seed, world, pipeline, behaviour, params)
        if sim_config.camera.enabled:
            from pico_fsm.perception.vision import VisionStage
            from pico_fsm.sim.camera import Camera

            session.camera = Camera(sim_config.camera, world.caster, maze.signs)
            session.vision = VisionStage(perception_params.vision, session.camera.info)
        return session


def frame_every_ticks(session: Session) -> int:
    """Laser ticks per camera frame (40 Hz laser, 10 Hz camera: every 4th tick)."""
    cam = session.world.config.camera
    return max(1, round(session.world.config.laser.rate_hz / cam.rate_hz))


def vision_tick(session: Session, perceived: Any) -> Any:
    """Render a frame at PICO's true pose and run the Vision node on it (laser: ``perceived``).

    A frame no sign can be in is not drawn unless ``session.every_frame``: the Vision node then
    gets an empty frame (its confirmation window moves on, as for a frame without arrows)."""
    from pico_fsm.sim.camera import signs_maybe_in_view

    world, camera = session.world, session.camera
    pose = world.pose
    if session.every_frame or signs_maybe_in_view(camera.params, pose, camera.signs):
        frame = camera.render(pose, stamp=world.time, rng=world.rng)
        signs = session.vision.process(frame, perceived.raw, perceived.angles, world.odometry)
    else:
        signs = session.vision.nothing_seen(world.odometry, world.time)
    session.last_signs = signs
    return signs


def signs_summary(session: Session, behaviour: Any) -> dict[str, Any] | None:
    """The summary's ``signs``: the maze's, the confirmed ones (odometry) and those obeyed."""
    if session.vision is None:
        return None
    pico = getattr(behaviour, "pico", None)
    decided = list(getattr(getattr(pico, "memory", None), "signs_decided", []) or [])
    return {
        "in_maze": [s.as_dict() for s in session.maze.signs],
        "seen": [
            {
                "points": c.points,
                "x": round(c.x, 3),
                "y": round(c.y, 3),
                "first_t": round(c.first_t, 3),
                "frames": c.seen,
            }
            for c in session.vision.tracker.confirmed
        ],
        "decided": decided,  # every sign that decided at a crossing, and what PICO did
        "obeyed": sum(1 for d in decided if d["obeyed"]),
    }


def run_episode(
    session: Session,
    max_time_s: float | None = None,
    progress: ProgressHook | None = None,
    on_tick: Callable[[Session, Percept, Twist], None] | None = None,
) -> Episode:
    """Run the tick loop until PICO is out, the behaviour gives up, or time runs out.

    Never raises for a failure inside the loop: the episode ends with reason ``error`` and the
    message, so the caller can still write the summary and the log.
    """
    world, pipeline, behaviour = session.world, session.pipeline, session.behaviour
    ep_params = session.params.episode
    limit = ep_params.max_time_s if max_time_s is None else max_time_s
    ep = Episode(maze=session.maze.name, seed=session.seed)
    dt = world.config.laser.period_s
    stage = dict.fromkeys(STAGES, 0.0)
    clock = time.perf_counter
    start = last_progress = clock()
    pipeline.reset()
    reset = getattr(behaviour, "reset_unless_pristine", None)  # (a stand-in may lack it)
    (reset or behaviour.reset)()
    memory: Any = getattr(getattr(behaviour, "pico", None), "memory", None)
    if hasattr(memory, "time_limit_s"):  # one limit: Decision Making's TimeLimit reads the run's
        memory.time_limit_s = limit
    stop_request, restore_signals = signals_interrupt()
    camera_every = frame_every_ticks(session) if session.vision is not None else 0
    if session.vision is not None:
        session.vision.reset()
        stage["vision"] = 0.0
    signs = None
    try:
        while True:
            if stop_request.name is not None:
                raise Interrupted(stop_request.name)
            t0 = clock()
            scan = world.scan()
            session.last_scan = scan
            t1 = clock()
            perceived = pipeline.process(scan)
            session.last_perception = perceived
            seen_s = 0.0
            if camera_every and ep.ticks % camera_every == 0:
                tv = clock()
                signs = vision_tick(session, perceived)
                seen_s = clock() - tv
                stage["vision"] += seen_s
            percept = Percept(
                t=world.time,
                extrema=perceived.extrema,
                ranges=perceived.averaged,
                angles=perceived.angles,
                odometry=world.odometry,
                raw=perceived.raw,
                valid=perceived.valid,
                scan_stamp=scan.stamp,
                dropout_fraction=dropout_fraction(scan.ranges),
                signs=signs,
            )
            t2 = clock()
            twist = behaviour.step(percept)
            t3 = clock()
            stage["laser"] += t1 - t0
            stage["perception"] += t2 - t1 - seen_s
            stage["fsm"] += t3 - t2
            if on_tick is not None:
                on_tick(session, percept, twist)
            pose = world.pose  # (one pymunk read a tick, not three)
            if ep.ticks % ep_params.trajectory_every_ticks == 0:
                ep.trajectory.append(_record(world.time, pose, behaviour, twist, percept))
            ep.ticks += 1
            if session.maze.is_out(pose.x, pose.y):
                ep.solved, ep.reason = True, "exit"
                break
            if behaviour.finished in ("stuck", "timeout"):
                ep.reason = behaviour.finished
                break
            if ep_params.stop_on_collision and world.collisions:
                ep.reason = "collision"
                break
            if world.time >= limit:
                ep.reason = "timeout"
                break
            t4 = clock()
            world.step(twist, dt)
            stage["physics"] += clock() - t4
            if progress is not None and clock() - last_progress >= ep_params.progress_interval_s:
                last_progress = clock()
                progress(world.time, behaviour.state, len(behaviour.crossings_log))
    except Exception as exc:  # the run must not lose its log: record and end the episode
        log.debug("episode failed at t=%.3f s", world.time, exc_info=True)
        ep.reason, ep.error = "error", f"{type(exc).__name__}: {exc}"
    except (Interrupted, KeyboardInterrupt) as exc:  # killed: the same, reason "interrupted"
        ep.stopped_by = exc.name if isinstance(exc, Interrupted) else "SIGINT"
        ep.reason, ep.error = "interrupted", f"{ep.stopped_by} at t={world.time:.3f} s"
    finally:
        restore_signals()
    ep.wall_time_s = clock() - start
    ep.sim_time_s = world.time
    ep.distance_m = world.distance_m
    ep.collisions = [_collision_dict(c) for c in world.collisions]
    ep.min_clearance_m = world.min_clearance_m
    ep.crossings = list(behaviour.crossings_log)
    from pico_fsm.behaviour.map_summary import map_summary

    mapper = getattr(getattr(behaviour, "pico", None), "mapper", None)
    odometry = world.odometry
    out_at = (odometry.x, odometry.y, odometry.yaw) if ep.solved else None
    ep.final_map, ep.final_map_poses, ep.mapped_graph = map_summary(mapper, out_at)
    ep.states_visited = list(behaviour.states_visited)
    ep.ways_out_of = functools.partial(ways_out, session.maze, world.config.robot.radius_m)
    ep.transitions_fired = {k: v for k, v in behaviour.transition_counts.items() if v}
    ep.signs = signs_summary(session, behaviour)
    n = max(ep.ticks, 1)
    ep.stage_ms_per_tick = {k: round(1000 * v / n, 4) for k, v in stage.items()}
    return ep


def _rounded(value: float | None, digits: int = 4) -> float | None:
    return None if value is None or not math.isfinite(value) else round(value, digits)


def ways_out(maze: Maze, clearance_m: float) -> tuple[float, float]:
    """(graph distance, geodesic) from the spawn to the exit, m: along the corridors' middles,
    and the tightest way that keeps PICO's body off the walls (a lower bound).

    A pure function of the maze (a frozen, hashable value) and the clearance, so each process
    computes it once per maze: the seeds of a scenario or a batch share it.
    """
    return _ways_out(maze, float(clearance_m))


@functools.lru_cache(maxsize=32)
def _ways_out(maze: Maze, clearance_m: float) -> tuple[float, float]:
    from pico_fsm.sim.occupancy import centreline_path_length, shortest_path_length

    start = (maze.spawn.x, maze.spawn.y)
    return (
        centreline_path_length(maze, start, clearance_m),
        shortest_path_length(maze, start, clearance_m),
    )


def _record(t: float, pose: Pose, behaviour: Any, twist: Twist, percept: Percept) -> TickRecord:
    minima = percept.extrema.minima  # perception-valid only: the body artefact never counts
    return TickRecord(
        t=round(t, 4),
        x=pose.x,
        y=pose.y,
        yaw=pose.yaw,
        state=behaviour.state,
        drive=behaviour.drive,
        linear_x=twist.linear_x,
        angular_z=twist.angular_z,
        min_range_m=min([m.distance for m in minima], default=math.inf),
    )


def _collision_dict(c: Any) -> dict[str, float]:
    if isinstance(c, dict):
        return {k: round(float(v), 4) for k, v in c.items()}
    return {k: round(float(getattr(c, k)), 4) for k in ("t", "x", "y")}
