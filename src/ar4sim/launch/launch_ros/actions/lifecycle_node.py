"""`<lifecycle_node>`: run a managed node; drive it with ChangeState, hear it as StateTransition.

The launch's own graph node (one per launch, `launch_ros_<pid>` as in ROS 2) listens on the
node's `transition_event` topic and turns each message into a StateTransition event; a
ChangeState event the action's matcher accepts becomes a call of the node's `change_state`
service, made off the event loop so that a slow node never stalls the launch.
"""

from __future__ import annotations

import os
from typing import TYPE_CHECKING, Any, cast

from ar4sim.launch.frontend.expose import expose_action
from ar4sim.launch.launch_ros.actions.node import Node
from ar4sim.launch.launch_ros.events.lifecycle.change_state import ChangeState
from ar4sim.launch.launch_ros.events.lifecycle.state_transition import StateTransition
from ar4sim.launch.utilities.daemon_call import call_in_daemon_thread

if TYPE_CHECKING:
    from ar4sim.graph import Client
    from ar4sim.graph import Node as GraphNode
    from ar4sim.launch.frontend.entity import Entity
    from ar4sim.launch.frontend.parser import Parser
    from ar4sim.launch.launch_context import LaunchContext
    from ar4sim.launch.launch_description_entity import LaunchDescriptionEntity
    from ar4sim.launch.some_substitutions_type import SomeSubstitutionsType

_LOGGER = "launch_ros.lifecycle"
_WAIT_STEP_S = 1.0
"""How often a wait for the service (or its answer) looks whether the launch is shutting down."""

_LAUNCH_NODE_KEY = "launch_ros_node"
"""Where the launch context keeps its graph node, among its globals."""


def launch_graph_node(context: LaunchContext) -> GraphNode:
    """Return the launch's own graph node, making it on first use (gone at shutdown)."""
    from ar4sim.graph import Node as GraphNode

    runtime = context.runtime
    if runtime is None:
        raise RuntimeError("a LifecycleNode runs only inside a LaunchService (no runtime is set)")
    # Asked for by actions' `execute` only, on the event loop: no two callers race here.
    node: GraphNode | None = context.get_locals_as_dict().get(_LAUNCH_NODE_KEY)
    if node is None:
        node = GraphNode(runtime.graph(), f"launch_ros_{os.getpid()}")
        context.extend_globals({_LAUNCH_NODE_KEY: node})
        runtime.on_shutdown(node.destroy_node)
    return node


@expose_action("lifecycle_node")
class LifecycleNode(Node):
    """A Node whose lifecycle the launch drives: `name` and `namespace` are required."""

    def __init__(
        self, *, name: SomeSubstitutionsType, namespace: SomeSubstitutionsType, **kwargs: Any
    ) -> None:
        super().__init__(name=name, namespace=namespace, **kwargs)
        self.__client: Client | None = None
        self.__current_state = ChangeState.valid_states[0]

    @classmethod
    def parse(cls, entity: Entity, parser: Parser) -> Node:
        """Build from `<lifecycle_node>`: a `<node>` whose `name` and `namespace` are required."""
        parser.required_text(entity, "name")
        given = (entity.get_attr(attr, optional=True) for attr in ("namespace", "ns"))
        if all(value is None for value in given):
            raise entity.error(
                "<lifecycle_node> needs namespace= (use namespace='' for the root); a lifecycle "
                "node's full name must be known to drive it"
            )
        return super().parse(entity, parser)

    @property
    def current_state(self) -> str:
        """Return the lifecycle_msgs/State name of the last state the node reported."""
        return self.__current_state

    # -- events from the node ----------------------------------------------------------------
    def _on_transition_event(self, context: LaunchContext, msg: Any) -> None:
        """Turn a TransitionEvent (on a transport thread) into a StateTransition event."""
        self.__current_state = ChangeState.valid_states.get(
            int(msg.goal_state.id), self.__current_state
        )
        loop = context.asyncio_loop
        if loop is not None and not loop.is_closed():
            event = StateTransition(action=self, msg=msg)
            loop.call_soon_threadsafe(context.emit_event_sync, event)

    # -- requests to the node ----------------------------------------------------------------
    def _log(self, context: LaunchContext, level: str, message: str) -> None:
        runtime, loop = context.runtime, context.asyncio_loop
        if runtime is None or loop is None or loop.is_closed():
            return
        loop.call_soon_threadsafe(runtime.log, level, _LOGGER, message)

    def _call_change_state(self, context: LaunchContext, transition_id: int) -> None:
        """Call `change_state` (in a worker thread); log a refusal naming the transition."""
        client = self.__client
        assert client is not None
        name = ChangeState.valid_transitions[transition_id]
        while not client.wait_for_service(_WAIT_STEP_S):
            if context.is_shutdown:
                self._log(
                    context,
                    "WARNING",
                    f"Abandoning wait for the '{client.service_name}' service, due to shutdown.",
                )
                return
        request = client.new_request()
        request.transition.id = transition_id
        future = client.call_async(request, timeout_s=3600.0)
        while not future.wait(_WAIT_STEP_S):
            if context.is_shutdown:
                self._log(
                    context,
                    "WARNING",
                    f"Abandoning wait for the '{client.service_name}' service response, due to "
                    "shutdown.",
                )
                return
        try:
            response = future.result()
        except Exception as exc:
            self._log(context, "ERROR", f"transition '{name}' of '{self.node_name}': {exc}")
            return
        if response is None or not response.success:
            self._log(
                context,
                "ERROR",
                f"Failed to make transition '{name}' for LifecycleNode '{self.node_name}' "
                f"(it was in {self.__current_state}; the node's log says why)",
            )

    def _on_change_state_event(self, context: LaunchContext) -> None:
        event = cast(ChangeState, context.locals.event)
        if not event.lifecycle_node_matcher(self):
            return
        loop = context.asyncio_loop
        assert loop is not None
        context.add_completion_future(call_in_daemon_thread(
            loop, "lifecycle_change_state", self._call_change_state, context, event.transition_id
        ))

    # -- running -----------------------------------------------------------------------------
    def execute(self, context: LaunchContext) -> list[LaunchDescriptionEntity] | None:
        """Start the node, listen to its transitions and answer ChangeState events for it."""
        from ar4sim.launch.actions.opaque_function import OpaqueFunction
        from ar4sim.launch.event_handler import EventHandler

        entities = super().execute(context)  # resolves the name and namespace
        if not self.is_node_name_fully_specified():
            raise RuntimeError("node_name unexpectedly incomplete for lifecycle node")
        full_name = self.node_name
        node = launch_graph_node(context)
        node.create_subscription(
            "lifecycle_msgs/msg/TransitionEvent",
            f"{full_name}/transition_event",
            lambda msg: self._on_transition_event(context, msg),
            10,
            direct=True,
        )
        self.__client = node.create_client(
            "lifecycle_msgs/srv/ChangeState", f"{full_name}/change_state"
        )
        context.register_event_handler(
            EventHandler(
                matcher=lambda event: isinstance(event, ChangeState),
                entities=[OpaqueFunction(function=self._on_change_state_event)],
            )
        )
        return entities
