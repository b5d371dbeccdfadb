"""Client (rclpy's): rosidl requests in, Futures of rosidl responses out.

Responses are completed by the transport, not by the caller's executor, so `call()` from inside
a callback returns once the server answers. A server spun by that same single-threaded executor
cannot answer while the callback blocks: that deadlocks (until `timeout_sec`), as in rclpy, whose
documentation warns against calling `call()` from a callback.
"""

from __future__ import annotations

import itertools
import threading
import time
from typing import TYPE_CHECKING, Any

from ar4sim.graph.callback_groups import CallbackGroup
from ar4sim.graph.errors import ServiceUnavailableError
from ar4sim.graph.future import Future as GraphFuture
from ar4sim.rclpy.exceptions import InvalidHandle
from ar4sim.rclpy.impl.convert import from_store, to_store, type_name_of
from ar4sim.rclpy.task import Future

if TYPE_CHECKING:
    from ar4sim.graph.client import Client as GraphClient
    from ar4sim.graph.node import Node as GraphNode
    from ar4sim.rclpy.context import Context
    from ar4sim.rclpy.qos import QoSProfile


class Client:
    """Sends `srv_type` requests to one service name."""

    def __init__(
        self, context: Context, graph_node: GraphNode, srv_type: Any, srv_name: str,
        qos_profile: QoSProfile, callback_group: CallbackGroup,
    ) -> None:  # fmt: skip
        self.context = context
        self.srv_type = srv_type
        self.srv_name = srv_name
        self.qos_profile = qos_profile
        self.callback_group = callback_group
        self._graph_node = graph_node
        self._client: GraphClient = graph_node.create_client(
            type_name_of(srv_type), srv_name, qos_profile=qos_profile._to_graph(),
            callback_group=callback_group,
        )  # fmt: skip
        self._pending_requests: dict[int, Future[Any]] = {}
        self._sequence = itertools.count(1)
        self._lock = threading.Lock()
        self._destroyed = False

    def _check(self) -> GraphClient:
        if self._destroyed:
            raise InvalidHandle("cannot use Destroyable because destruction was requested")
        return self._client

    def call_async(self, request: Any) -> Future[Any]:
        """Send `request`; return a Future of the response."""
        if not isinstance(request, self.srv_type.Request):
            raise TypeError(f"Expected {self.srv_type.Request}, got {type(request)}")
        client = self._check()
        future: Future[Any] = Future()
        with self._lock:
            sequence = next(self._sequence)
            self._pending_requests[sequence] = future
        future.add_done_callback(self.remove_pending_request)
        response_class = self.srv_type.Response

        def on_response(done: GraphFuture[Any]) -> None:
            with self._lock:
                if self._pending_requests.get(sequence) is not future:
                    return  # removed: the caller gave up on it
            error = done.exception()
            if isinstance(error, ServiceUnavailableError):
                # rclpy's request to a service nobody serves is simply never answered: the
                # future stays pending, and `call` returns None after its timeout.
                return
            if error is not None:
                future.set_exception(error)
            else:
                future.set_result(from_store(response_class, done.result()))

        client.call_async(to_store(request, client.node.context.store)).add_done_callback(
            on_response
        )
        return future

    def call(self, request: Any, timeout_sec: float | None = None) -> Any:
        """Send `request` and wait for the response; None after `timeout_sec` without one."""
        if not isinstance(request, self.srv_type.Request):
            raise TypeError(f"Expected {self.srv_type.Request}, got {type(request)}")
        future = self.call_async(request)
        if not future.wait(timeout_sec):
            self.remove_pending_request(future)
        if future.exception() is not None:
            raise future.exception()  # type: ignore[misc]
        return future.result()

    def get_pending_request(self, sequence_number: int) -> Future[Any]:
        """Return the Future of pending request `sequence_number`."""
        with self._lock:
            return self._pending_requests[sequence_number]

    def remove_pending_request(self, future: GraphFuture[Any]) -> None:
        """Forget `future`: a late response will not complete it."""
        with self._lock:
            for sequence, pending in list(self._pending_requests.items()):
                if pending is future:
                    del self._pending_requests[sequence]
                    break

    def service_is_ready(self) -> bool:
        """Return whether a server of this service is in the graph."""
        return self._check().service_is_ready()

    def wait_for_service(self, timeout_sec: float | None = None) -> bool:
        """Wait until a server is in the graph or `timeout_sec` passed; return whether ready."""
        client = self._check()
        end = None if timeout_sec is None else time.monotonic() + timeout_sec
        while self.context.ok():
            remaining = 0.25 if end is None else min(0.25, end - time.monotonic())
            if client.wait_for_service(max(0.0, remaining)) or (
                end is not None and time.monotonic() >= end
            ):
                break
        return client.service_is_ready()

    @property
    def service_name(self) -> str:
        """Return the fully qualified service name."""
        return self._check().service_name

    @property
    def logger_name(self) -> str:
        """Return the name of the node's logger."""
        return self._graph_node.get_logger().name

    @property
    def handle(self) -> Any:
        """Raise NotImplementedError: there is no rcl client under this layer."""
        raise NotImplementedError("Client.handle: there is no rcl client here")

    def configure_introspection(self, clock: Any, service_event_qos_profile: Any,
                                introspection_state: Any) -> None:  # fmt: skip
        """Raise NotImplementedError: service introspection is not offered."""
        raise NotImplementedError("Client.configure_introspection is not supported")

    def destroy(self) -> None:
        """Leave the graph."""
        if not self._destroyed:
            self._destroyed = True
            self._client.destroy()
