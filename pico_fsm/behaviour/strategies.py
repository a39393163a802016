"""Decision Making's exploration strategies: which unexplored opening to take at a crossing.

The seed: "it is easy to ... manipulate its choices by always making a specific turn or balancing
them". A strategy sees only the unexplored openings (code 1) of the current node, in the robot's
frame, and picks one; the Mapper handles backtracking when none is left.

    pick = make_strategy("balanced")
    pick.choose(("right", "left"))  # -> "right"
    pick.taken("right")             # the turn was made: stateful strategies learn from it

Names are the YAML's (``strategy: right_first``); an unknown name is a ``ValueError`` listing
the valid ones.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Protocol

import numpy as np

from pico_fsm.config import did_you_mean

STRATEGIES = ("right_first", "left_first", "straight_first", "first_exit", "balanced", "random")
SIDES = ("right", "ahead", "left")  # the choosable openings, counter-clockwise

_ORDERS = {
    "right_first": ("right", "ahead", "left"),  # a right-hand wall follower
    "left_first": ("left", "ahead", "right"),
    "straight_first": ("ahead", "right", "left"),
    # The seed's corridor challenge: leave by the first side exit, whichever side it is on.
    "first_exit": ("right", "left", "ahead"),
}


class Strategy(Protocol):
    name: str

    def choose(self, options: Sequence[str]) -> str: ...

    def taken(self, direction: str) -> None: ...


def _check_options(options: Sequence[str]) -> None:
    if not options:
        raise ValueError("no unexplored opening to choose from")
    bad = [o for o in options if o not in SIDES]
    if bad:
        raise ValueError(f"unknown direction(s) {bad}; expected some of {list(SIDES)}")


class FixedOrder:
    """Always the first open direction of a fixed preference order."""

    def __init__(self, name: str) -> None:
        self.name = name
        self.order = _ORDERS[name]

    def choose(self, options: Sequence[str]) -> str:
        _check_options(options)
        return next(d for d in self.order if d in options)

    def taken(self, direction: str) -> None:
        pass


class Balanced:
    """Keep the count of left and right turns balanced (the seed's "balancing them").

    The choice is the one that leaves ``|lefts - rights|`` smallest, so in a maze of mostly
    left/right options PICO alternates and keeps its general heading. Ties (balance 0, both sides
    open, ahead closed) go to the side opposite to the last turn; the very first tie goes right.
    """

    name = "balanced"

    def __init__(self) -> None:
        self.balance = 0  # lefts minus rights taken so far
        self.last_side: str | None = None

    def choose(self, options: Sequence[str]) -> str:
        _check_options(options)
        tie_first = "left" if self.last_side == "right" else "right"
        tie_rank = {"left": 1, "right": 1, "ahead": 0, tie_first: 0}

        def cost(d: str) -> tuple[int, int]:
            after = self.balance + {"left": 1, "right": -1, "ahead": 0}[d]
            return (abs(after), tie_rank[d])

        return min(options, key=cost)

    def taken(self, direction: str) -> None:
        if direction == "left":
            self.balance += 1
            self.last_side = "left"
        elif direction == "right":
            self.balance -= 1
            self.last_side = "right"


class Random:
    """Uniform over the open directions, drawn from the run's seeded Generator."""

    name = "random"

    def __init__(self, rng: np.random.Generator) -> None:
        self.rng = rng

    def choose(self, options: Sequence[str]) -> str:
        _check_options(options)
        ordered = [d for d in SIDES if d in options]  # draw order must not depend on the caller's
        return ordered[int(self.rng.integers(len(ordered)))]

    def taken(self, direction: str) -> None:
        pass


def check_strategy(name: str) -> str:
    """``name`` if it is a strategy, else ValueError naming the valid ones."""
    if name not in STRATEGIES:
        raise ValueError(
            f"unknown strategy '{name}'{did_you_mean(name, STRATEGIES)};"
            f" valid: {', '.join(STRATEGIES)}"
        )
    return name


def make_strategy(name: str, rng: np.random.Generator | None = None) -> Strategy:
    """A fresh strategy object; ``random`` needs the run's seeded Generator."""
    check_strategy(name)
    if name == "balanced":
        return Balanced()
    if name == "random":
        if rng is None:
            raise ValueError("strategy 'random' needs a seeded numpy Generator (rng=...)")
        return Random(rng)
    return FixedOrder(name)
