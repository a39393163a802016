"""machines/robot.yaml: the dataclass defaults equal the file; overrides and errors."""

from __future__ import annotations

import math

import pytest

from pico_fsm.config import load_yaml_text, parse_override
from pico_fsm.config.schema import build
from pico_fsm.errors import InputError
from pico_fsm.sim.simconfig import ROBOT_YAML, SimConfig, load_sim_config


def test_robot_yaml_equals_the_dataclass_defaults() -> None:
    assert load_sim_config() == SimConfig()
    assert build(SimConfig, load_yaml_text("", "empty.yaml")) == SimConfig()


def test_default_robot_is_the_seeds_pico_and_hokuyo() -> None:
    c = load_sim_config()
    assert c.robot.footprint_diameter_m == 0.4 and not c.robot.holonomic
    assert c.laser.beams == 1081
    assert math.isclose(c.laser.angle_min, math.radians(-135.0))
    assert math.isclose(c.laser.angle_increment * 540, 3 * math.pi / 4)  # index 540 is ahead
    assert (c.laser.range_min_m, c.laser.range_max_m, c.laser.rate_hz) == (0.1, 30.0, 40.0)
    assert c.physics.steps_per_second >= 100


def test_set_override_changes_one_value() -> None:
    c = load_sim_config(overrides=[parse_override("robot.noise.enabled=false")])
    assert c.noise.enabled is False
    assert c.noise.range_sigma_m == SimConfig().noise.range_sigma_m


def test_overrides_for_other_files_are_left_alone() -> None:
    assert load_sim_config(overrides=[parse_override("perception.x.y=3")]) == SimConfig()


def test_misspelt_override_key_suggests_the_right_one() -> None:
    with pytest.raises(
        InputError, match=r"unknown key 'rang_sigma_m' \(did you mean 'range_sigma_m'"
    ):
        load_sim_config(overrides=[parse_override("robot.noise.rang_sigma_m=0.1")])


def test_out_of_bounds_value_names_the_file_and_line(tmp_path) -> None:  # type: ignore[no-untyped-def]
    text = ROBOT_YAML.read_text().replace("steps_per_second: 200", "steps_per_second: 50")
    path = tmp_path / "robot.yaml"
    path.write_text(text)
    with pytest.raises(InputError) as info:
        load_sim_config(path)
    line = next(i for i, s in enumerate(text.splitlines(), 1) if "steps_per_second" in s)
    assert str(info.value).startswith(f"{path}:{line}:")
    assert "must be >= 100" in str(info.value)


def test_inconsistent_dust_band_is_an_error() -> None:
    with pytest.raises(InputError, match="dust_max_m"):
        load_sim_config(overrides=[parse_override("robot.noise.dust_max_m=0.01")])
