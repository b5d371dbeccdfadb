"""`<group>`: actions that share a scope for launch configurations, namespaces and environment."""

from __future__ import annotations

from collections.abc import Iterable
from typing import TYPE_CHECKING, Any

from ar4sim.launch.action import Action
from ar4sim.launch.frontend.expose import expose_action

if TYPE_CHECKING:
    from ar4sim.launch.frontend.entity import Entity
    from ar4sim.launch.frontend.parser import Parser
    from ar4sim.launch.launch_context import LaunchContext
    from ar4sim.launch.launch_description_entity import LaunchDescriptionEntity
    from ar4sim.launch.some_substitutions_type import SomeSubstitutionsType


@expose_action("group")
class GroupAction(Action):
    """Visit `actions` in a scope.

    `scoped`: configurations (and with them pushed ROS namespaces, remaps and global parameters)
    and the environment set inside do not leak out. `forwarding`: the group sees the outer
    configurations; when False it starts with only `launch_configurations`.
    """

    def __init__(
        self,
        actions: Iterable[LaunchDescriptionEntity],
        *,
        scoped: bool = True,
        forwarding: bool = True,
        launch_configurations: dict[SomeSubstitutionsType, SomeSubstitutionsType] | None = None,
        **kwargs: Any,
    ) -> None:
        super().__init__(**kwargs)
        self.__actions = list(actions)
        self.__scoped = scoped
        self.__forwarding = forwarding
        self.__configurations = dict(launch_configurations or {})

    @classmethod
    def parse(cls, entity: Entity, parser: Parser) -> GroupAction:
        """Build from `<group scoped= forwarding=>` with `<keep name= value=>` children.

        The seed's dialect `<group ns="/left">` pushes that ROS namespace first.
        """
        from ar4sim.launch.launch_ros.actions.push_ros_namespace import PushRosNamespace

        scoped = entity.get_attr("scoped", data_type=bool, optional=True)
        forwarding = entity.get_attr("forwarding", data_type=bool, optional=True)
        keep: dict[SomeSubstitutionsType, SomeSubstitutionsType] = {}
        for kept in entity.get_children("keep"):
            keep[tuple(parser.required_text(kept, "name"))] = parser.required_text(kept, "value")
            kept.assert_entity_completely_parsed()
        actions: list[LaunchDescriptionEntity] = []
        namespace = parser.text(entity, "ns", optional=True)
        if namespace is not None:
            actions.append(PushRosNamespace(namespace))
        actions.extend(
            parser.parse_action(child) for child in entity.children if child.type_name != "keep"
        )
        return cls(
            actions,
            scoped=True if scoped is None else scoped,
            forwarding=True if forwarding is None else forwarding,
            launch_configurations=keep,
            condition=parser.parse_condition(entity),
        )

    @property
    def actions(self) -> list[LaunchDescriptionEntity]:
        """Return the grouped actions."""
        return self.__actions

    def describe(self) -> str:
        """Return `GroupAction(scoped=…, forwarding=…)`."""
        return f"GroupAction(scoped={self.__scoped}, forwarding={self.__forwarding})"

    def describe_sub_entities(self) -> list[LaunchDescriptionEntity]:
        """Return the grouped actions."""
        return list(self.__actions)

    def execute(self, context: LaunchContext) -> list[LaunchDescriptionEntity] | None:
        """Return the actions wrapped in the scope's push and pop.

        A group that does not forward starts from the environment ar4sim was started with and
        only the kept configurations; an unscoped group sets its configurations in the
        enclosing scope (forwarding has no meaning there).
        """
        from ar4sim.launch.actions.pop_environment import PopEnvironment
        from ar4sim.launch.actions.pop_launch_configurations import PopLaunchConfigurations
        from ar4sim.launch.actions.push_environment import PushEnvironment
        from ar4sim.launch.actions.push_launch_configurations import PushLaunchConfigurations
        from ar4sim.launch.actions.reset_environment import ResetEnvironment
        from ar4sim.launch.actions.reset_launch_configurations import ResetLaunchConfigurations
        from ar4sim.launch.actions.set_launch_configuration import SetLaunchConfiguration

        sets = [SetLaunchConfiguration(k, v) for k, v in self.__configurations.items()]
        if not self.__scoped:
            return [*sets, *self.__actions]
        if self.__forwarding:
            opening: list[LaunchDescriptionEntity] = [*sets]
        else:
            opening = [ResetEnvironment(), ResetLaunchConfigurations(self.__configurations)]
        return [
            PushLaunchConfigurations(),
            PushEnvironment(),
            *opening,
            *self.__actions,
            PopEnvironment(),
            PopLaunchConfigurations(),
        ]
