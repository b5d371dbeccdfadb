"""The controller manager: loads controllers, drives their lifecycle and runs the loop.

One `cycle(time_s, period_s)` is read (all hardware) → update (every active controller whose
rate is due) → write (all hardware). Whoever owns time calls it: the simulated world once per
manager period, or `WallClockDriver` for standalone use. A controller whose update returns ERROR
or raises is deactivated and reported in `failures`; the others run on. Service-style calls
(`load_controller`, `switch_controllers` …) may come from any thread: they take the same lock
as the loop, so a switch happens between two cycles, never inside one.
"""

from __future__ import annotations

import logging
import math
import threading
from collections import deque
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

from ar4sim.control.controller_types import ControllerTypes
from ar4sim.control.controllers.base import ControllerInterface
from ar4sim.control.errors import ControlError, InterfaceError, ParameterError
from ar4sim.control.hardware.plugins import HardwareFactory
from ar4sim.control.interfaces import InterfaceConfiguration, InterfaceConfigurationType
from ar4sim.control.lifecycle import LifecycleState
from ar4sim.control.parameter_files import fill_tf_prefix, read_parameter_file
from ar4sim.control.resource_manager import ResourceManager
from ar4sim.control.return_type import CallbackReturn, ReturnType

BEST_EFFORT = 1
STRICT = 2
AUTO = 3
FORCE_AUTO = 4
DEFAULT_UPDATE_RATE = 100
DEFAULT_SWITCH_TIMEOUT_S = 1.0

ParameterSource = Callable[[str], Mapping[str, object]]
"""Return the raw parameters given to the controller named by the argument."""


@dataclass
class ControllerRecord:
    """One loaded controller."""

    name: str
    type: str
    controller: ControllerInterface
    claimed: list[str] = field(default_factory=list)
    last_update_s: float | None = None

    @property
    def state(self) -> LifecycleState:
        """Return the controller's lifecycle state."""
        return self.controller.state


@dataclass(frozen=True)
class ControllerFailure:
    """A controller taken down by the loop, and why."""

    time_s: float
    name: str
    reason: str


@dataclass(frozen=True)
class CycleStatus:
    """What one cycle did: which controllers and hardware failed in it."""

    time_s: float
    failed_controllers: tuple[str, ...] = ()
    failed_hardware: tuple[str, ...] = ()

    @property
    def ok(self) -> bool:
        """Return True when nothing failed."""
        return not self.failed_controllers and not self.failed_hardware


@dataclass(frozen=True)
class SwitchResult:
    """The answer to a switch request."""

    ok: bool
    message: str


@dataclass
class _SwitchRequest:
    activate: list[str]
    deactivate: list[str]
    done: threading.Event = field(default_factory=threading.Event)
    result: SwitchResult | None = None


