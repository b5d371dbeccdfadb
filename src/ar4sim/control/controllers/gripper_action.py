"""`position_controllers/GripperActionController`: move one gripper joint to a commanded position.

Every goal is taken (after a finiteness and URDF-limit check this stand-in adds); a new goal
cancels the one before. Each cycle the position set-point is written; the goal succeeds once the
error is under `goal_tolerance`, and a gripper that stops moving (|velocity| under
`stall_velocity_threshold` for `stall_timeout`) stalls: success when `allow_stalling`, otherwise
abort. No feedback is ever published, as upstream.
"""

from __future__ import annotations

import math
import threading
from dataclasses import dataclass
from typing import Any

from ar4sim.control.controllers.base import ControllerInterface
from ar4sim.control.goal_handle import GoalHandle
from ar4sim.control.interfaces import (
    HW_IF_POSITION,
    HW_IF_VELOCITY,
    InterfaceConfiguration,
    LoanedStateInterface,
)
from ar4sim.control.parameters import ParameterSchema, ParameterSpec, at_least
from ar4sim.control.return_type import CallbackReturn, ReturnType
from ar4sim.control.trajectory.validation import LIMIT_SLACK


@dataclass(frozen=True)
class GripperGoal:
    """A GripperCommand goal: target position (m or rad) and the effort allowed."""

    position: float
    max_effort: float = 0.0


@dataclass(frozen=True)
class GripperResult:
    """A GripperCommand result."""

    position: float
    effort: float
    stalled: bool
    reached_goal: bool


GripperGoalHandle = GoalHandle[GripperGoal, GripperResult, GripperResult]
AnyGoal = GoalHandle[Any, Any, Any]

GRIPPER_PARAMETERS = ParameterSchema(
    [
        ParameterSpec("action_monitor_rate", "double", 20.0, "Hz of goal results",
                      at_least(0.1)),
        ParameterSpec("goal_tolerance", "double", 0.01, "position error counted as reached",
                      at_least(0.0)),
        ParameterSpec("allow_stalling", "bool", False, "a stalled gripper succeeds"),
        ParameterSpec("stall_velocity_threshold", "double", 0.001,
                      "speed under which the gripper counts as not moving", at_least(0.0)),
        ParameterSpec("stall_timeout", "double", 1.0, "s without moving before stalling",
                      at_least(0.0)),
    ]
)


