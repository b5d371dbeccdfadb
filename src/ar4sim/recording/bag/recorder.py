"""The graph side of `ros2 bag record`: find topics, subscribe raw, hand bytes to a BagWriter.

Topics are looked for every `poll_s` (rosbag2's polling interval, 100 ms), so a topic that
appears later is recorded from then on. Each subscription takes CDR bytes in the transport's
thread (nothing is decoded) and appends them, with their receive time, to a queue; one writer
thread empties the queue into the bag. The receive time is the wall clock, or with
`use_sim_time` the latest /clock (nothing is written before the first one).
"""

from __future__ import annotations

import collections
import functools
import re
import threading
import time
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from ar4sim.recording.bag.qos_yaml import offer_of, subscription_for
from ar4sim.recording.bag.writer import BagWriter

if TYPE_CHECKING:
    from ar4sim.graph import Context, Node
    from ar4sim.graph.qos import QoSProfile
    from ar4sim.recording.bag.metadata import BagMetadata

CLOCK_TOPIC = "/clock"
CLOCK_TYPE = "rosgraph_msgs/msg/Clock"
MAX_QUEUED = 500_000
"""Messages waiting for the writer beyond which new ones are dropped (and counted)."""
_WRITER_IDLE_S = 0.005


@dataclass(frozen=True)
class Selection:
    """Which topics to record: all, named ones, or a regex; minus an exclusion regex."""

    topics: tuple[str, ...] = ()
    all_topics: bool = False
    regex: re.Pattern[str] | None = None
    exclude_regex: re.Pattern[str] | None = None
    exclude_topics: frozenset[str] = field(default_factory=frozenset)
    include_hidden: bool = False

    def wants(self, name: str) -> bool:
        """Tell whether topic `name` is to be recorded."""
        if name in self.topics:
            return True
        if not (self.all_topics or self.regex is not None):
            return False
        if name in self.exclude_topics:
            return False
        if self.exclude_regex is not None and self.exclude_regex.search(name):
            return False
        if not self.include_hidden and any(part.startswith("_") for part in name.split("/")):
            return False
        return self.all_topics or bool(self.regex is not None and self.regex.search(name))


class Recorder:
    """Records the topics of `selection` on the graph of `context` into `writer`."""

    def __init__(
        self,
        context: Context,
        writer: BagWriter,
        selection: Selection,
        *,
        qos_overrides: Mapping[str, QoSProfile] | None = None,
        use_sim_time: bool = False,
        poll_s: float = 0.1,
        node_name: str = "rosbag2_recorder",
    ) -> None:
        from ar4sim.graph import Node

        self.context = context
        self.writer = writer
        self.selection = selection
        self.qos_overrides = dict(qos_overrides or {})
        self.use_sim_time = use_sim_time
        self.poll_s = poll_s
        self.node: Node = Node(context, node_name, start_parameter_services=False)
        self._queue: collections.deque[tuple[str, bytes, int, int]] = collections.deque()
        self._lock = threading.Lock()
        self._stop = threading.Event()
        self._subscriptions: dict[str, Any] = {}
        self._sim_ns: int | None = None
        self._last_log_ns = 0
        self.received = 0
        self.written = 0
        self.dropped = 0
        self.before_clock = 0
        self.error: Exception | None = None
        """What ended the writer thread, if anything did; the bag then stops growing."""
        self._threads: list[threading.Thread] = []
        self._closed = False

    @property
    def recorded_topics(self) -> list[str]:
        """Return the topics subscribed so far."""
        return list(self._subscriptions)

    def start(self) -> None:
        """Subscribe to what is there now and start the discovery and writer threads."""
        log = self.node.get_logger()
        if self.use_sim_time:
            self.node.create_subscription(CLOCK_TYPE, CLOCK_TOPIC, self._on_clock, 10,
                                          direct=True)
        log.info("Listening for topics...")
        self.discover()
        for target, name in ((self._discover_loop, "bag-discovery"),
                             (self._write_loop, "bag-writer")):
            thread = threading.Thread(target=target, name=name, daemon=True)
            thread.start()
            self._threads.append(thread)
        log.info("Recording...")

    def discover(self) -> list[str]:
        """Subscribe to every wanted topic that has publishers now; return the new ones."""
        graph = self.context.graph
        new = []
        for name, types in sorted(graph.topics().items()):
            if name in self._subscriptions or not self.selection.wants(name):
                continue
            publishers = [ep for ep in graph.publishers(name)
                          if ep.node != self.node.get_fully_qualified_name()]
            if not publishers or not types:
                continue
            msg_type = publishers[0].type_name
            if msg_type not in self.context.store:
                self._subscriptions[name] = None
                self.node.get_logger().warning(
                    f"topic '{name}' has type {msg_type}, which this store does not know: "
                    "not recorded"
                )
                continue
            offers = [ep.qos for ep in publishers if ep.type_name == msg_type and ep.qos]
            qos = self.qos_overrides.get(name) or subscription_for(offers)
            with self._lock:
                self.writer.add_topic(name, msg_type, [offer_of(o) for o in offers])
            self._subscriptions[name] = self.node.create_subscription(
                msg_type, name, functools.partial(self._arrived, name), qos,
                raw=True, direct=True, message_info=True,
            )
            self.node.get_logger().info(f"Subscribed to topic '{name}'")
            new.append(name)
        return new

    # -- arrival (transport threads; never raises) -------------------------------------------

    def _on_clock(self, msg: Any) -> None:
        self._sim_ns = msg.clock.sec * 1_000_000_000 + msg.clock.nanosec

    def _arrived(self, topic: str, data: bytes, info: dict[str, int]) -> None:
        self.received += 1
        if self.use_sim_time:
            stamp = self._sim_ns
            if stamp is None:
                self.before_clock += 1
                return
        else:
            stamp = info["received_timestamp"]
        if len(self._queue) >= MAX_QUEUED:
            self.dropped += 1
            return
        self._queue.append((topic, data, stamp, info["source_timestamp"]))

    # -- threads -----------------------------------------------------------------------------

    def _discover_loop(self) -> None:
        while not self._stop.wait(self.poll_s):
            try:
                self.discover()
            except Exception:  # a graph that closes under us ends discovery, not the bag
                if not self._stop.is_set():
                    self.node.get_logger().error("topic discovery failed", exc_info=True)

    def _write_loop(self) -> None:
        try:
            while not self._stop.is_set():
                if not self._drain():
                    time.sleep(_WRITER_IDLE_S)
                    with self._lock:
                        self.writer.flush_if_due()
        except Exception as exc:  # a full disk, a removed directory: the caller must stop
            self.error = exc
            self.node.get_logger().error(f"writing the bag failed: {exc}")

    def _drain(self) -> int:
        """Write every queued message; return how many."""
        count = 0
        queue = self._queue
        with self._lock:
            while queue:
                topic, data, stamp, sent = queue.popleft()
                # Receive times taken on several transport threads can cross by microseconds;
                # readers want them non-decreasing.
                stamp = max(stamp, self._last_log_ns)
                self._last_log_ns = stamp
                self.writer.write(topic, data, stamp, sent)
                count += 1
        self.written += count
        return count

    def stop(self) -> BagMetadata:
        """Stop receiving, write what is queued, close the bag; return its metadata."""
        if not self._closed:
            self._closed = True
            self._stop.set()
            for subscription in self._subscriptions.values():
                if subscription is not None:
                    subscription.destroy()
            for thread in self._threads:
                thread.join(5.0)
            if self.error is None:
                self._drain()
            self.node.get_logger().info("Recording stopped")
            self.node.destroy_node()
        return self.writer.close()

