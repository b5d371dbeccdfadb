"""`launch.events.timer_event`: the module path ROS 2 gives; TimerEvent lives with TimerAction."""

from ar4sim.launch.actions.timer_action import TimerEvent

__all__ = ["TimerEvent"]
