"""Xbox teleoperation of one AR4: move_group, servo_node, RViz, joy_node and joystick_servo.py.

Run it next to whatever drives the arm in the root namespace (the real arm's driver, or
annin_ar4_gazebo's gazebo.launch.py with `use_sim_time:=True` here too). The pad's mapping is
in `ar4sim.teleop`; `docs/servo.md` lists the buttons.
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
from launch_param_builder import ParameterBuilder

MOVEIT_CONFIG = "annin_ar4_moveit_config"


def moveit_yaml(relative_path):
    """The dict of a YAML file of annin_ar4_moveit_config, read now (as the launch loads)."""
    with open(os.path.join(get_package_share_directory(MOVEIT_CONFIG), relative_path),
              encoding="utf-8") as handle:
        return yaml.safe_load(handle)


def moveit_file(relative_path):
    """A parameters file of annin_ar4_moveit_config whose `$(var tf_prefix)` keys get filled."""
    return ParameterFile(PathJoinSubstitution([FindPackageShare(MOVEIT_CONFIG), relative_path]),
                         allow_substs=True)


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
        DeclareLaunchArgument("use_sim_time", default_value="False",
                              description="Use the simulation's clock (True for a simulated arm)"),
        DeclareLaunchArgument("tf_prefix", default_value="",
                              description="Prefix of the arm's link and joint names"),
        DeclareLaunchArgument("include_gripper", default_value="True",
                              choices=["True", "False"],
                              description="Whether the arm has the gripper"),
        DeclareLaunchArgument("rviz_config_file",
                              default_value=PathJoinSubstitution(
                                  [FindPackageShare(MOVEIT_CONFIG), "rviz", "moveit.rviz"]),
                              description="RViz configuration to open"),
        DeclareLaunchArgument("ar_model", default_value="mk3", choices=["mk1", "mk2", "mk3"],
                              description="Model of the arm"),
    ]

    robot_description = {"robot_description": xacro(
        "annin_ar4_description", "urdf/ar.urdf.xacro",
        ("ar_model", ar_model), ("tf_prefix", tf_prefix), ("include_gripper", include_gripper))}
    robot_description_semantic = {"robot_description_semantic": xacro(
        MOVEIT_CONFIG, "srdf/ar.srdf.xacro", ("name", ar_model), ("tf_prefix", tf_prefix),
        ("include_gripper", include_gripper))}
    robot_description_kinematics = {
        "robot_description_kinematics": moveit_yaml("config/kinematics.yaml")}
    joint_limits = moveit_file("config/joint_limits.yaml")
    planning_pipelines = {
        "default_planning_pipeline": "ompl",
        "planning_pipelines": ["ompl"],
        "ompl": moveit_yaml("config/ompl_planning.yaml"),
    }
    planning_scene_monitor = {
        "publish_planning_scene": True,
        "publish_geometry_updates": True,
        "publish_state_updates": True,
        "publish_transforms_updates": True,
        "publish_robot_description_semantic": True,
    }
    clock = {"use_sim_time": use_sim_time}

    move_group = Node(
        package="moveit_ros_move_group",
        executable="move_group",
        output="screen",
        parameters=[
            robot_description,
            robot_description_semantic,
            robot_description_kinematics,
            joint_limits,
            planning_pipelines,
            {
                "moveit_manage_controllers": False,
                "trajectory_execution.allowed_execution_duration_scaling": 1.2,
                "trajectory_execution.allowed_goal_duration_margin": 0.5,
                "trajectory_execution.allowed_start_tolerance": 0.01,
                "moveit_controller_manager":
                    "moveit_simple_controller_manager/MoveItSimpleControllerManager",
            },
            moveit_file("config/controllers.yaml"),
            planning_scene_monitor,
            clock,
        ],
    )
    servo = Node(
        package="moveit_servo",
        executable="servo_node",
        name="servo_node",
        output="screen",
        parameters=[
            {"moveit_servo": ParameterBuilder("annin_ar4_joystick_servo").yaml(
                "config/moveit_servo.yaml").to_dict()},
            # The acceleration-limiting filter's period, and the group it limits.
            {"update_period": 0.01},
            {"planning_group_name": "ar_manipulator"},
            robot_description,
            robot_description_semantic,
            robot_description_kinematics,
            joint_limits,
            planning_scene_monitor,
            clock,
        ],
    )
    rviz = Node(
        package="rviz2",
        executable="rviz2",
        output="log",
        arguments=["-d", LaunchConfiguration("rviz_config_file")],
        parameters=[robot_description, robot_description_semantic, planning_pipelines,
                    robot_description_kinematics, joint_limits, clock],
    )
    joy = Node(package="joy", executable="joy_node", output="screen",
               parameters=[{"deadzone": 0.1}])
    teleop = Node(package="annin_ar4_joystick_servo", executable="joystick_servo.py",
                  output="screen", parameters=[clock])
    return LaunchDescription(arguments + [move_group, servo, rviz, joy, teleop])
