"""`launch.events.process.process_io`, the module path ROS 2 gives.

The code is in ar4sim.launch.events.process_events.
"""

from ar4sim.launch.events.process_events import ProcessIO

__all__ = ["ProcessIO"]
