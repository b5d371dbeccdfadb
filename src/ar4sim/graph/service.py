"""Service server: a complete Zenoh queryable whose requests the executor answers.

A request arrives on a Zenoh thread, is read there and queued; the executor runs
`callback(request, response) -> response` and replies on the service key with the request's
sequence number and the client's GID in the attachment, as rmw_zenoh does.
"""

from __future__ import annotations

import collections
import time
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from ar4sim.graph import attachment
from ar4sim.graph.callback_groups import CallbackGroup
from ar4sim.graph.keyexpr import data_key
from ar4sim.graph.liveliness import EntityKind
from ar4sim.graph.qos import QoSProfile
from ar4sim.graph.subscription import should_warn

if TYPE_CHECKING:
    from ar4sim.graph.node import Node

ServiceCallback = Callable[[Any, Any], Any]


class Responder:
    """Answers one request later, from any thread (for replies that wait, like get_result)."""

    def __init__(self, service: Service, query: Any, meta: attachment.Attachment | None) -> None:
        self._service = service
        self._query: Any = query
        self._meta = meta

    @property
    def answered(self) -> bool:
        """Return whether `respond` or `fail` was called."""
        return self._query is None

    def respond(self, response: Any) -> None:
        """Send `response` (once; later calls are ignored)."""
        query, self._query = self._query, None
        if query is not None:
            self._service._reply(query, response, self._meta)

    def fail(self, reason: str) -> None:
        """Answer with an error saying `reason`."""
        query, self._query = self._query, None
        if query is not None:
            query.reply_err(reason)


class Service:
    """Answers requests of one service type on one name."""

    def __init__(
        self,
        node: Node,
        srv_type: str,
        service_name: str,
        callback: ServiceCallback,
        qos: QoSProfile,
        callback_group: CallbackGroup,
        *,
        deferred: bool = False,
        direct: bool = False,
    ) -> None:
        """Serve `srv_type` on `service_name`.

        With `deferred`, `callback(request, responder)` answers through the Responder whenever
        it is ready, instead of returning the response. With `direct`, the callback runs on the
        Zenoh thread the request arrives on, never queued: for a quick, thread-safe callback
        whose requests must not be dropped while the executor is busy.
        """
        import zenoh

        store = node.context.store
        self.node = node
        self.srv_type = srv_type
        self.service_name = service_name
        self.callback = callback
        self.deferred = deferred
        self._direct = direct
        self.callback_group = callback_group
        self.qos = qos.resolved()
        self._store = store
        self._desc = store.service(srv_type)
        ctx = node.context
        self.key = data_key(
            ctx.domain_id, service_name, self._desc.dds_type_name, self._desc.type_hash
        )
        self._queue: collections.deque[tuple[Any, Any, attachment.Attachment | None]] = (
            collections.deque()
        )
        self.malformed_requests = 0
        self.dropped_requests = 0
        self._queryable = ctx.session.declare_queryable(
            self.key, zenoh.handlers.Callback(self._on_query, indirect=False), complete=True
        )
        self._token = node._declare_entity_token(
            EntityKind.SERVICE,
            service_name,
            self._desc.dds_type_name,
            self._desc.type_hash,
            self.qos,
        )
        self._destroyed = False

    def _on_query(self, query: Any) -> None:
        try:
            payload = query.payload
            if payload is None:
                raise ValueError("the query carries no request payload")
            request = self._store.deserialize(payload.to_bytes(), self._desc.request)
            raw = query.attachment
            meta = attachment.Attachment.decode(raw.to_bytes()) if raw is not None else None
        except Exception as exc:
            self.malformed_requests += 1
            # A flood of garbage must not flood the log as well: a handful of lines say it.
            if should_warn(self.malformed_requests):
                self.node.get_logger().warning(
                    f"service {self.service_name}: unreadable {self._desc.request} request "
                    f"({self.malformed_requests} so far): {exc}"
                )
            query.reply_err(f"unreadable {self._desc.request} request: {exc}")
            return
        if self._direct:
            try:
                self._answer(query, request, meta)
            except Exception:  # answered with the error already; the Zenoh thread goes on
                self.node.get_logger().error(
                    f"callback of service {self.service_name} raised", exc_info=True)
            return
        if len(self._queue) >= self.qos.queue_limit:
            self.dropped_requests += 1
            # Under a flood every request overflows: a handful of lines say it, not one each.
            if should_warn(self.dropped_requests):
                self.node.get_logger().error(
                    f"service {self.service_name}: request queue full ({self.qos.queue_limit}); "
                    f"dropping the oldest ({self.dropped_requests} so far)"
                )
            old_query, _, _ = self._queue.popleft()
            old_query.reply_err("request dropped: the service's queue is full")
        self._queue.append((query, request, meta))
        self.node._notify(self)

    def _take(self) -> Callable[[], Any] | None:
        try:
            query, request, meta = self._queue.popleft()
        except IndexError:
            return None
        return lambda: self._answer(query, request, meta)

    def _pending(self) -> int:
        return len(self._queue)

    def _answer(self, query: Any, request: Any, meta: attachment.Attachment | None) -> None:
        if self.deferred:
            responder = Responder(self, query, meta)
            try:
                self.callback(request, responder)
            except Exception as exc:
                responder.fail(f"service {self.service_name} failed: {exc}")
                raise
            return
        try:
            response = self.callback(request, self._store.new(self._desc.response))
        except Exception as exc:
            query.reply_err(f"service {self.service_name} failed: {exc}")
            raise
        self._reply(query, response, meta)

    def _reply(self, query: Any, response: Any, meta: attachment.Attachment | None) -> None:
        try:
            if getattr(response, "__msgtype__", None) != self._desc.response:
                raise TypeError(
                    f"the callback of service {self.service_name} returned "
                    f"{getattr(response, '__msgtype__', type(response).__name__)}, "
                    f"expected a {self._desc.response}"
                )
            payload = self._store.serialize(response, self._desc.response)
        except Exception as exc:
            query.reply_err(f"service {self.service_name} failed: {exc}")
            raise
        seq = meta.sequence_number if meta is not None else 0
        gid = meta.source_gid if meta is not None else bytes(attachment.GID_SIZE)
        reply_meta = attachment.Attachment(seq, time.time_ns(), gid).encode()
        query.reply(self.key, payload, attachment=reply_meta)

    def destroy(self) -> None:
        """Stop serving and leave the graph."""
        if self._destroyed:
            return
        self._destroyed = True
        self._queryable.undeclare()
        self._token.undeclare()
        self.node._forget(self)
