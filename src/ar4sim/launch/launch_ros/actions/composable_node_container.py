"""`<node_container pkg= exec= name= namespace=>`: a container node, then its composable nodes.

ar4sim's container is `rclcpp_components component_container` (a registered executable): it
loads registered executables as composable nodes over composition_interfaces' LoadNode.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from ar4sim.launch.frontend.expose import expose_action
from ar4sim.launch.launch_ros.actions.node import Node
from ar4sim.launch.launch_ros.descriptions.composable_node import ComposableNode

if TYPE_CHECKING:
    from ar4sim.launch.frontend.entity import Entity
    from ar4sim.launch.frontend.parser import Parser
    from ar4sim.launch.launch_context import LaunchContext
    from ar4sim.launch.launch_description_entity import LaunchDescriptionEntity
    from ar4sim.launch.some_substitutions_type import SomeSubstitutionsType


@expose_action("node_container")
class ComposableNodeContainer(Node):
    """Run a container node (name and namespace required) and load nodes into it once visited."""

    def __init__(
        self,
        *,
        name: SomeSubstitutionsType,
        namespace: SomeSubstitutionsType,
        composable_node_descriptions: list[ComposableNode] | None = None,
        **kwargs: Any,
    ) -> None:
        super().__init__(name=name, namespace=namespace, **kwargs)
        self.__composable_node_descriptions = list(composable_node_descriptions or [])

    @classmethod
    def parse(cls, entity: Entity, parser: Parser) -> ComposableNodeContainer:
        """Build from `<node_container>` with `<composable_node>` children."""
        descriptions = []
        for child in entity.get_children("composable_node"):
            node_cls, kwargs = ComposableNode.parse(parser, child)
            descriptions.append(node_cls(**kwargs))
        node = super().parse(entity, parser)
        assert isinstance(node, ComposableNodeContainer)
        node.__composable_node_descriptions = descriptions
        return node

    @property
    def composable_node_descriptions(self) -> list[ComposableNode]:
        """Return the descriptions of the nodes loaded once the container runs."""
        return self.__composable_node_descriptions

    def execute(self, context: LaunchContext) -> list[LaunchDescriptionEntity] | None:
        """Start the container; a LoadComposableNodes then loads the nodes whose condition holds."""
        from ar4sim.launch.launch_ros.actions.load_composable_nodes import LoadComposableNodes

        wanted = [
            d
            for d in self.__composable_node_descriptions
            if d.condition() is None or d.condition().evaluate(context)  # type: ignore[union-attr]
        ]
        entities = list(super().execute(context) or [])
        if wanted:
            entities.append(
                LoadComposableNodes(composable_node_descriptions=wanted, target_container=self)
            )
        return entities or None
