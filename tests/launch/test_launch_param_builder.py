"""launch_param_builder, as MoveIt launch files use it: parameters from a package's share folder."""

from __future__ import annotations

import pytest

from launch_param_builder import ParameterBuilder
from launch_param_builder.utils import ParameterBuilderFileNotFoundError


def test_yaml_xacro_and_plain_parameters_gather_into_one_dict() -> None:
    params = (
        ParameterBuilder("annin_ar4_moveit_config")
        .yaml("config/kinematics.yaml")
        .yaml("config/ompl_planning.yaml", parameter_namespace="ompl")
        .xacro_parameter("robot_description_semantic", "srdf/ar.srdf.xacro", {"name": "mk3"})
        .parameter("use_sim_time", True)
        .path_parameter("limits_file", "config/joint_limits.yaml")
        .to_dict()
    )
    assert params["ar_manipulator"]["kinematics_solver_timeout"] == 0.005
    assert params["ompl"]["ar_manipulator"]["default_planner_config"] == "RRTConnectkConfigDefault"
    assert '<robot name="mk3"' in params["robot_description_semantic"]
    assert params["use_sim_time"] is True
    assert params["limits_file"].endswith("annin_ar4_moveit_config/config/joint_limits.yaml")


def test_a_missing_file_names_itself() -> None:
    with pytest.raises(ParameterBuilderFileNotFoundError, match="no_such.yaml"):
        ParameterBuilder("annin_ar4_moveit_config").yaml("config/no_such.yaml")
