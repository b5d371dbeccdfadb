"""`launch.LaunchIntrospector`: print a launch description as a tree without running it."""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from ar4sim.launch.launch_description import LaunchDescription


class LaunchIntrospector:
    """Formats descriptions the way `ar4sim launch -p` (ROS 2's `ros2 launch -p`) shows them."""

    def format_launch_description(self, launch_description: LaunchDescription) -> str:
        """Return the entity tree of `launch_description`, one line per entity."""
        from ar4sim.launch.introspection import format_launch_description

        return format_launch_description(launch_description)
