"""Import this to register every condition, action and controller of the behaviour library.

import pico_fsm.behaviour.library  # noqa: F401  (pico_fsm.fsm.registry does it for you)
"""

from __future__ import annotations

from pico_fsm.behaviour import actions, conditions, controllers

__all__ = ["actions", "conditions", "controllers"]
