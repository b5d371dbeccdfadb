"""Held sends: a thread's messages reach this process at once and other processes together."""

from __future__ import annotations

import threading
import time
from typing import Any

import pytest

from ar4sim.graph import Context, Node, SingleThreadedExecutor

from .conftest import until

TOPIC = "/held/chatter"
STRING = "std_msgs/msg/String"


def _string(ctx: Context, text: str) -> Any:
    return ctx.store.new(STRING, data=text)


def _listen(ctx: Context, name: str) -> tuple[list[str], SingleThreadedExecutor]:
    node = Node(ctx, name)
    got: list[str] = []
    node.create_subscription(STRING, TOPIC, lambda m: got.append(str(m.data)), 10)
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    threading.Thread(target=executor.spin, daemon=True).start()
    return got, executor


def test_held_messages_reach_this_process_at_once_and_others_at_the_end_in_order(
    ctx: Context,
) -> None:
    # A second Context has a session of its own: to Zenoh it is another process.
    other = Context()
    try:
        here, here_exec = _listen(ctx, "here")
        there, there_exec = _listen(other, "there")
        publisher = Node(ctx, "talker").create_publisher(STRING, TOPIC, 10)
        assert until(lambda: publisher.get_subscription_count() == 2, 10.0)
        assert until(lambda: publisher.has_subscribers and publisher._remote_matched, 10.0)
        publisher.publish(_string(ctx, "before"))
        assert until(lambda: there == ["before"], 10.0)
        with ctx.held_sends.hold():
            with ctx.held_sends.hold():  # an inner block joins the outer one
                for text in ("one", "two"):
                    assert publisher.publish(_string(ctx, text))
            publisher.publish(_string(ctx, "three"))
            assert until(lambda: here == ["before", "one", "two", "three"], 5.0)
            time.sleep(0.3)
            assert there == ["before"], "a held message left before the end of the block"
        assert until(lambda: there == ["before", "one", "two", "three"], 5.0), there
        # Another thread's sends are not held by this one's block.
        with ctx.held_sends.hold():
            sender = threading.Thread(target=publisher.publish, args=(_string(ctx, "free"),))
            sender.start()
            sender.join()
            assert until(lambda: there[-1:] == ["free"], 5.0), there
        here_exec.shutdown()
        there_exec.shutdown()
    finally:
        other.close()


def test_a_publisher_destroyed_before_the_end_of_the_block_is_skipped_with_a_warning(
    ctx: Context, caplog: pytest.LogCaptureFixture,
) -> None:
    other = Context()
    try:
        there, there_exec = _listen(other, "there")
        node = Node(ctx, "talker")
        gone = node.create_publisher(STRING, TOPIC, 10)
        kept = Node(ctx, "talker_2").create_publisher(STRING, TOPIC, 10)
        assert until(lambda: gone._remote_matched and kept._remote_matched, 10.0)
        with ctx.held_sends.hold():
            gone.publish(_string(ctx, "lost"))
            kept.publish(_string(ctx, "kept"))
            gone.destroy()
        assert until(lambda: there == ["kept"], 5.0), there
        assert f"publisher of {TOPIC} cannot send" in caplog.text
        there_exec.shutdown()
    finally:
        other.close()
