"""The seed's Detect Crossing node: crossing-type patterns from ``machines/crossings.yaml``.

    patterns = CrossingPatterns.load(MACHINES_DIR / "crossings.yaml")
    situation = patterns.match(percept, corridor_width_m=pico.memory.corridor_width_m)
    patterns.turn_complete(percept, "t_crossing", "left", corridor_width_m=...)

Each pattern is a list of *rules* over angular regions (degrees, 0 ahead, + left), tried in the
file's order; the first pattern whose ``match`` rules all hold is the situation. Its ``centre``
rules say when PICO is in the middle of the crossing (or its ``centre_or`` rules, a second way to
see it), and ``turn_complete`` holds one rule list per choice. One generic matcher: adding a
crossing type is a YAML edit.

Rule kinds (one per rule):

- ``minimum: [lo, hi]`` — some minimum of the averaged scan lies in the region, at a distance in
  ``distance`` (× corridor width). ``no_minimum`` — none does. These are the seed's rules.
- ``free: [lo, hi]`` — at least ``fraction`` of the beams in the sector read farther than
  ``beyond`` × width (or ``beyond_m`` metres): an opening. ``blocked`` — at least ``fraction``
  read within ``within`` × width: a wall.

Why free space for openings: the seed told crossing types apart by the positions of the minima
alone, but the corner minima of a side opening sit at ±135° in the middle of a crossing — at the
edge of the field of view — and far walls seen through an opening also make minima. A sector of
long averaged ranges is an unambiguous opening, so the *type* is told by free/blocked sectors,
while the *moments* (at the centre, turn complete) use the minima, which move fast and precisely.

Distances are relative to the corridor width PICO remembered (``remember_width``), so one file
serves 0.8 m and 1.2 m corridors; until one is known, ``defaults.corridor_width_m`` stands in.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

import numpy as np

from pico_fsm.behaviour.geometry import minima_in, sector
from pico_fsm.config import Doc, Override, apply_overrides, build, load_yaml
from pico_fsm.messages import Directions, Extremum, Percept, Situation

Direction = Literal["right", "ahead", "left", "back"]
RULE_KINDS = ("minimum", "no_minimum", "free", "blocked")
HOKUYO_FOV_RAD = (-math.radians(135.0), math.radians(135.0))


@dataclass(frozen=True)
class Defaults:
    corridor_width_m: float = field(default=1.0, metadata={"min": 0.1})  # until one is measured
    free_beyond: float = field(default=1.0, metadata={"min": 0.0})  # × width
    blocked_within: float = field(default=1.0, metadata={"min": 0.0})  # × width
    fraction: float = field(default=0.9, metadata={"min": 0.0, "max": 1.0})  # of a sector's beams
    minimum_distance: tuple[float, float] = (0.0, 1.2)  # × width: the minima a rule considers


@dataclass(frozen=True)
class Rule:
    """One condition on a region of the scan; exactly one of the four kinds is given."""

    minimum: tuple[float, float] | None = None  # deg
    no_minimum: tuple[float, float] | None = None  # deg
    free: tuple[float, float] | None = None  # deg
    blocked: tuple[float, float] | None = None  # deg
    distance: tuple[float, float] | None = None  # × width, for minimum / no_minimum
    beyond: float | None = field(default=None, metadata={"min": 0.0})  # × width, for free
    # for free, instead of beyond: metres, whatever the width (the outside of the maze is
    # farther than any room in it, however narrow the corridors)
    beyond_m: float | None = field(default=None, metadata={"min": 0.0})
    within: float | None = field(default=None, metadata={"min": 0.0})  # × width, for blocked
    fraction: float | None = field(default=None, metadata={"min": 0.0, "max": 1.0})

    # Cached: the matcher reads every rule every tick.
    @functools.cached_property
    def kind(self) -> str:
        return next(k for k in RULE_KINDS if getattr(self, k) is not None)

    @functools.cached_property
    def region_deg(self) -> tuple[float, float]:
        region = getattr(self, self.kind)
        assert region is not None
        return region

    @functools.cached_property
    def region_rad(self) -> tuple[float, float]:
        return math.radians(self.region_deg[0]), math.radians(self.region_deg[1])


@dataclass(frozen=True)
class Pattern:
    name: str
    openings: tuple[Direction, ...]  # the ways out, in the robot's frame on arrival
    code: tuple[int, int, int, int] | None = None  # the mapper's [current, right, ahead, left]
    crossing: bool = True  # false: not a decision point (corridor, open space)
    match: tuple[Rule, ...] = ()
    centre: tuple[Rule, ...] = ()  # empty: never "at the centre"
    # or these: a second way to see the centre, where the first one's minima may be missing
    centre_or: tuple[Rule, ...] = ()
    turn_complete: dict[str, tuple[Rule, ...]] = field(default_factory=dict)  # choice -> rules


@dataclass(frozen=True)
class CrossingsFile:
    defaults: Defaults = Defaults()
    patterns: tuple[Pattern, ...] = ()


def _check_rule(rule: Rule, doc: Doc, path: tuple, fov_deg: tuple[float, float]) -> None:
    kinds = [k for k in RULE_KINDS if getattr(rule, k) is not None]
    if len(kinds) != 1:
        given = f"got {', '.join(kinds)}" if kinds else "got none"
        raise doc.error(path, f"a rule needs exactly one of {', '.join(RULE_KINDS)} ({given})")
    kind = kinds[0]
    lo, hi = getattr(rule, kind)
    where = (*path, kind)
    if not lo < hi:
        raise doc.error(where, f"region [{lo:g}, {hi:g}]: the first angle must be the smaller")
    if lo < fov_deg[0] - 1e-9 or hi > fov_deg[1] + 1e-9:
        raise doc.error(
            where,
            f"region [{lo:g}, {hi:g}]° lies outside the laser's field of view "
            f"[{fov_deg[0]:.1f}, {fov_deg[1]:.1f}]°",
        )
    if rule.distance is not None:
        if kind not in ("minimum", "no_minimum"):
            raise doc.error((*path, "distance"), f"'distance' applies to minimum rules, not {kind}")
        if not 0.0 <= rule.distance[0] <= rule.distance[1]:
            raise doc.error(
                (*path, "distance"), "distance must be [low, high] with 0 <= low <= high"
            )
    if rule.beyond is not None and rule.beyond_m is not None:
        raise doc.error((*path, "beyond_m"), "give 'beyond' (× width) or 'beyond_m', not both")
    for key, kind_ok in (("beyond", "free"), ("beyond_m", "free"), ("within", "blocked")):
        if getattr(rule, key) is not None and kind != kind_ok:
            raise doc.error((*path, key), f"'{key}' applies to {kind_ok} rules, not {kind}")
    if rule.fraction is not None and kind not in ("free", "blocked"):
        raise doc.error(
            (*path, "fraction"), f"'fraction' applies to free/blocked rules, not {kind}"
        )


def _check(spec: CrossingsFile, doc: Doc, fov_deg: tuple[float, float]) -> None:
    if not spec.patterns:
        raise doc.error(("patterns",) if "patterns" in (doc.data or {}) else (), "no patterns")
    lo, hi = spec.defaults.minimum_distance
    if not 0.0 <= lo <= hi:
        raise doc.error(("defaults", "minimum_distance"), "must be [low, high], 0 <= low <= high")
    seen: set[str] = set()
    for i, p in enumerate(spec.patterns):
        path = ("patterns", i)
        if p.name in seen:
            raise doc.error((*path, "name"), f"duplicate pattern '{p.name}'")
        seen.add(p.name)
        if not p.match:
            raise doc.error(path, f"pattern '{p.name}' has no 'match' rules")
        if p.code is not None and (p.code[0] != 3 or any(v not in (0, 1) for v in p.code[1:])):
            raise doc.error((*path, "code"), "code is [3, right, ahead, left] with 0 wall, 1 open")
        for section in ("match", "centre", "centre_or"):
            for j, rule in enumerate(getattr(p, section)):
                _check_rule(rule, doc, (*path, section, j), fov_deg)
        for choice, rules in p.turn_complete.items():
            where = (*path, "turn_complete", choice)
            if choice not in Directions:
                raise doc.error(
                    where, f"unknown choice '{choice}'; expected one of {list(Directions)}"
                )
            if choice not in p.openings:
                raise doc.error(where, f"'{choice}' is not among the openings of '{p.name}'")
            for j, rule in enumerate(rules):
                _check_rule(rule, doc, (*where, j), fov_deg)


class CrossingPatterns:
    """The loaded patterns and the one generic matcher over them."""

    def __init__(self, spec: CrossingsFile, file: str = "<crossings>") -> None:
        self.spec = spec
        self.file = file
        self._by_name = {p.name: p for p in spec.patterns}
        self._table = _RuleTable(spec)
        self._last: tuple[Percept, float, list[bool]] | None = None
        self._situations: dict[tuple[int, bool], Situation] = {}

    @classmethod
    def load(
        cls,
        path: str | Path,
        overrides: Iterable[Override] = (),
        fov_rad: tuple[float, float] = HOKUYO_FOV_RAD,
    ) -> CrossingPatterns:
        """Read and validate a crossings file. Raises InputError (file:line:col).

        ``fov_rad`` is the laser's usable field of view (default the Hokuyo's ±135°): every
        region must lie inside it, or it could never be seen.
        """
        doc = load_yaml(path)
        apply_overrides(doc, list(overrides), Path(path).stem)
        return cls.from_doc(doc, fov_rad)

    @classmethod
    def from_doc(cls, doc: Doc, fov_rad: tuple[float, float] = HOKUYO_FOV_RAD) -> CrossingPatterns:
        spec = build(CrossingsFile, doc)
        _check(spec, doc, (math.degrees(fov_rad[0]), math.degrees(fov_rad[1])))
        return cls(spec, doc.file)

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(p.name for p in self.spec.patterns)

    def pattern(self, name: str) -> Pattern | None:
        return self._by_name.get(name)

    def width(self, corridor_width_m: float | None) -> float:
        if corridor_width_m is None or not corridor_width_m > 0.0:
            return self.spec.defaults.corridor_width_m
        return float(corridor_width_m)

    def holds(self, rule: Rule, percept: Percept, width_m: float) -> bool:
        """Whether one rule holds on this percept, distances scaled by ``width_m``."""
        i = self._table.index.get(id(rule))
        if i is None:  # not one of the file's rules
            return self.holds_one(rule, percept, width_m)
        return self._evaluated(percept, width_m)[i]

    def _evaluated(self, percept: Percept, width_m: float) -> list[bool]:
        """Every rule of the file on this percept at this width (once per percept and width:
        the matcher, the centre and turn-complete rules of one tick share it)."""
        last = self._last
        if last is not None and last[0] is percept and last[1] == width_m:
            return last[2]
        ranges = np.ascontiguousarray(percept.ranges, dtype=float)
        angles = np.asarray(percept.angles, dtype=float)
        result = self._table.evaluate(percept.extrema.minima, ranges, angles, width_m, self._sector)
        self._last = (percept, width_m, result)
        return result

    def holds_one(self, rule: Rule, percept: Percept, width_m: float) -> bool:
        """:meth:`holds` of one rule by itself (the reference of the rule table's kernel)."""
        d = self.spec.defaults
        lo, hi = rule.region_rad
        kind = rule.kind
        if kind in ("minimum", "no_minimum"):
            dlo, dhi = rule.distance if rule.distance is not None else d.minimum_distance
            found = minima_in(percept.extrema.minima, lo, hi, dlo * width_m, dhi * width_m)
            return bool(found) == (kind == "minimum")
        fraction = d.fraction if rule.fraction is None else rule.fraction
        free_ranges, blocked_ranges, angles = self._sector_arrays(percept)
        beams = self._sector(angles, lo, hi)
        if kind == "free":
            if rule.beyond_m is not None:
                beyond_m = rule.beyond_m
            else:
                beyond_m = (d.free_beyond if rule.beyond is None else rule.beyond) * width_m
            # geometry.fraction_beyond over the sector, its slice looked up once per scanner
            values = free_ranges[beams]
            share = float(np.count_nonzero(values > beyond_m)) / values.size if values.size else 0.0
            return share >= fraction
        within = d.blocked_within if rule.within is None else rule.within
        values = blocked_ranges[beams]
        limit = within * width_m
        share = float(np.count_nonzero(values <= limit)) / values.size if values.size else 0.0
        return share >= fraction

    def _sector(self, angles: np.ndarray, lo_rad: float, hi_rad: float) -> slice:
        """``geometry.sector`` of a rule's region, computed once per scanner geometry (every
        tick passes the pipeline's same angles array)."""
        if getattr(self, "_slices_angles", None) is not angles:
            self._slices_angles = angles
            self._slices: dict[tuple[float, float], slice] = {}
        key = (lo_rad, hi_rad)
        beams = self._slices.get(key)
        if beams is None:
            beams = self._slices[key] = sector(angles, lo_rad, hi_rad)
        return beams

    def _sector_arrays(self, percept: Percept) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The percept's ranges prepared for free/blocked rules, once per percept (every rule
        of every pattern reads them): NaN is neither open space nor a wall."""
        cached = getattr(self, "_sectors", None)
        if cached is not None and cached[0] is percept:
            return cached[1]
        ranges = np.asarray(percept.ranges, dtype=float)
        nan = np.isnan(ranges)
        if nan.any():  # (the pipeline's ranges are finite: this is for hand-made percepts)
            ranges = np.where(nan, -1.0, ranges)
        negative = ranges < 0.0
        blocked = np.where(negative, np.inf, ranges) if negative.any() else ranges
        arrays = (ranges, blocked, np.asarray(percept.angles, float))
        self._sectors = (percept, arrays)
        return arrays

    def all_hold(self, rules: Sequence[Rule], percept: Percept, width_m: float) -> bool:
        return all(self.holds(r, percept, width_m) for r in rules)

    def match(self, percept: Percept, corridor_width_m: float | None = None) -> Situation:
        """The first pattern whose ``match`` rules hold, as a Situation (empty if none does)."""
        held = self._evaluated(percept, self.width(corridor_width_m))
        for i, (match, centre, centre_or) in enumerate(self._table.sections):
            if not _all(held, match):
                continue
            p = self.spec.patterns[i]
            at_centre = p.crossing and (
                (bool(centre) and _all(held, centre))
                or (bool(centre_or) and _all(held, centre_or))
            )
            key = (i, at_centre)
            situation = self._situations.get(key)
            if situation is None:  # (a frozen value: each outcome is built once)
                situation = self._situations[key] = Situation(
                    crossing=p.name,
                    openings=frozenset(p.openings),
                    at_centre=at_centre,
                    code=p.code,
                )
            return situation
        return _NO_SITUATION

    def has_turn_rules(self, crossing: str | None, choice: str | None) -> bool:
        p = self._by_name.get(crossing or "")
        return p is not None and bool(p.turn_complete.get(choice or ""))

    def turn_complete(
        self,
        percept: Percept,
        crossing: str | None,
        choice: str | None,
        corridor_width_m: float | None = None,
    ) -> bool:
        """The crossing's turn-complete rules for ``choice`` hold (False when it has none)."""
        p = self._by_name.get(crossing or "")
        rules = p.turn_complete.get(choice or "") if p is not None else None
        if not rules:
            return False
        return self.all_hold(rules, percept, self.width(corridor_width_m))

    def codes(self) -> Mapping[str, tuple[int, int, int, int] | None]:
        return {p.name: p.code for p in self.spec.patterns}


