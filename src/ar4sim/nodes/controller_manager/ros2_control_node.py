"""`ros2 run controller_manager ros2_control_node`: a manager driven by the wall clock.

The robot description comes from the `robot_description` topic; the loop starts once it has
arrived and runs at `update_rate` until the executable is stopped. In a simulated world the world
server creates the manager itself and drives it in simulated time instead.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from ar4sim.nodes.registry import RunContext


def main(run: RunContext) -> int:
    """Run a controller manager node until shutdown; return 0."""
    from ar4sim.nodes.controller_manager.manager_node import ControllerManagerNode

    cm = ControllerManagerNode(run.graph, cli_args=run.argv)
    cm.spin_in_background()
    try:
        while not run.shutdown.is_set():
            if cm.description_ready.is_set():
                cm.start_wall_clock()
            run.shutdown.wait(0.1)
    finally:
        cm.shutdown()
    return 0
