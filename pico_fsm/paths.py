"""Where the bundled files live (the repository root of an editable install)."""

from __future__ import annotations

from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
MACHINES_DIR = ROOT / "machines"
MAZES_DIR = ROOT / "mazes"
SCENARIOS_DIR = MAZES_DIR / "scenarios"
DEFAULT_MAZE = MAZES_DIR / "emc2013.yaml"
