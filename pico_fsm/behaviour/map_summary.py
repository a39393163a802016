"""The map in the run summary: ``final_map``, ``final_map_poses`` and ``mapped_graph`` written
from the map a run drove with, and a replay plan read back from a summary file.

The keys are documented with the rest of the run summary in ``docs/``; the writer and the reader
live here so the two stay in step.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from pico_fsm.behaviour.mapping import CrossingMap
from pico_fsm.behaviour.replay import ReplayPlan
from pico_fsm.errors import InputError, Location

__all__ = ["MapSummary", "map_summary", "replay_from_summary"]

MapSummary = tuple[list[list[int]], list[list[float] | None], dict[str, Any] | None]


def map_summary(mapper: CrossingMap | None, out_at: tuple[float, float] | None) -> MapSummary:
    """The summary's ``final_map``, ``final_map_poses`` and ``mapped_graph`` of ``mapper``
    (none: empty). ``out_at`` (odometry x, y where PICO got out; None when it did not) ends the
    graph's exit edge; a replay's graph is the one it drove over."""
    if mapper is None:
        return [], [], None
    final_map = [list(map(int, n)) for n in mapper.nodes]
    poses = [
        None if p is None else [round(p[0], 3), round(p[1], 3), int(p[2])] for p in mapper.poses()
    ]
    graph = mapper.graph
    if graph is None:
        return final_map, poses, None
    if out_at is not None and graph.exit is None:
        graph.exit_at(out_at)
    return final_map, poses, graph.to_dict()


def replay_from_summary(path: str | Path) -> ReplayPlan:
    """A ReplayPlan from a ``pico-fsm run --json`` summary file (its ``final_map``, and its
    ``final_map_poses`` and ``mapped_graph`` when it has them)."""
    p = Path(path)
    try:
        data = json.loads(p.read_text(encoding="utf-8"))
    except OSError as exc:
        raise InputError(str(p), f"cannot read replay summary: {exc.strerror}") from None
    except json.JSONDecodeError as exc:
        raise InputError(Location(str(p), exc.lineno, exc.colno), f"not JSON: {exc.msg}") from None
    if not isinstance(data, dict) or not isinstance(data.get("final_map"), list):
        raise InputError(str(p), "expected a run summary with a 'final_map' list")
    try:
        return ReplayPlan(
            data["final_map"], data.get("final_map_poses"), graph=data.get("mapped_graph")
        )
    except (TypeError, ValueError) as exc:
        raise InputError(str(p), str(exc)) from None
