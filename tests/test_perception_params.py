"""machines/perception.yaml: it loads, equals the dataclass defaults, and bad files say where."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest

from pico_fsm.config import load_yaml, parse_override
from pico_fsm.errors import InputError
from pico_fsm.perception.params import (
    PERCEPTION_YAML,
    PerceptionParams,
    load_perception_params,
)


def write(tmp_path: Path, text: str) -> Path:
    p = tmp_path / "perception.yaml"
    p.write_text(text, encoding="utf-8")
    return p


def test_bundled_yaml_loads_and_equals_the_dataclass_defaults() -> None:
    assert load_perception_params() == PerceptionParams()


def test_bundled_yaml_sets_every_field_so_it_is_the_source_of_truth() -> None:
    data = load_yaml(PERCEPTION_YAML).data
    defaults = PerceptionParams()
    for section in dataclasses.fields(PerceptionParams):
        names = {f.name for f in dataclasses.fields(getattr(defaults, section.name))}
        assert set(data[section.name]) == names, section.name


def test_unknown_key_is_an_error_with_did_you_mean_and_its_line(tmp_path: Path) -> None:
    p = write(tmp_path, "smoothing:\n  band_near_m: 0.3\nextrema:\n  windw_deg: 10\n")
    with pytest.raises(InputError) as err:
        load_perception_params(p)
    assert str(err.value) == (f"{p}:4:3: unknown key 'windw_deg' (did you mean 'window_deg'?)")


def test_wrong_type_points_at_file_line_col(tmp_path: Path) -> None:
    p = write(tmp_path, "averaging:\n  scans: five\n")
    with pytest.raises(InputError, match=r":2:3: expected an integer, got 'five'"):
        load_perception_params(p)


def test_unknown_averaging_method_suggests_the_right_one(tmp_path: Path) -> None:
    p = write(tmp_path, "averaging:\n  method: medain\n")
    with pytest.raises(InputError, match=r":2:3: .*did you mean 'median'"):
        load_perception_params(p)


def test_band_edges_in_the_wrong_order_are_an_error(tmp_path: Path) -> None:
    p = write(tmp_path, "smoothing:\n  band_near_m: 2.0\n  band_far_m: 1.0\n")
    with pytest.raises(InputError, match=r":3:3: must be > band_near_m"):
        load_perception_params(p)


def test_negative_ignored_beams_are_out_of_bounds(tmp_path: Path) -> None:
    p = write(tmp_path, "smoothing:\n  ignore_first: -1\n")
    with pytest.raises(InputError, match=r":2:3: must be >= 0"):
        load_perception_params(p)


def test_a_partial_file_keeps_the_other_defaults(tmp_path: Path) -> None:
    p = write(tmp_path, "extrema:\n  min_prominence_m: 0.05\n")
    params = load_perception_params(p)
    assert params.extrema.min_prominence_m == 0.05
    assert params.smoothing == PerceptionParams().smoothing


def test_set_overrides_a_value_and_ignores_other_files() -> None:
    params = load_perception_params(
        overrides=[
            parse_override("perception.averaging.method=median"),
            parse_override("perception.smoothing.window_far_deg=7.5"),
            parse_override("robot.noise.enabled=false"),
        ]
    )
    assert params.averaging.method == "median"
    assert params.smoothing.window_far_deg == 7.5


def test_set_with_a_misspelt_key_is_an_error_with_did_you_mean() -> None:
    with pytest.raises(InputError, match=r"unknown key 'scan' \(did you mean 'scans'\?\)"):
        load_perception_params(overrides=[parse_override("perception.averaging.scan=3")])


def test_set_with_a_wrong_type_is_an_error() -> None:
    with pytest.raises(InputError, match="expected a number"):
        load_perception_params(overrides=[parse_override("perception.extrema.window_deg=wide")])
