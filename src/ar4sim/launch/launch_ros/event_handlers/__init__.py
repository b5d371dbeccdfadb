"""The event handlers of launch_ros."""

from ar4sim.launch.launch_ros.event_handlers.on_state_transition import OnStateTransition

__all__ = ["OnStateTransition"]
