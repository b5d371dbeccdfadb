"""`<set_parameters_from_file filename=>`: every later node of this scope reads this file."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from ar4sim.launch.action import Action
from ar4sim.launch.frontend.expose import expose_action
from ar4sim.launch.launch_ros.actions.set_parameter import GLOBAL_PARAMS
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


@expose_action("set_parameters_from_file")
class SetParametersFromFile(Action):
    """Hand parameters file `filename` to every node (and composable node) later in this scope.

    The path joins the scope's parameters (GLOBAL_PARAMS) next to SetParameter's (name, value)
    pairs, in order: a later entry overrides an earlier one.
    """

    def __init__(self, filename: SomeSubstitutionsType, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        self._input_file = normalize_to_list_of_substitutions(filename)

    @classmethod
    def parse(cls, entity: Entity, parser: Parser) -> SetParametersFromFile:
        """Build from `<set_parameters_from_file filename=>`."""
        return cls(
            parser.parse_substitution(entity.get_attr("filename")),
            condition=parser.parse_condition(entity),
        )

    def describe(self) -> str:
        """Return `SetParametersFromFile(path)`."""
        return f"SetParametersFromFile({describe_substitutions(self._input_file)})"

    def execute(self, context: LaunchContext) -> list[LaunchDescriptionEntity] | None:
        """Append the path (to a new list, so an outer scope keeps its own)."""
        append_scoped(context, GLOBAL_PARAMS, perform_substitutions(context, self._input_file))
        return None
