import logging
import time

import pytest

from ar4sim.graph import (
    Context,
    DurabilityPolicy,
    GraphError,
    Node,
    QoSProfile,
    SingleThreadedExecutor,
)


def spin_until(executor: SingleThreadedExecutor, condition, timeout_s: float = 5.0) -> bool:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if condition():
            return True
        executor.spin_once(0.05)
    return condition()


def test_local_subscribers_get_the_published_object_itself(ctx: Context) -> None:
    talker = Node(ctx, "talker")
    listeners = [Node(ctx, f"listener_{i}") for i in range(2)]
    got: list[list[object]] = [[], []]
    for i, node in enumerate(listeners):
        node.create_subscription("std_msgs/msg/String", "/chatter", got[i].append, 10)
    pub = talker.create_publisher("std_msgs/msg/String", "chatter", 10)
    executor = SingleThreadedExecutor()
    for node in (talker, *listeners):
        executor.add_node(node)
    msg = ctx.store.new("std_msgs/msg/String", data="hello")
    pub.publish(msg)
    assert spin_until(executor, lambda: all(got))
    # Both subscribers hold the very object: nothing was serialised on the way.
    assert got[0][0] is msg and got[1][0] is msg


def test_queue_keeps_last_depth_messages_until_spun(ctx: Context) -> None:
    node = Node(ctx, "queue_node")
    got: list[str] = []
    node.create_subscription("std_msgs/msg/String", "q", lambda m: got.append(m.data), 3)
    pub = node.create_publisher("std_msgs/msg/String", "q", 10)
    for i in range(6):
        pub.publish(ctx.store.new("std_msgs/msg/String", data=str(i)))
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    spin_until(executor, lambda: len(got) >= 3, 1.0)
    assert got == ["3", "4", "5"]


def test_publish_of_wrong_type_is_a_clear_error(ctx: Context) -> None:
    node = Node(ctx, "typed")
    pub = node.create_publisher("std_msgs/msg/String", "typed", 10)
    with pytest.raises(GraphError, match="sends std_msgs/msg/String, got std_msgs/msg/Bool"):
        pub.publish(ctx.store.new("std_msgs/msg/Bool", data=True))


def test_type_mismatch_in_process_is_warned_counted_and_dropped(
    ctx: Context, caplog: pytest.LogCaptureFixture
) -> None:
    node = Node(ctx, "mismatch")
    got: list[object] = []
    sub = node.create_subscription("std_msgs/msg/String", "mixed", got.append, 10)
    pub = node.create_publisher("std_msgs/msg/Bool", "mixed", 10)
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    with caplog.at_level(logging.WARNING):
        for _ in range(2):
            pub.publish(ctx.store.new("std_msgs/msg/Bool", data=True))
        executor.spin_once(0.1)
    assert got == []
    assert sub.dropped_type_mismatch == 2
    assert "sends std_msgs/msg/Bool" in caplog.text and "1 so far" in caplog.text


def test_transient_local_late_subscriber_in_process(ctx: Context) -> None:
    latched = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL)
    pub_node = Node(ctx, "describer")
    pub = pub_node.create_publisher("std_msgs/msg/String", "robot_description", latched)
    pub.publish(ctx.store.new("std_msgs/msg/String", data="old"))
    pub.publish(ctx.store.new("std_msgs/msg/String", data="<robot/>"))
    late = Node(ctx, "late")
    got: list[str] = []
    late.create_subscription(
        "std_msgs/msg/String", "/robot_description", lambda m: got.append(m.data), latched
    )
    volatile: list[str] = []
    late.create_subscription(
        "std_msgs/msg/String", "/robot_description", lambda m: volatile.append(m.data), 10
    )
    executor = SingleThreadedExecutor()
    executor.add_node(late)
    assert spin_until(executor, lambda: got == ["<robot/>"], 2.0)
    assert volatile == []


