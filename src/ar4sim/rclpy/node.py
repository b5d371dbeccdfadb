"""Node (rclpy's) over a graph node: rosidl classes in, the graph's machinery underneath.

The rclpy node owns one `ar4sim.graph.Node` (its name, namespace, remappings, parameters, clock
and entities) and gives it rclpy's signatures and semantics: message classes instead of type
names, `timeout_sec`, rclpy's parameter exceptions, and `InvalidHandle` after `destroy_node`.
"""

from __future__ import annotations

import contextlib
from collections.abc import Callable, Iterator, Sequence
from typing import TYPE_CHECKING, Any

from ar4sim.graph import parameters as graph_parameters
from ar4sim.graph.callback_groups import CallbackGroup
from ar4sim.graph.liveliness import EntityKind
from ar4sim.graph.node import Node as GraphNode
from ar4sim.rclpy import exceptions as rclpy_exceptions
from ar4sim.rclpy.client import Client
from ar4sim.rclpy.clock import Clock, ROSClock
from ar4sim.rclpy.exceptions import InvalidHandle
from ar4sim.rclpy.guard_condition import GuardCondition
from ar4sim.rclpy.impl.convert import from_store, interface_class, to_store, type_name_of
from ar4sim.rclpy.logging import RcutilsLogger
from ar4sim.rclpy.parameter import Parameter
from ar4sim.rclpy.publisher import Publisher
from ar4sim.rclpy.qos import (
    QoSProfile,
    qos_profile_services_default,
)
from ar4sim.rclpy.service import Service
from ar4sim.rclpy.subscription import Subscription
from ar4sim.rclpy.time import Time
from ar4sim.rclpy.timer import Rate, Timer
from ar4sim.rclpy.topic_endpoint_info import TopicEndpointInfo, TopicEndpointTypeEnum

if TYPE_CHECKING:
    from ar4sim.rclpy.context import Context
    from ar4sim.rclpy.executors import Executor

_DESTROYED = "cannot use Destroyable because destruction was requested"


def _qos(qos_profile: QoSProfile | int, what: str = "qos_profile") -> QoSProfile:
    """Return `qos_profile` as an rclpy profile; an int is a KEEP_LAST depth, as rclpy takes."""
    if isinstance(qos_profile, QoSProfile):
        return qos_profile
    if isinstance(qos_profile, int) and not isinstance(qos_profile, bool):
        return QoSProfile(depth=qos_profile)
    raise TypeError(f"Expected QoSProfile or int, but received {type(qos_profile)!r}")


@contextlib.contextmanager
def _parameter_errors(value: Any = None) -> Iterator[None]:
    """Raise rclpy's parameter exceptions for the graph's parameter errors."""
    try:
        yield
    except graph_parameters.ParameterNotDeclaredError as exc:
        names = exc.names[0] if len(exc.names) == 1 else exc.names
        raise rclpy_exceptions.ParameterNotDeclaredException(names) from exc
    except graph_parameters.ParameterAlreadyDeclaredError as exc:
        raise rclpy_exceptions.ParameterAlreadyDeclaredException(exc.name) from exc
    except graph_parameters.InvalidParameterTypeError as exc:
        given_value = _value_or_none(value, exc)
        given = Parameter(exc.name, Parameter.Type.from_parameter_value(given_value), given_value)
        raise rclpy_exceptions.InvalidParameterTypeException(
            given, Parameter.Type(int(exc.expected)).name
        ) from exc
    except graph_parameters.InvalidParameterValueError as exc:
        raise rclpy_exceptions.InvalidParameterValueException(
            exc.name, exc.value, exc.reason
        ) from exc
    except graph_parameters.ParameterImmutableError as exc:
        raise rclpy_exceptions.ParameterImmutableException(exc.name) from exc
    except graph_parameters.ParameterUninitializedError as exc:
        raise rclpy_exceptions.ParameterUninitializedException(exc.name) from exc
    except graph_parameters.ParameterError as exc:
        raise rclpy_exceptions.InvalidParameterException(str(exc)) from exc


