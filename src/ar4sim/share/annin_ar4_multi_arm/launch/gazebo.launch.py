"""Two AR4 arms, /left and /right, in one simulated world with a shared clock.

Each arm gets a robot_state_publisher (its URDF from xacro), a spawner for its joint state
broadcaster, trajectory controller and gripper controller, and a `create` node that places it
in the world (x = -0.5 m for /left, 0.5 m for /right). One bridge brings the world's /clock.

Cameras: `scene_camera:=true` (the default) runs the world with a camera that sees both arms
(/scene_camera/image_raw, /scene_camera/camera_info), `false` the empty world;
`wrist_cameras:=true` gives each arm a camera on its flange (/left/wrist_camera/image_raw, ...).
"""

import tempfile

from launch.actions import DeclareLaunchArgument, IncludeLaunchDescription
from launch.conditions import IfCondition, UnlessCondition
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

from launch import LaunchDescription

ARMS = {"/left": "-0.5", "/right": "0.5"}


class ControllersFileWithPrefix(Substitution):
    """A copy of a controllers file with `$(var tf_prefix)` replaced; evaluates to its path."""

    def __init__(self, source, tf_prefix=""):
        super().__init__()
        self.source = source
        self.tf_prefix = tf_prefix

    def describe(self):
        return f"ControllersFileWithPrefix({self.source.describe()})"

    def perform(self, context):
        path = self.source.perform(context)
        prefix = (
            self.tf_prefix if isinstance(self.tf_prefix, str) else self.tf_prefix.perform(context)
        )
        with open(path, encoding="utf-8") as handle:
            text = handle.read().replace("$(var tf_prefix)", prefix)
        with tempfile.NamedTemporaryFile("w", suffix=".yaml", delete=False) as out:
            out.write(text)
        return out.name


def arm_nodes(namespace, ar_model, wrist_camera):
    controllers = ControllersFileWithPrefix(
        PathJoinSubstitution([FindPackageShare("annin_ar4_driver"), "config", "controllers.yaml"])
    )
    urdf = Command(
        [
            PathJoinSubstitution([FindExecutable(name="xacro")]),
            " ",
            PathJoinSubstitution(
                [FindPackageShare("annin_ar4_description"), "urdf", "ar_gazebo.urdf.xacro"]
            ),
            " ar_model:=",
            ar_model,
            f" namespace:={namespace}",
            " wrist_camera:=",
            wrist_camera,
            " simulation_controllers:=",
            controllers,
        ]
    )
    manager = f"{namespace}/controller_manager"
    return [
        Node(
            package="robot_state_publisher",
            executable="robot_state_publisher",
            output="both",
            parameters=[{"robot_description": urdf}, {"use_sim_time": True}],
            namespace=namespace,
            remappings=[("/tf", "tf"), ("/tf_static", "tf_static")],
        ),
        Node(
            package="controller_manager",
            executable="spawner",
            arguments=["joint_state_broadcaster", "-c", manager],
            namespace=namespace,
        ),
        Node(
            package="controller_manager",
            executable="spawner",
            arguments=["joint_trajectory_controller", "--param-file", controllers, "-c", manager],
        ),
        Node(
            package="controller_manager",
            executable="spawner",
            arguments=["gripper_controller", "--param-file", controllers, "-c", manager],
        ),
        Node(
            package="ros_gz_sim",
            executable="create",
            arguments=[
                "-name",
                f"{namespace}_arm",
                "-topic",
                f"{namespace}/robot_description",
                "-x",
                ARMS[namespace],
                "-y",
                "0",
                "-z",
                "0",
            ],
            output="screen",
            namespace=namespace,
        ),
    ]


def generate_launch_description():
    ar_model = LaunchConfiguration("ar_model")
    scene_camera = LaunchConfiguration("scene_camera")
    # The scene camera is a sensor of the world file, so the argument picks the world.
    worlds = [
        (PathJoinSubstitution([FindPackageShare("annin_ar4_multi_arm"), "worlds",
                               "dual_arm.world"]), IfCondition(scene_camera)),
        (PathJoinSubstitution([FindPackageShare("annin_ar4_gazebo"), "worlds", "empty.world"]),
         UnlessCondition(scene_camera)),
    ]
    world_servers = [
        IncludeLaunchDescription(
            PythonLaunchDescriptionSource(
                PathJoinSubstitution([FindPackageShare("ros_gz_sim"), "launch",
                                      "gz_sim.launch.py"])
            ),
            launch_arguments=[("gz_args", ["-r -v 4 ", world]), ("on_exit_shutdown", "True")],
            condition=condition,
        )
        for world, condition in worlds
    ]
    clock_bridge = Node(
        package="ros_gz_bridge",
        executable="parameter_bridge",
        arguments=["/clock@rosgraph_msgs/msg/Clock[ignition.msgs.Clock"],
        output="screen",
    )
    wrist_cameras = LaunchConfiguration("wrist_cameras")
    nodes = [node for namespace in ARMS for node in arm_nodes(namespace, ar_model, wrist_cameras)]
    return LaunchDescription(
        [
            DeclareLaunchArgument(
                "ar_model",
                default_value="mk3",
                choices=["mk1", "mk2", "mk3"],
                description="Model of AR4",
            ),
            DeclareLaunchArgument(
                "scene_camera",
                default_value="true",
                choices=["true", "false"],
                description="A camera that sees both arms (/scene_camera/image_raw)",
            ),
            DeclareLaunchArgument(
                "wrist_cameras",
                default_value="false",
                choices=["true", "false"],
                description="A camera on each arm's flange (/left/wrist_camera/image_raw, ...)",
            ),
            *world_servers,
            *nodes,
            clock_bridge,
        ]
    )
