"""The resource manager: owns the hardware components, their interfaces and who claimed what.

It builds components from the robot description's `<ros2_control>` tags, moves them through their
lifecycle, lends interfaces to controllers (a command interface to at most one), and runs the
`read` and `write` halves of the loop, clamping position commands into the described min/max.
"""

from __future__ import annotations

import threading
from collections.abc import Mapping
from dataclasses import dataclass, field

from ar4sim.control.errors import ControlError, DescriptionError, InterfaceError
from ar4sim.control.hardware.component import HardwareComponent
from ar4sim.control.hardware.component_parser import (
    JointLimits,
    parse_control_resources,
    parse_joint_limits,
)
from ar4sim.control.hardware.info import HardwareInfo
from ar4sim.control.hardware.plugins import HardwareFactory, builtin_hardware, create_component
from ar4sim.control.interfaces import (
    CommandInterface,
    LoanedCommandInterface,
    LoanedStateInterface,
    StateInterface,
)
from ar4sim.control.lifecycle import LifecycleState
from ar4sim.control.return_type import CallbackReturn, ReturnType


@dataclass
class ComponentRecord:
    """One hardware component with its lifecycle state and the names of what it exports."""

    info: HardwareInfo
    component: HardwareComponent
    state: LifecycleState = LifecycleState.UNCONFIGURED
    state_interfaces: list[str] = field(default_factory=list)
    command_interfaces: list[str] = field(default_factory=list)
    last_error: str = ""


def _call_hook(component: HardwareComponent, hook: str) -> tuple[bool, str]:
    try:
        result = getattr(component, hook)()
    except Exception as exc:  # a component's bug must not take the manager down
        return False, f"{hook} raised {type(exc).__name__}: {exc}"
    if result is not CallbackReturn.SUCCESS:
        return False, f"{hook} returned {getattr(result, 'name', result)}" + _reason(component)
    return True, ""


def _reason(component: HardwareComponent) -> str:
    """Return ': <why>' when the component says why it failed (its `last_error`), else ''."""
    why = getattr(component, "last_error", "")
    return f": {why}" if isinstance(why, str) and why else ""


