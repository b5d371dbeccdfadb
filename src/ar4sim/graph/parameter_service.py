"""The parameter services every node offers (`~/get_parameters`, ...) and its `/parameter_events`.

Both sit on the node's ``ParameterStore``: the services answer `ros2 param` and other nodes, the
event publisher reports every accepted change. A request never makes a service raise: a bad or
undeclared name gives the empty answer rclpy gives.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, Protocol

from ar4sim.graph.parameters import (
    ListResult,
    ParameterChange,
    ParameterError,
    ParameterStore,
    SetResult,
    descriptor_to_msg,
    list_result_to_msg,
    parameter_event_to_msg,
    parameter_from_msg,
    parameter_value_to_msg,
    set_result_to_msg,
)

#: Topic of parameter events, shared by all nodes.
PARAMETER_EVENTS_TOPIC = "/parameter_events"
#: History depth of the parameter services and events (rmw's qos_profile_parameters).
PARAMETER_QOS_DEPTH = 1000
_SRV = "rcl_interfaces/srv/"
#: The services a node offers, relative to its own name, with their types.
SERVICE_TYPES: dict[str, str] = {
    "describe_parameters": _SRV + "DescribeParameters",
    "get_parameters": _SRV + "GetParameters",
    "get_parameter_types": _SRV + "GetParameterTypes",
    "list_parameters": _SRV + "ListParameters",
    "set_parameters": _SRV + "SetParameters",
    "set_parameters_atomically": _SRV + "SetParametersAtomically",
}


class _Messages(Protocol):
    def new(self, name: str, /, **fields: Any) -> Any: ...


class _Node(Protocol):
    def get_fully_qualified_name(self) -> str: ...

    def create_service(self, srv_type: str, name: str, callback: Callable[[Any, Any], Any]) -> Any:
        ...

    def create_publisher(self, msg_type: str, topic: str, qos: Any) -> Any: ...

    def get_clock(self) -> Any: ...


def _default_messages() -> _Messages:
    from ar4sim.msgs import default_store

    store: _Messages = default_store()
    return store


class ParameterHandlers:
    """The six rcl_interfaces parameter services as plain request -> response functions."""

    def __init__(self, store: ParameterStore, messages: _Messages | None = None) -> None:
        self.store = store
        self.messages = messages if messages is not None else _default_messages()

    def _response(self, service: str, **fields: Any) -> Any:
        return self.messages.new(f"{SERVICE_TYPES[service]}_Response", **fields)

    def describe_parameters(self, request: Any, response: Any = None) -> Any:
        """Answer DescribeParameters: every descriptor, or none when a name is unknown."""
        try:
            descriptors = self.store.describe_many(list(request.names))
        except ParameterError:
            descriptors = []
        return self._response(
            "describe_parameters",
            descriptors=[descriptor_to_msg(self.messages, d) for d in descriptors],
        )

    def get_parameters(self, request: Any, response: Any = None) -> Any:
        """Answer GetParameters: every value, or none when a name is unknown or has no value."""
        try:
            parameters = self.store.get_many(list(request.names))
        except ParameterError:
            parameters = []
        return self._response(
            "get_parameters",
            values=[parameter_value_to_msg(self.messages, p) for p in parameters],
        )

    def get_parameter_types(self, request: Any, response: Any = None) -> Any:
        """Answer GetParameterTypes: every type number, or none when a name is unknown."""
        try:
            types = [int(t) for t in self.store.types(list(request.names))]
        except ParameterError:
            types = []
        return self._response("get_parameter_types", types=types)

    def list_parameters(self, request: Any, response: Any = None) -> Any:
        """Answer ListParameters with the names and prefixes under the requested prefixes."""
        try:
            result = self.store.list(list(request.prefixes), int(request.depth))
        except ParameterError:
            result = ListResult()
        return self._response("list_parameters", result=list_result_to_msg(self.messages, result))

    def _set_one_batch(self, parameters: list[Any]) -> SetResult:
        try:
            batch = [parameter_from_msg(p) for p in parameters]
            return self.store.set_atomically(batch)
        except ParameterError as exc:
            return SetResult(False, str(exc))
        except Exception as exc:  # a node's callback must not take the service down
            return SetResult(False, f"a parameter callback of the node raised {exc!r}")

    def set_parameters(self, request: Any, response: Any = None) -> Any:
        """Answer SetParameters: each parameter set on its own, one result each."""
        results = [self._set_one_batch([p]) for p in request.parameters]
        return self._response(
            "set_parameters", results=[set_result_to_msg(self.messages, r) for r in results]
        )

    def set_parameters_atomically(self, request: Any, response: Any = None) -> Any:
        """Answer SetParametersAtomically: all parameters or none, one result."""
        result = self._set_one_batch(list(request.parameters))
        return self._response(
            "set_parameters_atomically", result=set_result_to_msg(self.messages, result)
        )


class ParameterService:
    """Offer the parameter services of ``node`` on its ``store``: `~/list_parameters`, ..."""

    def __init__(
        self, node: _Node, store: ParameterStore, messages: _Messages | None = None
    ) -> None:
        self.handlers = ParameterHandlers(store, messages)
        self.services: dict[str, Any] = {}
        for name, srv_type in SERVICE_TYPES.items():
            callback = getattr(self.handlers, name)
            self.services[name] = node.create_service(srv_type, f"~/{name}", callback)


class ParameterEventPublisher:
    """Publish each accepted change of ``store`` on `/parameter_events` for ``node``."""

    def __init__(
        self, node: _Node, store: ParameterStore, messages: _Messages | None = None
    ) -> None:
        self.node = node
        self.messages = messages if messages is not None else _default_messages()
        self.publisher = node.create_publisher(
            "rcl_interfaces/msg/ParameterEvent", PARAMETER_EVENTS_TOPIC, PARAMETER_QOS_DEPTH
        )
        store.add_change_listener(self.publish)

    def publish(self, change: ParameterChange) -> None:
        """Publish one change as an rcl_interfaces/msg/ParameterEvent stamped with node time."""
        stamp = self.node.get_clock().now().to_msg()
        self.publisher.publish(
            parameter_event_to_msg(
                self.messages, change, self.node.get_fully_qualified_name(), stamp
            )
        )
