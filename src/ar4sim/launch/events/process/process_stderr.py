"""`launch.events.process.process_stderr`, the module path ROS 2 gives.

The code is in ar4sim.launch.events.process_events.
"""

from ar4sim.launch.events.process_events import ProcessStderr

__all__ = ["ProcessStderr"]
