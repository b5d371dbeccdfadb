"""The dual-arm system of gazebo.launch.py, and the web viewer (rviz2) showing both arms.

Arguments: `ar_model` (passed on), `viewer_host` (default 127.0.0.1; 0.0.0.0 opens the page to
other machines), `viewer_port` (default 8080), `demo_motion` (true: each arm waves once its
trajectory controller is up, so that a new user sees them move; default false).
"""

from launch.actions import DeclareLaunchArgument, IncludeLaunchDescription
from launch.conditions import IfCondition, UnlessCondition
from launch.launch_description_sources import PythonLaunchDescriptionSource
from launch.substitutions import LaunchConfiguration, PathJoinSubstitution
from launch_ros.actions import Node
from launch_ros.substitutions import FindPackageShare

from launch import LaunchDescription


def generate_launch_description():
    viewer_args = ["--host", LaunchConfiguration("viewer_host"),
                   "--port", LaunchConfiguration("viewer_port")]
    return LaunchDescription([
        DeclareLaunchArgument("ar_model", default_value="mk3",
                              choices=["mk1", "mk2", "mk3"], description="the AR4 model"),
        DeclareLaunchArgument("viewer_host", default_value="127.0.0.1",
                              description="where the viewer's page listens"),
        DeclareLaunchArgument("viewer_port", default_value="8080",
                              description="the viewer's port (the next free one if taken)"),
        DeclareLaunchArgument("demo_motion", default_value="false",
                              choices=["true", "false"],
                              description="wave both arms once, to see them move"),
        IncludeLaunchDescription(
            PythonLaunchDescriptionSource(PathJoinSubstitution(
                [FindPackageShare("annin_ar4_multi_arm"), "launch", "gazebo.launch.py"])),
            launch_arguments={"ar_model": LaunchConfiguration("ar_model")}.items(),
        ),
        Node(package="rviz2", executable="rviz2", output="screen",
             arguments=[*viewer_args, "--demo-motion"],
             condition=IfCondition(LaunchConfiguration("demo_motion"))),
        Node(package="rviz2", executable="rviz2", output="screen", arguments=viewer_args,
             condition=UnlessCondition(LaunchConfiguration("demo_motion"))),
    ])
