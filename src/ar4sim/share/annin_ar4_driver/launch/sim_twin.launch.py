"""A simulated AR4 beside the real one: a MuJoCo world whose arm follows the real arm's joints.

`driver.launch.py sim_twin:=True` runs this file in a process of its own, so the world's physics
and the follower never share an interpreter with the driver's control loop. The world (server
only) holds one AR4 under `/twin`, `twin_offset` metres along y from the real arm's base; its
controller manager runs the joint state broadcaster, the trajectory controller and (with the
gripper) the gripper controller, and `twin_follower` feeds them the real arm's `/joint_states`.
A viewer (`ar4sim run rviz2 rviz2`) then draws both: the real arm from `/robot_description` and
`/tf`, the twin from `/twin/robot_description` and `/twin/tf`.
"""

import os
import tempfile

from launch.actions import DeclareLaunchArgument, IncludeLaunchDescription, OpaqueFunction
from launch.conditions import IfCondition
from launch.launch_description_sources import PythonLaunchDescriptionSource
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

TWIN = "/twin"


def controllers_file(context):
    """The path of a copy of the arm's controllers.yaml with `$(var tf_prefix)` filled in."""
    source = os.path.join(get_package_share_directory("annin_ar4_driver"), "config",
                          "controllers.yaml")
    with open(source, encoding="utf-8") as handle:
        text = handle.read().replace("$(var tf_prefix)",
                                     LaunchConfiguration("tf_prefix").perform(context))
    with tempfile.NamedTemporaryFile("w", suffix=".yaml", delete=False) as copy:
        copy.write(text)
    return copy.name


def twin_nodes(context):
    ar_model = LaunchConfiguration("ar_model")
    tf_prefix = LaunchConfiguration("tf_prefix")
    include_gripper = LaunchConfiguration("include_gripper")
    controllers = controllers_file(context)
    urdf = Command([
        PathJoinSubstitution([FindExecutable(name="xacro")]), " ",
        PathJoinSubstitution([FindPackageShare("annin_ar4_description"), "urdf",
                              "ar_gazebo.urdf.xacro"]),
        " ar_model:=", ar_model, " tf_prefix:=", tf_prefix, f" namespace:={TWIN}",
        " simulation_controllers:=", controllers])
    manager = f"{TWIN}/controller_manager"

    def spawner(controller, condition=None):
        # Named apart from the driver's spawners, which are on the same graph.
        return Node(package="controller_manager", executable="spawner",
                    name=f"twin_spawner_{controller}",
                    arguments=[controller, "--param-file", controllers, "-c", manager,
                               "--controller-manager-timeout", "60"],
                    condition=condition)

    world = os.path.join(get_package_share_directory("annin_ar4_gazebo"), "worlds", "empty.world")
    return [
        IncludeLaunchDescription(
            PythonLaunchDescriptionSource(
                [FindPackageShare("ros_gz_sim"), "/launch", "/gz_sim.launch.py"]),
            launch_arguments={"gz_args": f"-s -r -v 1 {world}",
                              "on_exit_shutdown": "True"}.items()),
        Node(package="robot_state_publisher", executable="robot_state_publisher",
             namespace=TWIN, output="both",
             parameters=[{"robot_description": urdf}, {"use_sim_time": True}],
             remappings=[("/tf", "tf"), ("/tf_static", "tf_static")]),
        Node(package="ros_gz_sim", executable="create", namespace=TWIN, output="screen",
             arguments=["-name", f"{TWIN}_arm", "-topic", f"{TWIN}/robot_description",
                        "-x", "0", "-y", LaunchConfiguration("twin_offset"), "-z", "0"]),
        spawner("joint_state_broadcaster"),
        spawner("joint_trajectory_controller"),
        spawner("gripper_controller", IfCondition(include_gripper)),
        Node(package="annin_ar4_driver", executable="twin_follower", output="screen",
             parameters=[{"twin_namespace": TWIN, "tf_prefix": tf_prefix,
                          "source_joint_states": "/joint_states",
                          "include_gripper": include_gripper}]),
    ]


def generate_launch_description():
    return LaunchDescription([
        DeclareLaunchArgument("ar_model", default_value="mk3", choices=["mk1", "mk2", "mk3"],
                              description="Model of AR4 (the real arm's)"),
        DeclareLaunchArgument("tf_prefix", default_value="",
                              description="Prefix of the real arm's joint names"),
        DeclareLaunchArgument("include_gripper", default_value="True",
                              choices=["True", "False"],
                              description="Whether the real arm has the servo gripper"),
        DeclareLaunchArgument("twin_offset", default_value="0.6",
                              description="Where the twin stands: metres along y from the real "
                                          "arm's base, so the two do not overlap in the viewer"),
        OpaqueFunction(function=twin_nodes),
    ])
