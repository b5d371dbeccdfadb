"""`launch.events.process.shutdown_process`, the module path ROS 2 gives.

The code is in ar4sim.launch.events.process_events.
"""

from ar4sim.launch.events.process_events import ShutdownProcess

__all__ = ["ShutdownProcess"]
