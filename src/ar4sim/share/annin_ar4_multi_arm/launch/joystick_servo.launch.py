"""Xbox teleoperation of either arm of gazebo.launch.py: a servo_node per arm, one joy_node, and
joystick_servo.py driving one arm at a time (Back switches; `/joystick_servo/live_arm` says which).

Run it next to gazebo.launch.py and moveit.launch.py (whose move_groups do the Start button's
reset move). Each servo reads annin_ar4_joystick_servo's config, with its joint states and its
output pointed at its own arm's namespace.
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

ARMS = ("left", "right")


def moveit_yaml(relative_path):
    """The dict of a YAML file of annin_ar4_moveit_config, read now (as the launch loads)."""
    share = get_package_share_directory("annin_ar4_moveit_config")
    with open(os.path.join(share, relative_path), encoding="utf-8") as handle:
        return yaml.safe_load(handle)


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
        DeclareLaunchArgument("deadzone", default_value="0.1",
                              description="joy_node's deadzone of the sticks"),
        DeclareLaunchArgument("check_collisions", default_value="False",
                              choices=["True", "False"],
                              description="Servo slows and stops short of collisions, the "
                                          "other arm's included"),
    ]

    robot_description = {"robot_description": xacro(
        "annin_ar4_description", "urdf/ar.urdf.xacro",
        ("ar_model", ar_model), ("tf_prefix", tf_prefix), ("include_gripper", include_gripper))}
    robot_description_semantic = {"robot_description_semantic": xacro(
        "annin_ar4_moveit_config", "srdf/ar.srdf.xacro", ("name", ar_model),
        ("tf_prefix", tf_prefix), ("include_gripper", include_gripper))}
    robot_description_kinematics = {
        "robot_description_kinematics": moveit_yaml("config/kinematics.yaml")}
    joint_limits = ParameterFile(
        PathJoinSubstitution([FindPackageShare("annin_ar4_moveit_config"),
                              "config/joint_limits.yaml"]),
        allow_substs=True)
    servo_config = ParameterBuilder("annin_ar4_joystick_servo").yaml(
        "config/moveit_servo.yaml").to_dict()
    # The config names the one-arm system's absolute topics; relative names resolve in each
    # servo's namespace, so each reads and drives its own arm.
    servo_config.update({
        "joint_topic": "joint_states",
        "command_out_topic": "joint_trajectory_controller/joint_trajectory",
    })

    nodes = []
    for arm in ARMS:
        nodes.append(Node(
            package="moveit_servo",
            executable="servo_node",
            name="servo_node",
            namespace=arm,
            output="screen",
            parameters=[
                {"moveit_servo": servo_config},
                {"moveit_servo.check_collisions": LaunchConfiguration("check_collisions")},
                {"update_period": 0.01},
                {"planning_group_name": "ar_manipulator"},
                robot_description,
                robot_description_semantic,
                robot_description_kinematics,
                joint_limits,
                {"use_sim_time": use_sim_time},
            ],
        ))
    nodes.append(Node(package="joy", executable="joy_node", output="screen",
                      parameters=[{"deadzone": LaunchConfiguration("deadzone")}]))
    nodes.append(Node(
        package="annin_ar4_joystick_servo",
        executable="joystick_servo.py",
        output="screen",
        parameters=[{"arms": list(ARMS), "use_sim_time": use_sim_time}],
    ))
    return LaunchDescription(arguments + nodes)
