"""Node: a named member of the graph with its topics, services, timers, parameters and clock.

Its name, namespace, remappings and parameter overrides come from `cli_args` (`--ros-args ...`)
and the Context's global arguments, as rcl gives them to every ROS 2 node.
"""

from __future__ import annotations

import threading
from collections.abc import Callable, Iterable, Sequence
from typing import TYPE_CHECKING, Any

from ar4sim.graph.callback_groups import CallbackGroup, MutuallyExclusiveCallbackGroup
from ar4sim.graph.client import Client
from ar4sim.graph.clock import Clock, ClockType, Time
from ar4sim.graph.errors import ContextClosedError
from ar4sim.graph.liveliness import DEFAULT_ENCLAVE, Announcement, EntityKind, EntityToken
from ar4sim.graph.logger import NodeLogger, logger_name
from ar4sim.graph.parameters import (
    Parameter,
    ParameterDescriptor,
    ParameterStore,
    SetResult,
)
from ar4sim.graph.publisher import Publisher
from ar4sim.graph.qos import QoSProfile, as_profile, qos_profile_services_default
from ar4sim.graph.rate import Rate
from ar4sim.graph.ros_args import parameter_overrides, parse_ros_args, resolve_node
from ar4sim.graph.service import Service
from ar4sim.graph.sim_time import ClockSubscription
from ar4sim.graph.subscription import Subscription
from ar4sim.graph.timer import Timer

if TYPE_CHECKING:
    from ar4sim.graph.context import Context
    from ar4sim.graph.executors import Executor, Waitable

USE_SIM_TIME = "use_sim_time"


def _type_name(msg_type: Any) -> str:
    """Return the type name of a name or a message class (rclpy passes classes)."""
    if isinstance(msg_type, str):
        return msg_type
    name = getattr(msg_type, "__msgtype__", None)
    if isinstance(name, str):
        return name
    raise TypeError(
        f"expected a type name such as 'std_msgs/msg/String' or a message class, got {msg_type!r}"
    )


