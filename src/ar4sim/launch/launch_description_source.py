"""`launch.launch_description_source`: where ROS 2 keeps LaunchDescriptionSource."""

from ar4sim.launch.launch_description_sources.launch_description_source import (
    LaunchDescriptionSource,
)

__all__ = ["LaunchDescriptionSource"]
