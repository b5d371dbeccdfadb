"""Forward command controllers: write the last received command array to one interface per joint.

`forward_command_controller/ForwardCommandController` takes `joints` and `interface_name`; the
`JointGroup*Controller` types fix the interface (position, velocity, effort). A command must have
one finite value per joint (and, for positions, lie inside the URDF limits); until the first one
arrives nothing is written.
"""

from __future__ import annotations

import math
import threading

from ar4sim.control.controllers.base import ControllerInterface
from ar4sim.control.interfaces import (
    HW_IF_EFFORT,
    HW_IF_POSITION,
    HW_IF_VELOCITY,
    InterfaceConfiguration,
)
from ar4sim.control.parameters import (
    ParameterSchema,
    ParameterSpec,
    non_empty_string,
    unique_non_empty,
)
from ar4sim.control.return_type import CallbackReturn, ReturnType
from ar4sim.control.trajectory.validation import LIMIT_SLACK

_JOINTS = ParameterSpec("joints", "string_array", [], "joints commanded", unique_non_empty,
                        read_only=True)


class ForwardCommandController(ControllerInterface):
    """Forwards `~/commands` (std_msgs/Float64MultiArray) to `<joint>/<interface_name>`."""

    PARAMETERS = ParameterSchema(
        [_JOINTS, ParameterSpec("interface_name", "string", "", "interface to command",
                                non_empty_string, read_only=True)]
    )

    def __init__(self) -> None:
        super().__init__()
        self._lock = threading.Lock()
        self._command: list[float] | None = None

    @property
    def interface_name(self) -> str:
        """Return the commanded interface type."""
        return self.params.text("interface_name")

    @property
    def joints(self) -> list[str]:
        """Return the commanded joints."""
        return self.params.strings("joints")

    def command_interface_configuration(self) -> InterfaceConfiguration:
        """Claim `<joint>/<interface_name>` for every joint."""
        return InterfaceConfiguration.individual(
            [f"{j}/{self.interface_name}" for j in self.joints]
        )

    def state_interface_configuration(self) -> InterfaceConfiguration:
        """Read nothing."""
        return InterfaceConfiguration.none()

    def on_activate(self) -> CallbackReturn:
        """Forget any earlier command."""
        with self._lock:
            self._command = None
        return CallbackReturn.SUCCESS

    def set_command(self, values: list[float]) -> str | None:
        """Take a command; return None when taken, otherwise why it was refused."""
        if len(values) != len(self.joints):
            return (f"command has {len(values)} values for {len(self.joints)} joints "
                    f"({', '.join(self.joints)})")
        for joint, value in zip(self.joints, values, strict=True):
            if not math.isfinite(value):
                return f"command for {joint} is {value}, not finite"
            lim = self.joint_limits.get(joint)
            if self.interface_name == HW_IF_POSITION and lim is not None and (
                lim.has_position_limits
                and not lim.lower - LIMIT_SLACK <= value <= lim.upper + LIMIT_SLACK
            ):
                return (f"position {value:.6f} of {joint} is outside its URDF limits "
                        f"[{lim.lower:.6f}, {lim.upper:.6f}]")
        with self._lock:
            self._command = [float(v) for v in values]
        return None

    def update(self, time_s: float, period_s: float) -> ReturnType:
        """Write the last command, if one arrived."""
        with self._lock:
            command = self._command
        if command is not None:
            for handle, value in zip(self.command_interfaces, command, strict=True):
                handle.set_value(value)
        return ReturnType.OK


class _JointGroupController(ForwardCommandController):
    INTERFACE = HW_IF_POSITION
    PARAMETERS = ParameterSchema([_JOINTS])

    @property
    def interface_name(self) -> str:
        """Return the fixed interface type."""
        return self.INTERFACE


class JointGroupPositionController(_JointGroupController):
    """`position_controllers/JointGroupPositionController`."""

    INTERFACE = HW_IF_POSITION


class JointGroupVelocityController(_JointGroupController):
    """`velocity_controllers/JointGroupVelocityController`."""

    INTERFACE = HW_IF_VELOCITY


class JointGroupEffortController(_JointGroupController):
    """`effort_controllers/JointGroupEffortController`."""

    INTERFACE = HW_IF_EFFORT
