"""Publisher (rclpy's): publishes rosidl messages, converted to store messages at the boundary."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from ar4sim.graph.publisher import Publisher as GraphPublisher
from ar4sim.rclpy.exceptions import InvalidHandle
from ar4sim.rclpy.impl.convert import copy_function, to_store_function

if TYPE_CHECKING:
    from ar4sim.rclpy.qos import QoSProfile


class Publisher:
    """Publishes messages of `msg_type` (a rosidl class) on one topic."""

    def __init__(
        self, publisher: GraphPublisher, msg_type: Any, topic: str, qos_profile: QoSProfile,
        callback_group: Any = None, event_handlers: Any = None,
    ) -> None:  # fmt: skip
        self._publisher = publisher
        self.msg_type = msg_type
        self.topic = topic
        self.qos_profile = qos_profile
        self.callback_group = callback_group
        self.event_handlers = list(event_handlers or [])
        self._destroyed = False
        # Looked up once: every publish converts or copies.
        self._to_store = to_store_function(msg_type, publisher.node.context.store)
        self._copy = copy_function(msg_type)

    def _check(self) -> GraphPublisher:
        if self._destroyed:
            raise InvalidHandle("cannot use Destroyable because destruction was requested")
        return self._publisher

    def publish(self, msg: Any) -> None:
        """Send `msg` (an instance of `msg_type`, or its serialized bytes)."""
        publisher = self._check()
        if type(msg) is self.msg_type:
            # Subscriptions of this layer in this process get a copy, not a store message
            # converted there and back; what else listens gets the store message.
            publisher.publish_form(msg, self.msg_type, self._to_store, self._copy)
            return
        if isinstance(msg, (bytes, bytearray, memoryview)):
            publisher.publish_serialized(bytes(msg))
            return
        if not isinstance(msg, self.msg_type):
            raise TypeError(f"Expected {self.msg_type}, got {type(msg)}")
        publisher.publish(self._to_store(msg))

    def get_subscription_count(self) -> int:
        """Return how many subscriptions in the graph match this publisher."""
        return self._check().get_subscription_count()

    @property
    def topic_name(self) -> str:
        """Return the fully qualified topic name."""
        return self._check().topic_name

    @property
    def logger_name(self) -> str:
        """Return the name of the node's logger."""
        return self._check().node.get_logger().name

    @property
    def handle(self) -> Any:
        """Raise NotImplementedError: there is no rcl publisher under this layer."""
        raise NotImplementedError("Publisher.handle: there is no rcl publisher here")

    def assert_liveliness(self) -> None:
        """Do nothing: liveliness is automatic here."""

    def wait_for_all_acked(self, timeout: Any = None) -> bool:
        """Return True: delivery is not acknowledged per sample on this transport."""
        return True

    def destroy(self) -> None:
        """Stop publishing and leave the graph."""
        if not self._destroyed:
            self._destroyed = True
            self._publisher.destroy()
