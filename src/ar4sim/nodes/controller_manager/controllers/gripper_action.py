"""The gripper controllers' node: the `~/gripper_cmd` action.

Its type is GripperCommand, or ParallelGripperCommand for the parallel gripper controller.
"""

from __future__ import annotations

import uuid
from typing import Any

from ar4sim.control.controllers.gripper_action import (
    GripperActionController,
    GripperGoal,
    GripperGoalHandle,
)
from ar4sim.control.controllers.parallel_gripper_action import (
    ParallelGripperActionController,
    ParallelGripperGoalHandle,
)
from ar4sim.nodes.controller_manager.controllers.action_bridge import ActionBridge
from ar4sim.nodes.controller_manager.controllers.base import ControllerNode
from ar4sim.nodes.controller_manager.conversions import (
    gripper_result_msg,
    parallel_goal_from_msg,
    parallel_result_msg,
)


class GripperActionNode(ControllerNode):
    """Connects a position (or parallel) gripper action controller to the graph."""

    def __init__(self, node: Any, controller: GripperActionController, store: Any) -> None:
        super().__init__(node, controller, store)
        self.gripper = controller
        parallel = isinstance(controller, ParallelGripperActionController)
        action_type = ("control_msgs/action/ParallelGripperCommand" if parallel
                       else "control_msgs/action/GripperCommand")
        self.actions = ActionBridge(
            node, action_type, "~/gripper_cmd",
            check=self._check_parallel if parallel else self._check,
            start=self._start_parallel if parallel else self._start,
            cancel=self._cancel,
            feedback=None,
            result=(lambda r: parallel_result_msg(store, r)) if parallel
            else (lambda r: gripper_result_msg(store, r)),
            monitor_rate_hz=lambda: controller.params.double("action_monitor_rate"),
        )

    def _inactive(self) -> str | None:
        if self.gripper.state.label != "active":
            return "the gripper controller is not active"
        return None

    def _check(self, goal_msg: Any) -> str | None:
        why = self._inactive() or self.gripper.check_goal(
            GripperGoal(float(goal_msg.command.position), float(goal_msg.command.max_effort)))
        if why:
            self.node.get_logger().error(f"gripper goal rejected: {why}")
        return why

    def _start(self, goal_msg: Any) -> GripperGoalHandle:
        goal = GripperGoal(float(goal_msg.command.position), float(goal_msg.command.max_effort))
        handle = GripperGoalHandle(goal, uuid.uuid4().hex)
        self.gripper.accept_goal(handle)
        return handle

    def _check_parallel(self, goal_msg: Any) -> str | None:
        assert isinstance(self.gripper, ParallelGripperActionController)
        why = self._inactive() or self.gripper.check_parallel_goal(
            parallel_goal_from_msg(goal_msg))
        if why:
            self.node.get_logger().error(f"gripper goal rejected: {why}")
        return why

    def _start_parallel(self, goal_msg: Any) -> ParallelGripperGoalHandle:
        assert isinstance(self.gripper, ParallelGripperActionController)
        handle = ParallelGripperGoalHandle(parallel_goal_from_msg(goal_msg), uuid.uuid4().hex)
        self.gripper.accept_parallel_goal(handle)
        return handle

    def _cancel(self, handle: Any) -> None:
        self.gripper.cancel_goal(handle)
