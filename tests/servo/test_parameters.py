"""servo_node's parameters: the shipped file reads, and a bad value is refused by name."""

from __future__ import annotations

from typing import Any

import pytest

from ar4sim.servo.errors import ServoConfigError
from ar4sim.servo.parameters import read_parameters

from .helpers import params, shipped_flat


def test_the_shipped_config_reads_with_its_values_and_upstream_defaults_elsewhere() -> None:
    p = params()
    assert p.publish_period == 0.04 and p.max_expected_latency == 0.2
    assert p.command_in_type == "speed_units" and p.speed_units
    assert p.command_out_type == "trajectory_msgs/JointTrajectory"
    assert (p.lower_singularity_threshold, p.hard_stop_singularity_threshold) == (50.0, 80.0)
    assert p.leaving_singularity_threshold_multiplier == 2.0
    assert p.margins_for(6) == (0.05,) * 6
    assert p.move_group_name == "ar_manipulator"
    assert p.halt_all_joints_in_cartesian_mode is False
    assert p.singularity_step_scale == 0.01  # not in the file: the default
    assert p.unknown == ()


@pytest.mark.parametrize(("name", "value", "says"), [
    ("command_in_type", "metres", "valid: unitless or speed_units"),
    ("publish_period", -0.1, "valid: a period in seconds > 0"),
    ("publish_period", "fast", "expected a number, found 'fast'"),
    ("max_expected_latency", 0.05, "valid: ≥ 3 × publish_period"),
    ("hard_stop_singularity_threshold", 40.0, "above lower_singularity_threshold 50.0"),
    ("use_smoothing", "yes", "expected true or false"),
    ("joint_limit_margins", [], "a non-empty list"),
    ("command_out_type", "std_msgs/Float64MultiArray", "not both"),
    ("smoothing_filter_plugin_name", "online_signal_smoothing::RuckigFilterPlugin",
     "ButterworthFilterPlugin"),
    ("override_velocity_scaling_factor", 1.5, "[0, 1]"),
])
def test_a_bad_value_names_the_parameter_the_value_and_what_is_valid(
        name: str, value: Any, says: str) -> None:
    flat = shipped_flat()
    flat[f"moveit_servo.{name}"] = value
    with pytest.raises(ServoConfigError) as caught:
        read_parameters(flat)
    assert f"moveit_servo.{name}" in str(caught.value)
    assert says in str(caught.value)


def test_the_group_is_required() -> None:
    flat = shipped_flat()
    del flat["moveit_servo.move_group_name"]
    with pytest.raises(ServoConfigError, match="move_group_name is required"):
        read_parameters(flat)


def test_margins_are_one_for_all_or_one_per_joint() -> None:
    assert params(joint_limit_margins=[0.1, 0.2, 0.3, 0.1, 0.1, 0.1]).margins_for(6)[1] == 0.2
    with pytest.raises(ServoConfigError, match="1 entry .* or 6"):
        params(joint_limit_margins=[0.1, 0.2]).margins_for(6)


def test_names_servo_does_not_read_are_listed_for_a_warning() -> None:
    flat = shipped_flat()
    flat["moveit_servo.low_latency_mode"] = True
    assert read_parameters(flat).unknown == ("low_latency_mode",)
