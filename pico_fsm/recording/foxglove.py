"""Foxglove message shapes: JSON schemas (``jsonschema`` encoding) and the payloads that fill them.

Foxglove recognises its well-known messages by schema *name* (``foxglove.LaserScan``…); the JSON
schema says the fields and types. The schemas here are written out for exactly the fields we fill,
with the same names, types and required keys as Foxglove's published ones, so Foxglove's panels
(3D, Log, Raw Messages, Plot, State Transitions) open the file with no ROS installed.

Every builder is a pure function returning a plain dict ready for ``json.dumps``; times are
simulated seconds, written as ``{"sec", "nsec"}``.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np

from pico_fsm.messages import Pose, Twist
from pico_fsm.sim.maze import Rect

JSON = dict[str, Any]

# foxglove.LogLevel
DEBUG, INFO, WARNING, ERROR = 1, 2, 3, 4
# foxglove.LinePrimitive type
LINE_STRIP = 0

# -- schema pieces ------------------------------------------------------------------------------


def _obj(title: str | None, props: dict[str, JSON], required: Iterable[str] | None = None) -> JSON:
    out: JSON = {"type": "object", "properties": props}
    if title:
        out["title"] = title
    out["required"] = list(props) if required is None else list(required)
    return out


def _num() -> JSON:
    return {"type": "number"}


def _arr(items: JSON) -> JSON:
    return {"type": "array", "items": items}


def _enum(title: str, names: Sequence[str]) -> JSON:
    # Foxglove reads an integer enum as ``oneOf`` constants (a bare ``enum`` has no type for it).
    return {"title": title, "oneOf": [{"title": n, "const": i} for i, n in enumerate(names)]}


def _time_schema() -> JSON:
    return _obj(
        "time",
        {
            "sec": {"type": "integer", "minimum": 0},
            "nsec": {"type": "integer", "minimum": 0, "maximum": 999_999_999},
        },
        required=(),
    )


def _duration_schema() -> JSON:
    return _obj(
        "duration",
        {"sec": {"type": "integer"}, "nsec": {"type": "integer", "minimum": 0}},
        required=(),
    )


def _xyz(title: str) -> JSON:
    return _obj(title, {"x": _num(), "y": _num(), "z": _num()})


def _quat() -> JSON:
    return _obj("foxglove.Quaternion", {"x": _num(), "y": _num(), "z": _num(), "w": _num()})


def _pose_schema() -> JSON:
    return _obj("foxglove.Pose", {"position": _xyz("foxglove.Vector3"), "orientation": _quat()})


def _color_schema() -> JSON:
    return _obj("foxglove.Color", {"r": _num(), "g": _num(), "b": _num(), "a": _num()})


def _cube_schema() -> JSON:
    return _obj(
        "foxglove.CubePrimitive",
        {"pose": _pose_schema(), "size": _xyz("foxglove.Vector3"), "color": _color_schema()},
    )


def _cylinder_schema() -> JSON:
    return _obj(
        "foxglove.CylinderPrimitive",
        {
            "pose": _pose_schema(),
            "size": _xyz("foxglove.Vector3"),
            "bottom_scale": _num(),
            "top_scale": _num(),
            "color": _color_schema(),
        },
    )


def _arrow_schema() -> JSON:
    return _obj(
        "foxglove.ArrowPrimitive",
        {
            "pose": _pose_schema(),
            "shaft_length": _num(),
            "shaft_diameter": _num(),
            "head_length": _num(),
            "head_diameter": _num(),
            "color": _color_schema(),
        },
    )


def _line_schema() -> JSON:
    return _obj(
        "foxglove.LinePrimitive",
        {
            "type": _enum("foxglove.LineType", ("LINE_STRIP", "LINE_LOOP", "LINE_LIST")),
            "pose": _pose_schema(),
            "thickness": _num(),
            "scale_invariant": {"type": "boolean"},
            "points": _arr(_xyz("foxglove.Point3")),
            "color": _color_schema(),
            "colors": _arr(_color_schema()),
            "indices": _arr({"type": "integer", "minimum": 0}),
        },
    )


# Entity primitives we never fill still have to be present (Foxglove's schema requires them).
_UNUSED_PRIMITIVES = ("spheres", "triangles", "texts", "models")


def _entity_schema() -> JSON:
    props: JSON = {
        "timestamp": _time_schema(),
        "frame_id": {"type": "string"},
        "id": {"type": "string"},
        "lifetime": _duration_schema(),
        "frame_locked": {"type": "boolean"},
        "metadata": _arr(
            _obj("foxglove.KeyValuePair", {"key": {"type": "string"}, "value": {"type": "string"}})
        ),
        "arrows": _arr(_arrow_schema()),
        "cubes": _arr(_cube_schema()),
        "cylinders": _arr(_cylinder_schema()),
        "lines": _arr(_line_schema()),
    }
    for name in _UNUSED_PRIMITIVES:
        props[name] = _arr(_obj(None, {}))
    return _obj("foxglove.SceneEntity", props)


def schemas() -> dict[str, JSON]:
    """Schema name -> JSON schema of every message type a recording holds."""
    t = _time_schema()
    return {
        "foxglove.LaserScan": _obj(
            "foxglove.LaserScan",
            {
                "timestamp": t,
                "frame_id": {"type": "string"},
                "pose": _pose_schema(),
                "start_angle": _num(),
                "end_angle": _num(),
                "ranges": _arr(_num()),
                "intensities": _arr(_num()),
            },
        ),
        "foxglove.FrameTransform": _obj(
            "foxglove.FrameTransform",
            {
                "timestamp": t,
                "parent_frame_id": {"type": "string"},
                "child_frame_id": {"type": "string"},
                "translation": _xyz("foxglove.Vector3"),
                "rotation": _quat(),
            },
        ),
        "foxglove.SceneUpdate": _obj(
            "foxglove.SceneUpdate",
            {
                "deletions": _arr(
                    _obj(
                        "foxglove.SceneEntityDeletion",
                        {
                            "timestamp": t,
                            "type": _enum(
                                "foxglove.SceneEntityDeletionType", ("MATCHING_ID", "ALL")
                            ),
                            "id": {"type": "string"},
                        },
                    )
                ),
                "entities": _arr(_entity_schema()),
            },
        ),
        "foxglove.Log": _obj(
            "foxglove.Log",
            {
                "timestamp": t,
                "level": _enum(
                    "foxglove.LogLevel", ("UNKNOWN", "DEBUG", "INFO", "WARNING", "ERROR", "FATAL")
                ),
                "message": {"type": "string"},
                "name": {"type": "string"},
                "file": {"type": "string"},
                "line": {"type": "integer", "minimum": 0},
            },
        ),
        "pico_fsm.Twist": _obj(
            "pico_fsm.Twist",
            {"timestamp": t, "linear": _xyz("Vector3"), "angular": _xyz("Vector3")},
        ),
        "pico_fsm.MapperNodes": _obj(
            "pico_fsm.MapperNodes",
            {
                "timestamp": t,
                "nodes": _arr(_arr({"type": "integer", "minimum": 0, "maximum": 4})),
                "returning": {"type": "boolean"},
            },
        ),
        "pico_fsm.Status": _obj(
            "pico_fsm.Status",
            {
                "timestamp": t,
                "state": {"type": "string"},
                "drive": {"type": "integer"},
                "crossing": {"type": "string"},  # "" when no crossing pattern matches
                "min_range_m": _num(),  # absent when the scan has no minimum
            },
            required=("timestamp", "state", "drive", "crossing"),
        ),
    }


# -- payload pieces -----------------------------------------------------------------------------


def stamp(t_s: float) -> JSON:
    """Simulated seconds as a Foxglove ``time``."""
    ns = to_ns(t_s)
    return {"sec": ns // 1_000_000_000, "nsec": ns % 1_000_000_000}


def to_ns(t_s: float) -> int:
    """Simulated seconds as integer nanoseconds (MCAP's log_time); never negative."""
    return max(0, round(t_s * 1e9))


def vec(x: float = 0.0, y: float = 0.0, z: float = 0.0) -> JSON:
    return {"x": float(x), "y": float(y), "z": float(z)}


def yaw_quat(yaw_rad: float) -> JSON:
    """A rotation about +z (the map is planar)."""
    h = 0.5 * yaw_rad
    return {"x": 0.0, "y": 0.0, "z": math.sin(h), "w": math.cos(h)}


def pose(x: float = 0.0, y: float = 0.0, z: float = 0.0, yaw_rad: float = 0.0) -> JSON:
    return {"position": vec(x, y, z), "orientation": yaw_quat(yaw_rad)}


def color(rgba: Sequence[float]) -> JSON:
    r, g, b, a = (float(v) for v in rgba)
    return {"r": r, "g": g, "b": b, "a": a}


def finite_ranges(ranges: np.ndarray, decimals: int) -> list[float]:
    """Ranges as JSON numbers: JSON has no NaN/inf, so a beam without a reading becomes 0 (at the
    scan origin, inside the robot, where Foxglove draws nothing useful to confuse)."""
    r = np.asarray(ranges, dtype=float)
    r = np.where(np.isfinite(r), r, 0.0)
    return np.round(r, decimals).tolist()


def laser_scan(
    t_s: float,
    ranges: np.ndarray,
    angle_min_rad: float,
    angle_increment_rad: float,
    frame_id: str,
    offset_x_m: float = 0.0,
    decimals: int = 4,
) -> JSON:
    n = int(np.asarray(ranges).shape[0])
    return {
        "timestamp": stamp(t_s),
        "frame_id": frame_id,
        "pose": pose(offset_x_m),
        "start_angle": float(angle_min_rad),
        "end_angle": float(angle_min_rad + angle_increment_rad * max(n - 1, 0)),
        "ranges": finite_ranges(ranges, decimals),
        "intensities": [],
    }


def frame_transform(t_s: float, p: Pose, parent: str, child: str) -> JSON:
    return {
        "timestamp": stamp(t_s),
        "parent_frame_id": parent,
        "child_frame_id": child,
        "translation": vec(p.x, p.y),
        "rotation": yaw_quat(p.yaw),
    }


def entity(
    t_s: float, frame_id: str, entity_id: str, frame_locked: bool = False, **prims: Any
) -> JSON:
    out: JSON = {
        "timestamp": stamp(t_s),
        "frame_id": frame_id,
        "id": entity_id,
        "lifetime": {"sec": 0, "nsec": 0},  # 0: stays until replaced
        "frame_locked": frame_locked,
        "metadata": [],
    }
    for name in ("arrows", "cubes", "cylinders", "lines", *_UNUSED_PRIMITIVES):
        out[name] = list(prims.pop(name, []))
    if prims:
        raise TypeError(f"unknown primitive list(s): {sorted(prims)}")
    return out


def scene_update(*entities: JSON) -> JSON:
    return {"deletions": [], "entities": list(entities)}


def wall_cubes(walls: Iterable[Rect], height_m: float, rgba: Sequence[float]) -> list[JSON]:
    """One cube per wall block, standing on the floor (z = 0)."""
    c = color(rgba)
    return [
        {
            "pose": pose(0.5 * (w.x0 + w.x1), 0.5 * (w.y0 + w.y1), 0.5 * height_m),
            "size": vec(w.x1 - w.x0, w.y1 - w.y0, height_m),
            "color": c,
        }
        for w in walls
    ]


def line_strip(
    points: Iterable[tuple[float, float]],
    thickness_m: float,
    rgba: Sequence[float],
    z_m: float = 0.0,
) -> JSON:
    return {
        "type": LINE_STRIP,
        "pose": pose(),
        "thickness": float(thickness_m),
        "scale_invariant": False,
        "points": [vec(x, y, z_m) for x, y in points],
        "color": color(rgba),
        "colors": [],
        "indices": [],
    }


def robot_body(
    radius_m: float, height_m: float, rgba: Sequence[float], heading_rgba: Sequence[float]
) -> JSON:
    """PICO as a disc with a heading arrow, in its own frame (so it follows the transform)."""
    return {
        "cylinders": [
            {
                "pose": pose(z=0.5 * height_m),
                "size": vec(2 * radius_m, 2 * radius_m, height_m),
                "bottom_scale": 1.0,
                "top_scale": 1.0,
                "color": color(rgba),
            }
        ],
        "arrows": [
            {
                "pose": pose(z=height_m),
                "shaft_length": radius_m,
                "shaft_diameter": 0.2 * radius_m,
                "head_length": 0.5 * radius_m,
                "head_diameter": 0.4 * radius_m,
                "color": color(heading_rgba),
            }
        ],
    }


def log(t_s: float, level: int, message: str, name: str) -> JSON:
    return {
        "timestamp": stamp(t_s),
        "level": int(level),
        "message": message,
        "name": name,
        "file": "",
        "line": 0,
    }


def twist(t_s: float, tw: Twist) -> JSON:
    return {
        "timestamp": stamp(t_s),
        "linear": vec(tw.linear_x, tw.linear_y),
        "angular": vec(z=tw.angular_z),
    }


def mapper_nodes(t_s: float, nodes: Sequence[Sequence[int]], returning: bool) -> JSON:
    return {
        "timestamp": stamp(t_s),
        "nodes": [[int(v) for v in n] for n in nodes],
        "returning": bool(returning),
    }


def status(
    t_s: float, state: str, drive: int, crossing: str | None, min_range_m: float | None
) -> JSON:
    out: JSON = {
        "timestamp": stamp(t_s),
        "state": state,
        "drive": int(drive),
        "crossing": crossing or "",
    }
    if min_range_m is not None and math.isfinite(min_range_m):
        out["min_range_m"] = float(min_range_m)
    return out
