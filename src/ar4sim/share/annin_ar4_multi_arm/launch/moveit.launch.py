"""MoveIt for both arms of gazebo.launch.py: per arm a move_group and an RViz, in /left and /right.

Run it next to gazebo.launch.py. Both arms share one `tf_prefix`, so their link and joint names
are identical and only the namespace tells them apart; each move_group reads TF from its own
`<arm>/tf` and `<arm>/tf_static` through the remaps.
"""

import os

import yaml
from launch.actions import DeclareLaunchArgument
from launch.substitutions import (
    Command,
    FindExecutable,
    LaunchConfiguration,
    PathJoinSubstitution,
)
from launch_ros.actions import Node
from launch_ros.parameter_descriptions import ParameterFile
from launch_ros.substitutions import FindPackageShare

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription

ARMS = ("/left", "/right")
TF_REMAPS = [("/tf", "tf"), ("/tf_static", "tf_static")]


def config_yaml(relative_path):
    """The dict of a YAML file of annin_ar4_moveit_config, read now (as the launch loads)."""
    share = get_package_share_directory("annin_ar4_moveit_config")
    with open(os.path.join(share, relative_path), encoding="utf-8") as handle:
        return yaml.safe_load(handle)


def moveit_config_file(relative_path):
    """A parameters file of annin_ar4_moveit_config whose `$(var tf_prefix)` keys get filled."""
    return ParameterFile(
        PathJoinSubstitution([FindPackageShare("annin_ar4_moveit_config"), relative_path]),
        allow_substs=True,
    )


def xacro(package, relative_path, *arguments):
    """The text xacro makes of `package/relative_path` with `name:=value` arguments."""
    words = [PathJoinSubstitution([FindExecutable(name="xacro")]), " ",
             PathJoinSubstitution([FindPackageShare(package), relative_path])]
    for name, value in arguments:
        words += [f" {name}:=", value]
    return Command(words)


def generate_launch_description():
    use_sim_time = LaunchConfiguration("use_sim_time")
    include_gripper = LaunchConfiguration("include_gripper")
    ar_model = LaunchConfiguration("ar_model")
    tf_prefix = LaunchConfiguration("tf_prefix")

    arguments = [
        DeclareLaunchArgument("use_sim_time", default_value="True",
                              description="Use simulation time"),
        DeclareLaunchArgument("include_gripper", default_value="True",
                              choices=["True", "False"],
                              description="Whether to include the gripper"),
        DeclareLaunchArgument("ar_model", default_value="mk3", choices=["mk1", "mk2", "mk3"],
                              description="Model of both arms"),
        DeclareLaunchArgument("tf_prefix", default_value="",
                              description="Prefix of every link and joint name of both arms"),
    ]

    # The same descriptions for both arms: one tf_prefix, one model.
    robot_description = {"robot_description": xacro(
        "annin_ar4_description", "urdf/ar.urdf.xacro",
        ("ar_model", ar_model), ("tf_prefix", tf_prefix), ("include_gripper", include_gripper))}
    robot_description_semantic = {"robot_description_semantic": xacro(
        "annin_ar4_moveit_config", "srdf/ar.srdf.xacro", ("name", ar_model),
        ("tf_prefix", tf_prefix), ("include_gripper", include_gripper))}
    robot_description_kinematics = {
        "robot_description_kinematics": config_yaml("config/kinematics.yaml")}
    # Only the OMPL pipeline here (the one-arm launch of annin_ar4_moveit_config adds Pilz).
    planning_pipeline_config = {
        "default_planning_pipeline": "ompl",
        "planning_pipelines": ["ompl"],
        "ompl": config_yaml("config/ompl_planning.yaml"),
    }
    trajectory_execution = {
        "moveit_manage_controllers": False,
        "trajectory_execution.allowed_execution_duration_scaling": 1.2,
        "trajectory_execution.allowed_goal_duration_margin": 0.5,
        "trajectory_execution.allowed_start_tolerance": 0.01,
    }
    moveit_controller_manager = {
        "moveit_controller_manager":
            "moveit_simple_controller_manager/MoveItSimpleControllerManager"}
    planning_scene_monitor = {
        "publish_planning_scene": True,
        "publish_geometry_updates": True,
        "publish_state_updates": True,
        "publish_transforms_updates": True,
        "publish_robot_description_semantic": True,
        "use_sim_time": True,
    }

    nodes = []
    for arm in ARMS:
        nodes.append(Node(
            package="moveit_ros_move_group",
            executable="move_group",
            namespace=arm,
            output="screen",
            # Order matters: a later entry overrides an earlier one (use_sim_time last).
            parameters=[
                robot_description,
                robot_description_semantic,
                robot_description_kinematics,
                moveit_config_file("config/joint_limits.yaml"),
                planning_pipeline_config,
                trajectory_execution,
                moveit_controller_manager,
                moveit_config_file("config/controllers.yaml"),
                planning_scene_monitor,
                {"use_sim_time": use_sim_time},
            ],
            remappings=TF_REMAPS,
        ))
        nodes.append(Node(
            package="rviz2",
            executable="rviz2",
            namespace=arm,
            output="log",
            arguments=["-d", PathJoinSubstitution([
                FindPackageShare("annin_ar4_multi_arm"), "config",
                f"moveit_{arm.strip('/')}.rviz"])],
            # RViz gets the descriptions and the pipeline, but no limits and no controllers.
            parameters=[
                robot_description,
                robot_description_semantic,
                planning_pipeline_config,
                robot_description_kinematics,
                {"use_sim_time": use_sim_time},
            ],
            remappings=TF_REMAPS,
        ))
    return LaunchDescription(arguments + nodes)