CHILD_TALKER = """
    import time
    from ar4sim.graph import Context, Node, SingleThreadedExecutor
    with Context() as ctx:
        node = Node(ctx, "remote_talker")
        pub = node.create_publisher("std_msgs/msg/String", "/xchatter", 10)
        acked = []
        node.create_subscription("std_msgs/msg/String", "/xack", acked.append, 10)
        executor = SingleThreadedExecutor()
        executor.add_node(node)
        print("ready", ctx.zid, flush=True)
        deadline = time.monotonic() + 10
        i = 0
        while not acked and time.monotonic() < deadline:
            i += 1
            pub.publish(ctx.store.new("std_msgs/msg/String", data=f"msg {i}"))
            executor.spin_once(0.05)
        print("acked" if acked else "no ack", flush=True)
"""


def test_pubsub_across_two_processes_and_introspection(ctx: Context, peer) -> None:
    node = Node(ctx, "local_listener")
    got: list[str] = []
    node.create_subscription("std_msgs/msg/String", "/xchatter", lambda m: got.append(m.data), 10)
    ack = node.create_publisher("std_msgs/msg/String", "/xack", 10)
    child = peer(CHILD_TALKER)
    zid = child.wait_line("ready").split()[1]
    with Context(router_endpoint=ctx.settings.router_endpoint) as fresh:
        # A new Context knows the graph as soon as it exists, other processes included.
        assert "/remote_talker" in fresh.graph.node_names()
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    assert spin_until(executor, lambda: len(got) >= 3, 10.0), "no message from the other process"
    assert all(text.startswith("msg ") for text in got)
    # The other process's node and its endpoints are in this process's graph.
    assert ctx.graph.wait_for_node("/remote_talker", 5.0)
    info = ctx.graph.node("/remote_talker")
    assert info is not None and info.zid == zid
    assert {(e.name, e.type_name) for e in info.publishers} >= {
        ("/xchatter", "std_msgs/msg/String")
    }
    assert ctx.graph.topics()["/xchatter"] == ["std_msgs/msg/String"]
    ack.publish(ctx.store.new("std_msgs/msg/String", data="ok"))
    assert "acked" in child.finish()
    assert ctx.graph.wait_for(lambda g: g.node("/remote_talker") is None, 5.0)


def test_node_name_used_twice_is_a_warning_not_a_crash(
    ctx: Context, caplog: pytest.LogCaptureFixture
) -> None:
    with caplog.at_level(logging.WARNING):
        first = Node(ctx, "twin", namespace="/dup")
        assert ctx.graph.wait_for_node("/dup/twin", 2.0)
        second = Node(ctx, "twin", namespace="/dup")
    assert ctx.duplicate_node_names == 1
    assert "/dup/twin is already in the graph" in caplog.text
    assert first.get_fully_qualified_name() == second.get_fully_qualified_name()
    assert ctx.graph.wait_for(lambda g: g.node_names().count("/dup/twin") == 2, 2.0)


def test_serialised_once_per_message_and_only_for_other_processes() -> None:
    from ar4sim.msgs import TypeStore

    class CountingStore(TypeStore):
        serialized = 0

        def encoder(self, name):
            encode = super().encoder(name)

            def counted(msg):
                CountingStore.serialized += 1
                return encode(msg)

            return counted

    with Context(store=CountingStore()) as ctx:
        node = Node(ctx, "fanout")
        got: list[object] = []
        for _ in range(3):
            node.create_subscription("std_msgs/msg/String", "/fan", got.append, 100)
        pub = node.create_publisher("std_msgs/msg/String", "/fan", 10)
        executor = SingleThreadedExecutor()
        executor.add_node(node)
        before = CountingStore.serialized
        for _ in range(5):
            pub.publish(ctx.store.new("std_msgs/msg/String", data="x"))
        assert spin_until(executor, lambda: len(got) == 15)
        assert CountingStore.serialized == before  # nobody outside: nothing serialised
        with Context(router_endpoint=ctx.settings.router_endpoint) as other:
            remote: list[object] = []
            Node(other, "far_reader").create_subscription(
                "std_msgs/msg/String", "/fan", remote.append, 100
            )
            deadline = time.monotonic() + 3
            while not pub._remote_matched and time.monotonic() < deadline:
                time.sleep(0.01)
            for _ in range(5):
                pub.publish(ctx.store.new("std_msgs/msg/String", data="y"))
            assert spin_until(executor, lambda: len(got) == 30)
            assert CountingStore.serialized == before + 5  # once per message, not per reader


