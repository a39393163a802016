"""A process loads a machine (and its crossing patterns) once per file contents: an episode
reuses the last one's validated spec while its files read the same, and reads them again when
one changed; a fresh runner is not built twice by the episode it starts."""

from __future__ import annotations

import shutil
from pathlib import Path

from pico_fsm.behaviour.runtime import Behaviour, forget_loaded, load_crossings
from pico_fsm.config import parse_override
from pico_fsm.fsm.loader import load_machine
from pico_fsm.paths import MACHINES_DIR
from pico_fsm.run import Session, run_episode
from pico_fsm.sim.maze import load_maze


def _copy(tmp_path: Path) -> Path:
    out = tmp_path / "machines"
    shutil.copytree(MACHINES_DIR, out)
    return out


def test_an_unchanged_machine_is_loaded_once_and_an_edited_include_again(tmp_path) -> None:
    machines = _copy(tmp_path)
    root = machines / "decision_making.yaml"
    first = load_machine(root)
    assert load_machine(root) is first  # the same files, the same spec
    speed = parse_override("drive_safe.states.Normal.params.beta=2.5")
    tuned = load_machine(root, [speed])
    assert tuned is not first and load_machine(root, [speed]) is tuned
    # an included file edited: read again, and the edit is in the new spec
    drive_safe = machines / "drive_safe.yaml"
    text = drive_safe.read_text()
    assert "description:" in text
    drive_safe.write_text(text.replace("description:", "description: edited", 1))
    edited = load_machine(root)
    assert edited is not first
    assert edited.files == first.files
    forget_loaded()
    assert load_machine(root) is not edited  # forgotten: read again


def test_edited_crossing_patterns_are_read_again(tmp_path) -> None:
    machines = _copy(tmp_path)
    path = machines / "crossings.yaml"
    a, b = load_crossings(path), load_crossings(path)
    assert a is not b and a.spec is b.spec  # one validated file, a matcher each
    path.write_text(path.read_text() + "\n# edited\n")
    assert load_crossings(path).spec is not a.spec


def test_an_episode_does_not_build_a_fresh_runner_again_but_resets_a_used_one() -> None:
    session = Session.build(load_maze(MACHINES_DIR.parent / "mazes" / "corridor_left.yaml"))
    behaviour = session.behaviour
    built = behaviour.built
    first = run_episode(session, max_time_s=0.5)
    assert behaviour.built is built  # fresh from Session.build: not built again
    again = run_episode(session, max_time_s=0.5)
    assert behaviour.built is not built  # stepped: reset to a new machine
    assert again.states_visited == first.states_visited
    fresh = Behaviour.load()
    fresh.trigger("tick")
    assert not fresh.pristine
