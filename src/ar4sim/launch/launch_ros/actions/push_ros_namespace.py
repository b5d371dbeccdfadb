"""`<push_ros_namespace namespace=>`: nodes visited later in this scope get this namespace."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from ar4sim.launch.action import Action
from ar4sim.launch.frontend.expose import expose_action
from ar4sim.launch.launch_ros.namespaces import (
    check_namespace,
    make_namespace_absolute,
    prefix_namespace,
)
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
    from ar4sim.launch.some_substitutions_type import SomeSubstitutionsType

ROS_NAMESPACE = "ros_namespace"
"""The launch configuration that holds the pushed namespace (scoped with the others)."""


@expose_action("push_ros_namespace")
class PushRosNamespace(Action):
    """Push `namespace` (relative ones nest under the current one, absolute ones replace it)."""

    def __init__(self, namespace: SomeSubstitutionsType, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        self.__namespace = normalize_to_list_of_substitutions(namespace)

    @classmethod
    def parse(cls, entity: Entity, parser: Parser) -> PushRosNamespace:
        """Build from `<push_ros_namespace namespace=>`."""
        return cls(
            parser.required_text(entity, "namespace"), condition=parser.parse_condition(entity)
        )

    @property
    def namespace(self) -> list[Any]:
        """Return the namespace, as substitutions."""
        return self.__namespace

    def describe(self) -> str:
        """Return `PushRosNamespace(ns)`."""
        return f"PushRosNamespace({describe_substitutions(self.__namespace)})"

    def execute(self, context: LaunchContext) -> list[LaunchDescriptionEntity] | None:
        """Set the scoped namespace."""
        pushed = perform_substitutions(context, self.__namespace)
        where = self.source_location or "PushRosNamespace"
        combined = make_namespace_absolute(
            prefix_namespace(context.launch_configurations.get(ROS_NAMESPACE), pushed)
        )
        context.launch_configurations[ROS_NAMESPACE] = check_namespace(combined, where)
        return None


PushROSNamespace = PushRosNamespace
"""The spelling launch_ros uses since Jazzy; PushRosNamespace stays as its alias."""
