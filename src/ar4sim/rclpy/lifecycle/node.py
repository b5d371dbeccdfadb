"""LifecycleNode (rclpy.lifecycle.node): an rclpy Node driven by the lifecycle state machine.

The machine, its services and its transition events are the graph's (`ar4sim.graph.lifecycle`);
this layer hands the callbacks rclpy's `LifecycleState` tuples and lets managed entities (a
LifecyclePublisher) follow the transitions.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, NamedTuple

from ar4sim.graph import lifecycle as graph_lifecycle
from ar4sim.graph.lifecycle import CallbackReturn, LifecycleError, LifecycleInterface, StateMachine
from ar4sim.rclpy.impl.rcl_error import RCLError
from ar4sim.rclpy.lifecycle.managed_entity import ManagedEntity
from ar4sim.rclpy.lifecycle.publisher import LifecyclePublisher
from ar4sim.rclpy.node import Node

#: rclpy's name of the callback outcomes (SUCCESS, FAILURE, ERROR).
TransitionCallbackReturn = CallbackReturn

LifecycleCallback = Callable[["LifecycleState"], CallbackReturn]


class LifecycleState(NamedTuple):
    """A state as rclpy gives it to callbacks: its label and id."""

    label: str
    state_id: int


# Which hook of the node (and of its managed entities) each transition state runs.
_HOOKS: dict[int, str] = {
    graph_lifecycle.CONFIGURING.id: "on_configure",
    graph_lifecycle.CLEANINGUP.id: "on_cleanup",
    graph_lifecycle.SHUTTINGDOWN.id: "on_shutdown",
    graph_lifecycle.ACTIVATING.id: "on_activate",
    graph_lifecycle.DEACTIVATING.id: "on_deactivate",
    graph_lifecycle.ERRORPROCESSING.id: "on_error",
}


class LifecycleNodeMixin:
    """The lifecycle part of LifecycleNode, for a class that is also an rclpy Node."""

    _node: Any

    def __init__(
        self, *, callback_group: Any = None, enable_communication_interface: bool = True
    ) -> None:
        self._managed_entities: set[ManagedEntity] = set()
        self._callbacks: dict[int, LifecycleCallback] = {
            state_id: getattr(self, hook) for state_id, hook in _HOOKS.items()
        }
        where = f"lifecycle node '{self._node.get_fully_qualified_name()}'"
        self._state_machine = StateMachine(self._execute_callback, self._on_move, where=where)
        self._lifecycle_interface: LifecycleInterface | None = None
        if enable_communication_interface:
            self._lifecycle_interface = LifecycleInterface(self._node, lambda: self._state_machine)

    def _on_move(self, transition: graph_lifecycle.Transition) -> None:
        if self._lifecycle_interface is not None:
            self._lifecycle_interface.publish_transition(transition)

    def _execute_callback(
        self, state: graph_lifecycle.State, previous: graph_lifecycle.State
    ) -> CallbackReturn:
        callback = self._callbacks[state.id]
        return CallbackReturn(callback(LifecycleState(previous.label, previous.id)))

    def register_callback(self, state_id: int, callback: LifecycleCallback) -> bool:
        """Run `callback(previous_state)` in transition state `state_id` instead of the hook."""
        if state_id not in _HOOKS:
            valid = ", ".join(f"{i} ({graph_lifecycle.state_by_id(i).label})" for i in _HOOKS)
            raise ValueError(f"state {state_id} runs no callback; transition states: {valid}")
        self._callbacks[state_id] = callback
        return True

    def _trigger(self, label: str) -> CallbackReturn:
        try:
            return self._state_machine.trigger(label=label)
        except LifecycleError as exc:
            raise RCLError(str(exc)) from exc

    def trigger_configure(self) -> CallbackReturn:
        """Configure: unconfigured → inactive."""
        return self._trigger("configure")

    def trigger_cleanup(self) -> CallbackReturn:
        """Clean up: inactive → unconfigured."""
        return self._trigger("cleanup")

    def trigger_activate(self) -> CallbackReturn:
        """Activate: inactive → active."""
        return self._trigger("activate")

    def trigger_deactivate(self) -> CallbackReturn:
        """Deactivate: active → inactive."""
        return self._trigger("deactivate")

    def trigger_shutdown(self) -> CallbackReturn:
        """Shut down from any primary state: → finalized."""
        return self._trigger("shutdown")

    @property
    def current_state(self) -> LifecycleState:
        """Return the state the node is in now."""
        state = self._state_machine.current_state
        return LifecycleState(state.label, state.id)

    # -- managed entities --------------------------------------------------------------------
    def add_managed_entity(self, entity: ManagedEntity) -> None:
        """Tell `entity` of every transition from now on."""
        if not isinstance(entity, ManagedEntity):
            raise TypeError(f"expected a ManagedEntity, got {type(entity).__name__}")
        self._managed_entities.add(entity)

    def _entities_hook(self, hook: str, state: LifecycleState) -> CallbackReturn:
        for entity in self._managed_entities:
            outcome = CallbackReturn(getattr(entity, hook)(state))
            if outcome is not CallbackReturn.SUCCESS:
                return outcome
        return CallbackReturn.SUCCESS

    def create_lifecycle_publisher(self, *args: Any, **kwargs: Any) -> LifecyclePublisher:
        """Return a publisher that sends only while the node is active."""
        if "publisher_class" in kwargs:
            raise TypeError("create_lifecycle_publisher() chooses publisher_class itself")
        publisher: LifecyclePublisher = self.create_publisher(  # type: ignore[attr-defined]
            *args, publisher_class=LifecyclePublisher, **kwargs
        )
        self.add_managed_entity(publisher)
        return publisher

    def destroy_lifecycle_publisher(self, publisher: LifecyclePublisher) -> bool:
        """Stop managing `publisher` and destroy it."""
        self._managed_entities.discard(publisher)
        destroyed: bool = self.destroy_publisher(publisher)  # type: ignore[attr-defined]
        return destroyed

    # -- hooks: each tells the managed entities, then accepts --------------------------------
    def on_configure(self, state: LifecycleState) -> CallbackReturn:
        """Configure the managed entities."""
        return self._entities_hook("on_configure", state)

    def on_cleanup(self, state: LifecycleState) -> CallbackReturn:
        """Clean up the managed entities."""
        return self._entities_hook("on_cleanup", state)

    def on_shutdown(self, state: LifecycleState) -> CallbackReturn:
        """Shut down the managed entities."""
        return self._entities_hook("on_shutdown", state)

    def on_activate(self, state: LifecycleState) -> CallbackReturn:
        """Activate the managed entities (a LifecyclePublisher starts sending)."""
        return self._entities_hook("on_activate", state)

    def on_deactivate(self, state: LifecycleState) -> CallbackReturn:
        """Deactivate the managed entities."""
        return self._entities_hook("on_deactivate", state)

    def on_error(self, state: LifecycleState) -> CallbackReturn:
        """Tell the managed entities of the error."""
        return self._entities_hook("on_error", state)


class LifecycleNode(LifecycleNodeMixin, Node):
    """A managed rclpy Node: unconfigured at first, driven by `~/change_state` or `trigger_*`."""

    def __init__(
        self, node_name: str, *, enable_communication_interface: bool = True, **kwargs: Any
    ) -> None:
        Node.__init__(self, node_name, **kwargs)
        LifecycleNodeMixin.__init__(
            self, enable_communication_interface=enable_communication_interface
        )