def test_node_with_bad_override_fails_clearly_and_leaves_no_trace(ctx: Context) -> None:
    from ar4sim.graph.parameters import ParameterError

    with pytest.raises(ParameterError, match="use_sim_time"):
        Node(ctx, "broken", cli_args=["--ros-args", "-p", "use_sim_time:=5"])
    assert ctx.nodes() == []
    assert ctx.graph.wait_for(lambda g: "/broken" not in g.node_names(), 2.0)


def test_publish_after_destroy_or_close_returns_false(caplog: pytest.LogCaptureFixture) -> None:
    with Context() as ctx:
        node = Node(ctx, "closing")
        pub = node.create_publisher("std_msgs/msg/String", "/closing", 10)
        msg = ctx.store.new("std_msgs/msg/String", data="x")
        assert pub.publish(msg) is True
        node.destroy_node()
        with caplog.at_level(logging.WARNING):
            assert pub.publish(msg) is False
            assert pub.publish(msg) is False
    assert caplog.text.count("was destroyed; message dropped") == 1


def test_a_name_freed_by_destroy_can_be_taken_again_without_warning(
    ctx: Context, caplog: pytest.LogCaptureFixture
) -> None:
    with caplog.at_level(logging.WARNING):
        for _ in range(3):
            Node(ctx, "reborn").destroy_node()
    assert ctx.duplicate_node_names == 0 and "already in the graph" not in caplog.text


class Text:
    """A message class of std_msgs/msg/String that is not the store's (as rclpy's layer has)."""

    def __init__(self, data: str) -> None:
        self.data = data


def test_publish_form_copies_for_subscriptions_of_the_form_and_converts_once_for_the_rest(
    ctx: Context,
) -> None:
    node = Node(ctx, "former")
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    conversions: list[str] = []

    def to_store(msg: Text):
        conversions.append(msg.data)
        return ctx.store.new("std_msgs/msg/String", data=msg.data)

    def copy(msg: Text) -> Text:
        return Text(msg.data)

    latched = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL)
    pub = node.create_publisher("std_msgs/msg/String", "/form", latched)
    alone = Text("nobody else")
    assert pub.publish_form(alone, Text, to_store, copy)
    assert conversions == ["nobody else"]  # kept for late subscribers, so converted once
    conversions.clear()
    formed: list[object] = []
    stored: list[object] = []
    node.create_subscription("std_msgs/msg/String", "/form", formed.append, latched, form=Text)
    node.create_subscription("std_msgs/msg/String", "/form", stored.append, latched)
    assert spin_until(executor, lambda: len(formed) == len(stored) == 1)
    # A late subscription of the form gets what was kept: the store's message.
    assert [type(m).__name__ for m in formed] == ["std_msgs__msg__String"]
    sent = Text("hello")
    assert pub.publish_form(sent, Text, to_store, copy)
    assert spin_until(executor, lambda: len(formed) == len(stored) == 2)
    assert isinstance(formed[1], Text) and formed[1] is not sent and formed[1].data == "hello"
    assert stored[1].data == "hello" and stored[1].__msgtype__ == "std_msgs/msg/String"
    assert conversions == ["hello"]  # one store message for the cache and the store subscriber
    pub.destroy()
    assert pub.publish_form(sent, Text, to_store, copy) is False


def test_a_direct_subscription_runs_in_the_publishing_thread_without_an_executor(
    ctx: Context,
) -> None:
    import threading

    node = Node(ctx, "direct")
    seen: list[tuple[str, str]] = []
    node.create_subscription(
        "std_msgs/msg/String", "/direct", lambda m: seen.append(
            (m.data, threading.current_thread().name)), 10, direct=True)
    pub = node.create_publisher("std_msgs/msg/String", "/direct", 10)

    def publish() -> None:
        pub.publish(ctx.store.new("std_msgs/msg/String", data="now"))

    thread = threading.Thread(target=publish, name="the publisher")
    thread.start()
    thread.join()
    # Delivered before publish returned, on its thread, and nobody spun an executor.
    assert seen == [("now", "the publisher")]


