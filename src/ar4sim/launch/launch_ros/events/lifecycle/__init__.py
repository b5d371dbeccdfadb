"""Lifecycle events: ChangeState (asks nodes for a transition), StateTransition (one happened)."""

from ar4sim.launch.launch_ros.events.lifecycle.change_state import ChangeState
from ar4sim.launch.launch_ros.events.lifecycle.lifecycle_node_matchers import matches_node_name
from ar4sim.launch.launch_ros.events.lifecycle.state_transition import StateTransition

__all__ = ["ChangeState", "StateTransition", "matches_node_name"]
