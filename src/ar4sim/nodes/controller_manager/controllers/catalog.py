"""Which node class serves which controller class (the most specific match wins)."""

from __future__ import annotations

from typing import Any

from ar4sim.control.controllers.base import ControllerInterface
from ar4sim.control.controllers.forward_command import ForwardCommandController
from ar4sim.control.controllers.gripper_action import GripperActionController
from ar4sim.control.controllers.joint_state_broadcaster import JointStateBroadcaster
from ar4sim.control.controllers.joint_trajectory import JointTrajectoryController
from ar4sim.nodes.controller_manager.controllers.base import ControllerNode
from ar4sim.nodes.controller_manager.controllers.forward_command import ForwardCommandNode
from ar4sim.nodes.controller_manager.controllers.gripper_action import GripperActionNode
from ar4sim.nodes.controller_manager.controllers.joint_state_broadcaster import (
    JointStateBroadcasterNode,
)
from ar4sim.nodes.controller_manager.controllers.joint_trajectory import JointTrajectoryNode

NODE_CLASSES: tuple[tuple[type[ControllerInterface], type[ControllerNode]], ...] = (
    (JointTrajectoryController, JointTrajectoryNode),
    (GripperActionController, GripperActionNode),
    (JointStateBroadcaster, JointStateBroadcasterNode),
    (ForwardCommandController, ForwardCommandNode),
)


def controller_node(node: Any, controller: ControllerInterface, store: Any) -> ControllerNode:
    """Return the node object for `controller` (a plain node for types without ROS interface)."""
    for controller_class, node_class in NODE_CLASSES:
        if isinstance(controller, controller_class):
            return node_class(node, controller, store)  # type: ignore[arg-type]
    return ControllerNode(node, controller, store)
