"""Sim time for a whole process: one way in for /clock, shared by every node's clock.

In ROS 2 each node with `use_sim_time` subscribes to /clock itself. The graph still shows that
(each node keeps a `ClockSubscription` with its own liveliness token, so `ros2 node info` and
`count_subscribers("/clock")` read as in ROS 2), but the messages arrive once per process: the
Context's `SimTimeFeed` holds the one subscription to the intra-process bus and the one Zenoh
subscriber, reads each tick once, and sets every attached clock. With 32 arms a launch has about
160 sim-time nodes; a tick used to be delivered, checked and converted 160 times, on 160 Zenoh
callback threads for the ticks of another process.
"""

from __future__ import annotations

import threading
from typing import TYPE_CHECKING, Any

from ar4sim.graph.liveliness import EntityKind
from ar4sim.graph.qos import QoSProfile, ReliabilityPolicy
from ar4sim.graph.subscription import Subscription

if TYPE_CHECKING:
    from ar4sim.graph.clock import Clock
    from ar4sim.graph.node import Node

CLOCK_TOPIC = "/clock"
CLOCK_TYPE = "rosgraph_msgs/msg/Clock"
CLOCK_QOS = QoSProfile(depth=1, reliability=ReliabilityPolicy.BEST_EFFORT)
"""What rclpy's time source asks for: the latest tick only, best effort."""


class SimTimeFeed:
    """The /clock subscription of one Context, setting the clocks attached to it.

    One `Subscription` that the graph does not show (its nodes show theirs): publishers of this
    process hand it the message object, other processes' ticks come through its one Zenoh
    subscriber, and a malformed tick or one of another type is dropped and counted there. It
    exists while at least one clock is attached, so a process without sim-time nodes has no
    /clock subscriber.
    """

    def __init__(self, node: Node) -> None:
        self._clocks: tuple[Clock, ...] = ()
        # Warnings go to the log of the node that brought the feed up: one line per process.
        self._logger = node.get_logger()
        self.subscription = Subscription(
            node, CLOCK_TYPE, CLOCK_TOPIC, self._tick, CLOCK_QOS, node.default_callback_group,
            direct=True, announce=False,
        )

    @property
    def clocks(self) -> tuple[Clock, ...]:
        """Return the clocks this feed sets."""
        return self._clocks

    def attach(self, clock: Clock) -> None:
        """Set `clock` on every tick from now on."""
        self._clocks = (*self._clocks, clock)

    def detach(self, clock: Clock) -> bool:
        """Stop setting `clock`; return True when no clock is left."""
        self._clocks = tuple(c for c in self._clocks if c is not clock)
        return not self._clocks

    def close(self) -> None:
        """Stop receiving: leave the bus and undeclare the Zenoh subscriber."""
        self.subscription.destroy()

    def _tick(self, msg: Any) -> None:
        """Set every attached clock to the tick's time (in the thread that delivers it)."""
        stamp = msg.clock
        nanoseconds = stamp.sec * 1_000_000_000 + stamp.nanosec
        for clock in self._clocks:
            try:
                clock.set_ros_time_override(nanoseconds)
            except Exception:  # a jump callback of a user's clock: the other clocks still tick
                self._logger.error("a sim-time clock's jump callback raised", exc_info=True)


class SimTimeFeeds:
    """A Context's feed, brought up with its first sim-time clock and closed with its last."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._feed: SimTimeFeed | None = None

    @property
    def feed(self) -> SimTimeFeed | None:
        """Return the feed, or None while no clock follows /clock."""
        return self._feed

    def attach(self, node: Node, clock: Clock) -> None:
        """Make `clock` (of `node`) follow this process's /clock."""
        with self._lock:
            if self._feed is None:
                self._feed = SimTimeFeed(node)
            self._feed.attach(clock)

    def detach(self, clock: Clock) -> None:
        """Stop `clock` following /clock; close the feed with its last clock."""
        with self._lock:
            if self._feed is not None and self._feed.detach(clock):
                self._feed.close()
                self._feed = None


class ClockSubscription(Subscription):
    """A node's /clock subscription as the graph sees it; the ticks come from the feed.

    It declares the node's subscription token, as rclpy's time source does by subscribing, and
    attaches the node's clock to the Context's feed instead of receiving on its own.
    """

    def __init__(self, node: Node, clock: Clock) -> None:  # noqa: D107 - no Subscription setup
        ctx = node.context
        store = ctx.store
        self.node = node
        self.msg_type = CLOCK_TYPE
        self.topic_name = CLOCK_TOPIC
        self.callback = lambda _msg: None
        self.callback_group = node.default_callback_group
        self.qos = CLOCK_QOS.resolved()
        self.form = None
        self.raw = False
        self.message_info = False
        self._direct = True
        self._clock = clock
        self._destroyed = False
        self._dds_type = store.dds_type_name(CLOCK_TYPE)
        self._hash = store.type_hash(CLOCK_TYPE)
        self._token = node._declare_entity_token(
            EntityKind.SUBSCRIPTION, CLOCK_TOPIC, self._dds_type, self._hash, self.qos
        )
        ctx._sim_time.attach(node, clock)

    @property
    def received_count(self) -> int:  # type: ignore[override]
        """Return how many ticks this process's feed has taken (shared by its nodes)."""
        feed = self.node.context._sim_time.feed
        return feed.subscription.received_count if feed is not None else 0

    def _take(self) -> None:
        return None  # ticks set the clock where they arrive; nothing waits in a queue

    def _pending(self) -> int:
        return 0

    def destroy(self) -> None:
        """Leave the graph and detach the node's clock from the feed."""
        if self._destroyed:
            return
        self._destroyed = True
        self.node.context._sim_time.detach(self._clock)
        if self._token is not None:
            self._token.undeclare()
        self.node._forget(self)
