"""A node to load into a component container: package, plugin, name, parameters, remaps.

In ar4sim the plugin names a registered executable of the package (`ar4sim pkg executables
PKG` lists them), loaded into the container's process as ROS 2 loads a C++ component class.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from ar4sim.launch.launch_ros.utilities.normalize_parameters import normalize_parameters
from ar4sim.launch.launch_ros.utilities.normalize_remap_rule import normalize_remap_rules
from ar4sim.launch.utilities.normalize_to_list_of_substitutions import (
    describe_substitutions,
    normalize_to_list_of_substitutions,
)

if TYPE_CHECKING:
    from ar4sim.launch.condition import Condition
    from ar4sim.launch.frontend.entity import Entity
    from ar4sim.launch.frontend.parser import Parser
    from ar4sim.launch.launch_ros.parameters_type import Parameters
    from ar4sim.launch.launch_ros.remap_rule_type import RemapRule
    from ar4sim.launch.some_substitutions_type import SomeSubstitutionsType
    from ar4sim.launch.substitution import Substitution


class ComposableNode:
    """A description (not an action) of one composable node; containers and loaders use it."""

    def __init__(
        self,
        *,
        package: SomeSubstitutionsType,
        plugin: SomeSubstitutionsType,
        name: SomeSubstitutionsType | None = None,
        namespace: SomeSubstitutionsType | None = None,
        parameters: Any = None,
        remappings: Any = None,
        extra_arguments: Any = None,
        condition: Condition | None = None,
    ) -> None:
        self.__package = normalize_to_list_of_substitutions(package)
        self.__node_plugin = normalize_to_list_of_substitutions(plugin)
        self.__node_name = None if name is None else normalize_to_list_of_substitutions(name)
        self.__node_namespace = (
            None if namespace is None else normalize_to_list_of_substitutions(namespace)
        )
        self.__parameters = None if parameters is None else normalize_parameters(parameters)
        # A list, not the generator normalize_remap_rules gives: a description may be loaded
        # more than once (a container restarted, two loaders).
        self.__remappings: list[RemapRule] | None = (
            list(normalize_remap_rules(remappings)) if remappings else None
        )
        self.__extra_arguments = normalize_parameters(extra_arguments) if extra_arguments else None
        self.__condition = condition

    @classmethod
    def parse(cls, parser: Parser, entity: Entity) -> tuple[type[ComposableNode], dict[str, Any]]:
        """Return the class and keyword arguments of `<composable_node pkg= plugin= name=>`."""
        from ar4sim.launch.conditions import IfCondition, UnlessCondition
        from ar4sim.launch.launch_ros.actions.node import Node

        kwargs: dict[str, Any] = {
            "package": parser.parse_substitution(entity.get_attr("pkg")),
            "plugin": parser.parse_substitution(entity.get_attr("plugin")),
            "name": parser.parse_substitution(entity.get_attr("name")),
        }
        if_text = entity.get_attr("if", optional=True)
        unless_text = entity.get_attr("unless", optional=True)
        if if_text is not None and unless_text is not None:
            raise entity.error("<composable_node> takes 'if' or 'unless', not both")
        if if_text is not None:
            kwargs["condition"] = IfCondition(parser.parse_substitution(if_text))
        if unless_text is not None:
            kwargs["condition"] = UnlessCondition(parser.parse_substitution(unless_text))
        namespace = entity.get_attr("namespace", optional=True)
        if namespace is not None:
            kwargs["namespace"] = parser.parse_substitution(namespace)
        params = entity.get_children("param")
        if params:
            kwargs["parameters"] = Node.parse_nested_parameters(params, parser)
        remaps = entity.get_children("remap")
        if remaps:
            kwargs["remappings"] = [
                (
                    parser.parse_substitution(remap.get_attr("from")),
                    parser.parse_substitution(remap.get_attr("to")),
                )
                for remap in remaps
            ]
            for remap in remaps:
                remap.assert_entity_completely_parsed()
        extras = entity.get_children("extra_arg")
        if extras:
            kwargs["extra_arguments"] = [
                {
                    tuple(parser.parse_substitution(extra.get_attr("name"))): (
                        parser.parse_substitution(extra.get_attr("value"))
                    )
                }
                for extra in extras
            ]
            for extra in extras:
                extra.assert_entity_completely_parsed()
        entity.assert_entity_completely_parsed()
        return cls, kwargs

    @property
    def package(self) -> list[Substitution]:
        """Return the package, as substitutions."""
        return self.__package

    @property
    def node_plugin(self) -> list[Substitution]:
        """Return the plugin (in ar4sim: a registered executable), as substitutions."""
        return self.__node_plugin

    @property
    def node_name(self) -> list[Substitution] | None:
        """Return the node name, as substitutions (None: the plugin's default)."""
        return self.__node_name

    @property
    def node_namespace(self) -> list[Substitution] | None:
        """Return the namespace, as substitutions (None: the container's)."""
        return self.__node_namespace

    @property
    def parameters(self) -> Parameters | None:
        """Return the normalized parameters."""
        return self.__parameters

    @property
    def remappings(self) -> list[RemapRule] | None:
        """Return the normalized (from, to) remap rules."""
        return self.__remappings

    @property
    def extra_arguments(self) -> Parameters | None:
        """Return the container-specific arguments, normalized like parameters."""
        return self.__extra_arguments

    def condition(self) -> Condition | None:
        """Return the condition under which the node is loaded (None: always)."""
        return self.__condition

    def describe(self) -> str:
        """Return `ComposableNode(package=…, plugin=…, name=…)`."""
        name = "None" if self.__node_name is None else describe_substitutions(self.__node_name)
        return (
            f"ComposableNode(package={describe_substitutions(self.__package)}, "
            f"plugin={describe_substitutions(self.__node_plugin)}, name={name})"
        )
