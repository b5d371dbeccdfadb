"""move_group's parameters (flattened, as a launch file hands them over), read and validated once.

The launch passes YAML files as flattened names (`robot_description_planning.joint_limits.joint_1.
max_velocity`, `ompl.planner_configs.RRTkConfigDefault.type`, ...); this module folds them back
into the mappings the planning layer reads and refuses a configuration that cannot plan, naming
the parameter, what was found and what is valid.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from ar4sim import parameter_tree
from ar4sim.planning.errors import PlanningError

ROBOT_DESCRIPTION = "robot_description"
ROBOT_DESCRIPTION_SEMANTIC = "robot_description_semantic"
KINEMATICS = "robot_description_kinematics"
PLANNING = "robot_description_planning"
CONTROLLERS = "moveit_simple_controller_manager"
EXECUTION = "trajectory_execution"
DEFAULT_PIPELINE = "ompl"


class MoveGroupConfigError(PlanningError):
    """move_group's parameters cannot plan: missing, of the wrong type, or inconsistent."""


@dataclass(frozen=True)
class ControllerSpec:
    """One controller of moveit_simple_controller_manager: its action and the joints it moves."""

    name: str
    action_ns: str
    type: str
    joints: tuple[str, ...]
    default: bool = False

    @property
    def action_name(self) -> str:
        """Return the action, relative to the node's namespace (`<name>/<action_ns>`)."""
        return f"{self.name}/{self.action_ns}" if self.action_ns else self.name


@dataclass(frozen=True)
class ExecutionParameters:
    """`trajectory_execution.*`: how strictly an execution is watched (MoveIt's defaults)."""

    allowed_execution_duration_scaling: float = 1.1
    allowed_goal_duration_margin: float = 0.5
    allowed_start_tolerance: float = 0.01
    execution_duration_monitoring: bool = True


@dataclass(frozen=True)
class MoveGroupParameters:
    """Everything move_group reads from its parameters, validated."""

    robot_description: str
    robot_description_semantic: str
    kinematics: Mapping[str, Any]
    """group → solver keys (kinematics.yaml)."""
    joint_limits: Mapping[str, Any]
    """joint → has_*/max_* keys (joint_limits.yaml's `joint_limits`)."""
    ompl: Mapping[str, Any]
    """The flattened `ompl.*` parameters, as `planner_config.from_parameters` takes them."""
    controllers: tuple[ControllerSpec, ...]
    execution: ExecutionParameters = field(default_factory=ExecutionParameters)
    default_planning_pipeline: str = DEFAULT_PIPELINE
    allow_trajectory_execution: bool = True
    report_specific_error_codes: bool = False
    """ar4sim's opt-in: plan-only results carry the pipeline's code instead of FAILURE."""
    unavailable_pipelines: tuple[str, ...] = ()
    """Pipelines `planning_pipelines` names that this move_group does not plan with."""


def unflatten(flat: Mapping[str, Any], prefix: str) -> dict[str, Any]:
    """Return the nested mapping of every parameter under `prefix.` (the prefix dropped)."""
    try:
        return parameter_tree.unflatten(flat, prefix)
    except parameter_tree.ParameterTreeError as exc:
        raise MoveGroupConfigError(str(exc)) from exc


def _text(flat: Mapping[str, Any], name: str) -> str:
    value = flat.get(name, "")
    if not isinstance(value, str) or not value.strip():
        raise MoveGroupConfigError(
            f"parameter {name!r} is missing or empty; give the expanded xacro text "
            f"(moveit.launch.py passes it as a parameter)")
    return value


def _number(entry: Mapping[str, Any], key: str, default: float, where: str) -> float:
    value = entry.get(key, default)
    if isinstance(value, bool) or not isinstance(value, (int, float)) or value < 0:
        raise MoveGroupConfigError(
            f"parameter {where}.{key}: expected a number ≥ 0, found {value!r}")
    return float(value)


