"""`launch.events.process.running_process_event`, the module path ROS 2 gives.

The code is in ar4sim.launch.events.process_events.
"""

from ar4sim.launch.events.process_events import RunningProcessEvent

__all__ = ["RunningProcessEvent"]