class ControllerManager:
    """ros2_control's controller manager, without the graph."""

    def __init__(
        self,
        robot_description: str = "",
        *,
        parameters: Mapping[str, object] | None = None,
        controller_parameters: ParameterSource | Mapping[str, Mapping[str, object]] | None = None,
        hardware: Mapping[str, HardwareFactory] | None = None,
        controller_types: ControllerTypes | None = None,
        namespace: str = "",
        logger: logging.Logger | None = None,
    ) -> None:
        self._lock = threading.RLock()
        self.parameters: dict[str, object] = dict(parameters or {})
        self.update_rate = self._read_update_rate()
        if callable(controller_parameters):
            self._param_source: ParameterSource = controller_parameters
        else:
            table = {k: dict(v) for k, v in (controller_parameters or {}).items()}
            self._param_source = lambda name: table.get(name, {})
        self._hardware = dict(hardware or {})
        self.types = controller_types or ControllerTypes()
        self.namespace = namespace.rstrip("/")
        self.logger = logger or logging.getLogger("ar4sim.control.controller_manager")
        self.resource_manager = ResourceManager()
        self._controllers: dict[str, ControllerRecord] = {}
        self._queued: list[_SwitchRequest] = []
        self.failures: deque[ControllerFailure] = deque(maxlen=100)
        self.on_failure: Callable[[ControllerFailure], None] | None = None
        self.cycles = 0
        self._next_due_s: float | None = None
        self._last_cycle_s: float | None = None
        if robot_description:
            self.load_robot_description(robot_description)

    def _read_update_rate(self) -> int:
        rate = self.parameters.get("update_rate", DEFAULT_UPDATE_RATE)
        if isinstance(rate, bool) or not isinstance(rate, int) or rate <= 0:
            raise ParameterError(
                f"controller_manager: 'update_rate' = {rate!r}: must be an integer > 0 (Hz)"
            )
        return rate

    @property
    def period_s(self) -> float:
        """Return the loop period, 1 / update_rate."""
        return 1.0 / self.update_rate

    @property
    def tf_prefix(self) -> str:
        """Return the first non-empty hardware tf_prefix ("" when none)."""
        for record in self.resource_manager.components():
            if record.info.tf_prefix:
                return record.info.tf_prefix
        return ""

    def load_robot_description(self, robot_description: str) -> None:
        """Build the hardware from the URDF (once), honouring hardware_components_initial_state."""
        initial: dict[str, LifecycleState] = {}
        for label, state in (("unconfigured", LifecycleState.UNCONFIGURED),
                             ("inactive", LifecycleState.INACTIVE)):
            names = self.parameters.get(f"hardware_components_initial_state.{label}", [])
            for name in names if isinstance(names, list) else []:
                initial[str(name)] = state
        with self._lock:
            self.resource_manager.load_description(robot_description, self._hardware, initial)

    # controllers ----------------------------------------------------------------------------
    def fully_qualified(self, name: str) -> str:
        """Return the node name a controller gets: `<manager namespace>/<name>`."""
        return f"{self.namespace}/{name}"

    def controller_parameters(self, name: str) -> dict[str, object]:
        """Return the raw parameters of controller `name`: source, params_file(s), tf_prefix."""
        values = dict(self._param_source(name))
        files = self.parameters.get(f"{name}.params_file", [])
        paths = [files] if isinstance(files, str) else files if isinstance(files, list) else []
        for path in paths:
            if path:
                values.update(read_parameter_file(str(path), self.fully_qualified(name)))
        return fill_tf_prefix(values, self.tf_prefix)

    def load_controller(self, name: str, controller_type: str | None = None) -> ControllerRecord:
        """Create controller `name` (type from the argument or `<name>.type`); return it."""
        with self._lock:
            if not name or "/" in name:
                raise ControlError(f"'{name}' is not a valid controller name (no '/', not empty)")
            if name in self._controllers:
                raise ControlError(f"a controller named '{name}' is already loaded")
            ctype = controller_type or self.parameters.get(f"{name}.type")
            if not ctype or not isinstance(ctype, str):
                raise ControlError(f"The 'type' param was not defined for '{name}'")
            controller = self.types.create(ctype)
            params = self.controller_parameters(name)
            rm = self.resource_manager
            result = controller.init(name, params, self.update_rate, rm.joint_limits,
                                     rm.robot_description)
            if result is not CallbackReturn.SUCCESS:
                raise ControlError(f"controller '{name}' ({ctype}) failed to initialise: "
                                   f"{controller.last_error or result.name}")
            record = ControllerRecord(name, ctype, controller)
            self._controllers[name] = record
            self.logger.info("Loaded controller '%s' of type '%s'", name, ctype)
            return record

    def configure_controller(self, name: str) -> None:
        """Configure controller `name`, re-reading its parameters; raise ControlError on failure."""
        with self._lock:
            record = self._record(name)
            if record.state not in (LifecycleState.UNCONFIGURED, LifecycleState.INACTIVE):
                raise ControlError(f"controller '{name}' is {record.state.label}; only an "
                                   "unconfigured or inactive controller can be configured")
            record.controller.raw_parameters = self.controller_parameters(name)
            result = record.controller.configure()
            if result is not CallbackReturn.SUCCESS:
                raise ControlError(f"controller '{name}' failed to configure: "
                                   f"{record.controller.last_error or result.name}")
            rate = record.controller.update_rate
            if rate > self.update_rate or self.update_rate % max(rate, 1):
                self.logger.warning("controller '%s' update_rate %d Hz is above or not a divisor "
                                    "of the manager's %d Hz", name, rate, self.update_rate)

    def unload_controller(self, name: str) -> None:
        """Remove controller `name` (not while active)."""
        with self._lock:
            record = self._record(name)
            if record.state is LifecycleState.ACTIVE:
                raise ControlError(f"controller '{name}' is active; deactivate it before "
                                   "unloading")
            if record.state is LifecycleState.INACTIVE:
                record.controller.cleanup()
            record.controller.shutdown()
            del self._controllers[name]
            self.logger.info("Unloaded controller '%s'", name)

    def controllers(self) -> list[ControllerRecord]:
        """Return the loaded controllers, in load order."""
        with self._lock:
            return list(self._controllers.values())

    def get(self, name: str) -> ControllerRecord:
        """Return the record of controller `name`."""
        with self._lock:
            return self._record(name)

    def _record(self, name: str) -> ControllerRecord:
        record = self._controllers.get(name)
        if record is None:
            raise ControlError(f"no controller named '{name}' is loaded; loaded: "
                               + (", ".join(self._controllers) or "(none)"))
        return record

    def required_interfaces(self, record: ControllerRecord) -> tuple[list[str], list[str]]:
        """Return the command and state interface names `record` needs, expanded."""
        rm = self.resource_manager
        if record.state not in (LifecycleState.INACTIVE, LifecycleState.ACTIVE):
            return [], []

        def expand(conf: InterfaceConfiguration, every: list[str]) -> list[str]:
            if conf.type is InterfaceConfigurationType.ALL:
                return every
            if conf.type is InterfaceConfigurationType.NONE:
                return []
            return list(conf.names)

        ctrl = record.controller
        return (expand(ctrl.command_interface_configuration(), rm.available_command_interfaces()),
                expand(ctrl.state_interface_configuration(), rm.available_state_interfaces()))

    # switching ------------------------------------------------------------------------------
    def switch_controllers(
        self,
        activate: list[str],
        deactivate: list[str],
        strictness: int = 0,
        activate_asap: bool = False,
        timeout_s: float = 0.0,
    ) -> SwitchResult:
        """Deactivate then activate controllers atomically between two cycles."""
        if strictness == 0:
            default = str(self.parameters.get("defaults.switch_controller.strictness",
                                              "best_effort"))
            strictness = STRICT if default.lower() == "strict" else BEST_EFFORT
        if strictness not in (BEST_EFFORT, STRICT, AUTO, FORCE_AUTO):
            return SwitchResult(False, f"strictness {strictness} is not valid; use "
                                       f"{BEST_EFFORT} (BEST_EFFORT) or {STRICT} (STRICT)")
        if not activate and not deactivate:
            return SwitchResult(True, "nothing to switch")
        with self._lock:
            checked = self._check_switch(list(activate), list(deactivate), strictness == STRICT)
            if isinstance(checked, SwitchResult):
                return checked
            to_activate, to_deactivate, notes = checked
            if not to_activate and not to_deactivate:
                return SwitchResult(False, "no valid controller to switch: " + "; ".join(notes))
            if not activate_asap:
                result = self._perform_switch(to_activate, to_deactivate)
                return self._with_notes(result, notes)
            request = _SwitchRequest(to_activate, to_deactivate)
            self._queued.append(request)
        wait = timeout_s if timeout_s > 0.0 else DEFAULT_SWITCH_TIMEOUT_S
        if not request.done.wait(wait):
            with self._lock:
                if request in self._queued:
                    self._queued.remove(request)
                    return SwitchResult(False, f"switch timed out after {wait:.3f} s: no control "
                                               "cycle ran (is the loop being driven?)")
        assert request.result is not None
        return self._with_notes(request.result, notes)

    @staticmethod
    def _with_notes(result: SwitchResult, notes: list[str]) -> SwitchResult:
        if not notes:
            return result
        return SwitchResult(result.ok, "; ".join([result.message, *notes]))

    def _check_switch(
        self, activate: list[str], deactivate: list[str], strict: bool
    ) -> tuple[list[str], list[str], list[str]] | SwitchResult:
        notes: list[str] = []

        def drop(why: str) -> SwitchResult | None:
            if strict:
                return SwitchResult(False, why)
            notes.append(why)
            return None

        keep_d: list[str] = []
        for name in deactivate:
            record = self._controllers.get(name)
            if record is None:
                why = f"cannot deactivate '{name}': no such controller"
            elif record.state is not LifecycleState.ACTIVE:
                why = f"cannot deactivate '{name}': it is {record.state.label}, not active"
            else:
                keep_d.append(name)
                continue
            if (res := drop(why)) is not None:
                return res
        claimed = {iface for rec in self._controllers.values()
                   if rec.state is LifecycleState.ACTIVE and rec.name not in keep_d
                   for iface in rec.claimed}
        rm = self.resource_manager
        keep_a: list[str] = []
        for name in activate:
            record = self._controllers.get(name)
            why = ""
            if record is None:
                why = f"cannot activate '{name}': no such controller"
            elif record.state is LifecycleState.ACTIVE and name not in keep_d:
                why = f"cannot activate '{name}': it is already active"
            elif record.state not in (LifecycleState.INACTIVE, LifecycleState.ACTIVE):
                why = f"cannot activate '{name}': it is {record.state.label} (configure it first)"
            else:
                commands, states = self.required_interfaces(record)
                missing = [c for c in commands if not rm.is_command_available(c)]
                missing += [s for s in states if not rm.is_state_available(s)]
                taken = [c for c in commands if c in claimed]
                if missing:
                    why = f"cannot activate '{name}': interfaces not available: {missing}"
                elif taken:
                    why = (f"cannot activate '{name}': command interfaces already claimed: "
                           f"{taken}")
                else:
                    keep_a.append(name)
                    claimed.update(commands)
                    continue
            if (res := drop(why)) is not None:
                return res
        return keep_a, keep_d, notes

    def _perform_switch(self, activate: list[str], deactivate: list[str]) -> SwitchResult:
        # a queued (activate_asap) request is checked again: it may be stale by now
        for name in deactivate:
            record = self._controllers.get(name)
            if record is not None and record.state is LifecycleState.ACTIVE:
                self._deactivate(record)
        failed: list[str] = []
        for name in activate:
            record = self._controllers.get(name)
            if record is None:
                failed.append(f"controller '{name}' was unloaded before the switch")
                continue
            if record.state is LifecycleState.ACTIVE:
                continue
            why = self._activate(record)
            if why:
                failed.append(why)
        if failed:
            return SwitchResult(False, "; ".join(failed))
        return SwitchResult(True, f"activated {activate}, deactivated {deactivate}")

    def _activate(self, record: ControllerRecord) -> str:
        rm = self.resource_manager
        commands, states = self.required_interfaces(record)
        loaned = []
        try:
            for name in commands:
                loaned.append(rm.claim_command_interface(name))
            state_loans = [rm.loan_state_interface(name) for name in states]
        except InterfaceError as exc:
            for handle in loaned:
                rm.release_command_interface(handle.name)
            return f"cannot activate '{record.name}': {exc}"
        record.controller.assign_interfaces(loaned, state_loans)
        record.claimed = list(commands)
        result = record.controller.activate()
        if result is not CallbackReturn.SUCCESS:
            self._release(record)
            record.controller.state = LifecycleState.INACTIVE
            return (f"controller '{record.name}' failed to activate: "
                    f"{record.controller.last_error or result.name}")
        record.last_update_s = None
        self.logger.info("Activated controller '%s'", record.name)
        return ""

    def _deactivate(self, record: ControllerRecord) -> None:
        record.controller.deactivate()
        self._release(record)

    def _release(self, record: ControllerRecord) -> None:
        for name in record.claimed:
            self.resource_manager.release_command_interface(name)
        record.claimed = []
        record.controller.release_interfaces()

    # loop -----------------------------------------------------------------------------------
    def cycle(self, time_s: float, period_s: float) -> CycleStatus:
        """Run read → update → write once at `time_s`; `period_s` is the time since the last."""
        with self._lock:
            if self._queued:
                for request in self._queued:
                    request.result = self._perform_switch(request.activate, request.deactivate)
                    request.done.set()
                self._queued.clear()
            rm = self.resource_manager
            failed_hw = rm.read(time_s, period_s)
            failed: list[str] = []
            manager_rate = self.update_rate
            for record in self._controllers.values():
                controller = record.controller
                if controller.state is not LifecycleState.ACTIVE:
                    continue
                rate = controller.update_rate
                if rate <= 0 or rate >= manager_rate:  # every cycle: the common case
                    last_s = record.last_update_s
                    ctrl_period = period_s if last_s is None else time_s - last_s
                else:
                    slower = self._slower_period(record, rate, time_s)
                    if slower is None:
                        continue
                    ctrl_period = slower
                try:
                    result = controller.update(time_s, ctrl_period)
                    why = "" if result is ReturnType.OK else f"update returned {result}"
                except Exception as exc:  # isolate: one controller's bug stops only it
                    why = f"update raised {type(exc).__name__}: {exc}"
                record.last_update_s = time_s
                if why:
                    self._fail(record, time_s, why)
                    failed.append(record.name)
            failed_hw += rm.write(time_s, period_s)
            if failed_hw:
                failed += self._stop_users_of(failed_hw, time_s)
            self.cycles += 1
            self._last_cycle_s = time_s
            if failed or failed_hw:
                return CycleStatus(time_s, tuple(failed), tuple(failed_hw))
            return CycleStatus(time_s)

    def _slower_period(self, record: ControllerRecord, rate: int, time_s: float) -> float | None:
        """Return the period of a controller slower than the loop when it is due, else None."""
        own_period = 1.0 / rate
        if record.last_update_s is None:
            return own_period
        elapsed = time_s - record.last_update_s
        # run on the tick closest to the controller's own period
        if elapsed + 0.5 * self.period_s < own_period:
            return None
        return elapsed

    def _fail(self, record: ControllerRecord, time_s: float, why: str) -> None:
        self.logger.error("controller '%s' deactivated: %s", record.name, why)
        try:
            self._deactivate(record)
        except Exception as exc:
            self.logger.error("controller '%s' on_deactivate raised %s", record.name, exc)
            self._release(record)
            record.controller.state = LifecycleState.INACTIVE
        failure = ControllerFailure(time_s, record.name, why)
        self.failures.append(failure)
        self._activate_fallbacks(record.name)
        if self.on_failure is not None:
            try:
                self.on_failure(failure)
            except Exception as exc:
                self.logger.debug("on_failure hook raised %s", exc)

    def _activate_fallbacks(self, name: str) -> None:
        """Activate the `<name>.fallback_controllers` that are inactive and can claim."""
        fallbacks = self.parameters.get(f"{name}.fallback_controllers", [])
        names = [str(f) for f in fallbacks] if isinstance(fallbacks, list) else []
        if not names:
            return
        checked = self._check_switch(names, [], strict=False)
        if isinstance(checked, SwitchResult):
            return
        activate, _, notes = checked
        for note in notes:
            self.logger.error("fallback of '%s': %s", name, note)
        if activate:
            result = self._perform_switch(activate, [])
            self.logger.warning("controller '%s' failed; fallback controllers %s: %s", name,
                                activate, result.message)

    def _stop_users_of(self, components: list[str], time_s: float) -> list[str]:
        rm = self.resource_manager
        for component in rm.components():
            if component.info.name in components:
                self.logger.error("hardware component '%s' failed and is now %s: %s",
                                  component.info.name, component.state.label,
                                  component.last_error)
        stopped = []
        for record in self._controllers.values():
            if record.state is not LifecycleState.ACTIVE:
                continue
            # as ros2_control: every controller using the component's interfaces, commands or
            # states (so the joint_state_broadcaster too), is deactivated
            states = [s.name for s in record.controller.state_interfaces]
            if any(rm.component_of_command(c) in components for c in record.claimed) or any(
                rm.component_of_state(s) in components for s in states
            ):
                self._fail(record, time_s, f"hardware failed: {components}")
                stopped.append(record.name)
        return stopped

    def advance(self, time_s: float) -> CycleStatus | None:
        """Run a cycle when `time_s` has reached the next period; return its status, or None."""
        if self._next_due_s is None:
            self._next_due_s = time_s
        if time_s + 1e-9 < self._next_due_s:
            return None
        last = self._last_cycle_s
        period = self.period_s if last is None else time_s - last
        # the next tick is one period after this one's due time, so rounding never drifts
        self._next_due_s += self.period_s * max(1, math.floor(
            (time_s - self._next_due_s) / self.period_s + 1e-9) + 1)
        return self.cycle(time_s, period)
