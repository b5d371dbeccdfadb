"""A controller type that fails on request, to check that the manager isolates failures."""

from __future__ import annotations

from ar4sim.control.controllers.base import ControllerInterface
from ar4sim.control.interfaces import InterfaceConfiguration
from ar4sim.control.parameters import ParameterSchema, ParameterSpec
from ar4sim.control.return_type import ReturnType


class FaultyController(ControllerInterface):
    """Claims one joint's position; `mode` says how its update ends after `after` cycles."""

    PARAMETERS = ParameterSchema(
        [
            ParameterSpec("joint", "string", "joint_1", "joint commanded"),
            ParameterSpec("mode", "string", "ok", "ok | error | raise"),
            ParameterSpec("after", "int", 2, "cycles before failing"),
        ]
    )

    def __init__(self) -> None:
        super().__init__()
        self.updates = 0
        self.periods: list[float] = []

    def command_interface_configuration(self) -> InterfaceConfiguration:
        return InterfaceConfiguration.individual([f"{self.params.text('joint')}/position"])

    def state_interface_configuration(self) -> InterfaceConfiguration:
        return InterfaceConfiguration.none()

    def update(self, time_s: float, period_s: float) -> ReturnType:
        self.updates += 1
        self.periods.append(period_s)
        if self.updates > self.params.integer("after"):
            if self.params.text("mode") == "raise":
                raise RuntimeError("boom")
            if self.params.text("mode") == "error":
                return ReturnType.ERROR
        self.command_interfaces[0].set_value(0.01 * self.updates)
        return ReturnType.OK
