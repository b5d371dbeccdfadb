"""Bad input from the network: malformed payloads, other types, missing attachments."""

import logging
import time

import pytest

from ar4sim.graph import Context, DurabilityPolicy, Node, QoSProfile, SingleThreadedExecutor
from ar4sim.graph.attachment import encode


def _spin(executor: SingleThreadedExecutor, condition, timeout_s: float = 5.0) -> bool:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline and not condition():
        executor.spin_once(0.05)
    return condition()


@pytest.fixture
def other(ctx: Context):
    """A second session, standing for another process on the same router."""
    context = Context(router_endpoint=ctx.settings.router_endpoint)
    yield context
    context.close()


def test_malformed_payloads_are_dropped_counted_and_survived(
    ctx: Context, other: Context, caplog: pytest.LogCaptureFixture
) -> None:
    node = Node(ctx, "robust_listener")
    got: list[str] = []
    sub = node.create_subscription(
        "std_msgs/msg/String", "/noisy", lambda m: got.append(m.data), 10
    )
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    garbage = [
        b"",
        b"\x07\x07",
        b"\x00\x01\x00\x00\xff\xff\xff\x7f",
        b"\x00\x01\x00\x00" + b"x" * 64,
    ]
    raw = other.session.declare_publisher(sub.key)
    deadline = time.monotonic() + 3
    while not raw.matching_status.matching and time.monotonic() < deadline:
        time.sleep(0.01)
    with caplog.at_level(logging.WARNING):
        for payload in garbage:
            raw.put(payload, attachment=encode(1, bytes(16)))
        raw.put(b"\x00\x01\x00\x00\x03\x00\x00\x00ok\x00")  # no attachment
        assert _spin(executor, lambda: bool(got) and sub.dropped_malformed >= len(garbage))
    assert sub.dropped_malformed == len(garbage)
    assert got == ["ok"]
    assert "dropped a malformed std_msgs/msg/String sample on /noisy (1 so far)" in caplog.text


def test_type_mismatch_across_processes_is_warned_and_dropped(
    ctx: Context, other: Context, caplog: pytest.LogCaptureFixture
) -> None:
    node = Node(ctx, "typed_listener")
    got: list[object] = []
    sub = node.create_subscription("std_msgs/msg/String", "/mixed_types", got.append, 10)
    talker = Node(other, "bool_talker")
    pub = talker.create_publisher("std_msgs/msg/Bool", "/mixed_types", 10)
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    deadline = time.monotonic() + 3
    while not pub._remote_matched and time.monotonic() < deadline:
        time.sleep(0.01)
    with caplog.at_level(logging.WARNING):
        for _ in range(3):
            pub.publish(other.store.new("std_msgs/msg/Bool", data=True))
        assert _spin(executor, lambda: sub.dropped_type_mismatch == 3)
    assert got == []
    assert "a publisher in another process sends std_msgs/msg/Bool" in caplog.text


def test_transient_local_late_subscriber_in_another_session(ctx: Context, other: Context) -> None:
    latched = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL)
    pub = Node(other, "publisher_of_description").create_publisher(
        "std_msgs/msg/String", "/late/robot_description", latched
    )
    for text in ("first", "<robot name='ar4'/>"):
        pub.publish(other.store.new("std_msgs/msg/String", data=text))
    time.sleep(0.1)
    node = Node(ctx, "late_joiner")
    got: list[str] = []
    node.create_subscription(
        "std_msgs/msg/String", "/late/robot_description", lambda m: got.append(m.data), latched
    )
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    assert _spin(executor, lambda: bool(got), 5.0), "the late subscriber got nothing"
    executor.spin_once(0.2)
    assert got == ["<robot name='ar4'/>"]
    pub.publish(other.store.new("std_msgs/msg/String", data="update"))
    assert _spin(executor, lambda: got[-1:] == ["update"], 3.0)
    assert got == ["<robot name='ar4'/>", "update"]
