"""Service client: a Zenoh get per request, completed by the first reply, on any thread."""

from __future__ import annotations

import itertools
import time
from typing import TYPE_CHECKING, Any

from ar4sim.graph import attachment
from ar4sim.graph.callback_groups import CallbackGroup
from ar4sim.graph.errors import (
    GraphError,
    ServiceCallError,
    ServiceTimeoutError,
    ServiceUnavailableError,
)
from ar4sim.graph.future import Future
from ar4sim.graph.keyexpr import data_key
from ar4sim.graph.liveliness import EntityKind
from ar4sim.graph.qos import QoSProfile

if TYPE_CHECKING:
    from ar4sim.graph.node import Node

DEFAULT_QUERY_TIMEOUT_S = 600.0
"""How long an asynchronous request waits for an answer (rmw_zenoh's default)."""
UNBOUNDED_TIMEOUT_S = 10.0 * 365 * 24 * 3600
"""A get_result query waits as long as the goal runs (rmw uses u64::MAX ms)."""


class Client:
    """Sends requests of one service type to one service name."""

    def __init__(
        self,
        node: Node,
        srv_type: str,
        service_name: str,
        qos: QoSProfile,
        callback_group: CallbackGroup,
        *,
        query_timeout_s: float = DEFAULT_QUERY_TIMEOUT_S,
    ) -> None:
        store = node.context.store
        self.node = node
        self.srv_type = srv_type
        self.service_name = service_name
        self.callback_group = callback_group
        self.qos = qos.resolved()
        self.query_timeout_s = query_timeout_s
        self._store = store
        self._desc = store.service(srv_type)
        ctx = node.context
        self.key = data_key(
            ctx.domain_id, service_name, self._desc.dds_type_name, self._desc.type_hash
        )
        self._token = node._declare_entity_token(
            EntityKind.CLIENT,
            service_name,
            self._desc.dds_type_name,
            self._desc.type_hash,
            self.qos,
        )
        self.gid = attachment.gid_for(self._token.key_expr)
        self._seq = itertools.count(1)
        self._destroyed = False

    @property
    def request_type(self) -> str:
        """Return the request message type name."""
        return self._desc.request

    @property
    def response_type(self) -> str:
        """Return the response message type name."""
        return self._desc.response

    def new_request(self, **fields: Any) -> Any:
        """Return a request message with `fields` set."""
        return self._store.new(self._desc.request, **fields)

    def service_is_ready(self) -> bool:
        """Return whether a server of this name and type is in the graph."""
        return bool(self.node.context.graph.service_servers(self.service_name, self.srv_type))

    def wait_for_service(self, timeout_s: float | None = None) -> bool:
        """Wait until a server is in the graph; return False after `timeout_s` (None: forever)."""
        graph = self.node.context.graph
        if timeout_s is None:
            while not graph.wait_for_service(self.service_name, 3600.0, self.srv_type):
                pass
            return True
        return graph.wait_for_service(self.service_name, timeout_s, self.srv_type)

    def call_async(self, request: Any, timeout_s: float | None = None) -> Future[Any]:
        """Send `request`; return a Future of the response (completed on a Zenoh thread).

        The future fails with ServiceTimeoutError when no server answered within `timeout_s`
        (default `query_timeout_s`), or with ServiceCallError when the server reported an error.
        """
        import zenoh

        if self._destroyed:
            raise GraphError(f"client of {self.service_name} was destroyed")
        self.node._check_alive()
        declared = getattr(request, "__msgtype__", None)
        if declared != self._desc.request:
            raise GraphError(
                f"client of {self.service_name} sends {self._desc.request}, got "
                f"{declared or type(request).__name__}; build it with client.new_request()"
            )
        payload = self._store.serialize(request, self._desc.request)
        future: Future[Any] = Future()
        timeout = self.query_timeout_s if timeout_s is None else timeout_s
        name, response_type, store = self.service_name, self._desc.response, self._store

        def on_reply(reply: Any) -> None:
            if future.done():
                return
            sample = reply.ok
            if sample is None:
                error = reply.err
                text = error.payload.to_string() if error is not None else "unknown error"
                if text == "Timeout":
                    if reply.replier_id is None:
                        return  # Zenoh's own timeout notice: `on_done` reports it
                    # The same notice from a Zenoh node on the way (the session that routed
                    # the query), when the query's time ran out there: a timeout too, not an
                    # error of the server's.
                    future.set_exception(ServiceTimeoutError(
                        f"service {name} ({self.srv_type}) gave no response within "
                        f"{timeout:g} s (the query timed out on its way, after "
                        f"{time.monotonic() - sent:.1f} s); is its server running and spinning?"))
                    return
                future.set_exception(ServiceCallError(f"service {name} answered an error: {text}"))
                return
            try:
                future.set_result(store.deserialize(sample.payload.to_bytes(), response_type))
            except Exception as exc:
                future.set_exception(
                    ServiceCallError(f"service {name} sent an unreadable {response_type}: {exc}")
                )

        sent = time.monotonic()

        def on_done() -> None:
            if future.done():
                return
            if time.monotonic() - sent < 0.9 * timeout:
                # Zenoh ends a query at once when no queryable matches its key, and when a
                # router on the way refuses it (its access control) while the server is there.
                if self.node.context.graph.service_servers(name, self.srv_type):
                    future.set_exception(ServiceUnavailableError(
                        f"the call to service {name} ({self.srv_type}) reached no server "
                        "although one is in the graph: a router on the way refused it (its "
                        "access control lets this host read, not command, that name) or the "
                        "server has just left"))
                    return
                future.set_exception(
                    ServiceUnavailableError(
                        f"no server of service {name} ({self.srv_type}) is there to answer; "
                        "is it running? (`ar4sim service list` shows the services there are)"
                    )
                )
                return
            future.set_exception(
                ServiceTimeoutError(
                    f"service {name} ({self.srv_type}) gave no response within "
                    f"{timeout:g} s; is its server running and spinning?"
                )
            )

        self.node.context.session.get(
            self.key,
            # In a Python thread of its own, not Zenoh's: a done callback may block.
            zenoh.handlers.Callback(on_reply, on_done),
            target=zenoh.QueryTarget.ALL_COMPLETE,
            consolidation=zenoh.ConsolidationMode.NONE,
            timeout=timeout,
            payload=payload,
            attachment=attachment.encode(next(self._seq), self.gid),
        )
        return future

    def call(self, request: Any, timeout_s: float | None = 10.0) -> Any:
        """Send `request` and return the response; raise ServiceTimeoutError after `timeout_s`.

        Works from any thread, inside a callback too: the response does not need the executor.
        """
        future = self.call_async(request, timeout_s=timeout_s)
        if not future.wait(None if timeout_s is None else timeout_s + 1.0):
            raise ServiceTimeoutError(
                f"service {self.service_name} gave no response within {timeout_s:g} s"
            )
        return future.result()

    def destroy(self) -> None:
        """Leave the graph (pending futures still complete or time out)."""
        if self._destroyed:
            return
        self._destroyed = True
        self._token.undeclare()
        self.node._forget(self)