class GripperActionController(ControllerInterface):
    """Gripper action server logic on `<joint>/position` (command) and position/velocity states."""

    PARAMETERS = GRIPPER_PARAMETERS + ParameterSchema(
        [
            ParameterSpec("joint", "string", "", "the gripper joint"),
            ParameterSpec("max_effort", "double", 0.0, "effort reported after a cancel",
                          at_least(0.0)),
        ]
    )

    def __init__(self) -> None:
        super().__init__()
        self._lock = threading.Lock()
        self._goal: AnyGoal | None = None
        self._setpoint = math.nan
        self._effort = 0.0
        self._last_movement_s = 0.0
        self._now_s = 0.0
        self._position: LoanedStateInterface | None = None
        self._velocity: LoanedStateInterface | None = None

    @property
    def joint(self) -> str:
        """Return the gripper joint's name."""
        return self.params.text("joint")

    def on_configure(self) -> CallbackReturn:
        """Require a joint name."""
        if not self.joint:
            return self._fail("parameter 'joint' is empty; name the gripper joint (e.g. "
                              "gripper_jaw1_joint)", CallbackReturn.ERROR)
        return CallbackReturn.SUCCESS

    def command_interface_configuration(self) -> InterfaceConfiguration:
        """Claim the joint's position command."""
        return InterfaceConfiguration.individual([f"{self.joint}/{HW_IF_POSITION}"])

    def state_interface_configuration(self) -> InterfaceConfiguration:
        """Read the joint's position and velocity."""
        return InterfaceConfiguration.individual(
            [f"{self.joint}/{HW_IF_POSITION}", f"{self.joint}/{HW_IF_VELOCITY}"]
        )

    def on_activate(self) -> CallbackReturn:
        """Hold where the gripper is."""
        states = {s.interface_name: s for s in self.state_interfaces}
        self._position = states.get(HW_IF_POSITION)
        self._velocity = states.get(HW_IF_VELOCITY)
        if self._position is None or self._velocity is None or not self.command_interfaces:
            return self._fail(f"'{self.joint}' needs position and velocity state interfaces "
                              "and a position command interface", CallbackReturn.ERROR)
        self._setpoint = self._position.get_value()
        self._effort = self.params.double("max_effort")
        return CallbackReturn.SUCCESS

    def on_deactivate(self) -> CallbackReturn:
        """Drop the goal (canceled)."""
        with self._lock:
            goal, self._goal = self._goal, None
        if goal is not None:
            goal.cancel(None)
        return CallbackReturn.SUCCESS

    # goals ----------------------------------------------------------------------------------
    def check_position(self, position: float) -> str | None:
        """Return None when `position` is finite and inside the joint's URDF limits."""
        if not math.isfinite(position):
            return f"goal position {position} is not finite"
        lim = self.joint_limits.get(self.joint)
        if lim is not None and lim.has_position_limits and not (
            lim.lower - LIMIT_SLACK <= position <= lim.upper + LIMIT_SLACK
        ):
            return (f"goal position {position:.6f} of {self.joint} is outside its URDF limits "
                    f"[{lim.lower:.6f}, {lim.upper:.6f}]")
        return None

    def check_goal(self, goal: GripperGoal) -> str | None:
        """Return None when the goal is taken, otherwise why not."""
        if not math.isfinite(goal.max_effort):
            return f"max_effort {goal.max_effort} is not finite"
        return self.check_position(goal.position)

    def _start(self, handle: AnyGoal, position: float,
               effort: float) -> None:
        with self._lock:
            old, self._goal = self._goal, handle
            self._setpoint = position
            self._effort = effort
            self._last_movement_s = self._now_s
        if old is not None and old is not handle:
            old.cancel(None)

    def accept_goal(self, handle: GripperGoalHandle) -> None:
        """Make `handle` the goal: cancel the previous one, move the set-point."""
        self._start(handle, handle.request.position, handle.request.max_effort)

    def cancel_goal(self, handle: AnyGoal) -> bool:
        """Cancel `handle` if it is the goal: hold the measured position."""
        with self._lock:
            if handle is not self._goal:
                return False
            self._goal = None
            if self._position is not None:
                self._setpoint = self._position.get_value()
            self._effort = self.params.double("max_effort")
        handle.cancel(None)
        return True

    @property
    def active_goal(self) -> AnyGoal | None:
        """Return the goal being executed, if any."""
        return self._goal

    def _result(self, position: float, stalled: bool, reached: bool) -> object:
        return GripperResult(position, self._effort, stalled, reached)

    # loop -----------------------------------------------------------------------------------
    def update(self, time_s: float, period_s: float) -> ReturnType:
        """Write the set-point; end the goal when reached or stalled."""
        self._now_s = time_s
        if self._position is None or self._velocity is None:
            return ReturnType.ERROR
        self.command_interfaces[0].set_value(self._setpoint)
        with self._lock:
            goal = self._goal
        if goal is None:
            return ReturnType.OK
        measured = self._position.get_value()
        error = self._setpoint - measured
        if abs(error) < self.params.double("goal_tolerance"):
            self._end(goal, "succeed", self._result(measured, False, True))
        elif abs(self._velocity.get_value()) > self.params.double("stall_velocity_threshold"):
            self._last_movement_s = time_s
        elif time_s - self._last_movement_s > self.params.double("stall_timeout"):
            how = "succeed" if self.params.flag("allow_stalling") else "abort"
            self._end(goal, how, self._result(measured, True, False))
        return ReturnType.OK

    def _end(self, goal: AnyGoal, how: str, result: object) -> None:
        with self._lock:
            if self._goal is goal:
                self._goal = None
        getattr(goal, how)(result)