class Node:
    """A ROS 2 node on a Context (rclpy's `Node`, with type names as strings)."""

    def __init__(
        self,
        context: Context,
        node_name: str,
        *,
        namespace: str = "",
        cli_args: Sequence[str] | None = None,
        parameter_overrides: dict[str, Any] | None = None,
        use_global_arguments: bool = True,
        allow_undeclared_parameters: bool = False,
        automatically_declare_parameters_from_overrides: bool = False,
        start_parameter_services: bool = True,
    ) -> None:
        context._check_open()
        self.context = context
        local_args = parse_ros_args(list(cli_args or []))
        global_args = context.global_args if use_global_arguments else None
        self._identity = resolve_node(node_name, namespace or "/", local_args, global_args)
        fqn = self._identity.fully_qualified_name
        self._logger = NodeLogger(logger_name(fqn))
        self._executor: Executor | None = None
        self._lock = threading.Lock()
        self._entities: list[Any] = []
        self._timers: list[Timer] = []
        self._destroyed = False
        self.default_callback_group: CallbackGroup = MutuallyExclusiveCallbackGroup()
        self.node_id = context.next_id()
        self._clock = Clock(ClockType.ROS_TIME)
        self._clock_subscription: Subscription | None = None

        overrides = _overrides(fqn, global_args, local_args, parameter_overrides)
        self._parameters = ParameterStore(
            overrides,
            allow_undeclared_parameters=allow_undeclared_parameters,
            automatically_declare_parameters_from_overrides=(
                automatically_declare_parameters_from_overrides
            ),
            where=f"node '{fqn}'",
        )

        if context._name_in_use(fqn):
            context._warn_duplicate(fqn)
        context._add_node(self)
        node_token = EntityToken(
            context.domain_id,
            context.zid,
            self.node_id,
            self.node_id,
            EntityKind.NODE,
            DEFAULT_ENCLAVE,
            self.get_namespace(),
            self.get_name(),
        )
        self._node_token = Announcement(node_token, context.declare_token(node_token))

        self._parameter_services: list[Any] = []
        try:
            if not self._parameters.has(USE_SIM_TIME):
                self.declare_parameter(USE_SIM_TIME, False)
            self._parameters.add_post_set_callback(self._on_parameters_set)
            self._apply_use_sim_time(bool(self.get_parameter(USE_SIM_TIME).value))
            if start_parameter_services:
                self._start_parameter_services()
        except BaseException:
            self.destroy_node()  # leave no half-made node in the graph
            raise

    def _start_parameter_services(self) -> None:
        from ar4sim.graph.parameter_service import ParameterEventPublisher, ParameterService

        self._parameter_services = [
            ParameterService(self, self._parameters, self.context.store),
            ParameterEventPublisher(self, self._parameters, self.context.store),
        ]

    # -- identity ------------------------------------------------------------------------------

    def get_name(self) -> str:
        """Return the node's name after remapping."""
        return self._identity.name

    def get_namespace(self) -> str:
        """Return the node's namespace after remapping ('/' at the root)."""
        return self._identity.namespace

    def get_fully_qualified_name(self) -> str:
        """Return e.g. `/left/robot_state_publisher`."""
        return self._identity.fully_qualified_name

    def get_logger(self) -> NodeLogger:
        """Return the node's logger."""
        return self._logger

    def get_clock(self) -> Clock:
        """Return the node's ROS clock (sim time when `use_sim_time` is true)."""
        return self._clock

    def resolve_topic_name(self, topic: str) -> str:
        """Return the fully qualified name this node uses for topic `topic` (after remaps)."""
        return self._identity.resolve_topic(topic)

    def resolve_service_name(self, service: str) -> str:
        """Return the fully qualified name this node uses for service `service`."""
        return self._identity.resolve_service(service)

    # -- entities ------------------------------------------------------------------------------

    def _check_alive(self) -> None:
        if self._destroyed:
            raise ContextClosedError(f"node {self.get_fully_qualified_name()} was destroyed")
        self.context._check_open()

    def _declare_entity_token(
        self, kind: EntityKind, name: str, dds_type: str, type_hash: str, qos: QoSProfile
    ) -> Announcement:
        token = EntityToken(
            self.context.domain_id,
            self.context.zid,
            self.node_id,
            self.context.next_id(),
            kind,
            DEFAULT_ENCLAVE,
            self.get_namespace(),
            self.get_name(),
            name,
            dds_type,
            type_hash,
            qos,
        )
        return Announcement(token, self.context.declare_token(token))

    def _track(self, entity: Any) -> None:
        with self._lock:
            self._entities.append(entity)
        if self._executor is not None and hasattr(entity, "_pending"):
            for _ in range(entity._pending()):
                self._notify(entity)

    def _forget(self, entity: Any) -> None:
        with self._lock:
            if entity in self._entities:
                self._entities.remove(entity)

    def _waitables(self) -> list[Waitable]:
        with self._lock:
            return [e for e in self._entities if hasattr(e, "_take")] + list(self._timers)

    def _set_executor(self, executor: Executor | None) -> None:
        self._executor = executor

    @property
    def executor(self) -> Executor | None:
        """Return the executor that runs this node's callbacks, if any."""
        return self._executor

    def _notify(self, entity: Any) -> None:
        executor = self._executor
        if executor is not None:
            executor._ready.put(entity)

    def create_publisher(
        self,
        msg_type: Any,
        topic: str,
        qos_profile: QoSProfile | int = 10,
        *,
        callback_group: CallbackGroup | None = None,
    ) -> Publisher:
        """Return a publisher of `msg_type` on `topic` (relative names use the namespace)."""
        self._check_alive()
        publisher = Publisher(
            self, _type_name(msg_type), self.resolve_topic_name(topic), as_profile(qos_profile)
        )
        self._track(publisher)
        return publisher

    def create_subscription(
        self,
        msg_type: Any,
        topic: str,
        callback: Callable[..., Any],
        qos_profile: QoSProfile | int = 10,
        *,
        callback_group: CallbackGroup | None = None,
        form: type | None = None,
        direct: bool = False,
        raw: bool = False,
        message_info: bool = False,
    ) -> Subscription:
        """Call `callback(msg)` (in the executor) for each message of `msg_type` on `topic`.

        `form`: a class of the type other than the store's that `callback` takes as well
        (see `Publisher.publish_form`). `direct`: call `callback` at once in the thread that
        delivers the message (a publisher's of this process, or the transport's) instead of
        in the executor: for a short callback that guards its own state, it saves the hand-over
        to another thread. `raw`: `callback` gets the message's CDR bytes (with the
        encapsulation header) instead of the message. `message_info`: `callback(msg, info)`,
        `info` holding rclpy's MessageInfo keys (`source_timestamp` and `received_timestamp`
        in ns since the epoch, `publication_sequence_number`, `reception_sequence_number`).
        """
        self._check_alive()
        subscription = Subscription(
            self,
            _type_name(msg_type),
            self.resolve_topic_name(topic),
            callback,
            as_profile(qos_profile),
            callback_group or self.default_callback_group,
            direct=direct,
            form=form,
            raw=raw,
            message_info=message_info,
        )
        self._track(subscription)
        return subscription

    def create_service(
        self,
        srv_type: Any,
        srv_name: str,
        callback: Callable[[Any, Any], Any],
        *,
        qos_profile: QoSProfile | int = qos_profile_services_default,
        callback_group: CallbackGroup | None = None,
    ) -> Service:
        """Answer `srv_type` requests on `srv_name` with `callback(request, response)`."""
        self._check_alive()
        service = Service(
            self,
            _type_name(srv_type),
            self.resolve_service_name(srv_name),
            callback,
            as_profile(qos_profile),
            callback_group or self.default_callback_group,
        )
        self._track(service)
        return service

    def create_client(
        self,
        srv_type: Any,
        srv_name: str,
        *,
        qos_profile: QoSProfile | int = qos_profile_services_default,
        callback_group: CallbackGroup | None = None,
    ) -> Client:
        """Return a client of `srv_type` for `srv_name`."""
        self._check_alive()
        client = Client(
            self,
            _type_name(srv_type),
            self.resolve_service_name(srv_name),
            as_profile(qos_profile),
            callback_group or self.default_callback_group,
        )
        self._track(client)
        return client

    def create_timer(
        self,
        timer_period_sec: float,
        callback: Callable[[], Any],
        callback_group: CallbackGroup | None = None,
        clock: Clock | None = None,
        autostart: bool = True,
    ) -> Timer:
        """Call `callback()` every `timer_period_sec` seconds of the node clock (sim time too)."""
        self._check_alive()
        timer = Timer(
            self,
            timer_period_sec,
            callback,
            clock or self._clock,
            callback_group or self.default_callback_group,
            autostart,
        )
        with self._lock:
            self._timers.append(timer)
        self._notify(None)  # a spinning executor recomputes its wake-up time
        return timer

    def _remove_timer(self, timer: Timer) -> None:
        with self._lock:
            if timer in self._timers:
                self._timers.remove(timer)

    def create_rate(self, frequency: float, clock: Clock | None = None) -> Rate:
        """Return a Rate of `frequency` Hz on the node clock."""
        return Rate(frequency, clock or self._clock)

    def destroy_publisher(self, publisher: Publisher) -> None:
        """Destroy `publisher`."""
        publisher.destroy()

    def destroy_subscription(self, subscription: Subscription) -> None:
        """Destroy `subscription`."""
        subscription.destroy()

    def destroy_service(self, service: Service) -> None:
        """Destroy `service`."""
        service.destroy()

    def destroy_client(self, client: Client) -> None:
        """Destroy `client`."""
        client.destroy()

    def destroy_timer(self, timer: Timer) -> None:
        """Destroy `timer`."""
        timer.destroy()

    @property
    def publishers(self) -> list[Publisher]:
        """Return the node's publishers."""
        with self._lock:
            return [e for e in self._entities if isinstance(e, Publisher)]

    @property
    def subscriptions(self) -> list[Subscription]:
        """Return the node's subscriptions."""
        with self._lock:
            return [e for e in self._entities if isinstance(e, Subscription)]

    @property
    def services(self) -> list[Service]:
        """Return the node's services."""
        with self._lock:
            return [e for e in self._entities if isinstance(e, Service)]

    @property
    def clients(self) -> list[Client]:
        """Return the node's clients."""
        with self._lock:
            return [e for e in self._entities if isinstance(e, Client)]

    @property
    def timers(self) -> list[Timer]:
        """Return the node's timers."""
        with self._lock:
            return list(self._timers)

    # -- the graph as this node sees it (rclpy's Node methods) ---------------------------------

    def get_node_names(self) -> list[str]:
        """Return the names of the nodes in the graph."""
        return [name for name, _ in self.context.graph.node_names_and_namespaces()]

    def get_node_names_and_namespaces(self) -> list[tuple[str, str]]:
        """Return (name, namespace) of the nodes in the graph."""
        return self.context.graph.node_names_and_namespaces()

    def get_topic_names_and_types(self) -> list[tuple[str, list[str]]]:
        """Return (topic, types) of every topic in the graph."""
        return self.context.graph.topic_names_and_types()

    def get_service_names_and_types(self) -> list[tuple[str, list[str]]]:
        """Return (service, types) of every service in the graph."""
        return self.context.graph.service_names_and_types()

    def count_publishers(self, topic_name: str) -> int:
        """Return how many publishers `topic_name` (resolved for this node) has."""
        return len(self.context.graph.publishers(self.resolve_topic_name(topic_name)))

    def count_subscribers(self, topic_name: str) -> int:
        """Return how many subscriptions `topic_name` (resolved for this node) has."""
        return len(self.context.graph.subscriptions(self.resolve_topic_name(topic_name)))

    # -- sim time ------------------------------------------------------------------------------

    def _apply_use_sim_time(self, enabled: bool) -> None:
        if enabled and self._clock_subscription is None:
            self._clock.enable_ros_time_override(0)
            # The ticks come once per process (sim_time.py); the node keeps its subscription
            # in the graph, as in ROS 2.
            self._clock_subscription = ClockSubscription(self, self._clock)
            self._track(self._clock_subscription)
        elif not enabled and self._clock_subscription is not None:
            self._clock_subscription.destroy()
            self._clock_subscription = None
            self._clock.disable_ros_time_override()

    def _on_parameters_set(self, parameters: list[Parameter]) -> None:
        for parameter in parameters:
            if parameter.name == USE_SIM_TIME:
                self._apply_use_sim_time(bool(parameter.value))

    # -- parameters ----------------------------------------------------------------------------

    @property
    def parameter_store(self) -> ParameterStore:
        """Return the node's parameter store."""
        return self._parameters

    def declare_parameter(
        self,
        name: str,
        value: Any = None,
        descriptor: ParameterDescriptor | None = None,
        ignore_override: bool = False,
    ) -> Parameter:
        """Declare `name` with default `value`; an override from the arguments wins."""
        return self._parameters.declare(name, value, descriptor, ignore_override=ignore_override)

    def declare_parameters(
        self, namespace: str, parameters: Iterable[tuple[Any, ...]]
    ) -> list[Parameter]:
        """Declare `(name, value[, descriptor])` tuples, names prefixed by `namespace.`."""
        declared = []
        for entry in parameters:
            name = f"{namespace}.{entry[0]}" if namespace else entry[0]
            value = entry[1] if len(entry) > 1 else None
            descriptor = entry[2] if len(entry) > 2 else None
            declared.append(self.declare_parameter(name, value, descriptor))
        return declared

    def undeclare_parameter(self, name: str) -> None:
        """Remove parameter `name`."""
        self._parameters.undeclare(name)

    def has_parameter(self, name: str) -> bool:
        """Return whether `name` is declared."""
        return self._parameters.has(name)

    def get_parameter(self, name: str) -> Parameter:
        """Return parameter `name`; raise ParameterNotDeclaredError when undeclared."""
        return self._parameters.get(name)

    def get_parameter_or(self, name: str, alternative: Parameter | None = None) -> Parameter:
        """Return parameter `name`, or `alternative` when undeclared."""
        return self._parameters.get_or(name, alternative)

    def get_parameters(self, names: Iterable[str]) -> list[Parameter]:
        """Return the parameters called `names`."""
        return self._parameters.get_many(names)

    def get_parameters_by_prefix(self, prefix: str) -> dict[str, Parameter]:
        """Return the parameters under `prefix.`, keyed by the rest of their names."""
        return self._parameters.get_by_prefix(prefix)

    def describe_parameter(self, name: str) -> ParameterDescriptor:
        """Return the descriptor of `name`."""
        return self._parameters.describe(name)

    def set_parameters(self, parameters: Iterable[Parameter]) -> list[SetResult]:
        """Set each parameter on its own; return one result per parameter."""
        return self._parameters.set(parameters)

    def set_parameters_atomically(self, parameters: Iterable[Parameter]) -> SetResult:
        """Set all the parameters or none."""
        return self._parameters.set_atomically(parameters)

    def add_on_set_parameters_callback(
        self, callback: Callable[[list[Parameter]], SetResult]
    ) -> None:
        """Let `callback(parameters) -> SetResult` accept or refuse each set."""
        self._parameters.add_on_set_callback(callback)

    def remove_on_set_parameters_callback(
        self, callback: Callable[[list[Parameter]], SetResult]
    ) -> None:
        """Remove a callback added by `add_on_set_parameters_callback`."""
        self._parameters.remove_on_set_callback(callback)

    # -- life ----------------------------------------------------------------------------------

    def now(self) -> Time:
        """Return the node clock's time (shorthand for `get_clock().now()`)."""
        return self._clock.now()

    def destroy_node(self) -> None:
        """Leave the graph: destroy every entity, then the node token (idempotent)."""
        if self._destroyed:
            return
        with self._lock:
            entities = list(self._entities)
            timers = list(self._timers)
        for timer in timers:
            timer.destroy()
        for entity in reversed(entities):
            entity.destroy()
        self._destroyed = True
        if self._executor is not None:
            self._executor.remove_node(self)
        self._node_token.undeclare()
        self.context._remove_node(self)


def _overrides(
    fqn: str, global_args: Any, local_args: Any, extra: dict[str, Any] | None
) -> dict[str, Any]:
    arguments = [a for a in (global_args, local_args) if a is not None]
    return parameter_overrides(fqn, arguments, {fqn: extra} if extra else None)