_NO_SITUATION = Situation()


def _all(held: list[bool], rows: tuple[int, ...]) -> bool:
    return all(map(held.__getitem__, rows))  # (no generator frame per rule)


_KINDS = {"minimum": 0, "no_minimum": 1, "free": 2, "blocked": 3}


class _RuleTable:
    """Every rule of a crossings file in arrays, evaluated all at once by one compiled kernel
    (``perception._kernels.rules_kernel``) with the arithmetic of
    :meth:`CrossingPatterns.holds_one`: a tick matches all patterns from one call instead of a
    numpy reduction per rule. Rules are pure reads of the percept, so evaluating those the
    first-match order would skip changes nothing."""

    def __init__(self, spec: CrossingsFile) -> None:
        self.defaults = spec.defaults
        self.rules: list[Rule] = []
        self.index: dict[int, int] = {}  # id(rule) -> its row (the spec holds every rule)

        def rows(rules: Iterable[Rule]) -> tuple[int, ...]:
            out = []
            for rule in rules:
                if id(rule) not in self.index:
                    self.index[id(rule)] = len(self.rules)
                    self.rules.append(rule)
                out.append(self.index[id(rule)])
            return tuple(out)

        self.sections = [(rows(p.match), rows(p.centre), rows(p.centre_or)) for p in spec.patterns]
        for p in spec.patterns:
            for rules in p.turn_complete.values():
                rows(rules)
        d = self.defaults
        self.kind = [_KINDS[r.kind] for r in self.rules]
        self.fraction = [d.fraction if r.fraction is None else r.fraction for r in self.rules]
        self._widths: dict[float, np.ndarray] = {}
        self._rows: tuple[np.ndarray, int, np.ndarray] | None = None

    def limits(self, width_m: float) -> np.ndarray:
        """(lo, hi, low, high, fraction) of every rule at this width: its region (rad); a
        minimum's distance band, a free rule's ``beyond`` and a blocked rule's ``within`` (in
        ``low``), scaled as ``holds_one`` scales them; the share of beams a sector needs."""
        cached = self._widths.get(width_m)
        if cached is not None:
            return cached
        d = self.defaults
        table = []
        for r, fraction in zip(self.rules, self.fraction, strict=True):
            if r.kind in ("minimum", "no_minimum"):
                dlo, dhi = r.distance if r.distance is not None else d.minimum_distance
                low, high = dlo * width_m, dhi * width_m
            elif r.kind == "free":
                if r.beyond_m is not None:
                    low = r.beyond_m
                else:
                    low = (d.free_beyond if r.beyond is None else r.beyond) * width_m
                high = 0.0
            else:
                low = (d.blocked_within if r.within is None else r.within) * width_m
                high = 0.0
            table.append((*r.region_rad, low, high, fraction))
        if len(self._widths) > 64:  # (the remembered width changes rarely; bounded anyway)
            self._widths.clear()
        cached = self._widths[width_m] = np.array(table, dtype=float).reshape(-1, 5)
        return cached

    def evaluate(
        self,
        minima: Sequence[Extremum],
        ranges: np.ndarray,
        angles: np.ndarray,
        width_m: float,
        sector_of: Callable[[np.ndarray, float, float], slice],
    ) -> list[bool]:
        from pico_fsm.perception._kernels import rules_kernel

        rows = self._rows
        n = len(ranges)
        if rows is None or rows[0] is not angles or rows[1] != n:
            table = []
            for r, kind in zip(self.rules, self.kind, strict=True):
                beams = sector_of(angles, *r.region_rad)
                # (a slice past the end of a short hand-made scan holds fewer beams)
                stop = min(beams.stop, n)
                table.append((kind, min(beams.start, stop), stop))
            rows = self._rows = (angles, n, np.array(table, dtype=np.int64).reshape(-1, 3))
        held = rules_kernel(rows[2], self.limits(width_m), ranges, minima_table(minima))
        return held.tolist()


def minima_table(minima: Sequence[Extremum]) -> np.ndarray:
    """(angles, distances) of these minima, a 2 × n array."""
    return np.array([[m.angle for m in minima], [m.distance for m in minima]], dtype=float).reshape(
        2, len(minima)
    )


def usable_fov_rad(
    angle_min: float,
    angle_increment: float,
    beams: int,
    ignore_first: int = 0,
    ignore_last: int = 0,
) -> tuple[float, float]:
    """The field of view perception actually uses, from the scan geometry and ignored beams."""
    return (
        angle_min + angle_increment * ignore_first,
        angle_min + angle_increment * (beams - 1 - ignore_last),
    )
