"""Controller types by plugin name (`joint_trajectory_controller/JointTrajectoryController` …).

Entries name "module:Class" so that listing types imports nothing; a class is imported when a
controller of its type is loaded. Users add their own types by passing more entries.
"""

from __future__ import annotations

import importlib
from collections.abc import Mapping

from ar4sim.control.controllers.base import ControllerInterface
from ar4sim.control.errors import ControlError

BASE_CLASS = "controller_interface::ControllerInterface"

BUILTIN_TYPES: dict[str, str] = {
    "joint_trajectory_controller/JointTrajectoryController":
        "ar4sim.control.controllers.joint_trajectory:JointTrajectoryController",
    "joint_state_broadcaster/JointStateBroadcaster":
        "ar4sim.control.controllers.joint_state_broadcaster:JointStateBroadcaster",
    "position_controllers/GripperActionController":
        "ar4sim.control.controllers.gripper_action:GripperActionController",
    "parallel_gripper_action_controller/GripperActionController":
        "ar4sim.control.controllers.parallel_gripper_action:ParallelGripperActionController",
    "forward_command_controller/ForwardCommandController":
        "ar4sim.control.controllers.forward_command:ForwardCommandController",
    "position_controllers/JointGroupPositionController":
        "ar4sim.control.controllers.forward_command:JointGroupPositionController",
    "velocity_controllers/JointGroupVelocityController":
        "ar4sim.control.controllers.forward_command:JointGroupVelocityController",
    "effort_controllers/JointGroupEffortController":
        "ar4sim.control.controllers.forward_command:JointGroupEffortController",
}


class ControllerTypes:
    """A lookup of controller types, built from an explicit mapping (nothing global)."""

    def __init__(self, entries: Mapping[str, str] | None = None) -> None:
        self._entries = dict(BUILTIN_TYPES if entries is None else entries)

    def names(self) -> list[str]:
        """Return every type name, sorted."""
        return sorted(self._entries)

    def __contains__(self, name: object) -> bool:
        return name in self._entries

    def create(self, type_name: str) -> ControllerInterface:
        """Return a new, uninitialised controller of `type_name`; raise listing the valid types."""
        target = self._entries.get(type_name)
        if target is None:
            raise ControlError(
                f"controller type '{type_name}' does not exist; available types: "
                + ", ".join(self.names())
            )
        module_name, _, class_name = target.partition(":")
        cls = getattr(importlib.import_module(module_name), class_name)
        controller: ControllerInterface = cls()
        return controller