def _execution(flat: Mapping[str, Any]) -> ExecutionParameters:
    entry = unflatten(flat, EXECUTION)
    defaults = ExecutionParameters()
    monitoring = entry.get("execution_duration_monitoring", True)
    if not isinstance(monitoring, bool):
        raise MoveGroupConfigError(
            f"parameter {EXECUTION}.execution_duration_monitoring: expected true or false, "
            f"found {monitoring!r}")
    return ExecutionParameters(
        allowed_execution_duration_scaling=_number(
            entry, "allowed_execution_duration_scaling",
            defaults.allowed_execution_duration_scaling, EXECUTION),
        allowed_goal_duration_margin=_number(
            entry, "allowed_goal_duration_margin", defaults.allowed_goal_duration_margin,
            EXECUTION),
        allowed_start_tolerance=_number(
            entry, "allowed_start_tolerance", defaults.allowed_start_tolerance, EXECUTION),
        execution_duration_monitoring=monitoring,
    )


def _controllers(flat: Mapping[str, Any]) -> tuple[ControllerSpec, ...]:
    entry = unflatten(flat, CONTROLLERS)
    names = entry.get("controller_names", [])
    if not isinstance(names, list) or not all(isinstance(n, str) for n in names):
        raise MoveGroupConfigError(
            f"parameter {CONTROLLERS}.controller_names: expected a list of names, found {names!r}")
    specs = []
    for name in names:
        where = f"{CONTROLLERS}.{name}"
        config = entry.get(name)
        if not isinstance(config, Mapping):
            raise MoveGroupConfigError(
                f"controller {name!r} is listed in controller_names but {where}.* is not given")
        joints = config.get("joints", [])
        if not isinstance(joints, list) or not joints:
            raise MoveGroupConfigError(f"parameter {where}.joints: expected a non-empty list of "
                                       f"joint names, found {joints!r}")
        kind = config.get("type", "")
        if kind not in ("FollowJointTrajectory", "GripperCommand", "ParallelGripperCommand"):
            raise MoveGroupConfigError(
                f"parameter {where}.type: {kind!r} is not a controller type; valid: "
                "FollowJointTrajectory, GripperCommand, ParallelGripperCommand")
        specs.append(ControllerSpec(
            name=name, action_ns=str(config.get("action_ns", "")), type=kind,
            joints=tuple(str(j) for j in joints), default=bool(config.get("default", False))))
    return tuple(specs)


def read_parameters(flat: Mapping[str, Any]) -> MoveGroupParameters:
    """Return move_group's validated configuration from its flattened parameters."""
    kinematics = unflatten(flat, KINEMATICS)
    planning = unflatten(flat, PLANNING)
    limits = planning.get("joint_limits", {})
    if not isinstance(limits, Mapping):
        raise MoveGroupConfigError(
            f"parameter {PLANNING}.joint_limits: expected joint → limits, found {limits!r}")
    ompl = {k: v for k, v in flat.items() if k.startswith(f"{DEFAULT_PIPELINE}.")}
    pipeline = flat.get("default_planning_pipeline", DEFAULT_PIPELINE)
    if pipeline != DEFAULT_PIPELINE:
        raise MoveGroupConfigError(
            f"parameter default_planning_pipeline: {pipeline!r} is not a pipeline here; "
            f"valid: {DEFAULT_PIPELINE}")
    listed = flat.get("planning_pipelines", [DEFAULT_PIPELINE])
    if isinstance(listed, str) or not isinstance(listed, Sequence) \
            or not all(isinstance(p, str) for p in listed):
        raise MoveGroupConfigError(
            f"parameter planning_pipelines: expected a list of pipeline names, found {listed!r}")
    if DEFAULT_PIPELINE not in listed:
        raise MoveGroupConfigError(
            f"parameter planning_pipelines: {list(listed)} lacks {DEFAULT_PIPELINE!r}, the "
            "pipeline this move_group plans with")
    return MoveGroupParameters(
        robot_description=_text(flat, ROBOT_DESCRIPTION),
        robot_description_semantic=_text(flat, ROBOT_DESCRIPTION_SEMANTIC),
        kinematics=kinematics,
        joint_limits=limits,
        ompl=ompl,
        controllers=_controllers(flat),
        execution=_execution(flat),
        default_planning_pipeline=str(pipeline),
        allow_trajectory_execution=bool(flat.get("allow_trajectory_execution", True)),
        report_specific_error_codes=bool(flat.get("report_specific_error_codes", False)),
        unavailable_pipelines=tuple(p for p in listed if p != DEFAULT_PIPELINE),
    )
