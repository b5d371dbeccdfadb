"""Start the simulated world, as ros_gz_sim's gz_sim.launch.py starts Gazebo.

`gz_args` are the world server's arguments (`-r -v 4 WORLD_FILE`: run at once, verbosity,
world). With `on_exit_shutdown` true, the whole launch stops when the world server exits.
The world server is the executable ("ros_gz_sim", "gz_server"); where none is registered the
file says so and starts nothing.
"""

import shlex

from launch.actions import DeclareLaunchArgument, LogInfo, OpaqueFunction, Shutdown
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node

from launch import LaunchDescription

WORLD_SERVER = ("ros_gz_sim", "gz_server")


def start_world_server(context):
    # Asked when the launch runs, of the registry this launch uses, so that a server registered
    # later (or left out on purpose) is seen as it is.
    registry = context.runtime.registry if context.runtime is not None else None
    if registry is None:
        from ar4sim.nodes.catalog import default_registry

        registry = default_registry()
    gz_args = LaunchConfiguration("gz_args").perform(context)
    if WORLD_SERVER not in registry:
        return [
            LogInfo(msg=f"no world server exists yet; not starting one for gz_args '{gz_args}'")
        ]
    stop_all = LaunchConfiguration("on_exit_shutdown").perform(context).lower() in ("true", "1")
    return [
        Node(
            package=WORLD_SERVER[0],
            executable=WORLD_SERVER[1],
            arguments=shlex.split(gz_args),
            output="screen",
            on_exit=[Shutdown()] if stop_all else None,
        )
    ]


def generate_launch_description():
    return LaunchDescription(
        [
            DeclareLaunchArgument(
                "gz_args", default_value="", description="Arguments for the world server"
            ),
            DeclareLaunchArgument(
                "gz_version",
                default_value="8",
                description="Gazebo version (kept for compatibility)",
            ),
            DeclareLaunchArgument(
                "on_exit_shutdown",
                default_value="False",
                description="Shut down the whole launch when the world server exits",
            ),
            OpaqueFunction(function=start_world_server),
        ]
    )
