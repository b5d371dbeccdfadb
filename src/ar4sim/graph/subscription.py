"""Subscription: a bounded queue of received messages and the callback the executor runs on them.

Messages from publishers of this process arrive as objects (`_deliver_local`); from other
processes they arrive as CDR samples on a Zenoh thread (`_on_sample`), are read there, and join
the same queue. A malformed sample or one of another type is dropped and counted, with a warning.
A raw subscription (a recorder, a bridge) takes the CDR bytes as they came: from another process
nothing is decoded, from this one the object is serialized once.
"""

from __future__ import annotations

import collections
import time
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from ar4sim.graph import attachment
from ar4sim.graph.callback_groups import CallbackGroup
from ar4sim.graph.keyexpr import any_type_key, data_key, type_of_key
from ar4sim.graph.liveliness import EntityKind, ros_type_name
from ar4sim.graph.qos import QoSProfile, ReliabilityPolicy

if TYPE_CHECKING:
    from ar4sim.graph.node import Node


def should_warn(count: int) -> bool:
    """Return True on the 1st, 10th, 100th, ... occurrence, so a flood logs a handful of lines."""
    return count in (1, 10) or count % 100 == 0


class Subscription:
    """Receives messages of one type on one topic and runs `callback(msg)` in the executor."""

    def __init__(
        self,
        node: Node,
        msg_type: str,
        topic_name: str,
        callback: Callable[..., Any],
        qos: QoSProfile,
        callback_group: CallbackGroup,
        *,
        direct: bool = False,
        form: type | None = None,
        raw: bool = False,
        message_info: bool = False,
        announce: bool = True,
    ) -> None:
        """Subscribe `callback` to `topic_name`.

        Without `announce` the subscription receives but declares no token: the graph does
        not show it (a process's shared /clock subscription, whose nodes show their own).
        """
        import zenoh

        store = node.context.store
        store.kind(msg_type)
        ctx = node.context
        self.node = node
        self.msg_type = msg_type
        self.topic_name = topic_name
        self.callback = callback
        self.callback_group = callback_group
        self.qos = qos.resolved()
        self._direct = direct
        # Another layer's message class the callback takes too (the rclpy layer's rosidl
        # class): a publisher of this process sending that class hands over a copy of its own.
        self.form = form
        self.raw = raw
        # rclpy's MessageInfo as a second argument: when it was sent (the sender's clock, from
        # the attachment), when it came, and both sequence numbers (a recorder's times).
        self.message_info = message_info
        self._store = store
        self._dds_type = store.dds_type_name(msg_type)
        self._hash = store.type_hash(msg_type)
        self.key = data_key(ctx.domain_id, topic_name, self._dds_type, self._hash)
        self._type_suffix = f"/{self._dds_type}/{self._hash}"
        self._queue: collections.deque[Any] = collections.deque(maxlen=self.qos.queue_limit)
        self.received_count = 0
        self.dropped_malformed = 0
        self.dropped_type_mismatch = 0
        self._local_gids = ctx._local_gids
        self._token = node._declare_entity_token(
            EntityKind.SUBSCRIPTION, topic_name, self._dds_type, self._hash, self.qos
        ) if announce else None
        self._zsub: Any
        if self.qos.transient_local:
            import zenoh.ext as zext

            self._zsub = zext.declare_advanced_subscriber(
                ctx.session,
                self.key,
                self._on_sample,
                allowed_origin=zenoh.Locality.REMOTE,
                history=zext.HistoryConfig(detect_late_publishers=True, max_samples=self.qos.depth),
                recovery=(
                    zext.RecoveryConfig(periodic_queries=None, heartbeat=True)
                    if self.qos.reliability == ReliabilityPolicy.RELIABLE
                    else None
                ),
                subscriber_detection=True,
            )
        else:
            # Any type on this name: a publisher of another type is noticed, not silently unheard.
            self._zsub = ctx.session.declare_subscriber(
                any_type_key(ctx.domain_id, topic_name),
                self._on_sample,
                allowed_origin=zenoh.Locality.REMOTE,
            )
        self._destroyed = False
        local = ctx._bus.add_subscription(self)
        if self.qos.transient_local:
            for publisher in local.publishers:
                if publisher.msg_type == msg_type:
                    for msg in publisher.latched()[-self.qos.depth :]:
                        self._deliver_local(msg, msg_type)

    # -- arrival (any thread; never raises) -----------------------------------------------------

    def _enqueue(self, msg: Any, info: dict[str, int] | None = None) -> None:
        self.received_count += 1
        if not self.message_info:
            if self._direct:
                self._call_direct(msg)
                return
            self._queue.append(msg)
        else:
            if info is None:  # from this process: sent just now
                now = time.time_ns()
                info = {"source_timestamp": now, "received_timestamp": now,
                        "publication_sequence_number": 0}
            info["reception_sequence_number"] = self.received_count
            if self._direct:
                self._call_direct(msg, info)
                return
            self._queue.append((msg, info))
        self.node._notify(self)

    def _call_direct(self, *args: Any) -> None:
        try:
            self.callback(*args)
        except Exception:
            self.node.get_logger().error(f"callback of {self.topic_name} raised", exc_info=True)

    def _deliver_form(self, msg: Any) -> None:
        """Take `msg`, a message of `form` made for this subscription alone."""
        self._enqueue(msg)

    def _deliver_local(self, msg: Any, msg_type: str) -> None:
        if msg_type != self.msg_type:
            self._type_mismatch(msg_type, "this process")
            return
        self._enqueue(self._store.serialize(msg, msg_type) if self.raw else msg)

    def _on_sample(self, sample: Any) -> None:
        try:
            key = str(sample.key_expr)
            if not key.endswith(self._type_suffix):
                dds_type, _ = type_of_key(key)
                self._type_mismatch(ros_type_name(dds_type), "another process")
                return
            meta = None
            if self.qos.transient_local or self.message_info:
                att = sample.attachment
                meta = attachment.Attachment.decode(att.to_bytes()) if att is not None else None
            if self.qos.transient_local and meta is not None and (
                meta.source_gid in self._local_gids
            ):
                return  # already delivered as an object
            data = sample.payload.to_bytes()
            msg = data if self.raw else self._store.deserialize(data, self.msg_type)
        except Exception as exc:
            self.dropped_malformed += 1
            if should_warn(self.dropped_malformed):
                self.node.get_logger().warning(
                    f"dropped a malformed {self.msg_type} sample on {self.topic_name} "
                    f"({self.dropped_malformed} so far): {exc}"
                )
            return
        if self.message_info:
            now = time.time_ns()
            self._enqueue(msg, {
                "source_timestamp": meta.source_timestamp_ns if meta is not None else now,
                "received_timestamp": now,
                "publication_sequence_number": meta.sequence_number if meta is not None else 0,
            })
            return
        self._enqueue(msg)

    def _type_mismatch(self, other_type: str, where: str) -> None:
        self.dropped_type_mismatch += 1
        if should_warn(self.dropped_type_mismatch):
            self.node.get_logger().warning(
                f"topic {self.topic_name}: a publisher in {where} sends {other_type}, this "
                f"subscription takes {self.msg_type}; message dropped "
                f"({self.dropped_type_mismatch} so far)"
            )

    # -- executor side -------------------------------------------------------------------------

    def _take(self) -> Callable[[], Any] | None:
        try:
            msg = self._queue.popleft()
        except IndexError:
            return None
        callback = self.callback
        if self.message_info:
            item, info = msg
            return lambda: callback(item, info)
        return lambda: callback(msg)

    def _pending(self) -> int:
        return len(self._queue)

    def get_publisher_count(self) -> int:
        """Return how many publishers of the graph match this subscription (name and type)."""
        return len(self.node.context.graph.publishers(self.topic_name, self.msg_type))

    def destroy(self) -> None:
        """Stop receiving and leave the graph."""
        if self._destroyed:
            return
        self._destroyed = True
        self.node.context._bus.remove_subscription(self)
        self._zsub.undeclare()
        if self._token is not None:
            self._token.undeclare()
        self.node._forget(self)
