"""The launch's own ROS node: one graph node per launch, spun in a thread while it runs.

Actions that talk to the graph themselves (RosTimer's ROS-time timer, SetUseSimTime, the
loading of composable nodes) share it, as launch_ros's actions share its `launch_ros_<pid>`
node. It needs a running launch (a LaunchService): a bare LaunchContext has no graph.
"""

from __future__ import annotations

import os
import threading
from typing import TYPE_CHECKING

from ar4sim.launch.errors import LaunchError

if TYPE_CHECKING:
    from ar4sim.graph import Node
    from ar4sim.launch.launch_context import LaunchContext

_KEY = "launch_ros_node"
_LOCK = threading.Lock()


def get_ros_node(context: LaunchContext) -> Node:
    """Return the launch's ROS node (`launch_ros_<pid>`), creating and spinning it on first use.

    It is destroyed when the launch shuts down.
    """
    with _LOCK:
        node = getattr(context.locals, _KEY, None)
        if node is not None:
            return node
        runtime = context.runtime
        if runtime is None:
            raise LaunchError(
                "this action needs the launch's ROS node, which only a running launch has "
                "(run it from a LaunchService, not with a bare LaunchContext)"
            )
        from ar4sim.graph import Node, SingleThreadedExecutor

        node = Node(runtime.graph(), f"launch_ros_{os.getpid()}")
        executor = SingleThreadedExecutor()
        executor.add_node(node)
        thread = threading.Thread(target=executor.spin, name="launch_ros node", daemon=True)
        thread.start()
        # A global: every scope of the launch shares the one node.
        context.extend_globals({_KEY: node})

        def stop() -> None:
            executor.shutdown()
            thread.join(2.0)
            node.destroy_node()

        runtime.on_shutdown(stop)
        return node
