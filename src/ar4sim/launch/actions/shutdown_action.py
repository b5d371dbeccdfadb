"""`<shutdown reason=>`: end the launch, stopping every process and node."""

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


@expose_action("shutdown")
class Shutdown(Action):
    """Emit the Shutdown event with `reason`; the launch ends (with code 0, as in ROS 2)."""

    def __init__(self, *, reason: SomeSubstitutionsType | None = None, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        self.__reason = None if reason is None else normalize_to_list_of_substitutions(reason)

    @classmethod
    def parse(cls, entity: Entity, parser: Parser) -> Shutdown:
        """Build from `<shutdown reason=>`."""
        return cls(
            reason=parser.text(entity, "reason", optional=True),
            condition=parser.parse_condition(entity),
        )

    def describe(self) -> str:
        """Return `Shutdown(reason)`."""
        if self.__reason is None:
            return "Shutdown()"
        return f"Shutdown(reason={describe_substitutions(self.__reason)})"

    def execute(self, context: LaunchContext) -> list[LaunchDescriptionEntity] | None:
        """Emit the Shutdown event."""
        from ar4sim.launch.events.shutdown import Shutdown as ShutdownEvent

        if self.__reason is not None:
            reason = perform_substitutions(context, self.__reason)
        else:
            # Without a reason of its own, a Shutdown answering a process's exit names it.
            event = context.get_locals_as_dict().get("event")
            returncode = getattr(event, "returncode", None)
            if event is not None and returncode is not None:
                reason = f"process {event.process_name} exited with code {returncode}"
            else:
                reason = "Shutdown action"
        context.emit_event_sync(ShutdownEvent(reason=reason))
        return None
