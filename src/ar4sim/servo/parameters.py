"""servo_node's parameters (`moveit_servo.*`): declared once, read and validated together.

A configuration that cannot servo fails before anything moves.

Defaults and rules are moveit_servo 2.12's (Jazzy). Every error names the parameter, the value
found and what is valid.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, fields
from typing import Any

from ar4sim.servo.errors import ServoConfigError

PREFIX = "moveit_servo"
BUTTERWORTH = "online_signal_smoothing::ButterworthFilterPlugin"
COMMAND_IN_TYPES = ("unitless", "speed_units")
COMMAND_OUT_TYPES = ("trajectory_msgs/JointTrajectory", "std_msgs/Float64MultiArray")


@dataclass(frozen=True)
class Spec:
    """One declared parameter: its default, the kind of value it takes, and a rule beyond that."""

    default: Any
    kind: str
    """"float", "int", "bool", "str" or "floats" (a list of numbers)."""
    rule: Callable[[Any], bool] | None = None
    valid: str = ""
    """What the rule accepts, for the error message."""


def _positive(v: float) -> bool:
    return v > 0.0


def _non_negative(v: float) -> bool:
    return v >= 0.0


SCHEMA: dict[str, Spec] = {
    "publish_period": Spec(0.01, "float", _positive, "a period in seconds > 0"),
    "max_expected_latency": Spec(0.1, "float", _positive, "a time in seconds > 0"),
    "move_group_name": Spec(None, "str", bool, "the name of a planning group of the SRDF"),
    "active_subgroup": Spec("", "str"),
    "command_in_type": Spec("unitless", "str", lambda v: v in COMMAND_IN_TYPES,
                            " or ".join(COMMAND_IN_TYPES)),
    "scale.linear": Spec(0.4, "float", _positive, "a speed in m/s > 0"),
    "scale.rotational": Spec(0.8, "float", _positive, "an angular speed in rad/s > 0"),
    "scale.joint": Spec(0.5, "float", _positive, "a joint speed in rad/s > 0"),
    "incoming_command_timeout": Spec(0.1, "float", _positive, "a time in seconds > 0"),
    "apply_twist_commands_about_ee_frame": Spec(True, "bool"),
    "pose_tracking.linear_tolerance": Spec(0.001, "float", _non_negative, "a length in m ≥ 0"),
    "pose_tracking.angular_tolerance": Spec(0.01, "float", _non_negative, "an angle in rad ≥ 0"),
    "cartesian_command_in_topic": Spec("~/delta_twist_cmds", "str", bool, "a topic name"),
    "joint_command_in_topic": Spec("~/delta_joint_cmds", "str", bool, "a topic name"),
    "pose_command_in_topic": Spec("~/pose_target_cmds", "str", bool, "a topic name"),
    "status_topic": Spec("~/status", "str", bool, "a topic name"),
    "command_out_topic": Spec("/panda_arm_controller/joint_trajectory", "str", bool,
                              "a topic name"),
    "command_out_type": Spec("trajectory_msgs/JointTrajectory", "str",
                             lambda v: v in COMMAND_OUT_TYPES, " or ".join(COMMAND_OUT_TYPES)),
    "publish_joint_positions": Spec(True, "bool"),
    "publish_joint_velocities": Spec(True, "bool"),
    "publish_joint_accelerations": Spec(False, "bool"),
    "joint_topic": Spec("/joint_states", "str", bool, "a topic name"),
    "monitored_planning_scene_topic": Spec("/planning_scene", "str", bool, "a topic name"),
    "check_octomap_collisions": Spec(False, "bool"),
    "is_primary_planning_scene_monitor": Spec(True, "bool"),
    "use_smoothing": Spec(True, "bool"),
    "smoothing_filter_plugin_name": Spec(BUTTERWORTH, "str", lambda v: v == BUTTERWORTH,
                                         f"{BUTTERWORTH} (the one filter here)"),
    "butterworth_filter_coeff": Spec(1.5, "float", lambda v: v > 1.0, "a number > 1"),
    "check_collisions": Spec(True, "bool"),
    "self_collision_proximity_threshold": Spec(0.01, "float", _positive, "a distance in m > 0"),
    "scene_collision_proximity_threshold": Spec(0.02, "float", _positive, "a distance in m > 0"),
    "collision_check_rate": Spec(10.0, "float", _positive, "a rate in Hz > 0"),
    "lower_singularity_threshold": Spec(17.0, "float", _positive, "a condition number > 0"),
    "hard_stop_singularity_threshold": Spec(30.0, "float", _positive, "a condition number > 0"),
    "leaving_singularity_threshold_multiplier": Spec(2.0, "float", _positive, "a number > 0"),
    "singularity_step_scale": Spec(0.01, "float", _positive, "a step > 0"),
    "halt_all_joints_in_joint_mode": Spec(True, "bool"),
    "halt_all_joints_in_cartesian_mode": Spec(True, "bool"),
    "joint_limit_margins": Spec((0.1,), "floats", lambda v: len(v) > 0 and min(v) >= 0.0,
                                "a non-empty list of margins in rad (or m) ≥ 0"),
    "override_velocity_scaling_factor": Spec(0.0, "float", lambda v: 0.0 <= v <= 1.0,
                                             "a number in [0, 1]"),
    "thread_priority": Spec(40, "int", lambda v: 0 <= v <= 99, "an integer in [0, 99]"),
}


@dataclass(frozen=True)
class ScaleParameters:
    """`scale.*`: multipliers of unitless commands, and the speed caps of speed_units ones."""

    linear: float
    rotational: float
    joint: float


@dataclass(frozen=True)
class ServoParameters:
    """Every `moveit_servo.*` parameter, validated (names as the YAML has them, dots → _)."""

    publish_period: float
    max_expected_latency: float
    move_group_name: str
    active_subgroup: str
    command_in_type: str
    scale: ScaleParameters
    incoming_command_timeout: float
    apply_twist_commands_about_ee_frame: bool
    pose_linear_tolerance: float
    pose_angular_tolerance: float
    cartesian_command_in_topic: str
    joint_command_in_topic: str
    pose_command_in_topic: str
    status_topic: str
    command_out_topic: str
    command_out_type: str
    publish_joint_positions: bool
    publish_joint_velocities: bool
    publish_joint_accelerations: bool
    joint_topic: str
    monitored_planning_scene_topic: str
    check_octomap_collisions: bool
    is_primary_planning_scene_monitor: bool
    use_smoothing: bool
    smoothing_filter_plugin_name: str
    butterworth_filter_coeff: float
    check_collisions: bool
    self_collision_proximity_threshold: float
    scene_collision_proximity_threshold: float
    collision_check_rate: float
    lower_singularity_threshold: float
    hard_stop_singularity_threshold: float
    leaving_singularity_threshold_multiplier: float
    singularity_step_scale: float
    halt_all_joints_in_joint_mode: bool
    halt_all_joints_in_cartesian_mode: bool
    joint_limit_margins: tuple[float, ...]
    override_velocity_scaling_factor: float
    thread_priority: int
    unknown: tuple[str, ...] = ()
    """`moveit_servo.*` names given that servo does not read (the node warns about them)."""

    @property
    def speed_units(self) -> bool:
        """Return True when commands are in m/s and rad/s rather than −1..1."""
        return self.command_in_type == "speed_units"

    def margins_for(self, joints: int) -> tuple[float, ...]:
        """Return one joint-limit margin per joint: a single margin applies to all."""
        if len(self.joint_limit_margins) == 1:
            return self.joint_limit_margins * joints
        if len(self.joint_limit_margins) != joints:
            raise ServoConfigError(
                f"parameter {PREFIX}.joint_limit_margins: {list(self.joint_limit_margins)} has "
                f"{len(self.joint_limit_margins)} entries; valid: 1 entry (for every joint) or "
                f"{joints} (one per joint of the group)")
        return self.joint_limit_margins


def _typed(name: str, value: Any, spec: Spec) -> Any:
    where = f"parameter {PREFIX}.{name}"
    if spec.kind == "bool":
        if not isinstance(value, bool):
            raise ServoConfigError(f"{where}: expected true or false, found {value!r}")
        return value
    if spec.kind == "str":
        if not isinstance(value, str):
            raise ServoConfigError(f"{where}: expected a string, found {value!r}")
        return value
    if spec.kind == "int":
        if isinstance(value, bool) or not isinstance(value, int):
            raise ServoConfigError(f"{where}: expected an integer, found {value!r}")
        return value
    if spec.kind == "floats":
        items = value if isinstance(value, list | tuple) else None
        if items is None or not all(_is_number(v) for v in items):
            raise ServoConfigError(f"{where}: expected a list of numbers, found {value!r}")
        return tuple(float(v) for v in items)
    if not _is_number(value):
        raise ServoConfigError(f"{where}: expected a number, found {value!r}")
    return float(value)


def _is_number(value: Any) -> bool:
    return (not isinstance(value, bool) and isinstance(value, int | float)
            and math.isfinite(value))


def read_parameters(flat: Mapping[str, Any], prefix: str = PREFIX) -> ServoParameters:
    """Return servo's validated parameters from a node's flattened parameters (`prefix.name`)."""
    head = f"{prefix}."
    given = {k[len(head):]: v for k, v in flat.items() if k.startswith(head)}
    values: dict[str, Any] = {}
    for name, spec in SCHEMA.items():
        if name not in given:
            if spec.default is None:
                raise ServoConfigError(
                    f"parameter {prefix}.{name} is required and not given; valid: {spec.valid}")
            values[name] = spec.default
            continue
        value = _typed(name, given[name], spec)
        if spec.rule is not None and not spec.rule(value):
            raise ServoConfigError(
                f"parameter {prefix}.{name}: {given[name]!r} is not valid; valid: {spec.valid}")
        values[name] = value
    _check_together(values, prefix)
    params = {
        "scale": ScaleParameters(values.pop("scale.linear"), values.pop("scale.rotational"),
                                 values.pop("scale.joint")),
        "pose_linear_tolerance": values.pop("pose_tracking.linear_tolerance"),
        "pose_angular_tolerance": values.pop("pose_tracking.angular_tolerance"),
        **values,
    }
    known = {f.name for f in fields(ServoParameters)}
    assert known >= set(params), "SCHEMA and ServoParameters disagree"
    return ServoParameters(**params, unknown=tuple(sorted(set(given) - set(SCHEMA))))


def _check_together(v: Mapping[str, Any], prefix: str) -> None:
    """Refuse combinations that moveit_servo's own validation refuses."""
    if v["max_expected_latency"] / 3.0 < v["publish_period"]:
        raise ServoConfigError(
            f"parameter {prefix}.max_expected_latency: {v['max_expected_latency']} is too short "
            f"for publish_period {v['publish_period']}; valid: ≥ 3 × publish_period "
            f"({3.0 * v['publish_period']:g} s)")
    if v["hard_stop_singularity_threshold"] <= v["lower_singularity_threshold"]:
        raise ServoConfigError(
            f"parameter {prefix}.hard_stop_singularity_threshold: "
            f"{v['hard_stop_singularity_threshold']} is not above lower_singularity_threshold "
            f"{v['lower_singularity_threshold']}; valid: a condition number > the lower one")
    if v["self_collision_proximity_threshold"] > v["scene_collision_proximity_threshold"]:
        raise ServoConfigError(
            f"parameter {prefix}.self_collision_proximity_threshold: "
            f"{v['self_collision_proximity_threshold']} exceeds "
            f"scene_collision_proximity_threshold {v['scene_collision_proximity_threshold']}; "
            "valid: ≤ the scene threshold")
    if not (v["publish_joint_positions"] or v["publish_joint_velocities"]
            or v["publish_joint_accelerations"]):
        raise ServoConfigError(
            f"parameters {prefix}.publish_joint_positions/velocities/accelerations are all "
            "false; valid: at least one true")
    if v["command_out_type"] == "std_msgs/Float64MultiArray" and \
            v["publish_joint_positions"] and v["publish_joint_velocities"]:
        raise ServoConfigError(
            f"parameter {prefix}.command_out_type: std_msgs/Float64MultiArray carries positions "
            "or velocities, not both; valid: set publish_joint_positions or "
            "publish_joint_velocities to false")
