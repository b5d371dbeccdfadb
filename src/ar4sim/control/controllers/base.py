"""The contract of a controller (ros2_control's ControllerInterfaceBase).

A controller declares its parameters (`PARAMETERS`), says which command and state interfaces it
needs, and implements `update(time_s, period_s) -> ReturnType`. The controller manager drives its
lifecycle (`init` → `configure` → `activate` ⇄ `deactivate` → `cleanup`/`shutdown`), assigns the
claimed interfaces before activation and calls `update` only while it is active. A controller
never touches the simulator and never raises from `update`: it returns ERROR and the manager
deactivates it.
"""

from __future__ import annotations

import logging
from abc import ABC, abstractmethod
from collections.abc import Mapping
from typing import ClassVar

from ar4sim.control.errors import ParameterError
from ar4sim.control.hardware.component_parser import JointLimits
from ar4sim.control.interfaces import (
    InterfaceConfiguration,
    LoanedCommandInterface,
    LoanedStateInterface,
)
from ar4sim.control.lifecycle import LifecycleState
from ar4sim.control.parameters import Parameters, ParameterSchema, ParameterSpec, at_least
from ar4sim.control.return_type import CallbackReturn, ReturnType

COMMON_PARAMETERS = ParameterSchema(
    [
        ParameterSpec("update_rate", "int", 0, "Hz; 0 = the controller manager's rate",
                      at_least(0), read_only=True),
        ParameterSpec("is_async", "bool", False, "run outside the manager's loop (unsupported)"),
    ]
)


