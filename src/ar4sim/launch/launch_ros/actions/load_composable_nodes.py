"""`<load_composable_node target=>`: load composable nodes into a running container.

Each node becomes a composition_interfaces/srv/LoadNode request to the container's
`<container>/_container/load_node` service, sent one after the other from the launch's ROS
node, in a worker thread so that the launch goes on meanwhile. A refused load is logged with
the container's reason; it does not end the launch (as in ROS 2).
"""

from __future__ import annotations

import asyncio
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ar4sim.launch.action import Action
from ar4sim.launch.frontend.expose import expose_action
from ar4sim.launch.launch_ros.actions.push_ros_namespace import ROS_NAMESPACE
from ar4sim.launch.launch_ros.actions.set_parameter import GLOBAL_PARAMS
from ar4sim.launch.launch_ros.actions.set_remap import ROS_REMAPS
from ar4sim.launch.launch_ros.descriptions.composable_node import ComposableNode
from ar4sim.launch.launch_ros.parameter_descriptions import ParameterFile
from ar4sim.launch.launch_ros.utilities.evaluate_parameters import evaluate_parameters
from ar4sim.launch.launch_ros.utilities.namespace_utils import (
    make_namespace_absolute,
    prefix_namespace,
)
from ar4sim.launch.launch_ros.utilities.normalize_parameters import normalize_parameter_dict
from ar4sim.launch.launch_ros.utilities.to_parameters_list import to_parameters_list
from ar4sim.launch.launch_ros.utilities.track_node_names import (
    add_node_name,
    get_node_name_count,
)
from ar4sim.launch.some_substitutions_type import SomeSubstitutionsType_types_tuple
from ar4sim.launch.utilities.daemon_call import call_in_daemon_thread
from ar4sim.launch.utilities.normalize_to_list_of_substitutions import (
    describe_substitutions,
    normalize_to_list_of_substitutions,
)
from ar4sim.launch.utilities.perform_substitutions import perform_substitutions

if TYPE_CHECKING:
    from ar4sim.launch.frontend.entity import Entity
    from ar4sim.launch.frontend.parser import Parser
    from ar4sim.launch.launch_context import LaunchContext
    from ar4sim.launch.launch_description_entity import LaunchDescriptionEntity
    from ar4sim.launch.launch_ros.actions.composable_node_container import (
        ComposableNodeContainer,
    )
    from ar4sim.launch.some_substitutions_type import SomeSubstitutionsType

LOAD_NODE = "composition_interfaces/srv/LoadNode"
_WAIT_STEP_S = 1.0
"""How often a wait for the container looks whether the launch is shutting down."""


def _store() -> Any:
    from ar4sim.msgs.store import default_store

    return default_store()


