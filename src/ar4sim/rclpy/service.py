"""Service (rclpy's): the callback gets rosidl request and response, and may be a coroutine."""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from ar4sim.graph.callback_groups import CallbackGroup
from ar4sim.graph.service import Responder
from ar4sim.graph.service import Service as GraphService
from ar4sim.rclpy.exceptions import InvalidHandle
from ar4sim.rclpy.impl.callbacks import run_user_callback
from ar4sim.rclpy.impl.convert import from_store, to_store, type_name_of

if TYPE_CHECKING:
    from ar4sim.graph.node import Node as GraphNode
    from ar4sim.rclpy.qos import QoSProfile


class Service:
    """Answers `srv_type` requests on one name with `callback(request, response) -> response`."""

    def __init__(
        self, graph_node: GraphNode, srv_type: Any, srv_name: str,
        callback: Callable[[Any, Any], Any], callback_group: CallbackGroup,
        qos_profile: QoSProfile,
    ) -> None:  # fmt: skip
        self.srv_type = srv_type
        self.srv_name = srv_name
        self.callback = callback
        self.callback_group = callback_group
        self.qos_profile = qos_profile
        self._graph_node = graph_node
        self._destroyed = False
        # Deferred: the response may come later, when a coroutine callback finishes.
        self._service = GraphService(
            graph_node, type_name_of(srv_type), graph_node.resolve_service_name(srv_name),
            self._on_request, qos_profile._to_graph(), callback_group, deferred=True,
        )  # fmt: skip
        graph_node._track(self._service)

    def _on_request(self, request: Any, responder: Responder) -> None:
        store = self._graph_node.context.store

        def respond(response: Any) -> None:
            if not isinstance(response, self.srv_type.Response):
                responder.fail(f"the callback returned {type(response)!r}, not a Response")
                raise TypeError(
                    f"service {self.srv_name}: expected {self.srv_type.Response}, "
                    f"got {type(response)}"
                )
            responder.respond(to_store(response, store))

        run_user_callback(
            self._graph_node, self.callback,
            (from_store(self.srv_type.Request, request), self.srv_type.Response()),
            self.callback_group, respond, lambda exc: responder.fail(f"callback raised: {exc}"),
        )  # fmt: skip

    def send_response(self, response: Any, header: Any) -> None:
        """Raise NotImplementedError: answers go back through the callback's return value."""
        raise NotImplementedError("Service.send_response: return the response from the callback")

    @property
    def service_name(self) -> str:
        """Return the fully qualified service name."""
        if self._destroyed:
            raise InvalidHandle("cannot use Destroyable because destruction was requested")
        return self._service.service_name

    @property
    def logger_name(self) -> str:
        """Return the name of the node's logger."""
        return self._graph_node.get_logger().name

    @property
    def handle(self) -> Any:
        """Raise NotImplementedError: there is no rcl service under this layer."""
        raise NotImplementedError("Service.handle: there is no rcl service here")

    def configure_introspection(self, clock: Any, service_event_qos_profile: Any,
                                introspection_state: Any) -> None:  # fmt: skip
        """Raise NotImplementedError: service introspection is not offered."""
        raise NotImplementedError("Service.configure_introspection is not supported")

    def destroy(self) -> None:
        """Stop serving and leave the graph."""
        if not self._destroyed:
            self._destroyed = True
            self._service.destroy()
