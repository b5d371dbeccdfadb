"""Subscription (rclpy's): the callback gets rosidl messages (or the serialized bytes)."""

from __future__ import annotations

import inspect
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from ar4sim.graph.callback_groups import CallbackGroup
from ar4sim.rclpy.exceptions import InvalidHandle
from ar4sim.rclpy.impl.callbacks import run_user_callback
from ar4sim.rclpy.impl.convert import from_store_function

if TYPE_CHECKING:
    from ar4sim.graph.node import Node as GraphNode
    from ar4sim.graph.subscription import Subscription as GraphSubscription
    from ar4sim.rclpy.qos import QoSProfile


class Subscription:
    """Receives messages of `msg_type` (a rosidl class) on one topic."""

    def __init__(
        self, graph_node: GraphNode, msg_type: Any, topic: str, callback: Callable[[Any], Any],
        callback_group: CallbackGroup, qos_profile: QoSProfile, raw: bool,
        event_handlers: Any = None,
    ) -> None:  # fmt: skip
        self.msg_type = msg_type
        self.topic = topic
        self.__callback = callback
        self.callback_group = callback_group
        self.qos_profile = qos_profile
        self.raw = raw
        self.event_handlers = list(event_handlers or [])
        self._destroyed = False
        self._graph_node = graph_node
        # Looked up once: every message from the store converts.
        self._from_store = from_store_function(msg_type)
        # As rclpy: a callback of two parameters gets the MessageInfo dict as its second.
        self._with_info = _takes_two(callback)
        self._subscription: GraphSubscription = graph_node.create_subscription(
            _type_name(msg_type), topic, self._on_message, qos_profile._to_graph(),
            callback_group=callback_group, form=None if raw else msg_type, raw=raw,
            message_info=self._with_info,
        )  # fmt: skip

    def _on_message(self, msg: Any, info: dict[str, int] | None = None) -> None:
        if self.raw:
            arg: Any = msg  # the graph's raw subscription hands over the CDR bytes
        elif msg.__class__ is self.msg_type:
            arg = msg  # a copy a publisher of this layer and process made for this subscription
        else:
            arg = self._from_store(msg)
        args = (arg,) if info is None else (arg, info)
        run_user_callback(self._graph_node, self.__callback, args, self.callback_group)

    def _check(self) -> GraphSubscription:
        if self._destroyed:
            raise InvalidHandle("cannot use Destroyable because destruction was requested")
        return self._subscription

    @property
    def callback(self) -> Callable[[Any], Any]:
        """Return the user's callback."""
        return self.__callback

    @callback.setter
    def callback(self, value: Callable[[Any], Any]) -> None:
        self.__callback = value

    def get_publisher_count(self) -> int:
        """Return how many publishers in the graph match this subscription."""
        return self._check().get_publisher_count()

    @property
    def topic_name(self) -> str:
        """Return the fully qualified topic name."""
        return self._check().topic_name

    @property
    def logger_name(self) -> str:
        """Return the name of the node's logger."""
        return self._graph_node.get_logger().name

    @property
    def handle(self) -> Any:
        """Raise NotImplementedError: there is no rcl subscription under this layer."""
        raise NotImplementedError("Subscription.handle: there is no rcl subscription here")

    def destroy(self) -> None:
        """Stop receiving and leave the graph."""
        if not self._destroyed:
            self._destroyed = True
            self._subscription.destroy()


def _type_name(interface: Any) -> str:
    from ar4sim.rclpy.impl.convert import type_name_of

    return type_name_of(interface)


def _takes_two(callback: Callable[..., Any]) -> bool:
    try:
        return len(inspect.signature(callback).parameters) == 2
    except (TypeError, ValueError):  # a builtin without a signature takes the message only
        return False
