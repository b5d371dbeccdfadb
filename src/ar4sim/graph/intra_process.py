"""Delivery between nodes of one process: the message object itself, no serialisation.

Each topic name has one `LocalTopic` holding its publishers and subscriptions of this process.
A publisher hands each local subscription the object it was given (so a callback must not modify
a message it received); Zenoh carries the message only to other processes.
"""

from __future__ import annotations

import threading
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from ar4sim.graph.publisher import Publisher
    from ar4sim.graph.subscription import Subscription


class LocalTopic:
    """The publishers and subscriptions of one topic in this process (tuples: lock-free reads)."""

    def __init__(self, name: str) -> None:
        self.name = name
        self.publishers: tuple[Publisher, ...] = ()
        self.subscriptions: tuple[Subscription, ...] = ()


class IntraProcessBus:
    """The local topics of one Context."""

    def __init__(self) -> None:
        self._topics: dict[str, LocalTopic] = {}
        self._lock = threading.Lock()

    def topic(self, name: str) -> LocalTopic:
        """Return the local topic called `name` (fully qualified), creating it on first use."""
        with self._lock:
            topic = self._topics.get(name)
            if topic is None:
                topic = self._topics[name] = LocalTopic(name)
            return topic

    def add_publisher(self, publisher: Publisher) -> LocalTopic:
        """Register `publisher`; return its topic."""
        topic = self.topic(publisher.topic_name)
        with self._lock:
            topic.publishers = (*topic.publishers, publisher)
        return topic

    def remove_publisher(self, publisher: Publisher) -> None:
        """Forget `publisher`."""
        topic = self.topic(publisher.topic_name)
        with self._lock:
            topic.publishers = tuple(p for p in topic.publishers if p is not publisher)

    def add_subscription(self, subscription: Subscription) -> LocalTopic:
        """Register `subscription`; return its topic."""
        topic = self.topic(subscription.topic_name)
        with self._lock:
            topic.subscriptions = (*topic.subscriptions, subscription)
        return topic

    def remove_subscription(self, subscription: Subscription) -> None:
        """Forget `subscription`."""
        topic = self.topic(subscription.topic_name)
        with self._lock:
            topic.subscriptions = tuple(s for s in topic.subscriptions if s is not subscription)
