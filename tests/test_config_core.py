"""The config core: YAML with marks, dataclass validation, --set overrides, CLI error lines."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import pytest

from pico_fsm.cli import main
from pico_fsm.config import apply_overrides, build, load_yaml, load_yaml_text, parse_override
from pico_fsm.errors import InputError


@dataclass(frozen=True)
class Window:
    size: int = field(default=21, metadata={"min": 1, "odd": True})
    gain: float = 1.0
    mode: Literal["mean", "median"] = "mean"


@dataclass(frozen=True)
class Params:
    smoothing: Window = Window()
    band_m: tuple[float, float] = (0.3, 1.0)


def _error(text: str) -> str:
    with pytest.raises(InputError) as info:
        build(Params, load_yaml_text(text, "p.yaml"))
    return str(info.value)


def test_valid_file_builds_frozen_dataclass_with_defaults() -> None:
    params = build(Params, load_yaml_text("smoothing:\n  gain: 2\n", "p.yaml"))
    assert params == Params(smoothing=Window(gain=2.0))
    with pytest.raises(AttributeError):
        params.smoothing.gain = 3.0  # type: ignore[misc]


def test_unknown_key_names_line_column_and_suggestion() -> None:
    assert _error("smoothing:\n  sise: 3\n") == (
        "p.yaml:2:3: unknown key 'sise' (did you mean 'size'?)"
    )


def test_wrong_type_bounds_and_literal_are_located() -> None:
    assert _error("smoothing:\n  gain: fast\n").startswith("p.yaml:2:3: expected a number")
    assert _error("smoothing:\n  size: 4\n") == "p.yaml:2:3: must be odd, got 4"
    assert _error("smoothing:\n  size: 0\n") == "p.yaml:2:3: must be >= 1, got 0"
    assert "did you mean 'median'" in _error("smoothing:\n  mode: medain\n")
    assert "list of 2" in _error("band_m: [1, 2, 3]\n")


def test_malformed_yaml_and_boolean_keys_are_one_line_errors() -> None:
    assert _error("smoothing: [1,\n").startswith("p.yaml:")
    assert _error("on: 1\n") == (
        """p.yaml:1:1: key 'on' reads as a boolean in YAML; quote it: '"on"'"""
    )
    assert _error("a: 1\na: 2\n") == "p.yaml:2:1: duplicate key 'a'"


def test_missing_file_is_an_input_error(tmp_path) -> None:
    with pytest.raises(InputError, match="no such file"):
        load_yaml(tmp_path / "absent.yaml")


def test_set_override_changes_a_value_and_list_elements_by_name() -> None:
    doc = load_yaml_text("states:\n  - name: Normal\n    params: {beta: 1.0}\n", "d.yaml")
    apply_overrides(doc, [parse_override("drive_safe.states.Normal.params.beta=2.5")], "drive_safe")
    assert doc.data["states"][0]["params"]["beta"] == 2.5
    other = parse_override("perception.smoothing.size=31")
    apply_overrides(doc, [other], "drive_safe")  # meant for another file: untouched
    assert "smoothing" not in doc.data


def test_set_override_errors_name_the_option() -> None:
    with pytest.raises(InputError, match="expected KEY=VALUE"):
        parse_override("perception.smoothing")
    doc = load_yaml_text("states:\n  - name: Normal\n", "d.yaml")
    with pytest.raises(InputError, match="did you mean 'Normal'"):
        apply_overrides(doc, [parse_override("drive_safe.states.Normall.x=1")], "drive_safe")


def test_cli_usage_error_exits_2(capsys) -> None:
    assert main(["no-such-command"]) == 2


def test_input_errors_survive_pickling_across_processes() -> None:
    import pickle

    from pico_fsm.errors import InputErrors, Location

    err = InputError(Location("m.yaml", 3, 5), "unknown key 'x'")
    back = pickle.loads(pickle.dumps(err))
    assert str(back) == "m.yaml:3:5: unknown key 'x'" and back.location.line == 3
    many = pickle.loads(pickle.dumps(InputErrors([err, err])))
    assert [str(e) for e in many.errors] == [str(err)] * 2
