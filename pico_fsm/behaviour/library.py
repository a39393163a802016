"""PICO's library: every condition, action and controller of the seed behaviour, and the
``drive`` state key. Machine files use it with ``library: [pico_fsm.behaviour.library]``.
"""

from __future__ import annotations

from pico_fsm.behaviour import (  # noqa: F401
    actions,
    conditions,
    controllers,
    fallback,
    shortcut,
    signs,
    views,
)
from pico_fsm.behaviour.registry import DRIVE, DRIVE_VALUES, library

__all__ = ["DRIVE", "DRIVE_VALUES", "library"]
