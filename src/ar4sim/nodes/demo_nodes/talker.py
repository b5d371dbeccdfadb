"""`demo_nodes talker`: publish 'Hello World: N' on `chatter` once per `period_s` (default 1 s)."""

from __future__ import annotations

from typing import TYPE_CHECKING

from ar4sim.nodes.demo_nodes.spin import spin_until_shutdown

if TYPE_CHECKING:
    from ar4sim.nodes.registry import RunContext


def main(run: RunContext) -> int:
    """Publish until shutdown."""
    from ar4sim.graph import Node

    node = Node(run.graph, "talker", cli_args=run.argv)
    period_s = float(node.declare_parameter("period_s", 1.0).value)
    publisher = node.create_publisher("std_msgs/msg/String", "chatter", 10)
    store = run.graph.store
    count = 0

    def publish() -> None:
        nonlocal count
        count += 1
        msg = store.new("std_msgs/msg/String", data=f"Hello World: {count}")
        node.get_logger().info(f"Publishing: '{msg.data}'")
        publisher.publish(msg)

    node.create_timer(period_s, publish)
    return spin_until_shutdown(node, run)
