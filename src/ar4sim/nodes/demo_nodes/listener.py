"""`demo_nodes listener`: log every message heard on `chatter`."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from ar4sim.nodes.demo_nodes.spin import spin_until_shutdown

if TYPE_CHECKING:
    from ar4sim.nodes.registry import RunContext


def main(run: RunContext) -> int:
    """Listen until shutdown."""
    from ar4sim.graph import Node

    node = Node(run.graph, "listener", cli_args=run.argv)

    def heard(msg: Any) -> None:
        node.get_logger().info(f"I heard: [{msg.data}]")

    node.create_subscription("std_msgs/msg/String", "chatter", heard, 10)
    return spin_until_shutdown(node, run)
