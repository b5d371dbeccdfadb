"""`<set_ros_log_dir new_log_dir=>`: ROS_LOG_DIR for the processes started after it."""

from __future__ import annotations

import os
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


def current_ros_log_dir() -> str:
    """Return ROS_LOG_DIR, else `$ROS_HOME/log`, else `~/.ros/log` (where ROS 2 logs)."""
    if os.environ.get("ROS_LOG_DIR"):
        return os.environ["ROS_LOG_DIR"]
    home = os.environ.get("ROS_HOME") or os.path.join(os.path.expanduser("~"), ".ros")
    return os.path.join(home, "log")


@expose_action("set_ros_log_dir")
class SetROSLogDir(Action):
    """Set ROS_LOG_DIR: an absolute `new_log_dir` as it is, a relative one under the current.

    It is an environment variable, so a scoped GroupAction restores it at its end; nodes
    already loaded into a running container keep theirs.
    """

    def __init__(self, new_log_dir: SomeSubstitutionsType, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        self.__log_dir = normalize_to_list_of_substitutions(new_log_dir)

    @classmethod
    def parse(cls, entity: Entity, parser: Parser) -> SetROSLogDir:
        """Build from `<set_ros_log_dir new_log_dir=>`."""
        return cls(
            parser.parse_substitution(entity.get_attr("new_log_dir")),
            condition=parser.parse_condition(entity),
        )

    @property
    def log_dir(self) -> list[Any]:
        """Return the new folder, as substitutions."""
        return self.__log_dir

    def describe(self) -> str:
        """Return `SetROSLogDir(folder)`."""
        return f"SetROSLogDir({describe_substitutions(self.__log_dir)})"

    def execute(self, context: LaunchContext) -> list[LaunchDescriptionEntity] | None:
        """Set ROS_LOG_DIR (joining os.path.join-style: an absolute folder replaces the base)."""
        folder = os.path.join(current_ros_log_dir(), perform_substitutions(context, self.__log_dir))
        os.environ["ROS_LOG_DIR"] = os.path.abspath(folder)
        return None