def test_raw_subscriptions_get_cdr_and_serialized_publishing_reaches_every_kind(
    ctx: Context,
) -> None:
    """A recorder subscribes raw and a player publishes bytes: both sides meet the rest."""
    node = Node(ctx, "raw")
    raw: list[bytes] = []
    typed: list[str] = []
    node.create_subscription("std_msgs/msg/String", "/raw", raw.append, 10, raw=True,
                             direct=True)
    node.create_subscription("std_msgs/msg/String", "/raw", lambda m: typed.append(m.data), 10,
                             direct=True)
    latched = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL)
    pub = node.create_publisher("std_msgs/msg/String", "/raw", latched)
    pub.publish(ctx.store.new("std_msgs/msg/String", data="object"))
    cdr = ctx.store.serialize(ctx.store.new("std_msgs/msg/String", data="bytes"),
                              "std_msgs/msg/String")
    assert pub.publish_serialized(cdr)
    assert typed == ["object", "bytes"]
    assert raw[0][:4] == b"\x00\x01\x00\x00" and b"object" in raw[0]
    assert raw[1] == cdr
    # The transient-local cache keeps the message, so a late subscriber gets "bytes" too.
    assert [m.data for m in pub.latched()] == ["bytes"]
    with pytest.raises(GraphError, match="not a CDR std_msgs/msg/String"):
        pub.publish_serialized(b"\x00\x01")


def test_raw_subscription_takes_another_process_bytes_undecoded(ctx: Context, peer) -> None:
    node = Node(ctx, "raw_listener")
    got: list[bytes] = []
    node.create_subscription("std_msgs/msg/String", "/xchatter", got.append, 10, raw=True)
    ack = node.create_publisher("std_msgs/msg/String", "/xack", 10)
    child = peer(CHILD_TALKER)
    child.wait_line("ready")
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    assert spin_until(executor, lambda: len(got) >= 2, 10.0)
    assert all(isinstance(b, bytes) and b"msg " in b for b in got)
    assert ctx.store.deserialize(got[0], "std_msgs/msg/String").data.startswith("msg ")
    ack.publish(ctx.store.new("std_msgs/msg/String", data="ok"))
    assert "acked" in child.finish()


def test_message_info_says_when_each_message_was_sent_and_received(ctx: Context, peer) -> None:
    node = Node(ctx, "info_listener")
    got: list[tuple[str, dict]] = []
    node.create_subscription("std_msgs/msg/String", "/xchatter",
                             lambda m, info: got.append((m.data, info)), 10, message_info=True)
    ack = node.create_publisher("std_msgs/msg/String", "/xack", 10)
    child = peer(CHILD_TALKER)
    child.wait_line("ready")
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    assert spin_until(executor, lambda: len(got) >= 3, 10.0)
    ack.publish(ctx.store.new("std_msgs/msg/String", data="ok"))
    assert "acked" in child.finish()
    infos = [info for _, info in got]
    # The talker's sequence numbers and send times (from each attachment), this side's count.
    sequence = [info["publication_sequence_number"] for info in infos]
    assert sequence == sorted(sequence) and len(set(sequence)) == len(sequence)
    assert [info["reception_sequence_number"] for info in infos] == list(
        range(1, len(infos) + 1))
    for info in infos:
        assert 0 <= info["received_timestamp"] - info["source_timestamp"] < 2_000_000_000
    # A message published in this process is sent and received now.
    local: list[dict] = []
    node.create_subscription("std_msgs/msg/String", "/here", lambda m, info: local.append(info),
                             10, message_info=True, direct=True)
    before = time.time_ns()
    node.create_publisher("std_msgs/msg/String", "/here", 10).publish(
        ctx.store.new("std_msgs/msg/String", data="x"))
    assert len(local) == 1 and local[0]["source_timestamp"] >= before
