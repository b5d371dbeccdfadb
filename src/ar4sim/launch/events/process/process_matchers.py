"""`launch.events.process.process_matchers`, the module path ROS 2 gives.

The code is in ar4sim.launch.events.process_events.
"""

from ar4sim.launch.events.process_events import matches_executable, matches_name, matches_pid

__all__ = ["matches_executable", "matches_name", "matches_pid"]
