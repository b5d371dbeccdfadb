"""The contract every hardware component keeps (ros2_control's SystemInterface).

A component is told what it is (`on_init(info)`), exports the state and command interfaces it
owns, and in the loop `read`s the world into its state interfaces and `write`s its command
interfaces to the world. It is the only code that touches the simulator (or a serial port).
Lifecycle hooks return `CallbackReturn`; `read`/`write` return `ReturnType` and never raise.
"""

from __future__ import annotations

from abc import ABC, abstractmethod

from ar4sim.control.hardware.info import HardwareInfo
from ar4sim.control.interfaces import CommandInterface, StateInterface
from ar4sim.control.return_type import CallbackReturn, ReturnType


class HardwareComponent(ABC):
    """Base of all hardware components (systems, actuators, sensors)."""

    def __init__(self) -> None:
        self._info: HardwareInfo | None = None

    @property
    def info(self) -> HardwareInfo:
        """Return the description given to `on_init`."""
        if self._info is None:
            raise RuntimeError(f"{type(self).__name__}.on_init has not run yet")
        return self._info

    @property
    def name(self) -> str:
        """Return the component's name (the `<ros2_control name=…>`)."""
        return self.info.name

    def on_init(self, info: HardwareInfo) -> CallbackReturn:
        """Store the description; subclasses check it and allocate their interfaces here."""
        self._info = info
        return CallbackReturn.SUCCESS

    def on_configure(self) -> CallbackReturn:
        """Open the connection to the hardware (or the simulated world)."""
        return CallbackReturn.SUCCESS

    def on_activate(self) -> CallbackReturn:
        """Start acting on commands."""
        return CallbackReturn.SUCCESS

    def on_deactivate(self) -> CallbackReturn:
        """Stop acting on commands; states may still be read."""
        return CallbackReturn.SUCCESS

    def on_cleanup(self) -> CallbackReturn:
        """Undo `on_configure`."""
        return CallbackReturn.SUCCESS

    def on_error(self) -> CallbackReturn:
        """Make the hardware safe after a failed `read`/`write`; SUCCESS leaves it unconfigured."""
        return CallbackReturn.SUCCESS

    def on_shutdown(self) -> CallbackReturn:
        """Release everything before the component is destroyed."""
        return CallbackReturn.SUCCESS

    @abstractmethod
    def export_state_interfaces(self) -> list[StateInterface]:
        """Return the state interfaces this component owns (called once, after on_init)."""

    @abstractmethod
    def export_command_interfaces(self) -> list[CommandInterface]:
        """Return the command interfaces this component owns (called once, after on_init)."""

    @abstractmethod
    def read(self, time_s: float, period_s: float) -> ReturnType:
        """Refresh the state interfaces from the hardware; `time_s` is the loop time."""

    @abstractmethod
    def write(self, time_s: float, period_s: float) -> ReturnType:
        """Send the command interfaces' values to the hardware."""

    def prepare_command_mode_switch(
        self, start_interfaces: list[str], stop_interfaces: list[str]
    ) -> ReturnType:
        """Say whether claiming `start_interfaces` and releasing `stop_interfaces` is possible."""
        return ReturnType.OK

    def perform_command_mode_switch(
        self, start_interfaces: list[str], stop_interfaces: list[str]
    ) -> ReturnType:
        """Switch command modes once every component has agreed."""
        return ReturnType.OK

    def command_limits(self) -> dict[str, tuple[float, float]]:
        """Return [min, max] per command interface full name, from the description's params."""
        limits: dict[str, tuple[float, float]] = {}
        for joint in self.info.joints:
            for iface in joint.command_interfaces:
                if iface.min > -float("inf") or iface.max < float("inf"):
                    limits[f"{joint.name}/{iface.name}"] = (iface.min, iface.max)
        return limits
