"""The graph side of `ros2 bag play`: publish a bag's CDR bytes on its topics, timed by log time.

Each topic gets a publisher with the QoS its recorded publishers offered (rosbag2's rule, see
`qos_yaml.publisher_for`), so a transient_local topic (`robot_description`, `tf_static`) stays
transient_local and reaches subscribers that join later. Message k goes out at
`start + (log_time_k - first) / rate` of the wall clock. With a clock rate, /clock carries the
bag's time at that rate, and a recorded /clock is not replayed.
"""

from __future__ import annotations

import re
import threading
import time
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from ar4sim.recording.bag.errors import BagError
from ar4sim.recording.bag.qos_yaml import publisher_for
from ar4sim.recording.bag.reader import BagReader

if TYPE_CHECKING:
    from ar4sim.graph import Context
    from ar4sim.graph.qos import QoSProfile

CLOCK_TOPIC = "/clock"
CLOCK_TYPE = "rosgraph_msgs/msg/Clock"
DEFAULT_CLOCK_HZ = 40.0
_MAX_SLEEP_S = 0.05
"""Longest sleep between checks of the stop event."""


@dataclass(frozen=True)
class PlayOptions:
    """What `ros2 bag play` takes: rate, clock, loop, topic filter, offset, delay."""

    rate: float = 1.0
    clock_hz: float | None = None
    loop: bool = False
    topics: tuple[str, ...] | None = None
    exclude_regex: re.Pattern[str] | None = None
    start_offset_s: float = 0.0
    delay_s: float = 0.0

    def __post_init__(self) -> None:
        if not self.rate > 0:
            raise BagError(f"rate must be > 0, got {self.rate}")
        if self.clock_hz is not None and not self.clock_hz > 0:
            raise BagError(f"clock frequency must be > 0 Hz, got {self.clock_hz}")
        if self.start_offset_s < 0 or self.delay_s < 0:
            raise BagError("start offset and delay must be >= 0 seconds")


class _BagClock:
    """The player's time: bag time advancing at `rate` from where playback (re)started."""

    def __init__(self, rate: float) -> None:
        self.rate = rate
        self._lock = threading.Lock()
        self._wall0 = time.perf_counter()
        self._bag0 = 0

    def restart(self, bag_ns: int) -> None:
        with self._lock:
            self._wall0, self._bag0 = time.perf_counter(), bag_ns

    def now_ns(self) -> int:
        with self._lock:
            return self._bag0 + int((time.perf_counter() - self._wall0) * self.rate * 1e9)

    def wall_at(self, bag_ns: int) -> float:
        with self._lock:
            return self._wall0 + (bag_ns - self._bag0) / 1e9 / self.rate


class Player:
    """Plays `reader`'s bag on the graph of `context`."""

    def __init__(
        self,
        context: Context,
        reader: BagReader,
        options: PlayOptions | None = None,
        *,
        qos_overrides: Mapping[str, QoSProfile] | None = None,
        node_name: str = "rosbag2_player",
    ) -> None:
        from ar4sim.graph import Node

        self.context = context
        self.reader = reader
        self.options = options or PlayOptions()
        self.node = Node(context, node_name, start_parameter_services=False)
        self.published = 0
        self.loops = 0
        self._publishers: dict[str, Any] = {}
        self._clock = _BagClock(self.options.rate)
        log = self.node.get_logger()
        overrides = dict(qos_overrides or {})
        for topic in self._selected(reader.metadata.topics):
            if topic.type not in context.store:
                log.warning(f"topic '{topic.name}' has type {topic.type}, which this store does "
                            "not know: not played")
                continue
            qos = overrides.get(topic.name)
            if qos is None:
                qos, warning = publisher_for(topic.offered_qos_profiles)
                if warning is not None:
                    log.warning(f"topic '{topic.name}': {warning}")
            self._publishers[topic.name] = self.node.create_publisher(topic.type, topic.name, qos)
        self._clock_publisher = (
            self.node.create_publisher(CLOCK_TYPE, CLOCK_TOPIC, 10)
            if self.options.clock_hz is not None else None
        )

    @property
    def topics(self) -> list[str]:
        """Return the topics being played."""
        return list(self._publishers)

    def _selected(self, topics: Iterable[Any]) -> list[Any]:
        options = self.options
        chosen = []
        for topic in topics:
            if options.topics is not None and topic.name not in options.topics:
                continue
            if options.exclude_regex is not None and options.exclude_regex.search(topic.name):
                continue
            if options.clock_hz is not None and topic.name == CLOCK_TOPIC:
                continue  # the player's own clock replaces it, as in ros2
            chosen.append(topic)
        return chosen

    def run(self, stop: threading.Event | None = None) -> int:
        """Play until the bag ends (forever with loop) or `stop` is set; return messages sent."""
        stop = stop or threading.Event()
        metadata = self.reader.metadata
        if not metadata.message_count or not self._publishers:
            self.node.get_logger().warning("nothing to play: the bag has no message on the "
                                           "chosen topics")
            return 0
        first_ns = metadata.starting_time_ns + int(self.options.start_offset_s * 1e9)
        self.node.get_logger().info(
            f"Playing {len(self._publishers)} topics from {first_ns / 1e9:.3f} s at rate "
            f"{self.options.rate:g}" + (" (looping)" if self.options.loop else "")
        )
        self._clock.restart(first_ns)
        clock_thread = None
        if self._clock_publisher is not None:
            clock_thread = threading.Thread(target=self._publish_clock, args=(stop,),
                                            name="bag-clock", daemon=True)
            clock_thread.start()
        if self.options.delay_s and stop.wait(self.options.delay_s):
            return 0
        try:
            while not stop.is_set():
                self._clock.restart(first_ns)
                self._play_once(first_ns, stop)
                self.loops += 1
                if not self.options.loop:
                    break
        finally:
            stop.set()
            if clock_thread is not None:
                clock_thread.join(1.0)
        return self.published

    def _play_once(self, first_ns: int, stop: threading.Event) -> None:
        publishers = self._publishers
        clock = self._clock
        for message in self.reader.messages(topics=list(publishers), start_ns=first_ns):
            due = clock.wall_at(message.log_time_ns)
            while True:
                left = due - time.perf_counter()
                if left <= 0:
                    break
                if stop.wait(min(left, _MAX_SLEEP_S)):
                    return
            if stop.is_set():
                return
            publishers[message.topic].publish_serialized(message.data)
            self.published += 1

    def _publish_clock(self, stop: threading.Event) -> None:
        assert self._clock_publisher is not None and self.options.clock_hz is not None
        store = self.context.store
        period = 1.0 / self.options.clock_hz
        next_at = time.perf_counter()
        while not stop.is_set():
            ns = self._clock.now_ns()
            stamp = store.new("builtin_interfaces/msg/Time", sec=ns // 1_000_000_000,
                              nanosec=ns % 1_000_000_000)
            self._clock_publisher.publish(store.new(CLOCK_TYPE, clock=stamp))
            next_at += period
            stop.wait(max(0.0, next_at - time.perf_counter()))

    def close(self) -> None:
        """Leave the graph (what played stays with subscribers; latched samples go with us)."""
        self.node.destroy_node()
