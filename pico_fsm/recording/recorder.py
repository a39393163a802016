"""Record one episode as an MCAP file that Foxglove opens with no ROS installed.

    recorder = Recorder.for_session("run.mcap", session)   # walls and robot model at t = 0
    episode = run_episode(session, on_tick=recorder.on_tick)
    recorder.finish(episode)                                # final path, outcome, file index

Every message is JSON (``json`` message encoding, ``jsonschema`` schemas) and stamped with
*simulated* time: ``log_time`` = ``publish_time`` = the tick's time in nanoseconds, and the
payload's ``timestamp`` says the same. Topics (see ``TOPICS``): the raw and averaged laser
(``foxglove.LaserScan`` in the robot frame), the ground-truth pose (``foxglove.FrameTransform``
map → base_link), walls, robot and path (``foxglove.SceneUpdate``), the active state and every
fired transition (``foxglove.Log``), crossing decisions, wall contacts and the outcome (``/log``),
the mapper's node array, the velocity command and a per-tick status for Plot / State Transitions.

The ``mcap`` package is an optional extra, imported only here: ``pip install 'pico-fsm[record]'``.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO, Any, Literal

from pico_fsm.config import Override, apply_overrides, build, load_yaml
from pico_fsm.errors import InputError, Location
from pico_fsm.messages import Percept, Pose, Twist
from pico_fsm.paths import MACHINES_DIR
from pico_fsm.recording import foxglove as fx
from pico_fsm.sim.maze import Maze

INSTALL_HINT = "pip install 'pico-fsm[record]'"

RGBA = tuple[float, float, float, float]


@dataclass(frozen=True)
class FileParams:
    compression: Literal["zstd", "lz4", "none"] = "zstd"
    chunk_size_bytes: int = field(default=1048576, metadata={"min": 1024})
    range_decimals: int = field(default=3, metadata={"min": 0, "max": 9})
    averaged_scan: bool = True


@dataclass(frozen=True)
class FrameParams:
    map: str = "map"
    robot: str = "base_link"


@dataclass(frozen=True)
class PathParams:
    period_s: float = field(default=1.0, metadata={"min": 0.0})
    min_step_m: float = field(default=0.05, metadata={"min": 0.0})
    thickness_m: float = field(default=0.03, metadata={"min": 0.0})
    rgba: RGBA = (0.1, 0.6, 1.0, 1.0)


@dataclass(frozen=True)
class SceneParams:
    wall_height_m: float = field(default=0.3, metadata={"min": 0.0})
    wall_rgba: RGBA = (0.55, 0.55, 0.6, 1.0)
    robot_height_m: float = field(default=0.35, metadata={"min": 0.0})
    robot_rgba: RGBA = (1.0, 0.55, 0.1, 0.9)
    heading_rgba: RGBA = (1.0, 1.0, 1.0, 1.0)


@dataclass(frozen=True)
class RecordParams:
    """``machines/record.yaml``."""

    file: FileParams = FileParams()
    frames: FrameParams = FrameParams()
    path: PathParams = PathParams()
    scene: SceneParams = SceneParams()


RECORD_FILE = "record.yaml"


def load_record_params(
    machines_dir: Path = MACHINES_DIR,
    overrides: list[Override] = (),  # type: ignore[assignment]
) -> RecordParams:
    """``record.yaml`` of ``machines_dir`` with ``--set record.…`` applied; the defaults (equal to
    the bundled file) when a machines directory has none."""
    path = Path(machines_dir) / RECORD_FILE
    if not path.is_file():
        path = MACHINES_DIR / RECORD_FILE
    doc = load_yaml(path)
    apply_overrides(doc, list(overrides), "record")
    params = build(RecordParams, doc)
    for section, name in (
        ("path", "rgba"),
        ("scene", "wall_rgba"),
        ("scene", "robot_rgba"),
        ("scene", "heading_rgba"),
    ):
        if not all(0.0 <= v <= 1.0 for v in getattr(getattr(params, section), name)):
            raise doc.error((section, name), "colour components must lie in [0, 1]")
    return params


# topic -> schema name. Stable: tests, layouts and the README refer to these.
TOPICS: dict[str, str] = {
    "/scan": "foxglove.LaserScan",
    "/scan/averaged": "foxglove.LaserScan",
    "/tf": "foxglove.FrameTransform",
    "/walls": "foxglove.SceneUpdate",
    "/robot": "foxglove.SceneUpdate",
    "/path": "foxglove.SceneUpdate",
    "/fsm/state": "foxglove.Log",
    "/fsm/transitions": "foxglove.Log",
    "/log": "foxglove.Log",
    "/mapper/nodes": "pico_fsm.MapperNodes",
    "/cmd_vel": "pico_fsm.Twist",
    "/fsm/status": "pico_fsm.Status",
}


def _open_writer(output: Path | IO[bytes], params: FileParams) -> tuple[Any, IO[bytes] | None]:
    try:
        from mcap.writer import CompressionType, Writer
    except ModuleNotFoundError:
        raise InputError(
            Location("--record"), f"recording needs the 'mcap' package: {INSTALL_HINT}"
        ) from None
    owned: IO[bytes] | None = None
    if isinstance(output, str | Path):
        try:
            Path(output).parent.mkdir(parents=True, exist_ok=True)
            owned = open(output, "wb")  # noqa: SIM115 - closed in Recorder.finish
        except OSError as exc:
            raise InputError(Location(str(output)), f"cannot write: {exc.strerror}") from None
        output = owned
    compression = {
        "zstd": CompressionType.ZSTD,
        "lz4": CompressionType.LZ4,
        "none": CompressionType.NONE,
    }[params.compression]
    writer = Writer(output, chunk_size=params.chunk_size_bytes, compression=compression)
    writer.start(profile="", library="pico_fsm")
    return writer, owned


class Recorder:
    """An ``on_tick`` observer of ``run_episode`` that writes one MCAP file."""

    def __init__(
        self,
        output: Path | IO[bytes],
        maze: Maze,
        params: RecordParams = RecordParams(),
        robot_radius_m: float = 0.2,
        laser_offset_m: float = 0.0,
    ) -> None:
        self.params = params
        self.laser_offset_m = laser_offset_m
        self._writer, self._owned = _open_writer(output, params.file)
        self._channels = self._register()
        self.counts: dict[str, int] = dict.fromkeys(TOPICS, 0)  # messages written per topic
        self._t = 0.0
        self._state: str | None = None
        self._transitions: dict[str, int] = {}
        self._crossings = 0
        self._contacts = 0
        self._nodes: list[list[int]] | None = None
        self._path: list[tuple[float, float]] = []
        self._path_t = -math.inf
        self._finished = False
        self._write_static(maze, robot_radius_m)

    @classmethod
    def for_session(
        cls,
        output: Path | IO[bytes],
        session: Any,
        overrides: list[Override] = (),  # type: ignore[assignment]
        machines_dir: Path = MACHINES_DIR,
    ) -> Recorder:
        """A recorder for ``session`` (a ``pico_fsm.run.Session``): robot size and laser mount
        from its world, parameters from ``record.yaml``."""
        params = load_record_params(machines_dir, overrides)
        cfg = session.world.config
        return cls(output, session.maze, params, cfg.robot.radius_m, cfg.laser.mount_offset_m)

    # -- writing ------------------------------------------------------------------------------

    def _register(self) -> dict[str, int]:
        schema_ids = {
            name: self._writer.register_schema(
                name=name, encoding="jsonschema", data=json.dumps(schema).encode()
            )
            for name, schema in fx.schemas().items()
        }
        return {
            topic: self._writer.register_channel(
                topic=topic, message_encoding="json", schema_id=schema_ids[name]
            )
            for topic, name in TOPICS.items()
        }

    def _write(self, topic: str, t_s: float, payload: dict[str, Any]) -> None:
        ns = fx.to_ns(t_s)
        self._writer.add_message(
            channel_id=self._channels[topic],
            log_time=ns,
            publish_time=ns,
            data=json.dumps(payload, separators=(",", ":"), allow_nan=False).encode(),
            sequence=self.counts[topic],
        )
        self.counts[topic] += 1

    def _write_static(self, maze: Maze, radius_m: float) -> None:
        frames, scene = self.params.frames, self.params.scene
        cubes = fx.wall_cubes(maze.walls, scene.wall_height_m, scene.wall_rgba)
        self._write(
            "/walls", 0.0, fx.scene_update(fx.entity(0.0, frames.map, "walls", cubes=cubes))
        )
        body = fx.robot_body(radius_m, scene.robot_height_m, scene.robot_rgba, scene.heading_rgba)
        robot = fx.entity(0.0, frames.robot, "pico", frame_locked=True, **body)
        self._write("/robot", 0.0, fx.scene_update(robot))

    def _log(self, topic: str, t: float, level: int, message: str, name: str) -> None:
        self._write(topic, t, fx.log(t, level, message, name))

    # -- the observer -------------------------------------------------------------------------

    def on_tick(self, session: Any, percept: Percept, twist: Twist) -> None:
        """Called by ``run_episode`` once per tick, after the behaviour chose ``twist``."""
        world, behaviour = session.world, session.behaviour
        t = float(percept.t)
        self._t = t
        frames, file = self.params.frames, self.params.file
        pose: Pose = world.pose
        self._write("/tf", t, fx.frame_transform(t, pose, frames.map, frames.robot))
        scan = getattr(session, "last_scan", None)
        if scan is not None:
            self._write(
                "/scan",
                t,
                fx.laser_scan(
                    t,
                    scan.ranges,
                    scan.angle_min,
                    scan.angle_increment,
                    frames.robot,
                    self.laser_offset_m,
                    file.range_decimals,
                ),
            )
        if file.averaged_scan and len(percept.angles) > 1:
            a = percept.angles
            self._write(
                "/scan/averaged",
                t,
                fx.laser_scan(
                    t,
                    percept.ranges,
                    float(a[0]),
                    float(a[1] - a[0]),
                    frames.robot,
                    self.laser_offset_m,
                    file.range_decimals,
                ),
            )
        self._write("/cmd_vel", t, fx.twist(t, twist))
        self._record_fsm(t, behaviour, percept)
        self._record_events(t, world, behaviour)
        self._record_mapper(t, behaviour)
        self._record_path(t, pose)

    def _record_fsm(self, t: float, behaviour: Any, percept: Percept) -> None:
        state = str(behaviour.state)
        counts = behaviour.transition_counts
        # A fired transition shows as a count that went up since the last tick.
        for tid, n in counts.items():
            for _ in range(n - self._transitions.get(tid, 0)):
                self._log(
                    "/fsm/transitions", t, fx.INFO, f"{self._state} → {state}  [{tid}]", "fsm"
                )
        self._transitions = dict(counts)
        if state != self._state:
            self._log("/fsm/state", t, fx.INFO, f"{state} (drive {behaviour.drive})", "fsm")
            self._state = state
        minima = percept.extrema.minima
        situation = getattr(getattr(behaviour, "pico", None), "situation", None)
        self._write(
            "/fsm/status",
            t,
            fx.status(
                t,
                state,
                behaviour.drive,
                getattr(situation, "crossing", None),
                min((m.distance for m in minima), default=None),
            ),
        )

    def _record_events(self, t: float, world: Any, behaviour: Any) -> None:
        crossings = behaviour.crossings_log
        for c in crossings[self._crossings :]:
            self._log("/log", t, fx.INFO, f"crossing {c['type']}: take {c['choice']}", "mapper")
        self._crossings = len(crossings)
        contacts = world.collisions
        for c in contacts[self._contacts :]:
            x, y = _xy(c)
            self._log("/log", t, fx.WARNING, f"wall contact at ({x:.2f}, {y:.2f})", "sim")
        self._contacts = len(contacts)

    def _record_mapper(self, t: float, behaviour: Any) -> None:
        mapper = getattr(getattr(behaviour, "pico", None), "mapper", None)
        if mapper is None:
            return
        nodes = [list(map(int, n)) for n in mapper.nodes]
        if nodes != self._nodes:
            returning = bool(getattr(mapper, "returning", False))
            self._write("/mapper/nodes", t, fx.mapper_nodes(t, nodes, returning))
            self._nodes = nodes

    def _record_path(self, t: float, pose: Pose) -> None:
        p = self.params.path
        if not self._path or math.dist(self._path[-1], (pose.x, pose.y)) >= p.min_step_m:
            self._path.append((pose.x, pose.y))
        if t - self._path_t >= p.period_s:
            self._write_path(t, (pose.x, pose.y))

    def _write_path(self, t: float, current: tuple[float, float] | None = None) -> None:
        p = self.params.path
        points = self._path + ([current] if current and current != self._path[-1] else [])
        line = fx.line_strip(points, p.thickness_m, p.rgba)
        self._write(
            "/path", t, fx.scene_update(fx.entity(t, self.params.frames.map, "path", lines=[line]))
        )
        self._path_t = t

    # -- the end ------------------------------------------------------------------------------

    def finish(self, episode: Any = None) -> None:
        """The final path and the outcome (from ``episode``, a ``pico_fsm.run.Episode``), then the
        MCAP summary and index. Safe to call twice."""
        if self._finished:
            return
        self._finished = True
        try:
            t = max(self._t, float(getattr(episode, "sim_time_s", 0.0) or 0.0))
            if self._path:
                self._write_path(t)
            if episode is not None:
                level, text = _outcome(episode)
                self._log("/log", t, level, text, "run")
            self._writer.finish()
        finally:
            if self._owned is not None:
                self._owned.close()

    def __enter__(self) -> Recorder:
        return self

    def __exit__(self, *exc: object) -> None:
        self.finish()


def _xy(contact: Any) -> tuple[float, float]:
    if isinstance(contact, dict):
        return float(contact["x"]), float(contact["y"])
    return float(contact.x), float(contact.y)


def _outcome(episode: Any) -> tuple[int, str]:
    if episode.error:
        return fx.ERROR, f"run failed at t={episode.sim_time_s:.2f} s: {episode.error}"
    if episode.solved:
        return fx.INFO, f"solved: PICO is out at t={episode.sim_time_s:.2f} s"
    return fx.WARNING, f"not solved ({episode.reason}) at t={episode.sim_time_s:.2f} s"
