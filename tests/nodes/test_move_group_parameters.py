"""move_group's parameters: the flattened set moveit.launch.py passes, read and validated."""

from __future__ import annotations

from typing import Any

import pytest
import yaml

from ar4sim.description.xacro import process_xacro
from ar4sim.nodes.moveit_ros_move_group.parameters import (
    MoveGroupConfigError,
    read_parameters,
    unflatten,
)
from ar4sim.packages.index import get_package_share_directory
from ar4sim.parameter_tree import flatten
from description.ar4_files import moveit_parameters


def config(name: str) -> Any:
    """Return a parsed YAML file of annin_ar4_moveit_config/config."""
    share = get_package_share_directory("annin_ar4_moveit_config")
    return yaml.safe_load((share / "config" / name).read_text())


def move_group_parameters(model: str = "mk3") -> dict[str, Any]:
    """Return the nested parameters moveit.launch.py gives move_group, built from the files."""
    description = get_package_share_directory("annin_ar4_description") / "urdf" / "ar.urdf.xacro"
    semantic = get_package_share_directory("annin_ar4_moveit_config") / "srdf" / "ar.srdf.xacro"
    args = {"ar_model": model, "tf_prefix": "", "include_gripper": "True"}
    controllers = moveit_parameters("controllers.yaml")
    return {
        "robot_description": process_xacro(description, args),
        "robot_description_semantic": process_xacro(semantic, {**args, "name": model}),
        "robot_description_kinematics": config("kinematics.yaml"),
        "robot_description_planning":
            moveit_parameters("joint_limits.yaml")["robot_description_planning"],
        "default_planning_pipeline": "ompl",
        "ompl": config("ompl_planning.yaml"),
        "trajectory_execution": {
            "allowed_execution_duration_scaling": 1.2,
            "allowed_goal_duration_margin": 0.5,
            "allowed_start_tolerance": 0.01,
        },
        "moveit_controller_manager":
            "moveit_simple_controller_manager/MoveItSimpleControllerManager",
        "moveit_simple_controller_manager": controllers["moveit_simple_controller_manager"],
        "use_sim_time": True,
    }


@pytest.fixture(scope="module")
def flat() -> dict[str, Any]:
    return flatten(move_group_parameters())


def test_the_launch_parameters_read_into_the_planning_configuration(flat: dict[str, Any]) -> None:
    params = read_parameters(flat)
    assert params.kinematics["ar_manipulator"]["kinematics_solver_timeout"] == 0.005
    assert params.joint_limits["joint_1"]["max_velocity"] == pytest.approx(1.0472)
    assert params.execution.allowed_execution_duration_scaling == 1.2
    trajectory, gripper = params.controllers
    assert trajectory.action_name == "joint_trajectory_controller/follow_joint_trajectory"
    assert trajectory.joints == tuple(f"joint_{i}" for i in range(1, 7))
    assert trajectory.default and gripper.default  # both, as upstream's controllers.yaml
    assert gripper.action_name == "gripper_controller/gripper_cmd"
    assert params.ompl["ompl.ar_manipulator.default_planner_config"] == "RRTConnectkConfigDefault"
    assert not params.report_specific_error_codes


def test_unset_execution_parameters_take_moveits_defaults(flat: dict[str, Any]) -> None:
    without = {k: v for k, v in flat.items() if not k.startswith("trajectory_execution.")}
    assert read_parameters(without).execution.allowed_execution_duration_scaling == 1.1


@pytest.mark.parametrize(("change", "words"), [
    ({"robot_description": ""}, "robot_description"),
    ({"default_planning_pipeline": "pilz"}, "valid: ompl"),
    ({"trajectory_execution.allowed_start_tolerance": -1.0}, "allowed_start_tolerance"),
    ({"moveit_simple_controller_manager.gripper_controller.type": "Gripper"}, "valid:"),
    ({"moveit_simple_controller_manager.controller_names": ["ghost"]}, "'ghost'"),
])
def test_a_configuration_that_cannot_plan_is_refused_naming_the_parameter(
    flat: dict[str, Any], change: dict[str, Any], words: str
) -> None:
    with pytest.raises(MoveGroupConfigError, match=words):
        read_parameters({**flat, **change})


def test_unflatten_refuses_a_name_that_is_both_value_and_mapping() -> None:
    assert unflatten({"a.b.c": 1, "a.d": 2, "z": 0}, "a") == {"b": {"c": 1}, "d": 2}
    with pytest.raises(MoveGroupConfigError, match="already has a value"):
        unflatten({"a.b": 1, "a.b.c": 2}, "a")