@expose_action("load_composable_node")
class LoadComposableNodes(Action):
    """Load `composable_node_descriptions` into `target_container` (a name or the action)."""

    def __init__(
        self,
        *,
        composable_node_descriptions: list[ComposableNode],
        target_container: SomeSubstitutionsType | ComposableNodeContainer,
        **kwargs: Any,
    ) -> None:
        from ar4sim.launch.launch_ros.actions.composable_node_container import (
            ComposableNodeContainer,
        )

        if not isinstance(
            target_container, (ComposableNodeContainer, *SomeSubstitutionsType_types_tuple)
        ):
            raise TypeError(
                f"LoadComposableNodes target_container must be a container's name "
                f"(text or substitutions) or a ComposableNodeContainer, got {target_container!r}"
            )
        super().__init__(**kwargs)
        self.__composable_node_descriptions = list(composable_node_descriptions)
        self.__target_container: Any = (
            target_container
            if isinstance(target_container, ComposableNodeContainer)
            else normalize_to_list_of_substitutions(target_container)
        )
        self.__final_target_container_name: str | None = None

    @classmethod
    def parse(cls, entity: Entity, parser: Parser) -> LoadComposableNodes:
        """Build from `<load_composable_node target=>` with `<composable_node>` children."""
        descriptions = []
        for child in entity.get_children("composable_node"):
            node_cls, kwargs = ComposableNode.parse(parser, child)
            descriptions.append(node_cls(**kwargs))
        return cls(
            target_container=parser.parse_substitution(entity.get_attr("target")),
            composable_node_descriptions=descriptions,
            condition=parser.parse_condition(entity),
        )

    def describe(self) -> str:
        """Return `LoadComposableNodes(target=…, nodes=[…])`."""
        target = self.__target_container
        text = target.describe() if hasattr(target, "describe") else describe_substitutions(target)
        nodes = ", ".join(d.describe() for d in self.__composable_node_descriptions)
        return f"LoadComposableNodes(target={text}, nodes=[{nodes}])"

    def execute(self, context: LaunchContext) -> list[LaunchDescriptionEntity] | None:
        """Build the requests now (in this scope) and send them from a worker thread."""
        from ar4sim.launch.launch_ros.actions.composable_node_container import (
            ComposableNodeContainer,
        )
        from ar4sim.launch.launch_ros.ros_adapters import get_ros_node

        target = self.__target_container
        if isinstance(target, ComposableNodeContainer):
            self.__final_target_container_name = target.node_name
        else:
            self.__final_target_container_name = perform_substitutions(context, target)
        requests = [
            request
            for request in (
                get_composable_node_load_request(description, context)
                for description in self.__composable_node_descriptions
            )
            if request is not None
        ]
        if not requests:
            return None
        node = get_ros_node(context)
        service = f"{self.__final_target_container_name}/_container/load_node"
        client = node.create_client(LOAD_NODE, service)
        loop = asyncio.get_running_loop()
        context.add_completion_future(call_in_daemon_thread(
            loop, "load_composable_nodes", self._load_in_sequence, client, requests, context
        ))
        return None

    def _log(self, context: LaunchContext, level: str, message: str) -> None:
        if context.runtime is not None:
            context.runtime.log(level, "launch_ros.load_composable_nodes", message)

    def _load_in_sequence(self, client: Any, requests: list[Any], context: LaunchContext) -> None:
        try:
            for request in requests:
                if not self._load_node(client, request, context):
                    return
        finally:
            client.destroy()

    def _load_node(self, client: Any, request: Any, context: LaunchContext) -> bool:
        """Send one request and log the answer; return False when the launch is shutting down."""
        container = self.__final_target_container_name
        while not client.wait_for_service(_WAIT_STEP_S):
            if context.is_shutdown:
                self._log(
                    context,
                    "WARNING",
                    f"Abandoning wait for the '{container}/_container/load_node' service, due "
                    "to shutdown.",
                )
                return False
        future = client.call_async(request)
        while not future.done():
            if context.is_shutdown:
                self._log(context, "WARNING", "Abandoning a load of a node, due to shutdown.")
                future.cancel()
                return False
            future.wait(_WAIT_STEP_S)
        response = future.result()
        name = response.full_node_name or request.node_name
        if response.success:
            add_node_name(context, name)
            count = get_node_name_count(context, name)
            if count > 1:
                self._log(
                    context,
                    "WARNING",
                    f"there are now at least {count} nodes with the name {name} created within "
                    "this launch context",
                )
            self._log(context, "INFO", f"Loaded node '{name}' in container '{container}'")
        else:
            self._log(
                context,
                "ERROR",
                f"Failed to load node '{name}' of type '{request.plugin_name}' in container "
                f"'{container}': {response.error_message}",
            )
        return True


def get_composable_node_load_request(
    composable_node_description: ComposableNode, context: LaunchContext
) -> Any:
    """Return the LoadNode request for one description in this scope (None: condition false).

    The scope's pushed namespace, remaps and parameters (SetParameter, SetParametersFromFile)
    apply before the description's own.
    """
    description = composable_node_description
    condition = description.condition()
    if condition is not None and not condition.evaluate(context):
        return None
    request = _store().new(LOAD_NODE + "_Request")
    request.package_name = perform_substitutions(context, description.package)
    request.plugin_name = perform_substitutions(context, description.node_plugin)
    if description.node_name is not None:
        request.node_name = perform_substitutions(context, description.node_name)
    own_ns = (
        None
        if description.node_namespace is None
        else perform_substitutions(context, description.node_namespace)
    )
    namespace = make_namespace_absolute(
        prefix_namespace(context.launch_configurations.get(ROS_NAMESPACE), own_ns)
    )
    if namespace is not None:
        request.node_namespace = namespace
    rules = [f"{src}:={dst}" for src, dst in context.launch_configurations.get(ROS_REMAPS, [])]
    rules += [
        f"{perform_substitutions(context, list(src))}:={perform_substitutions(context, list(dst))}"
        for src, dst in description.remappings or []
    ]
    request.remap_rules = rules
    parameters: list[Any] = []
    for item in context.launch_configurations.get(GLOBAL_PARAMS, []):
        if isinstance(item, tuple):
            parameters.append(normalize_parameter_dict({item[0]: item[1]}))
        else:
            parameters.append(ParameterFile(Path(item).resolve()))
    parameters.extend(description.parameters or [])
    if parameters:
        request.parameters = _parameter_msgs(context, request, namespace, parameters)
    if description.extra_arguments:
        request.extra_arguments = _parameter_msgs(
            context, request, namespace, list(description.extra_arguments)
        )
    return request


def _parameter_msgs(
    context: LaunchContext, request: Any, namespace: str | None, parameters: list[Any]
) -> list[Any]:
    from ar4sim.graph.parameters import Parameter, parameter_to_msg

    store = _store()
    return [
        parameter_to_msg(store, Parameter(p.name, p.value))
        for p in to_parameters_list(
            context, request.node_name, namespace or "/", evaluate_parameters(context, parameters)
        )
    ]
