"""Managed (lifecycle) nodes: ROS 2's default state machine and the services that drive it.

`StateMachine` holds the states and transitions of rcl_lifecycle's default machine and runs a
transition's callback; `LifecycleInterface` puts `~/change_state`, `~/get_state`,
`~/get_available_states`, `~/get_available_transitions`, `~/get_transition_graph` and the
`~/transition_event` topic on a graph node; `LifecycleNode` is a graph Node with both and the
`on_configure` … `on_error` hooks to override. The rclpy layer's `rclpy.lifecycle` sits on the
first two.
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from dataclasses import dataclass
from enum import IntEnum
from typing import TYPE_CHECKING, Any

from ar4sim.graph.errors import GraphError
from ar4sim.graph.node import Node

if TYPE_CHECKING:
    from ar4sim.graph.context import Context


class LifecycleError(GraphError):
    """A transition that the current state does not offer, or one asked for mid-transition."""


class CallbackReturn(IntEnum):
    """What a transition callback returns (lifecycle_msgs/Transition TRANSITION_CALLBACK_*)."""

    SUCCESS = 97
    FAILURE = 98
    ERROR = 99


@dataclass(frozen=True)
class State:
    """One state of the machine: its lifecycle_msgs/State id and label."""

    id: int
    label: str

    @property
    def is_primary(self) -> bool:
        """Return whether the node rests in this state (ids below 10)."""
        return self.id < 10


@dataclass(frozen=True)
class Transition:
    """One edge of the machine: its lifecycle_msgs/Transition id and label, start and goal."""

    id: int
    label: str
    start: State
    goal: State


UNKNOWN = State(0, "unknown")
UNCONFIGURED = State(1, "unconfigured")
INACTIVE = State(2, "inactive")
ACTIVE = State(3, "active")
FINALIZED = State(4, "finalized")
CONFIGURING = State(10, "configuring")
CLEANINGUP = State(11, "cleaningup")
SHUTTINGDOWN = State(12, "shuttingdown")
ACTIVATING = State(13, "activating")
DEACTIVATING = State(14, "deactivating")
ERRORPROCESSING = State(15, "errorprocessing")

#: Every state, in the order rcl_lifecycle registers them.
STATES: tuple[State, ...] = (
    UNKNOWN, UNCONFIGURED, INACTIVE, ACTIVE, FINALIZED,
    CONFIGURING, CLEANINGUP, SHUTTINGDOWN, ACTIVATING, DEACTIVATING, ERRORPROCESSING,
)  # fmt: skip

#: The transitions a client may ask for, by id (lifecycle_msgs/Transition constants).
TRANSITION_CONFIGURE = 1
TRANSITION_CLEANUP = 2
TRANSITION_ACTIVATE = 3
TRANSITION_DEACTIVATE = 4
TRANSITION_UNCONFIGURED_SHUTDOWN = 5
TRANSITION_INACTIVE_SHUTDOWN = 6
TRANSITION_ACTIVE_SHUTDOWN = 7

_EXTERNAL: tuple[Transition, ...] = (
    Transition(TRANSITION_CONFIGURE, "configure", UNCONFIGURED, CONFIGURING),
    Transition(TRANSITION_CLEANUP, "cleanup", INACTIVE, CLEANINGUP),
    Transition(TRANSITION_ACTIVATE, "activate", INACTIVE, ACTIVATING),
    Transition(TRANSITION_DEACTIVATE, "deactivate", ACTIVE, DEACTIVATING),
    Transition(TRANSITION_UNCONFIGURED_SHUTDOWN, "shutdown", UNCONFIGURED, SHUTTINGDOWN),
    Transition(TRANSITION_INACTIVE_SHUTDOWN, "shutdown", INACTIVE, SHUTTINGDOWN),
    Transition(TRANSITION_ACTIVE_SHUTDOWN, "shutdown", ACTIVE, SHUTTINGDOWN),
)

# Where each transition state leads on SUCCESS, FAILURE and ERROR of its callback, and the id
# of the first of its three internal transitions (ids base, base + 1, base + 2).
_OUTCOMES: dict[State, tuple[int, State, State, State]] = {
    CONFIGURING: (10, INACTIVE, UNCONFIGURED, ERRORPROCESSING),
    CLEANINGUP: (20, UNCONFIGURED, INACTIVE, ERRORPROCESSING),
    ACTIVATING: (30, ACTIVE, INACTIVE, ERRORPROCESSING),
    DEACTIVATING: (40, INACTIVE, ACTIVE, ERRORPROCESSING),
    SHUTTINGDOWN: (50, FINALIZED, FINALIZED, ERRORPROCESSING),
    ERRORPROCESSING: (60, UNCONFIGURED, FINALIZED, FINALIZED),
}
_OUTCOME_LABELS = ("transition_success", "transition_failure", "transition_error")


def _internal_transitions() -> tuple[Transition, ...]:
    edges = []
    for state, (base, *goals) in _OUTCOMES.items():
        for offset, (label, goal) in enumerate(zip(_OUTCOME_LABELS, goals, strict=True)):
            edges.append(Transition(base + offset, label, state, goal))
    return tuple(edges)


#: The whole graph: what `~/get_transition_graph` answers.
TRANSITIONS: tuple[Transition, ...] = _EXTERNAL + _internal_transitions()

#: Callback of a transition state: (the transition state, the state it left) -> outcome.
TransitionCallback = Callable[[State, State], CallbackReturn]
#: Told of every move the machine makes, internal ones included (to publish TransitionEvents).
TransitionListener = Callable[[Transition], None]


def state_by_id(state_id: int) -> State:
    """Return the state of id `state_id`, or raise LifecycleError listing them."""
    for state in STATES:
        if state.id == state_id:
            return state
    valid = ", ".join(f"{s.id} ({s.label})" for s in STATES)
    raise LifecycleError(f"no lifecycle state has id {state_id}; valid: {valid}")


class StateMachine:
    """The default lifecycle state machine of one node, starting unconfigured."""

    def __init__(
        self,
        callback: TransitionCallback,
        listener: TransitionListener | None = None,
        *,
        where: str = "lifecycle node",
    ) -> None:
        self._callback = callback
        self._listener = listener
        self._where = where
        self._lock = threading.Lock()
        self._busy = False
        self._current = UNCONFIGURED

    @property
    def current_state(self) -> State:
        """Return the state the node is in now."""
        return self._current

    def available_transitions(self) -> list[Transition]:
        """Return the transitions that start from the current state."""
        return [t for t in TRANSITIONS if t.start == self._current]

    def find_transition(self, transition_id: int = 0, label: str = "") -> Transition:
        """Return the transition from here with `label` (when given) or `transition_id`.

        Raise LifecycleError naming the current state and what it offers.
        """
        for transition in _EXTERNAL:
            if transition.start != self._current:
                continue
            # A label, when given, wins over the id, as rclcpp's change_state takes them.
            wanted = transition.label == label if label else transition.id == transition_id
            if wanted:
                return transition
        asked = f"'{label}'" if label else f"id {transition_id}"
        offered = ", ".join(f"{t.label} ({t.id})" for t in _EXTERNAL if t.start == self._current)
        raise LifecycleError(
            f"{self._where}: transition {asked} is not possible from state "
            f"'{self._current.label}'; possible: {offered or 'none (finalized)'}"
        )

    def trigger(self, transition_id: int = 0, label: str = "") -> CallbackReturn:
        """Take the transition, run its callback and settle; return the callback's outcome.

        A callback that raises counts as ERROR; ERROR runs the error callback, whose SUCCESS
        leads back to unconfigured and anything else to finalized.
        """
        with self._lock:
            if self._busy:
                raise LifecycleError(
                    f"{self._where}: a transition out of '{self._current.label}' is under way"
                )
            transition = self.find_transition(transition_id, label)
            self._busy = True
        try:
            previous = self._current
            self._move(transition)
            outcome = self._run(transition.goal, previous)
            self._settle(transition.goal, outcome)
            if outcome is CallbackReturn.ERROR:
                self._settle(ERRORPROCESSING, self._run(ERRORPROCESSING, previous))
            return outcome
        finally:
            with self._lock:
                self._busy = False

    def _run(self, state: State, previous: State) -> CallbackReturn:
        try:
            return CallbackReturn(self._callback(state, previous))
        except Exception:
            return CallbackReturn.ERROR

    def _settle(self, state: State, outcome: CallbackReturn) -> None:
        base = _OUTCOMES[state][0]
        offset = outcome - CallbackReturn.SUCCESS
        self._move(next(t for t in TRANSITIONS if t.id == base + offset))

    def _move(self, transition: Transition) -> None:
        self._current = transition.goal
        if self._listener is not None:
            self._listener(transition)


_MSG = "lifecycle_msgs/msg/"
_SRV = "lifecycle_msgs/srv/"
#: The services of a managed node, relative to its name, with their types.
SERVICE_TYPES: dict[str, str] = {
    "change_state": _SRV + "ChangeState",
    "get_state": _SRV + "GetState",
    "get_available_states": _SRV + "GetAvailableStates",
    "get_available_transitions": _SRV + "GetAvailableTransitions",
    "get_transition_graph": _SRV + "GetAvailableTransitions",
}
TRANSITION_EVENT_TOPIC = "~/transition_event"
TRANSITION_EVENT_TYPE = _MSG + "TransitionEvent"


class LifecycleInterface:
    """The lifecycle services and transition events of `node`, answered from `machine`."""

    def __init__(self, node: Node, machine_of: Callable[[], StateMachine]) -> None:
        self._node = node
        self._machine_of = machine_of
        self._store = node.context.store
        self._publisher = node.create_publisher(TRANSITION_EVENT_TYPE, TRANSITION_EVENT_TOPIC, 10)
        handlers: dict[str, Callable[[Any, Any], Any]] = {
            "change_state": self._change_state,
            "get_state": self._get_state,
            "get_available_states": self._get_available_states,
            "get_available_transitions": self._get_available_transitions,
            "get_transition_graph": self._get_transition_graph,
        }
        self._services = [
            node.create_service(SERVICE_TYPES[name], f"~/{name}", handler)
            for name, handler in handlers.items()
        ]

    # -- messages ------------------------------------------------------------------------------
    def state_msg(self, state: State) -> Any:
        """Return `state` as a lifecycle_msgs/State."""
        return self._store.new(_MSG + "State", id=state.id, label=state.label)

    def transition_msg(self, transition: Transition) -> Any:
        """Return `transition` as a lifecycle_msgs/Transition."""
        return self._store.new(_MSG + "Transition", id=transition.id, label=transition.label)

    def _description(self, transition: Transition) -> Any:
        return self._store.new(
            _MSG + "TransitionDescription",
            transition=self.transition_msg(transition),
            start_state=self.state_msg(transition.start),
            goal_state=self.state_msg(transition.goal),
        )

    def publish_transition(self, transition: Transition) -> None:
        """Publish one TransitionEvent on `~/transition_event`."""
        self._publisher.publish(
            self._store.new(
                TRANSITION_EVENT_TYPE,
                timestamp=self._node.get_clock().now().nanoseconds,
                transition=self.transition_msg(transition),
                start_state=self.state_msg(transition.start),
                goal_state=self.state_msg(transition.goal),
            )
        )

    # -- services ------------------------------------------------------------------------------
    def _change_state(self, request: Any, response: Any) -> Any:
        try:
            outcome = self._machine_of().trigger(
                int(request.transition.id), str(request.transition.label)
            )
        except LifecycleError as exc:
            self._node.get_logger().warning(str(exc))
            response.success = False
            return response
        response.success = outcome is CallbackReturn.SUCCESS
        return response

    def _get_state(self, request: Any, response: Any) -> Any:
        response.current_state = self.state_msg(self._machine_of().current_state)
        return response

    def _get_available_states(self, request: Any, response: Any) -> Any:
        response.available_states = [self.state_msg(s) for s in STATES]
        return response

    def _get_available_transitions(self, request: Any, response: Any) -> Any:
        available = self._machine_of().available_transitions()
        response.available_transitions = [self._description(t) for t in available]
        return response

    def _get_transition_graph(self, request: Any, response: Any) -> Any:
        response.available_transitions = [self._description(t) for t in TRANSITIONS]
        return response

    def destroy(self) -> None:
        """Take the services and the event publisher off the graph."""
        for service in self._services:
            service.destroy()
        self._publisher.destroy()


class LifecycleNode(Node):
    """A graph Node managed by the lifecycle state machine; override the `on_*` hooks.

    Each hook gets the state the node left and returns a CallbackReturn; the defaults accept.
    """

    def __init__(
        self,
        context: Context,
        node_name: str,
        *,
        enable_communication_interface: bool = True,
        **kwargs: Any,
    ) -> None:
        super().__init__(context, node_name, **kwargs)
        self._interface: LifecycleInterface | None = None
        where = f"lifecycle node '{self.get_fully_qualified_name()}'"
        self._machine = StateMachine(self._dispatch, self._on_transition, where=where)
        if enable_communication_interface:
            self._interface = LifecycleInterface(self, lambda: self._machine)

    def _on_transition(self, transition: Transition) -> None:
        if self._interface is not None:
            self._interface.publish_transition(transition)

    def _dispatch(self, state: State, previous: State) -> CallbackReturn:
        hooks: dict[State, Callable[[State], CallbackReturn]] = {
            CONFIGURING: self.on_configure,
            CLEANINGUP: self.on_cleanup,
            ACTIVATING: self.on_activate,
            DEACTIVATING: self.on_deactivate,
            SHUTTINGDOWN: self.on_shutdown,
            ERRORPROCESSING: self.on_error,
        }
        return hooks[state](previous)

    # -- state ---------------------------------------------------------------------------------
    def get_current_state(self) -> State:
        """Return the state the node is in."""
        return self._machine.current_state

    def trigger_transition(self, transition_id: int = 0, label: str = "") -> CallbackReturn:
        """Take a transition by id or label; raise LifecycleError when it is not possible."""
        return self._machine.trigger(transition_id, label)

    def trigger_configure(self) -> CallbackReturn:
        """Configure: unconfigured → inactive."""
        return self._machine.trigger(label="configure")

    def trigger_cleanup(self) -> CallbackReturn:
        """Clean up: inactive → unconfigured."""
        return self._machine.trigger(label="cleanup")

    def trigger_activate(self) -> CallbackReturn:
        """Activate: inactive → active."""
        return self._machine.trigger(label="activate")

    def trigger_deactivate(self) -> CallbackReturn:
        """Deactivate: active → inactive."""
        return self._machine.trigger(label="deactivate")

    def trigger_shutdown(self) -> CallbackReturn:
        """Shut down from any primary state: → finalized."""
        return self._machine.trigger(label="shutdown")

    # -- hooks ---------------------------------------------------------------------------------
    def on_configure(self, previous: State) -> CallbackReturn:
        """Allocate what the node needs; the default accepts."""
        return CallbackReturn.SUCCESS

    def on_cleanup(self, previous: State) -> CallbackReturn:
        """Release what configure allocated; the default accepts."""
        return CallbackReturn.SUCCESS

    def on_activate(self, previous: State) -> CallbackReturn:
        """Start working; the default accepts."""
        return CallbackReturn.SUCCESS

    def on_deactivate(self, previous: State) -> CallbackReturn:
        """Stop working; the default accepts."""
        return CallbackReturn.SUCCESS

    def on_shutdown(self, previous: State) -> CallbackReturn:
        """Prepare to be destroyed; the default accepts."""
        return CallbackReturn.SUCCESS

    def on_error(self, previous: State) -> CallbackReturn:
        """Recover after a callback's ERROR (SUCCESS: back to unconfigured); default accepts."""
        return CallbackReturn.SUCCESS
