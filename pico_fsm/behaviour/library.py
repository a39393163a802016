"""PICO's library: every condition, action and controller of the seed behaviour, and the
``drive`` state key. Machine files use it with ``library: [pico_fsm.behaviour.library]``.
"""

from __future__ import annotations

from pico_fsm.behaviour import actions, conditions, controllers, shortcut, signs, views  # noqa: F401
from pico_fsm.behaviour.registry import DRIVE, DRIVE_VALUES, library

__all__ = ["DRIVE", "DRIVE_VALUES", "library"]
