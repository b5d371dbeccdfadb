"""Transient-local topics: a subscriber that joins late still gets the latched sample."""

import time

from ar4sim.graph import Context, DurabilityPolicy, Node, QoSProfile, SingleThreadedExecutor

LATCHED = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL)

LATCHING_PUBLISHER = """
    import sys
    from ar4sim.graph import Context, DurabilityPolicy, Node, QoSProfile
    latched = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL)
    with Context() as ctx:
        node = Node(ctx, "robot_state_publisher", namespace="/left")
        pub = node.create_publisher("std_msgs/msg/String", "robot_description", latched)
        pub.publish(ctx.store.new("std_msgs/msg/String", data="stale"))
        pub.publish(ctx.store.new("std_msgs/msg/String", data="<robot name='left'/>"))
        print("published", flush=True)
        sys.stdin.read()
"""


def test_late_subscriber_in_another_process_gets_latched_sample(ctx: Context, peer) -> None:
    child = peer(LATCHING_PUBLISHER)
    child.wait_line("published")
    assert ctx.graph.wait_for_publishers("/left/robot_description", 5.0)
    time.sleep(0.1)  # join well after the publication
    node = Node(ctx, "late_viewer")
    got: list[str] = []
    node.create_subscription(
        "std_msgs/msg/String", "/left/robot_description", lambda m: got.append(m.data), LATCHED
    )
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    deadline = time.monotonic() + 5
    while not got and time.monotonic() < deadline:
        executor.spin_once(0.05)
    executor.spin_once(0.2)
    assert got == ["<robot name='left'/>"]
    endpoint = ctx.graph.publishers("/left/robot_description")[0]
    assert endpoint.node == "/left/robot_state_publisher"
    assert endpoint.qos is not None and endpoint.qos.durability == DurabilityPolicy.TRANSIENT_LOCAL
    child.finish()
