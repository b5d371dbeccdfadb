"""The events of launch_ros and their matchers."""

from ar4sim.launch.launch_ros.events import lifecycle
from ar4sim.launch.launch_ros.events.matchers import matches_node_name

__all__ = ["lifecycle", "matches_node_name"]