class ControllerInterface(ABC):
    """Base of every controller type."""

    PARAMETERS: ClassVar[ParameterSchema] = ParameterSchema(())
    """The type's own parameters; `COMMON_PARAMETERS` are added to them."""

    def __init__(self) -> None:
        self.name = ""
        self.state = LifecycleState.UNKNOWN
        self.raw_parameters: dict[str, object] = {}
        self.params = Parameters({})
        self.cm_update_rate = 0
        # update_rate as last worked out, and the parameters and manager rate it came from
        self._rate_params: Parameters | None = None
        self._rate_cm = -1
        self._rate = 0
        self.joint_limits: dict[str, JointLimits] = {}
        self.robot_description = ""
        self.command_interfaces: list[LoanedCommandInterface] = []
        self.state_interfaces: list[LoanedStateInterface] = []
        self.logger = logging.getLogger("ar4sim.control")
        self.last_error = ""

    @classmethod
    def schema(cls) -> ParameterSchema:
        """Return every parameter this type declares, common ones included."""
        return COMMON_PARAMETERS + cls.PARAMETERS

    @property
    def update_rate(self) -> int:
        """Return this controller's rate in Hz (its own, or the manager's when 0)."""
        # The manager asks every cycle; parameters are replaced, never changed in place.
        if self._rate_params is self.params and self._rate_cm == self.cm_update_rate:
            return self._rate
        own = self.params.get("update_rate", 0)
        rate = own if isinstance(own, int) and own > 0 else self.cm_update_rate
        self._rate_params, self._rate_cm, self._rate = self.params, self.cm_update_rate, rate
        return rate

    @property
    def update_period_s(self) -> float:
        """Return 1 / update_rate in seconds."""
        rate = self.update_rate
        return 1.0 / rate if rate > 0 else 0.0

    # lifecycle driven by the manager --------------------------------------------------------
    def init(
        self,
        name: str,
        parameters: Mapping[str, object],
        cm_update_rate: int,
        joint_limits: Mapping[str, JointLimits] | None = None,
        robot_description: str = "",
    ) -> CallbackReturn:
        """Take the name, raw parameters and robot facts, check the parameters, run on_init."""
        self.name = name
        self.logger = logging.getLogger(f"ar4sim.control.{name}")
        self.raw_parameters = dict(parameters)
        self.cm_update_rate = cm_update_rate
        self.joint_limits = dict(joint_limits or {})
        self.robot_description = robot_description
        try:
            self.params = self.schema().resolve(self.raw_parameters, f"controller '{name}'")
        except ParameterError as exc:
            return self._fail(str(exc))
        result = self._hook("on_init")
        if result is CallbackReturn.SUCCESS:
            self.state = LifecycleState.UNCONFIGURED
        return result

    def configure(self) -> CallbackReturn:
        """Re-read the parameters and run on_configure (from unconfigured or inactive)."""
        if self.state is LifecycleState.INACTIVE:
            self.cleanup()
        if self.state is not LifecycleState.UNCONFIGURED:
            return self._fail(f"cannot configure controller '{self.name}' from state "
                              f"'{self.state.label}'")
        try:
            self.params = self.schema().resolve(self.raw_parameters, f"controller '{self.name}'")
        except ParameterError as exc:
            return self._fail(str(exc))
        result = self._hook("on_configure")
        if result is CallbackReturn.SUCCESS:
            self.state = LifecycleState.INACTIVE
        return result

    def activate(self) -> CallbackReturn:
        """Run on_activate (interfaces are assigned already); go active on success."""
        result = self._hook("on_activate")
        if result is CallbackReturn.SUCCESS:
            self.state = LifecycleState.ACTIVE
        return result

    def deactivate(self) -> CallbackReturn:
        """Run on_deactivate; the controller is inactive afterwards whatever it returned."""
        result = self._hook("on_deactivate")
        self.state = LifecycleState.INACTIVE
        return result

    def cleanup(self) -> CallbackReturn:
        """Run on_cleanup; go unconfigured on success."""
        result = self._hook("on_cleanup")
        if result is CallbackReturn.SUCCESS:
            self.state = LifecycleState.UNCONFIGURED
        return result

    def shutdown(self) -> CallbackReturn:
        """Run on_shutdown; the controller is finalized afterwards."""
        result = self._hook("on_shutdown")
        self.state = LifecycleState.FINALIZED
        return result

    def set_parameters(self, values: Mapping[str, object]) -> str | None:
        """Change parameters at runtime; return None, or why nothing was changed.

        Read-only parameters can only change while unconfigured; the values take effect
        at once for the others.
        """
        schema = self.schema()
        for name in values:
            spec = schema.spec(name)
            if spec is not None and spec.read_only and self.state not in (
                LifecycleState.UNKNOWN, LifecycleState.UNCONFIGURED
            ):
                return f"parameter '{name}' is read-only while the controller is configured"
        merged = {**self.raw_parameters, **values}
        try:
            params = schema.resolve(merged, f"controller '{self.name}'")
        except ParameterError as exc:
            return str(exc)
        self.raw_parameters = merged
        self.params = params
        self.on_parameters_changed()
        return None

    def assign_interfaces(
        self,
        command_interfaces: list[LoanedCommandInterface],
        state_interfaces: list[LoanedStateInterface],
    ) -> None:
        """Hand over the claimed interfaces, ordered as the configurations listed them."""
        self.command_interfaces = command_interfaces
        self.state_interfaces = state_interfaces

    def release_interfaces(self) -> None:
        """Forget the claimed interfaces."""
        self.command_interfaces = []
        self.state_interfaces = []

    def _hook(self, hook: str) -> CallbackReturn:
        try:
            result = getattr(self, hook)()
        except Exception as exc:  # a controller's bug is reported, never propagated
            return self._fail(f"{hook} raised {type(exc).__name__}: {exc}", CallbackReturn.ERROR)
        if not isinstance(result, CallbackReturn):
            return self._fail(f"{hook} returned {result!r}, not a CallbackReturn",
                              CallbackReturn.ERROR)
        return result

    def _fail(self, why: str, result: CallbackReturn = CallbackReturn.FAILURE) -> CallbackReturn:
        self.last_error = why
        self.logger.error(why)
        return result

    # what a controller type implements ------------------------------------------------------
    @abstractmethod
    def command_interface_configuration(self) -> InterfaceConfiguration:
        """Return the command interfaces to claim (valid once configured)."""

    @abstractmethod
    def state_interface_configuration(self) -> InterfaceConfiguration:
        """Return the state interfaces to read (valid once configured)."""

    @abstractmethod
    def update(self, time_s: float, period_s: float) -> ReturnType:
        """Compute and write commands for one cycle; `period_s` is the time since the last."""

    def on_init(self) -> CallbackReturn:
        """Declare what is needed; parameters are already checked."""
        return CallbackReturn.SUCCESS

    def on_configure(self) -> CallbackReturn:
        """Read the parameters into working form."""
        return CallbackReturn.SUCCESS

    def on_activate(self) -> CallbackReturn:
        """Take over the claimed interfaces."""
        return CallbackReturn.SUCCESS

    def on_deactivate(self) -> CallbackReturn:
        """Leave the hardware in a safe state."""
        return CallbackReturn.SUCCESS

    def on_cleanup(self) -> CallbackReturn:
        """Undo on_configure."""
        return CallbackReturn.SUCCESS

    def on_shutdown(self) -> CallbackReturn:
        """Release everything."""
        return CallbackReturn.SUCCESS

    def on_parameters_changed(self) -> None:
        """React to runtime parameter changes (`self.params` holds the new values)."""
        return None
