"""One AR4 arm in the root namespace of the empty world, as annin_ar4_gazebo starts it.

A robot_state_publisher with the simulation URDF, the world server with the clock bridge, a
`create` node that spawns the arm from `robot_description`, and spawners for the joint state
broadcaster, the trajectory controller and the gripper controller on /controller_manager.
"""

import os
import tempfile

from launch.actions import DeclareLaunchArgument, IncludeLaunchDescription
from launch.launch_description_sources import PythonLaunchDescriptionSource
from launch.substitution import Substitution
from launch.substitutions import (
    Command,
    FindExecutable,
    LaunchConfiguration,
    PathJoinSubstitution,
)
from launch_ros.actions import Node
from launch_ros.substitutions import FindPackageShare

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription


class ControllerConfigSubstitution(Substitution):
    """A copy of a controllers file with `$(var tf_prefix)` filled in; evaluates to its path."""

    def __init__(self, file_path, tf_prefix):
        super().__init__()
        self._file_path = file_path
        self._tf_prefix = tf_prefix

    def describe(self):
        return f"ControllerConfigSubstitution({self._file_path.describe()})"

    def perform(self, context):
        with open(self._file_path.perform(context), encoding="utf-8") as handle:
            text = handle.read().replace("$(var tf_prefix)", self._tf_prefix.perform(context))
        with tempfile.NamedTemporaryFile("w", suffix=".yaml", delete=False) as copy:
            copy.write(text)
        return copy.name


def spawner(controller):
    """A spawner of `controller` on the root controller manager, patient for 60 s."""
    return Node(package="controller_manager", executable="spawner",
                arguments=[controller, "-c", "/controller_manager",
                           "--controller-manager-timeout", "60"])


def generate_launch_description():
    ar_model = LaunchConfiguration("ar_model")
    tf_prefix = LaunchConfiguration("tf_prefix")
    controllers = ControllerConfigSubstitution(
        PathJoinSubstitution([FindPackageShare("annin_ar4_driver"), "config", "controllers.yaml"]),
        tf_prefix=tf_prefix)
    robot_description = {"robot_description": Command([
        PathJoinSubstitution([FindExecutable(name="xacro")]), " ",
        PathJoinSubstitution([FindPackageShare("annin_ar4_description"), "urdf",
                              "ar_gazebo.urdf.xacro"]),
        " ar_model:=", ar_model, " tf_prefix:=", tf_prefix,
        " simulation_controllers:=", controllers])}
    world = os.path.join(get_package_share_directory("annin_ar4_gazebo"), "worlds", "empty.world")
    return LaunchDescription([
        DeclareLaunchArgument("ar_model", default_value="mk3", choices=["mk1", "mk2", "mk3"],
                              description="Model of AR4"),
        DeclareLaunchArgument("tf_prefix", default_value="",
                              description="Prefix for AR4 tf_tree"),
        Node(package="ros_gz_bridge", executable="parameter_bridge",
             arguments=["/clock@rosgraph_msgs/msg/Clock[ignition.msgs.Clock"], output="screen"),
        IncludeLaunchDescription(
            PythonLaunchDescriptionSource(
                [FindPackageShare("ros_gz_sim"), "/launch", "/gz_sim.launch.py"]),
            launch_arguments={
                # Upstream asks Gazebo for Bullet Featherstone; ar4sim's world is MuJoCo.
                "gz_args": "-r -v 4 --physics-engine gz-physics-bullet-featherstone-plugin "
                           + world,
                "on_exit_shutdown": "True"}.items()),
        Node(package="ros_gz_sim", executable="create",
             arguments=["-name", ar_model, "-topic", "robot_description"], output="screen"),
        Node(package="robot_state_publisher", executable="robot_state_publisher",
             output="both", parameters=[robot_description]),
        spawner("joint_state_broadcaster"),
        spawner("joint_trajectory_controller"),
        spawner("gripper_controller"),
    ])
