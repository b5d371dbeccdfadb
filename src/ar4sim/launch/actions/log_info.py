"""`<log message=>`: write a line to the launch's log and screen."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from ar4sim.launch.action import Action
from ar4sim.launch.frontend.expose import expose_action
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
    from ar4sim.launch.substitution import Substitution


@expose_action("log")
class LogInfo(Action):
    """Log the evaluated `msg` at INFO level, as `[INFO] [launch.user]: …`."""

    def __init__(self, *, msg: SomeSubstitutionsType, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        self.__msg = normalize_to_list_of_substitutions(msg)

    @classmethod
    def parse(cls, entity: Entity, parser: Parser) -> LogInfo:
        """Build from `<log message=>`."""
        return cls(
            msg=parser.required_text(entity, "message"), condition=parser.parse_condition(entity)
        )

    @property
    def msg(self) -> list[Substitution]:
        """Return the message, as substitutions."""
        return self.__msg

    def describe(self) -> str:
        """Return `LogInfo(msg)`."""
        return f"LogInfo({describe_substitutions(self.__msg)})"

    def execute(self, context: LaunchContext) -> list[LaunchDescriptionEntity] | None:
        """Write the message."""
        text = perform_substitutions(context, self.__msg)
        if context.runtime is not None:
            context.runtime.log("INFO", "launch.user", text)
        else:
            print(f"[INFO] [launch.user]: {text}", flush=True)
        return None
