"""`parallel_gripper_action_controller/GripperActionController`: a JointState-commanded gripper.

The goal carries one joint position (and optionally velocity and effort, written only where the
`max_velocity_interface` / `max_effort_interface` parameters name a command interface); the
success, stall and cancel rules are those of the position gripper controller.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from ar4sim.control.controllers.gripper_action import GRIPPER_PARAMETERS, GripperActionController
from ar4sim.control.goal_handle import GoalHandle
from ar4sim.control.interfaces import HW_IF_POSITION, InterfaceConfiguration
from ar4sim.control.parameters import ParameterSchema, ParameterSpec, at_least, subset_of
from ar4sim.control.return_type import CallbackReturn, ReturnType


@dataclass(frozen=True)
class ParallelGripperGoal:
    """A ParallelGripperCommand goal: the `command` JointState's fields."""

    name: list[str] = field(default_factory=list)
    position: list[float] = field(default_factory=list)
    velocity: list[float] = field(default_factory=list)
    effort: list[float] = field(default_factory=list)


@dataclass(frozen=True)
class ParallelGripperResult:
    """A ParallelGripperCommand result: the joint's state and how the goal ended."""

    name: list[str]
    position: list[float]
    velocity: list[float]
    effort: list[float]
    stalled: bool
    reached_goal: bool


ParallelGripperGoalHandle = GoalHandle[ParallelGripperGoal, ParallelGripperResult,
                                       ParallelGripperResult]


class ParallelGripperActionController(GripperActionController):
    """The parallel-gripper variant with optional max-velocity/max-effort command interfaces."""

    PARAMETERS = GRIPPER_PARAMETERS + ParameterSchema(
        [
            ParameterSpec("joint", "string", "", "the gripper joint"),
            ParameterSpec("state_interfaces", "string_array", ["position", "velocity"],
                          "state interfaces read", subset_of("position", "velocity", "effort")),
            ParameterSpec("max_effort_interface", "string", "", "command interface for effort"),
            ParameterSpec("max_effort", "double", 10.0, "default effort", at_least(0.0)),
            ParameterSpec("max_velocity_interface", "string", "",
                          "command interface for velocity"),
            ParameterSpec("max_velocity", "double", 0.1, "default velocity", at_least(0.0)),
        ]
    )

    def __init__(self) -> None:
        super().__init__()
        self._velocity_limit = math.nan

    def command_interface_configuration(self) -> InterfaceConfiguration:
        """Claim position, plus the optional max-velocity and max-effort interfaces."""
        names = [f"{self.joint}/{HW_IF_POSITION}"]
        for key in ("max_velocity_interface", "max_effort_interface"):
            if self.params.text(key):
                names.append(f"{self.joint}/{self.params.text(key)}")
        return InterfaceConfiguration.individual(names)

    def state_interface_configuration(self) -> InterfaceConfiguration:
        """Read the configured state interfaces."""
        return InterfaceConfiguration.individual(
            [f"{self.joint}/{i}" for i in self.params.strings("state_interfaces")]
        )

    def on_activate(self) -> CallbackReturn:
        """Hold where the gripper is."""
        result = super().on_activate()
        self._velocity_limit = self.params.double("max_velocity")
        return result

    def check_parallel_goal(self, goal: ParallelGripperGoal) -> str | None:
        """Return None when the goal has exactly one usable position."""
        if len(goal.position) != 1:
            return f"the command must hold exactly one position, got {len(goal.position)}"
        for what, values in (("velocity", goal.velocity), ("effort", goal.effort)):
            if any(not math.isfinite(v) for v in values):
                return f"command {what} {values} is not finite"
        return self.check_position(goal.position[0])

    def accept_parallel_goal(self, handle: ParallelGripperGoalHandle) -> None:
        """Make `handle` the goal: cancel the previous one, move the set-point."""
        goal = handle.request
        effort = goal.effort[0] if goal.effort and self.params.text("max_effort_interface") \
            else self.params.double("max_effort")
        self._velocity_limit = (goal.velocity[0] if goal.velocity
                                and self.params.text("max_velocity_interface")
                                else self.params.double("max_velocity"))
        self._start(handle, goal.position[0], effort)

    def _result(self, position: float, stalled: bool, reached: bool) -> object:
        velocity = self._velocity.get_value() if self._velocity is not None else math.nan
        return ParallelGripperResult([self.joint], [position], [velocity], [self._effort],
                                     stalled, reached)

    def update(self, time_s: float, period_s: float) -> ReturnType:
        """Write set-point, velocity and effort limits; end the goal when reached or stalled."""
        by_iface = {c.interface_name: c for c in self.command_interfaces}
        vel_if = self.params.text("max_velocity_interface")
        eff_if = self.params.text("max_effort_interface")
        if vel_if in by_iface:
            by_iface[vel_if].set_value(self._velocity_limit)
        if eff_if in by_iface:
            by_iface[eff_if].set_value(self._effort)
        return super().update(time_s, period_s)
