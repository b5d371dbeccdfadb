"""Publisher: hands messages to the subscriptions of this process, Zenoh carries them further."""

from __future__ import annotations

import collections
import itertools
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from ar4sim.graph import attachment
from ar4sim.graph.errors import GraphError
from ar4sim.graph.keyexpr import data_key
from ar4sim.graph.liveliness import EntityKind
from ar4sim.graph.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy

if TYPE_CHECKING:
    from ar4sim.graph.node import Node


class Publisher:
    """Publishes messages of one type on one topic."""

    def __init__(self, node: Node, msg_type: str, topic_name: str, qos: QoSProfile) -> None:
        import zenoh

        store = node.context.store
        store.kind(msg_type)  # unknown type: UnknownTypeError naming the valid form
        self.node = node
        self.msg_type = msg_type
        self.topic_name = topic_name
        self.qos = qos.resolved()
        self._store = store
        # Serializes this publisher's messages, faster while they keep their shape.
        self._encode = store.encoder(msg_type)
        ctx = node.context
        self.key = data_key(
            ctx.domain_id, topic_name, store.dds_type_name(msg_type), store.type_hash(msg_type)
        )
        self._token = node._declare_entity_token(
            EntityKind.PUBLISHER,
            topic_name,
            store.dds_type_name(msg_type),
            store.type_hash(msg_type),
            self.qos,
        )
        self.gid = attachment.gid_for(self._token.key_expr)
        ctx._local_gids.add(self.gid)
        self._seq = itertools.count(1)
        self._cache: collections.deque[Any] | None = (
            collections.deque(maxlen=self.qos.queue_limit) if self.qos.transient_local else None
        )
        reliable = self.qos.reliability == ReliabilityPolicy.RELIABLE
        reliability = zenoh.Reliability.RELIABLE if reliable else zenoh.Reliability.BEST_EFFORT
        congestion = (
            zenoh.CongestionControl.BLOCK
            if reliable and self.qos.history == HistoryPolicy.KEEP_ALL
            else zenoh.CongestionControl.DROP
        )
        self._remote_matched = False
        self._matching_listener: Any = None
        self._zpub: Any
        if self.qos.transient_local:
            import zenoh.ext as zext

            self._zpub = zext.declare_advanced_publisher(
                ctx.session,
                self.key,
                reliability=reliability,
                congestion_control=congestion,
                allowed_destination=zenoh.Locality.REMOTE,
                cache=zext.CacheConfig(max_samples=self.qos.depth),
                publisher_detection=True,
                sample_miss_detection=(
                    zext.MissDetectionConfig(heartbeat=None, sporadic_heartbeat=0.5)
                    if reliable
                    else None
                ),
            )
            self._remote_matched = True  # the cache must see every sample
        else:
            self._zpub = ctx.session.declare_publisher(
                self.key,
                reliability=reliability,
                congestion_control=congestion,
                allowed_destination=zenoh.Locality.REMOTE,
            )
            self._remote_matched = self._zpub.matching_status.matching
            self._matching_listener = self._zpub.declare_matching_listener(self._on_matching)
        self._local = ctx._bus.add_publisher(self)
        self._held = ctx.held_sends.box
        self._destroyed = False
        self._warned = False
        self.publish_count = 0

    def _on_matching(self, status: Any) -> None:
        self._remote_matched = status.matching

    @property
    def has_subscribers(self) -> bool:
        """Tell whether a message published now would reach anyone (or be kept for later).

        True with a subscription of this process or another's, or a transient-local cache: a
        caller may skip building a message when it is False, and no one can tell.
        """
        return bool(self._local.subscriptions) or self._remote_matched or self._cache is not None

    def publish(self, msg: Any) -> bool:
        """Send `msg` to every subscription of the topic; return False if it could not go out.

        A message of another type raises GraphError; a destroyed publisher, or a transport that
        is gone (the process shutting down), makes it return False, with one warning.
        """
        declared = getattr(msg, "__msgtype__", None)
        if declared != self.msg_type:
            raise GraphError(
                f"publisher of {self.topic_name} sends {self.msg_type}, got "
                f"{declared or type(msg).__name__}; build it with "
                f"store.new({self.msg_type!r})"
            )
        if self._destroyed:
            self._warn_once(f"publisher of {self.topic_name} was destroyed; message dropped")
            return False
        self.publish_count += 1
        for subscription in self._local.subscriptions:
            subscription._deliver_local(msg, self.msg_type)
        return self._send_out(msg)

    def publish_serialized(self, data: bytes) -> bool:
        """Send `data`, a message of this type already in CDR (a bag being played); as `publish`.

        Other processes get the bytes as they are; this process's subscriptions and the
        transient-local cache need the message, read once and only if one of them is there.
        Bytes that do not read as this type raise GraphError.
        """
        if self._destroyed:
            self._warn_once(f"publisher of {self.topic_name} was destroyed; message dropped")
            return False
        self.publish_count += 1
        msg = None
        if self._local.subscriptions or self._cache is not None:
            try:
                msg = self._store.deserialize(bytes(data), self.msg_type)
            except Exception as exc:
                raise GraphError(
                    f"publisher of {self.topic_name}: {len(data)} bytes are not a CDR "
                    f"{self.msg_type}: {exc}"
                ) from exc
            for subscription in self._local.subscriptions:
                if subscription.raw:
                    subscription._enqueue(bytes(data))
                else:
                    subscription._deliver_local(msg, self.msg_type)
        if self._cache is not None:
            self._cache.append(msg)
        return self._put(bytes(data)) if self._remote_matched else True

    def publish_form(
        self, msg: Any, form: type, to_store: Callable[[Any], Any], copy: Callable[[Any], Any]
    ) -> bool:
        """Send `msg`, a message of class `form` rather than a store message; as `publish`.

        `form` is another layer's class of this type (the rclpy layer's rosidl class). Each
        subscription of this process that takes `form` gets `copy(msg)` of its own, so that
        nothing is converted twice on the way; the rest (other subscriptions of this process,
        other processes, the transient-local cache) get the store message `to_store(msg)`,
        made once and only if one of them is there.
        """
        if self._destroyed:
            self._warn_once(f"publisher of {self.topic_name} was destroyed; message dropped")
            return False
        self.publish_count += 1
        converted = None
        for subscription in self._local.subscriptions:
            if subscription.form is form:
                subscription._deliver_form(copy(msg))
                continue
            if converted is None:
                converted = to_store(msg)
            subscription._deliver_local(converted, self.msg_type)
        if self._cache is None and not self._remote_matched:
            return True
        return self._send_out(to_store(msg) if converted is None else converted)

    def _send_out(self, msg: Any) -> bool:
        """Keep `msg` for late transient-local subscribers and send it to other processes."""
        if self._cache is not None:
            self._cache.append(msg)
        return self._put(self._encode(msg)) if self._remote_matched else True

    def _put(self, payload: bytes) -> bool:
        """Send CDR bytes to other processes now, or when this thread's held sends go out."""
        held = self._held.held
        if held is not None:
            held.append((self, payload))
            return True
        return self._send_now(payload)

    def _send_now(self, payload: bytes) -> bool:
        """Send CDR bytes to other processes, with rmw_zenoh's attachment; False if it failed."""
        try:
            self._zpub.put(payload, attachment=attachment.encode(next(self._seq), self.gid))
        except Exception as exc:  # the session closed under a publishing thread
            self._warn_once(f"publisher of {self.topic_name} cannot send: {exc}")
            return False
        return True

    def _warn_once(self, message: str) -> None:
        if not self._warned:
            self._warned = True
            self.node.get_logger().warning(message)

    def latched(self) -> list[Any]:
        """Return the messages a late transient-local subscriber of this process gets."""
        return list(self._cache) if self._cache is not None else []

    def get_subscription_count(self) -> int:
        """Return how many subscriptions of the graph match this publisher (name and type)."""
        return len(self.node.context.graph.subscriptions(self.topic_name, self.msg_type))

    def destroy(self) -> None:
        """Stop publishing and leave the graph."""
        if self._destroyed:
            return
        self._destroyed = True
        self.node.context._bus.remove_publisher(self)
        self.node.context._local_gids.discard(self.gid)
        if self._matching_listener is not None:
            self._matching_listener.undeclare()
        self._zpub.undeclare()
        self._token.undeclare()
        self.node._forget(self)