def _value_or_none(value: Any, exc: graph_parameters.InvalidParameterTypeError) -> Any:
    try:
        Parameter(exc.name, Parameter.Type(int(exc.given)), value)
    except (TypeError, ValueError):
        return None
    return value


class Node:
    """A ROS 2 node (rclpy's `Node`)."""

    PARAM_REL_TOL = graph_parameters.PARAM_REL_TOL

    def __init__(
        self,
        node_name: str,
        *,
        context: Context | None = None,
        cli_args: list[str] | None = None,
        namespace: str | None = None,
        use_global_arguments: bool = True,
        enable_rosout: bool = True,
        start_parameter_services: bool = True,
        parameter_overrides: list[Parameter] | None = None,
        allow_undeclared_parameters: bool = False,
        automatically_declare_parameters_from_overrides: bool = False,
        enable_logger_service: bool = False,
    ) -> None:
        from ar4sim.rclpy.utilities import get_default_context

        self._context = get_default_context() if context is None else context
        graph_context = self._context._graph_context()
        overrides = {p.name: p._to_graph().value for p in parameter_overrides or []}
        self._node = GraphNode(
            graph_context,
            node_name,
            namespace=namespace or "",
            cli_args=cli_args,
            parameter_overrides=overrides or None,
            use_global_arguments=use_global_arguments,
            allow_undeclared_parameters=allow_undeclared_parameters,
            automatically_declare_parameters_from_overrides=(
                automatically_declare_parameters_from_overrides
            ),
            start_parameter_services=start_parameter_services,
        )
        self._logger = RcutilsLogger(self._node.get_logger().name)
        self._clock = ROSClock._over(self._node.get_clock())
        self._publishers: list[Publisher] = []
        self._subscriptions: list[Subscription] = []
        self._clients: list[Client] = []
        self._services: list[Service] = []
        self._timers: list[Timer] = []
        self._guards: list[GuardCondition] = []
        self._waitables: list[Any] = []
        self._parameter_callbacks: dict[tuple[str, int], Any] = {}

    # -- identity and pieces -------------------------------------------------------------------

    def _graph_node(self) -> GraphNode:
        """Return the graph node; InvalidHandle once destroyed."""
        if self._node._destroyed:
            raise InvalidHandle(_DESTROYED)
        return self._node

    @property
    def context(self) -> Context:
        """Return the node's context."""
        return self._context

    @property
    def handle(self) -> Any:
        """Raise NotImplementedError: there is no rcl node under this layer."""
        raise NotImplementedError("Node.handle: there is no rcl node here")

    @property
    def executor(self) -> Executor | None:
        """Return the executor spinning this node, if any."""
        executor: Any = self._graph_node().executor
        return executor

    @executor.setter
    def executor(self, new_executor: Executor | None) -> None:
        current = self.executor
        if current is new_executor:
            return
        if current is not None:
            current.remove_node(self)
        if new_executor is not None:
            new_executor.add_node(self)

    @property
    def default_callback_group(self) -> CallbackGroup:
        """Return the group of entities created without one."""
        return self._node.default_callback_group

    @property
    def publishers(self) -> Iterator[Publisher]:
        """Return the node's publishers."""
        yield from list(self._publishers)

    @property
    def subscriptions(self) -> Iterator[Subscription]:
        """Return the node's subscriptions."""
        yield from list(self._subscriptions)

    @property
    def clients(self) -> Iterator[Client]:
        """Return the node's clients."""
        yield from list(self._clients)

    @property
    def services(self) -> Iterator[Service]:
        """Return the node's services."""
        yield from list(self._services)

    @property
    def timers(self) -> Iterator[Timer]:
        """Return the node's timers."""
        yield from list(self._timers)

    @property
    def guards(self) -> Iterator[GuardCondition]:
        """Return the node's guard conditions."""
        yield from list(self._guards)

    @property
    def waitables(self) -> Iterator[Any]:
        """Return the node's waitables (action clients and servers)."""
        yield from list(self._waitables)

    def get_name(self) -> str:
        """Return the node's name."""
        return self._graph_node().get_name()

    def get_namespace(self) -> str:
        """Return the node's namespace."""
        return self._graph_node().get_namespace()

    def get_fully_qualified_name(self) -> str:
        """Return namespace and name, e.g. `/left/talker`."""
        return self._graph_node().get_fully_qualified_name()

    def get_logger(self) -> RcutilsLogger:
        """Return the node's logger."""
        return self._logger

    def get_clock(self) -> ROSClock:
        """Return the node's ROS clock (it follows `/clock` under `use_sim_time`)."""
        return self._clock  # type: ignore[return-value]

    def resolve_topic_name(self, topic: str, *, only_expand: bool = False) -> str:
        """Return the fully qualified name of `topic` for this node."""
        return self._graph_node().resolve_topic_name(topic)

    def resolve_service_name(self, service: str, *, only_expand: bool = False) -> str:
        """Return the fully qualified name of `service` for this node."""
        return self._graph_node().resolve_service_name(service)

    # -- parameters ----------------------------------------------------------------------------

    def _descriptor_to_graph(self, descriptor: Any) -> graph_parameters.ParameterDescriptor:
        store = self._graph_node().context.store
        return graph_parameters.descriptor_from_msg(to_store(descriptor, store))

    def _descriptor_from_graph(self, descriptor: graph_parameters.ParameterDescriptor) -> Any:
        store = self._graph_node().context.store
        cls = interface_class("rcl_interfaces/msg/ParameterDescriptor")
        return from_store(cls, graph_parameters.descriptor_to_msg(store, descriptor))

    def _set_result(self, result: graph_parameters.SetResult) -> Any:
        cls = interface_class("rcl_interfaces/msg/SetParametersResult")
        return cls(successful=result.successful, reason=result.reason)

    def declare_parameter(
        self,
        name: str,
        value: Any = None,
        descriptor: Any = None,
        ignore_override: bool = False,
    ) -> Parameter:
        """Declare `name` with default `value` (or a Parameter.Type); an override wins."""
        store = self._graph_node().parameter_store
        default: Any = value
        if isinstance(value, Parameter.Type):
            default = graph_parameters.ParameterType(value.value)
        elif isinstance(value, Parameter):
            raise TypeError("declare_parameter takes a value or a Parameter.Type, not a Parameter")
        graph_descriptor = None if descriptor is None else self._descriptor_to_graph(descriptor)
        override = None if ignore_override else store.overrides.get(name)
        with _parameter_errors(value if override is None else override.value):
            declared = store.declare(
                name, default, graph_descriptor, ignore_override=ignore_override
            )
        return Parameter._from_graph(declared)

    def declare_parameters(
        self,
        namespace: str,
        parameters: Sequence[tuple[Any, ...]],
        ignore_override: bool = False,
    ) -> list[Parameter]:
        """Declare `(name[, value[, descriptor]])` tuples, names prefixed by `namespace.`."""
        declared = []
        for entry in parameters:
            if not isinstance(entry, tuple) or not 1 <= len(entry) <= 3:
                raise TypeError(
                    f"a parameter is declared as (name,), (name, value) or "
                    f"(name, value, descriptor); got {entry!r}"
                )
            if not isinstance(entry[0], str):
                raise TypeError(f"first element {entry[0]!r} of {entry!r} must be a str")
            name = f"{namespace}.{entry[0]}" if namespace else entry[0]
            value = entry[1] if len(entry) > 1 else None
            descriptor = entry[2] if len(entry) > 2 else None
            declared.append(self.declare_parameter(name, value, descriptor, ignore_override))
        return declared

    def undeclare_parameter(self, name: str) -> None:
        """Remove parameter `name`."""
        with _parameter_errors():
            self._graph_node().parameter_store.undeclare(name)

    def has_parameter(self, name: str) -> bool:
        """Return whether `name` is declared."""
        return self._graph_node().has_parameter(name)

    def get_parameter(self, name: str) -> Parameter:
        """Return parameter `name`."""
        with _parameter_errors():
            return Parameter._from_graph(self._graph_node().get_parameter(name))

    def get_parameter_or(self, name: str, alternative_value: Parameter | None = None) -> Parameter:
        """Return parameter `name`, or `alternative_value` when undeclared."""
        if alternative_value is None:
            alternative_value = Parameter(name, Parameter.Type.NOT_SET)
        if not self.has_parameter(name):
            return alternative_value
        return self.get_parameter(name)

    def get_parameters(self, names: list[str]) -> list[Parameter]:
        """Return the parameters called `names`."""
        return [self.get_parameter(name) for name in names]

    def get_parameters_by_prefix(self, prefix: str) -> dict[str, Parameter]:
        """Return the parameters under `prefix.`, keyed by the rest of their names."""
        found = self._graph_node().get_parameters_by_prefix(prefix)
        return {key: Parameter._from_graph(p) for key, p in found.items()}

    def get_parameter_types(self, names: list[str]) -> list[int]:
        """Return the ParameterType values of `names`."""
        with _parameter_errors():
            return [int(t) for t in self._graph_node().parameter_store.types(names)]

    def describe_parameter(self, name: str) -> Any:
        """Return the ParameterDescriptor message of `name`."""
        with _parameter_errors():
            return self._descriptor_from_graph(self._graph_node().describe_parameter(name))

    def describe_parameters(self, names: list[str]) -> list[Any]:
        """Return the ParameterDescriptor messages of `names`."""
        return [self.describe_parameter(name) for name in names]

    def set_descriptor(self, name: str, descriptor: Any, alternative_value: Any = None) -> Any:
        """Raise NotImplementedError: descriptors are fixed at declaration here."""
        raise NotImplementedError("Node.set_descriptor is not supported")

    def list_parameters(self, prefixes: list[str], depth: int) -> Any:
        """Return a ListParametersResult message of the names under `prefixes`."""
        result = self._graph_node().parameter_store.list(prefixes, depth)
        cls = interface_class("rcl_interfaces/msg/ListParametersResult")
        return cls(names=list(result.names), prefixes=list(result.prefixes))

    def set_parameters(self, parameter_list: list[Parameter]) -> list[Any]:
        """Set each parameter on its own; return one SetParametersResult message per parameter."""
        return [self.set_parameters_atomically([parameter]) for parameter in parameter_list]

    def set_parameters_atomically(self, parameter_list: list[Parameter]) -> Any:
        """Set all the parameters or none; return a SetParametersResult message."""
        store = self._graph_node().parameter_store
        with _parameter_errors():
            result = store.set_atomically([p._to_graph() for p in parameter_list])
        return self._set_result(result)

    def add_on_set_parameters_callback(self, callback: Callable[[list[Parameter]], Any]) -> Any:
        """Let `callback(parameters) -> SetParametersResult` accept or refuse each set."""

        def on_set(parameters: list[graph_parameters.Parameter]) -> Any:
            return callback([Parameter._from_graph(p) for p in parameters])

        self._parameter_callbacks[("on_set", id(callback))] = on_set
        self._graph_node().parameter_store.add_on_set_callback(on_set)
        return callback

    def remove_on_set_parameters_callback(self, callback: Callable[..., Any]) -> None:
        """Remove a callback added by `add_on_set_parameters_callback`."""
        wrapper = self._parameter_callbacks.pop(("on_set", id(callback)))
        self._graph_node().parameter_store.remove_on_set_callback(wrapper)

    def add_pre_set_parameters_callback(
        self, callback: Callable[[list[Parameter]], list[Parameter]]
    ) -> Any:
        """Let `callback(parameters) -> parameters` rewrite a set before it is checked."""

        def pre_set(parameters: list[graph_parameters.Parameter]) -> list[Any]:
            rewritten = callback([Parameter._from_graph(p) for p in parameters])
            return [p._to_graph() for p in rewritten]

        self._parameter_callbacks[("pre_set", id(callback))] = pre_set
        self._graph_node().parameter_store.add_pre_set_callback(pre_set)
        return callback

    def remove_pre_set_parameters_callback(self, callback: Callable[..., Any]) -> None:
        """Remove a callback added by `add_pre_set_parameters_callback`."""
        wrapper = self._parameter_callbacks.pop(("pre_set", id(callback)))
        self._graph_node().parameter_store.remove_pre_set_callback(wrapper)

    def add_post_set_parameters_callback(self, callback: Callable[[list[Parameter]], None]) -> Any:
        """Tell `callback(parameters)` of each accepted set."""

        def post_set(parameters: list[graph_parameters.Parameter]) -> None:
            callback([Parameter._from_graph(p) for p in parameters])

        self._parameter_callbacks[("post_set", id(callback))] = post_set
        self._graph_node().parameter_store.add_post_set_callback(post_set)
        return callback

    def remove_post_set_parameters_callback(self, callback: Callable[..., Any]) -> None:
        """Remove a callback added by `add_post_set_parameters_callback`."""
        wrapper = self._parameter_callbacks.pop(("post_set", id(callback)))
        self._graph_node().parameter_store.remove_post_set_callback(wrapper)

    # -- entities ------------------------------------------------------------------------------

    def _group(self, callback_group: CallbackGroup | None) -> CallbackGroup:
        return callback_group or self._node.default_callback_group

    def create_publisher(
        self,
        msg_type: Any,
        topic: str,
        qos_profile: QoSProfile | int,
        *,
        callback_group: CallbackGroup | None = None,
        event_callbacks: Any = None,
        qos_overriding_options: Any = None,
        publisher_class: type[Publisher] = Publisher,
    ) -> Publisher:
        """Return a publisher of `msg_type` (a message class) on `topic`."""
        node = self._graph_node()
        profile = _qos(qos_profile)
        graph_publisher = node.create_publisher(type_name_of(msg_type), topic, profile._to_graph())
        publisher = (publisher_class or Publisher)(
            graph_publisher, msg_type, topic, profile, self._group(callback_group)
        )
        self._publishers.append(publisher)
        return publisher

    def create_subscription(
        self,
        msg_type: Any,
        topic: str,
        callback: Callable[[Any], Any],
        qos_profile: QoSProfile | int,
        *,
        callback_group: CallbackGroup | None = None,
        event_callbacks: Any = None,
        qos_overriding_options: Any = None,
        raw: bool = False,
    ) -> Subscription:
        """Call `callback(msg)` for each message of `msg_type` on `topic`."""
        subscription = Subscription(
            self._graph_node(), msg_type, topic, callback, self._group(callback_group),
            _qos(qos_profile), raw,
        )  # fmt: skip
        self._subscriptions.append(subscription)
        return subscription

    def create_service(
        self,
        srv_type: Any,
        srv_name: str,
        callback: Callable[[Any, Any], Any],
        *,
        qos_profile: QoSProfile = qos_profile_services_default,
        callback_group: CallbackGroup | None = None,
    ) -> Service:
        """Answer `srv_type` requests on `srv_name` with `callback(request, response)`."""
        service = Service(
            self._graph_node(), srv_type, srv_name, callback, self._group(callback_group),
            _qos(qos_profile),
        )  # fmt: skip
        self._services.append(service)
        return service

    def create_client(
        self,
        srv_type: Any,
        srv_name: str,
        *,
        qos_profile: QoSProfile = qos_profile_services_default,
        callback_group: CallbackGroup | None = None,
    ) -> Client:
        """Return a client of `srv_type` for `srv_name`."""
        client = Client(
            self._context, self._graph_node(), srv_type, srv_name, _qos(qos_profile),
            self._group(callback_group),
        )  # fmt: skip
        self._clients.append(client)
        return client

    def create_timer(
        self,
        timer_period_sec: float,
        callback: Callable[[], Any] | None,
        callback_group: CallbackGroup | None = None,
        clock: Clock | None = None,
        autostart: bool = True,
    ) -> Timer:
        """Call `callback()` every `timer_period_sec` of `clock` (default: the node clock)."""
        node = self._graph_node()
        timer = Timer(
            node, timer_period_sec, callback, clock or self._clock, self._group(callback_group),
            autostart,
        )  # fmt: skip
        with node._lock:  # the graph executor watches the graph node's timers
            node._timers.append(timer)
        node._notify(None)
        self._timers.append(timer)
        return timer

    def create_rate(self, frequency: float, clock: Clock | None = None) -> Rate:
        """Return a Rate of `frequency` Hz on `clock` (default: the node clock)."""
        self._graph_node()
        return Rate(frequency, clock or self._clock, self._context)

    def create_guard_condition(
        self, callback: Callable[[], Any], callback_group: CallbackGroup | None = None
    ) -> GuardCondition:
        """Return a guard condition whose `trigger()` runs `callback()` in the executor."""
        guard = GuardCondition(self._graph_node(), callback, self._group(callback_group))
        self._guards.append(guard)
        return guard

    def add_waitable(self, waitable: Any) -> None:
        """Keep `waitable` (an action client or server) with the node."""
        self._waitables.append(waitable)

    def remove_waitable(self, waitable: Any) -> None:
        """Forget `waitable`."""
        if waitable in self._waitables:
            self._waitables.remove(waitable)

    def _destroy(self, entity: Any, entities: list[Any]) -> bool:
        if entity not in entities:
            return False
        entities.remove(entity)
        entity.destroy()
        return True

    def destroy_publisher(self, publisher: Publisher) -> bool:
        """Destroy `publisher`; return whether it was the node's."""
        return self._destroy(publisher, self._publishers)

    def destroy_subscription(self, subscription: Subscription) -> bool:
        """Destroy `subscription`; return whether it was the node's."""
        return self._destroy(subscription, self._subscriptions)

    def destroy_client(self, client: Client) -> bool:
        """Destroy `client`; return whether it was the node's."""
        return self._destroy(client, self._clients)

    def destroy_service(self, service: Service) -> bool:
        """Destroy `service`; return whether it was the node's."""
        return self._destroy(service, self._services)

    def destroy_timer(self, timer: Timer) -> bool:
        """Destroy `timer`; return whether it was the node's."""
        return self._destroy(timer, self._timers)

    def destroy_guard_condition(self, guard: GuardCondition) -> bool:
        """Destroy `guard`; return whether it was the node's."""
        return self._destroy(guard, self._guards)

    def destroy_rate(self, rate: Rate) -> bool:
        """Destroy `rate`."""
        rate.destroy()
        return True

    def destroy_node(self) -> None:
        """Destroy every entity and leave the graph."""
        for waitable in list(self._waitables):
            waitable.destroy()
        self._waitables.clear()
        groups: tuple[list[Any], ...] = (
            self._publishers, self._subscriptions, self._clients, self._services, self._timers,
            self._guards,
        )  # fmt: skip
        for entities in groups:
            for entity in list(entities):
                entity.destroy()
            entities.clear()
        self._node.destroy_node()

    # -- the graph as this node sees it --------------------------------------------------------

    def _graph(self) -> Any:
        return self._graph_node().context.graph

    def get_node_names(self) -> list[str]:
        """Return the names of the nodes in the graph."""
        return self._graph_node().get_node_names()

    def get_node_names_and_namespaces(self) -> list[tuple[str, str]]:
        """Return (name, namespace) of the nodes in the graph."""
        return self._graph_node().get_node_names_and_namespaces()

    def get_node_names_and_namespaces_with_enclaves(self) -> list[tuple[str, str, str]]:
        """Return (name, namespace, enclave) of the nodes in the graph."""
        return [(n, ns, "/") for n, ns in self.get_node_names_and_namespaces()]

    def get_fully_qualified_node_names(self) -> list[str]:
        """Return the fully qualified names of the nodes in the graph."""
        return [f"{ns.rstrip('/')}/{n}" for n, ns in self.get_node_names_and_namespaces()]

    def get_topic_names_and_types(self, no_demangle: bool = False) -> list[tuple[str, list[str]]]:
        """Return (topic, types) of every topic in the graph."""
        return self._graph_node().get_topic_names_and_types()

    def get_service_names_and_types(self) -> list[tuple[str, list[str]]]:
        """Return (service, types) of every service in the graph."""
        return self._graph_node().get_service_names_and_types()

    def get_publisher_names_and_types_by_node(
        self, node_name: str, node_namespace: str, no_demangle: bool = False
    ) -> list[tuple[str, list[str]]]:
        """Return (topic, types) the node publishes."""
        return self._graph().publisher_names_and_types_by_node(node_name, node_namespace)

    def get_subscriber_names_and_types_by_node(
        self, node_name: str, node_namespace: str, no_demangle: bool = False
    ) -> list[tuple[str, list[str]]]:
        """Return (topic, types) the node subscribes to."""
        return self._graph().subscriber_names_and_types_by_node(node_name, node_namespace)

    def get_service_names_and_types_by_node(
        self, node_name: str, node_namespace: str
    ) -> list[tuple[str, list[str]]]:
        """Return (service, types) the node serves."""
        return self._graph().service_names_and_types_by_node(node_name, node_namespace)

    def get_client_names_and_types_by_node(
        self, node_name: str, node_namespace: str
    ) -> list[tuple[str, list[str]]]:
        """Return (service, types) the node is a client of."""
        return self._graph().client_names_and_types_by_node(node_name, node_namespace)

    def _endpoint_info(self, topic_name: str, kind: EntityKind) -> list[TopicEndpointInfo]:
        from ar4sim.rclpy.qos import QoSProfile as RclpyProfile

        graph = self._graph()
        name = self.resolve_topic_name(topic_name)
        endpoints = graph.publishers(name) if kind == EntityKind.PUBLISHER else (
            graph.subscriptions(name)
        )  # fmt: skip
        infos = []
        for endpoint in endpoints:
            namespace, _, node_name = endpoint.node.rpartition("/")
            infos.append(TopicEndpointInfo(
                node_name=node_name, node_namespace=namespace or "/",
                topic_type=endpoint.type_name, topic_type_hash=endpoint.type_hash,
                endpoint_type=TopicEndpointTypeEnum.PUBLISHER
                if kind == EntityKind.PUBLISHER else TopicEndpointTypeEnum.SUBSCRIPTION,
                qos_profile=RclpyProfile._from_graph(endpoint.qos) if endpoint.qos else None,
            ))  # fmt: skip
        return infos

    def get_publishers_info_by_topic(
        self, topic_name: str, no_mangle: bool = False
    ) -> list[TopicEndpointInfo]:
        """Return what the graph knows of each publisher of `topic_name`."""
        return self._endpoint_info(topic_name, EntityKind.PUBLISHER)

    def get_subscriptions_info_by_topic(
        self, topic_name: str, no_mangle: bool = False
    ) -> list[TopicEndpointInfo]:
        """Return what the graph knows of each subscription of `topic_name`."""
        return self._endpoint_info(topic_name, EntityKind.SUBSCRIPTION)

    def count_publishers(self, topic_name: str) -> int:
        """Return how many publishers `topic_name` has."""
        return self._graph_node().count_publishers(topic_name)

    def count_subscribers(self, topic_name: str) -> int:
        """Return how many subscriptions `topic_name` has."""
        return self._graph_node().count_subscribers(topic_name)

    def count_clients(self, service_name: str) -> int:
        """Return how many clients `service_name` has."""
        return len(self._graph().service_clients(self.resolve_service_name(service_name)))

    def count_services(self, service_name: str) -> int:
        """Return how many servers `service_name` has."""
        return len(self._graph().service_servers(self.resolve_service_name(service_name)))

    def wait_for_node(self, fully_qualified_node_name: str, timeout: float) -> bool:
        """Wait until a node of that name is in the graph; return whether it is."""
        return bool(self._graph().wait_for_node(fully_qualified_node_name, timeout))

    def now(self) -> Time:
        """Return the node clock's time."""
        return self._clock.now()

    def __enter__(self) -> Node:
        return self

    def __exit__(self, *_exc: object) -> None:
        self.destroy_node()
