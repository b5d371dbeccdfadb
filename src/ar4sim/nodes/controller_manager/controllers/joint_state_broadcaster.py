"""The joint state broadcaster's node: `joint_states` and `dynamic_joint_states`.

Both are relative to the manager's namespace (or under `~/` with `use_local_topics`).
"""

from __future__ import annotations

from typing import Any

from ar4sim.control.controllers.joint_state_broadcaster import JointStateBroadcaster
from ar4sim.nodes.controller_manager.controllers.base import ControllerNode
from ar4sim.nodes.controller_manager.conversions import dynamic_joint_state_msg, joint_state_msg


class JointStateBroadcasterNode(ControllerNode):
    """Publishes what a `JointStateBroadcaster` samples each cycle."""

    def __init__(self, node: Any, controller: JointStateBroadcaster, store: Any) -> None:
        super().__init__(node, controller, store)
        self.jsb = controller
        prefix = "~/" if controller.params.flag("use_local_topics") else ""
        self._joint_states = node.create_publisher("sensor_msgs/msg/JointState",
                                                   f"{prefix}joint_states", 10)
        self._dynamic = node.create_publisher("control_msgs/msg/DynamicJointState",
                                              f"{prefix}dynamic_joint_states", 10)
        controller.on_state = self._publish

    def _publish(self) -> None:
        self.publish_sample(self._joint_states, lambda: self.jsb.joint_state, joint_state_msg)
        self.publish_sample(self._dynamic, lambda: self.jsb.dynamic_joint_state,
                            dynamic_joint_state_msg)

    def close(self) -> None:
        """Stop publishing from the loop, then destroy the node."""
        self.jsb.on_state = None
        super().close()
