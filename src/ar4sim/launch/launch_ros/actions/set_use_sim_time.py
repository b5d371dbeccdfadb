"""`<set_use_sim_time value=>`: the launch's own ROS node runs on /clock time (or stops to)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from ar4sim.launch.action import Action
from ar4sim.launch.frontend.expose import expose_action
from ar4sim.launch.utilities.type_utils import (
    normalize_typed_substitution,
    perform_typed_substitution,
)

if TYPE_CHECKING:
    from ar4sim.launch.frontend.entity import Entity
    from ar4sim.launch.frontend.parser import Parser
    from ar4sim.launch.launch_context import LaunchContext
    from ar4sim.launch.launch_description_entity import LaunchDescriptionEntity


@expose_action("set_use_sim_time")
class SetUseSimTime(Action):
    """Set `use_sim_time` on the launch's ROS node, so that RosTimer counts simulated time.

    Nodes the launch starts are not affected: give them `use_sim_time` as a parameter
    (SetParameter does it for a whole scope).
    """

    def __init__(self, value: Any, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        self.__value = normalize_typed_substitution(value, bool)

    @classmethod
    def parse(cls, entity: Entity, parser: Parser) -> SetUseSimTime:
        """Build from `<set_use_sim_time value=>`."""
        return cls(
            parser.parse_substitution(entity.get_attr("value")),
            condition=parser.parse_condition(entity),
        )

    @property
    def value(self) -> Any:
        """Return the value: a bool, or substitutions that evaluate to one."""
        return self.__value

    def describe(self) -> str:
        """Return `SetUseSimTime(value)`."""
        return f"SetUseSimTime({self.__value!r})"

    def execute(self, context: LaunchContext) -> list[LaunchDescriptionEntity] | None:
        """Set the parameter; raise RuntimeError if the node did not take it."""
        from ar4sim.graph.parameters import Parameter
        from ar4sim.launch.launch_ros.ros_adapters import get_ros_node

        enabled = bool(perform_typed_substitution(context, self.__value, bool))
        node = get_ros_node(context)
        node.set_parameters([Parameter("use_sim_time", enabled)])
        if bool(node.get_parameter("use_sim_time").value) is not enabled:
            raise RuntimeError(f"the launch's ROS node did not take use_sim_time={enabled}")
        return None
