"""`<set_parameter name= value=>`: every node visited later in this scope gets this parameter."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from ar4sim.launch.action import Action
from ar4sim.launch.frontend.expose import expose_action
from ar4sim.launch.launch_ros.scoped_list import append_scoped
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

GLOBAL_PARAMS = "global_params"
"""The launch configuration that holds the scoped (name, value) parameters."""


@expose_action("set_parameter")
class SetParameter(Action):
    """Give parameter `name` the value `value` in every later node of this scope."""

    def __init__(self, name: SomeSubstitutionsType, value: Any, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        self.__name = normalize_to_list_of_substitutions(name)
        self.__value = value

    @classmethod
    def parse(cls, entity: Entity, parser: Parser) -> SetParameter:
        """Build from `<set_parameter name= value=>`."""
        return cls(
            parser.required_text(entity, "name"),
            parser.value(entity, "value"),
            condition=parser.parse_condition(entity),
        )

    @property
    def name(self) -> list[Any]:
        """Return the parameter name, as substitutions."""
        return self.__name

    @property
    def value(self) -> Any:
        """Return the value as given (substitutions, a plain value or a ParameterValue)."""
        return self.__value

    def describe(self) -> str:
        """Return `SetParameter(name, value)`."""
        return f"SetParameter({describe_substitutions(self.__name)}, {self.__value!r})"

    def execute(self, context: LaunchContext) -> list[LaunchDescriptionEntity] | None:
        """Append the parameter (to a new list, so an outer scope keeps its own)."""
        from ar4sim.launch.launch_ros.parameters import evaluate_parameter_value

        name = perform_substitutions(context, self.__name)
        value = evaluate_parameter_value(context, self.__value, name)
        append_scoped(context, GLOBAL_PARAMS, (name, value))
        return None