class ResourceManager:
    """Hardware components and interfaces of one controller manager."""

    def __init__(
        self,
        robot_description: str = "",
        hardware: Mapping[str, HardwareFactory] | None = None,
        initial_states: Mapping[str, LifecycleState] | None = None,
    ) -> None:
        self._lock = threading.RLock()
        self._records: dict[str, ComponentRecord] = {}
        self._state: dict[str, StateInterface] = {}
        self._command: dict[str, CommandInterface] = {}
        self._owner: dict[str, str] = {}
        self._claimed: set[str] = set()
        self._limits: list[tuple[CommandInterface, float, float]] = []
        self.joint_limits: dict[str, JointLimits] = {}
        self.robot_description = ""
        if robot_description:
            self.load_description(robot_description, hardware, initial_states)

    def load_description(
        self,
        robot_description: str,
        hardware: Mapping[str, HardwareFactory] | None = None,
        initial_states: Mapping[str, LifecycleState] | None = None,
    ) -> None:
        """Build, initialise and bring up every component the URDF describes (once only)."""
        with self._lock:
            if self.robot_description:
                raise ControlError("the robot description is already loaded; reloading is not "
                                   "supported")
            factories = dict(builtin_hardware())
            factories.update(hardware or {})
            infos = parse_control_resources(robot_description)
            self.joint_limits = parse_joint_limits(robot_description)
            try:
                for info in infos:
                    self._add(info, create_component(info.plugin_name, factories))
            except Exception:
                # the description is refused as a whole: release what was already built (an
                # open serial port, a running arm) instead of leaving it half up
                self._discard_all()
                raise
            self.robot_description = robot_description
            wanted = dict(initial_states or {})
            for name in self._records:
                target = wanted.get(name, LifecycleState.ACTIVE)
                if target is not LifecycleState.UNCONFIGURED:
                    self.set_component_state(name, target)

    def _discard_all(self) -> None:
        for record in self._records.values():
            _call_hook(record.component, "on_shutdown")
        self._records.clear()
        self._state.clear()
        self._command.clear()
        self._owner.clear()
        self._limits.clear()

    def add_component(self, info: HardwareInfo, component: HardwareComponent,
                      state: LifecycleState = LifecycleState.ACTIVE) -> None:
        """Add a component built elsewhere and bring it to `state`."""
        with self._lock:
            self._add(info, component)
            if state is not LifecycleState.UNCONFIGURED:
                self.set_component_state(info.name, state)

    def _add(self, info: HardwareInfo, component: HardwareComponent) -> None:
        if info.name in self._records:
            raise DescriptionError(f"hardware component '{info.name}' exists already")
        ok, why = _call_hook_init(component, info)
        if not ok:
            raise DescriptionError(f"hardware component '{info.name}' ({info.plugin_name}): {why}")
        record = ComponentRecord(info, component)
        for handle in component.export_state_interfaces():
            if handle.name in self._state:
                first = self._owner_of_state(handle.name)
                raise InterfaceError(
                    f"state interface '{handle.name}' exported twice ('{first}', '{info.name}')"
                )
            self._state[handle.name] = handle
            record.state_interfaces.append(handle.name)
        for command in component.export_command_interfaces():
            if command.name in self._command:
                raise InterfaceError(f"command interface '{command.name}' exported twice")
            self._command[command.name] = command
            self._owner[command.name] = info.name
            record.command_interfaces.append(command.name)
        for name, (lo, hi) in component.command_limits().items():
            if name in self._command:
                self._limits.append((self._command[name], lo, hi))
        self._records[info.name] = record

    def _owner_of_state(self, name: str) -> str:
        for rec in self._records.values():
            if name in rec.state_interfaces:
                return rec.info.name
        return "?"

    # lifecycle -----------------------------------------------------------------------------
    def set_component_state(self, name: str, target: LifecycleState) -> LifecycleState:
        """Walk component `name` through its transitions to `target`; return the state reached."""
        with self._lock:
            record = self._records.get(name)
            if record is None:
                raise ControlError(f"no hardware component '{name}'; components: "
                                   + (", ".join(self._records) or "(none)"))
            path: dict[tuple[LifecycleState, LifecycleState], tuple[str, LifecycleState]] = {
                (LifecycleState.UNCONFIGURED, LifecycleState.INACTIVE): ("on_configure",
                                                                          LifecycleState.INACTIVE),
                (LifecycleState.INACTIVE, LifecycleState.ACTIVE): ("on_activate",
                                                                    LifecycleState.ACTIVE),
                (LifecycleState.ACTIVE, LifecycleState.INACTIVE): ("on_deactivate",
                                                                    LifecycleState.INACTIVE),
                (LifecycleState.INACTIVE, LifecycleState.UNCONFIGURED): (
                    "on_cleanup", LifecycleState.UNCONFIGURED),
            }
            order = [LifecycleState.UNCONFIGURED, LifecycleState.INACTIVE, LifecycleState.ACTIVE]
            if target is LifecycleState.FINALIZED:
                while record.state is not LifecycleState.UNCONFIGURED:
                    before = record.state
                    self.set_component_state(name, order[order.index(before) - 1])
                    if record.state is before:
                        return record.state
                _call_hook(record.component, "on_shutdown")
                record.state = LifecycleState.FINALIZED
                return record.state
            if target not in order or record.state not in order:
                return record.state
            while record.state is not target:
                i = order.index(record.state)
                nxt = order[i + 1] if order.index(target) > i else order[i - 1]
                hook, reached = path[(record.state, nxt)]
                ok, why = _call_hook(record.component, hook)
                if not ok:
                    record.last_error = why
                    break
                record.state = reached
            return record.state

    # interfaces ----------------------------------------------------------------------------
    def _available(self, name: str, command: bool) -> bool:
        owner = self._owner.get(name) if command else None
        if command:
            record = self._records.get(owner or "")
            return record is not None and record.state is LifecycleState.ACTIVE
        for rec in self._records.values():
            if name in rec.state_interfaces:
                return rec.state in (LifecycleState.INACTIVE, LifecycleState.ACTIVE)
        return False

    def state_interface_names(self) -> list[str]:
        """Return every state interface name, in export order."""
        return list(self._state)

    def command_interface_names(self) -> list[str]:
        """Return every command interface name, in export order."""
        return list(self._command)

    def available_state_interfaces(self) -> list[str]:
        """Return the state interfaces of inactive or active components."""
        return [n for n in self._state if self._available(n, command=False)]

    def available_command_interfaces(self) -> list[str]:
        """Return the command interfaces of active components."""
        return [n for n in self._command if self._available(n, command=True)]

    def is_state_available(self, name: str) -> bool:
        """Return True when state interface `name` exists and may be read."""
        return name in self._state and self._available(name, command=False)

    def is_command_available(self, name: str) -> bool:
        """Return True when command interface `name` exists and its component is active."""
        return name in self._command and self._available(name, command=True)

    def is_claimed(self, name: str) -> bool:
        """Return True when command interface `name` is lent to a controller."""
        return name in self._claimed

    def claim_command_interface(self, name: str) -> LoanedCommandInterface:
        """Lend command interface `name` exclusively; raise InterfaceError when impossible."""
        with self._lock:
            if name not in self._command:
                raise InterfaceError(f"no command interface '{name}'; available: "
                                     + ", ".join(self._command))
            if not self._available(name, command=True):
                raise InterfaceError(f"command interface '{name}' is not available (its hardware "
                                     "component is not active)")
            if name in self._claimed:
                raise InterfaceError(f"command interface '{name}' is already claimed")
            self._claimed.add(name)
            return LoanedCommandInterface(self._command[name])

    def release_command_interface(self, name: str) -> None:
        """Take command interface `name` back."""
        with self._lock:
            self._claimed.discard(name)

    def loan_state_interface(self, name: str) -> LoanedStateInterface:
        """Lend state interface `name` (shared); raise InterfaceError when it does not exist."""
        if name not in self._state:
            raise InterfaceError(f"no state interface '{name}'; available: "
                                 + ", ".join(self._state))
        return LoanedStateInterface(self._state[name])

    def command_value(self, name: str) -> float:
        """Return the value last written to command interface `name` (for inspection)."""
        if name not in self._command:
            raise InterfaceError(f"no command interface '{name}'; available: "
                                 + ", ".join(self._command))
        return self._command[name].get_value()

    def components(self) -> list[ComponentRecord]:
        """Return the component records, in description order."""
        return list(self._records.values())

    def component_of_state(self, name: str) -> str:
        """Return the name of the component that exports state interface `name`."""
        for rec in self._records.values():
            if name in rec.state_interfaces:
                return rec.info.name
        return ""

    def component_of_command(self, name: str) -> str:
        """Return the name of the component that exports command interface `name`."""
        return self._owner.get(name, "")

    # loop ----------------------------------------------------------------------------------
    def read(self, time_s: float, period_s: float) -> list[str]:
        """Run `read` on every configured component; return the names of those that failed."""
        return self._run("read", time_s, period_s)

    def write(self, time_s: float, period_s: float) -> list[str]:
        """Clamp position commands into their limits, then run `write` on active components."""
        for handle, lo, hi in self._limits:
            value = handle.get_value()
            if value < lo or value > hi:  # never true for NaN, which stays
                handle.set_value(min(max(value, lo), hi))
        return self._run("write", time_s, period_s)

    def _run(self, what: str, time_s: float, period_s: float) -> list[str]:
        failed: list[str] = []
        allowed = _WRITES_IN if what == "write" else _READS_IN
        for record in self._records.values():
            if record.state not in allowed:
                continue
            raised = ""
            try:
                result = getattr(record.component, what)(time_s, period_s)
            except Exception as exc:  # the loop goes on; the component is taken down
                result = ReturnType.ERROR
                raised = f"{what} raised {type(exc).__name__}: {exc}"
            if result is not ReturnType.OK:
                # the component's own word on why (`last_error`), if it keeps one
                said = _reason(record.component).removeprefix(": ")
                record.last_error = raised or said or f"{what} returned {result}"
                # as ros2_control: on_error runs; SUCCESS leaves the component unconfigured
                # (recoverable by activating it again), anything else finalizes it
                ok, why = _call_hook(record.component, "on_error")
                record.state = LifecycleState.UNCONFIGURED if ok else LifecycleState.FINALIZED
                if not ok:
                    record.last_error += f"; {why}"
                failed.append(record.info.name)
        return failed


# The lifecycle states in which components are read, and written.
_READS_IN = (LifecycleState.INACTIVE, LifecycleState.ACTIVE)
_WRITES_IN = (LifecycleState.ACTIVE,)


def _call_hook_init(component: HardwareComponent, info: HardwareInfo) -> tuple[bool, str]:
    try:
        result = component.on_init(info)
    except Exception as exc:
        return False, f"on_init raised {type(exc).__name__}: {exc}"
    if result is not CallbackReturn.SUCCESS:
        return False, f"on_init returned {getattr(result, 'name', result)}" + _reason(component)
    return True, ""
