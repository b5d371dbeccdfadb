"""The two terminals of the MoveIt example, for the move_group system tests of this folder.

`moveit_system()` starts the dual-arm world, then the examples' moveit.launch.py on its graph, as
a user runs them, and yields once both move_groups said they are ready. `GraphPeer` is the test's
own node on that graph, spinning in a thread, with a blocking service call.
"""

from __future__ import annotations

import threading
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

from system.rig import System, start_system

JOINTS = [f"joint_{i}" for i in range(1, 7)]
READY_LINE = "You can start planning now!"


@contextmanager
def moveit_system() -> Iterator[tuple[System, System]]:
    """Yield (the world's launch, moveit.launch.py's) once both move_groups are ready."""
    system = start_system(["annin_ar4_multi_arm", "gazebo.launch.py"])
    moveit = System(["annin_ar4_multi_arm", "moveit.launch.py"], system.env)
    try:
        moveit.start()
        moveit.wait_for_line(READY_LINE, 60.0)
        moveit.wait_for_line(READY_LINE, 60.0)
        yield system, moveit
    finally:
        moveit.close()
        system.close()


class GraphPeer:
    """A node of the test on the system's graph (`env`'s domain and router), spun in a thread."""

    def __init__(self, env: dict[str, str], name: str) -> None:
        from ar4sim.graph import Context, MultiThreadedExecutor, Node

        self.context = Context(int(env["ROS_DOMAIN_ID"]), router_endpoint=env["AR4SIM_ROUTER"])
        self.node = Node(self.context, name)
        self.store = self.context.store
        self.executor = MultiThreadedExecutor(num_threads=4)
        self.executor.add_node(self.node)

    def spin(self) -> None:
        """Start spinning, once the subclass has made its subscriptions."""
        threading.Thread(target=self.executor.spin, daemon=True).start()

    def call(self, srv_type: str, name: str, **fields: Any) -> Any:
        """Call service `name` with a request of `fields`; fail the test if none answers."""
        client = self.node.create_client(srv_type, name)
        try:
            assert client.wait_for_service(timeout_s=10.0), f"no service {name}"
            return client.call(client.new_request(**fields), timeout_s=20.0)
        finally:
            self.node.destroy_client(client)

    def close(self) -> None:
        """Stop spinning and leave the graph."""
        self.executor.shutdown()
        self.context.close()
