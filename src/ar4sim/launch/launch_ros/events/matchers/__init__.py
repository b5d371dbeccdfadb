"""Matchers of launch_ros's events: which node actions an event or handler is about."""

from ar4sim.launch.launch_ros.events.matchers.matches_node_name import matches_node_name

__all__ = ["matches_node_name"]
