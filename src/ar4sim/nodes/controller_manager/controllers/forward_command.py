"""The forward command controllers' node: `~/commands` (std_msgs/Float64MultiArray)."""

from __future__ import annotations

from typing import Any

from ar4sim.control.controllers.forward_command import ForwardCommandController
from ar4sim.nodes.controller_manager.controllers.base import ControllerNode


class ForwardCommandNode(ControllerNode):
    """Hands `~/commands` messages to a `ForwardCommandController`."""

    def __init__(self, node: Any, controller: ForwardCommandController, store: Any) -> None:
        super().__init__(node, controller, store)
        self.forward = controller
        node.create_subscription("std_msgs/msg/Float64MultiArray", "~/commands",
                                 self._on_command, 10)

    def _on_command(self, msg: Any) -> None:
        if self.forward.state.label != "active":
            return
        why = self.forward.set_command([float(v) for v in msg.data])
        if why is not None:
            self.node.get_logger().error(f"command ignored: {why}")
