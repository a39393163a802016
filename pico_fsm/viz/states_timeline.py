"""``states.png``: which state was active when, over simulated time.

One row per state: the Decision Making states on top (DriveSafe spans all its sub-states), the
Drive Safe sub-states below, one colour per Decision Making state; under them the Drive message
(1 drive, 0 stop and turn, 2 exit crossing) as a step line, and the crossings as marks.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

Interval = tuple[float, float]  # (start, duration), simulated seconds

PALETTE = [
    "tab:blue",
    "tab:orange",
    "tab:green",
    "tab:red",
    "tab:purple",
    "tab:brown",
    "tab:pink",
    "tab:gray",
    "tab:olive",
    "tab:cyan",
]


def state_intervals(
    times: Sequence[float], states: Sequence[str], end_t: float | None = None
) -> dict[str, list[Interval]]:
    """Runs of equal ``states`` as (start, duration); each run lasts until the next record (the
    last until ``end_t``, default its own time)."""
    out: dict[str, list[Interval]] = {}
    if not times:
        return out
    end = times[-1] if end_t is None else max(end_t, times[-1])
    start = 0
    for i in range(1, len(times) + 1):
        if i == len(times) or states[i] != states[start]:
            stop = times[i] if i < len(times) else end
            out.setdefault(states[start], []).append((times[start], stop - times[start]))
            start = i
    return out


def rows_of(states_seen: Sequence[str], spec: Any = None) -> tuple[list[str], list[str]]:
    """(Decision Making rows, sub-state rows as full names), in the spec's order when given
    (every state, visited or not), else in order of first appearance."""
    if spec is not None:
        names = [s.full_name for s in spec.iter_states()]
    else:
        names = list(dict.fromkeys(states_seen))
        names = list(dict.fromkeys([n.split("_", 1)[0] for n in names] + names))
    tops = [n for n in names if "_" not in n]
    subs = [n for n in names if "_" in n]
    return tops, subs


def timeline_figure(episode: Any, spec: Any = None) -> Figure:
    traj = episode.trajectory
    times = [r.t for r in traj]
    leaf = [r.state for r in traj]
    end_t = max(getattr(episode, "sim_time_s", 0.0) or 0.0, times[-1] if times else 0.0)
    tops, subs = rows_of(leaf, spec)
    by_leaf = state_intervals(times, leaf, end_t)
    by_top = state_intervals(times, [s.split("_", 1)[0] for s in leaf], end_t)
    colour = {name: PALETTE[i % len(PALETTE)] for i, name in enumerate(tops)}
    rows = tops + subs
    fig = Figure(figsize=(10, 1.2 + 0.32 * len(rows) + 1.0), layout="constrained")
    FigureCanvasAgg(fig)
    ax, ax_drive = fig.subplots(
        2, 1, sharex=True, height_ratios=[max(1, len(rows)), 2.5], squeeze=True
    )
    for y, name in enumerate(rows):
        spans = by_top.get(name, []) if name in tops else by_leaf.get(name, [])
        top = name.split("_", 1)[0]
        if spans:
            ax.broken_barh(spans, (y - 0.4, 0.8), color=colour.get(top, "0.5"), lw=0)
    if subs:
        ax.axhline(len(tops) - 0.5, color="0.5", lw=0.8)
    ax.set_yticks(range(len(rows)))
    ax.set_yticklabels([n if n in tops else "  " + n.replace("_", " › ") for n in rows])
    ax.set_ylim(len(rows) - 0.5, -0.5)
    ax.grid(axis="x", alpha=0.3)
    for c in getattr(episode, "crossings", []):
        for a in (ax, ax_drive):
            a.axvline(c["t"], color="tab:purple", lw=0.8, ls=":")
        ax.annotate(
            f"{c['type']}→{c['choice']}",
            (c["t"], -0.5),
            fontsize=6,
            rotation=90,
            va="top",
            ha="right",
            color="tab:purple",
            annotation_clip=False,
        )
    if times:
        ax_drive.step(times + [end_t], [r.drive for r in traj] + [traj[-1].drive], where="post")
    ax_drive.set_yticks([0, 1, 2])
    ax_drive.set_ylim(-0.3, 2.3)
    ax_drive.set_ylabel("drive")
    ax_drive.set_xlabel("simulated time [s]")
    ax_drive.set_xlim(0.0, max(end_t, 1e-3))
    verdict = "solved" if getattr(episode, "solved", False) else getattr(episode, "reason", "")
    ax.set_title(
        f"{getattr(episode, 'maze', '')} seed {getattr(episode, 'seed', '')}: active states"
        f" ({verdict}, {end_t:.1f} s)",
        fontsize=9,
    )
    return fig


def plot_states_timeline(episode: Any, path: str | Path, spec: Any = None) -> Path:
    """Write ``states.png`` of ``episode`` (its ``trajectory`` records) and return the path."""
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    timeline_figure(episode, spec).savefig(out, dpi=100)
    return out
