"""`launch.events.process.process_stdin`, the module path ROS 2 gives.

The code is in ar4sim.launch.events.process_events.
"""

from ar4sim.launch.events.process_events import ProcessStdin

__all__ = ["ProcessStdin"]
