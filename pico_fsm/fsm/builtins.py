"""Machine-level conditions that know about states, not about walls (the behaviour library's are in
``pico_fsm.behaviour``). The runtime keeps the bookkeeping they read in ``pico.memory``.
"""

from __future__ import annotations

from typing import Any

from pico_fsm.fsm.registry import StateName, condition

# pico.memory.extra key: the full name of the leaf state active before the current one.
PREVIOUS_STATE = "previous_state"


@condition("came_from")
def came_from(pico: Any, state: StateName) -> bool:
    """The previous active state was ``state`` (or inside it): returns to where PICO came from."""
    prev = str(pico.memory.extra.get(PREVIOUS_STATE, ""))
    return prev == state or prev.startswith(state + "_")
