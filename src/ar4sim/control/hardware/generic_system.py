"""`mock_components/GenericSystem`: an in-memory system whose states follow its commands.

Parameters (from `<hardware><param>`): `position_state_following_offset` (added to the mirrored
position; with `custom_interface_with_following_offset` it goes to that interface instead),
`calculate_dynamics` (integrate velocity and acceleration commands instead of copying them),
`disable_commands` (states never follow commands), `mock_sensor_commands` (sensors get command
interfaces that their states mirror). Mimic joints follow their source joint.
"""

from __future__ import annotations

import math

from ar4sim.control.hardware.component import HardwareComponent
from ar4sim.control.hardware.info import ComponentInfo, HardwareInfo
from ar4sim.control.interfaces import (
    HW_IF_ACCELERATION,
    HW_IF_POSITION,
    HW_IF_VELOCITY,
    CommandInterface,
    StateInterface,
)
from ar4sim.control.return_type import CallbackReturn, ReturnType

_TRUE = ("true", "1", "yes", "on")


def _flag(params: dict[str, str], name: str) -> bool:
    return params.get(name, "false").strip().lower() in _TRUE


class GenericSystem(HardwareComponent):
    """The mock system ros2_control ships, for tests and for driving controllers without physics."""

    def __init__(self) -> None:
        super().__init__()
        self._states: dict[str, dict[str, StateInterface]] = {}
        self._commands: dict[str, dict[str, CommandInterface]] = {}
        self._offset = 0.0
        self._offset_interface = ""
        self._dynamics = False
        self._disabled = False

    def on_init(self, info: HardwareInfo) -> CallbackReturn:
        """Allocate one handle per described interface, states at their initial values."""
        super().on_init(info)
        params = info.hardware_parameters
        try:
            self._offset = float(params.get("position_state_following_offset", "0") or 0.0)
        except ValueError:
            return CallbackReturn.ERROR
        self._offset_interface = params.get("custom_interface_with_following_offset", "")
        self._dynamics = _flag(params, "calculate_dynamics")
        self._disabled = _flag(params, "disable_commands")
        components: list[ComponentInfo] = [*info.joints, *info.gpios, *info.sensors]
        mock_sensors = _flag(params, "mock_sensor_commands")
        for comp in components:
            states = self._states.setdefault(comp.name, {})
            for s in comp.state_interfaces:
                init = 0.0 if math.isnan(s.initial_value) else s.initial_value
                states[s.name] = StateInterface(comp.name, s.name, init)
            commands = self._commands.setdefault(comp.name, {})
            cmd_infos = list(comp.command_interfaces)
            if comp.type == "sensor" and mock_sensors:
                cmd_infos = list(comp.state_interfaces)
            for c in cmd_infos:
                commands[c.name] = CommandInterface(comp.name, c.name, c.initial_value)
        if self._offset_interface and not any(
            self._offset_interface in s for s in self._states.values()
        ):
            return CallbackReturn.ERROR
        return CallbackReturn.SUCCESS

    def export_state_interfaces(self) -> list[StateInterface]:
        """Return every state handle."""
        return [h for states in self._states.values() for h in states.values()]

    def export_command_interfaces(self) -> list[CommandInterface]:
        """Return every command handle."""
        return [h for cmds in self._commands.values() for h in cmds.values()]

    def read(self, time_s: float, period_s: float) -> ReturnType:
        """Let the states follow the commands (or integrate them), then the mimic joints."""
        if not self._disabled:
            for name, commands in self._commands.items():
                states = self._states[name]
                if self._dynamics and name in {j.name for j in self.info.joints}:
                    self._integrate(states, commands, period_s)
                    continue
                for iface, cmd in commands.items():
                    value = cmd.get_value()
                    if math.isnan(value):
                        continue
                    if iface == HW_IF_POSITION and self._offset != 0.0:
                        if self._offset_interface:
                            target = states.get(self._offset_interface)
                            if target is not None:
                                target.set_value(value + self._offset)
                            if iface in states:
                                states[iface].set_value(value)
                            continue
                        value += self._offset
                    if iface in states:
                        states[iface].set_value(value)
        self._follow_mimics()
        return ReturnType.OK

    def write(self, time_s: float, period_s: float) -> ReturnType:
        """Do nothing: the commands are already in memory, `read` mirrors them."""
        return ReturnType.OK

    def _integrate(
        self,
        states: dict[str, StateInterface],
        commands: dict[str, CommandInterface],
        period_s: float,
    ) -> None:
        pos = states.get(HW_IF_POSITION)
        vel = states.get(HW_IF_VELOCITY)
        acc = states.get(HW_IF_ACCELERATION)
        cmd = {i: c.get_value() for i, c in commands.items() if not math.isnan(c.get_value())}
        if HW_IF_POSITION in cmd and pos is not None:
            old = pos.get_value()
            pos.set_value(cmd[HW_IF_POSITION])
            if vel is not None and period_s > 0.0:
                vel.set_value((cmd[HW_IF_POSITION] - old) / period_s)
        elif HW_IF_VELOCITY in cmd:
            if vel is not None:
                vel.set_value(cmd[HW_IF_VELOCITY])
            if pos is not None:
                pos.set_value(pos.get_value() + cmd[HW_IF_VELOCITY] * period_s)
        elif HW_IF_ACCELERATION in cmd and vel is not None:
            if acc is not None:
                acc.set_value(cmd[HW_IF_ACCELERATION])
            v = vel.get_value() + cmd[HW_IF_ACCELERATION] * period_s
            vel.set_value(v)
            if pos is not None:
                pos.set_value(pos.get_value() + v * period_s)

    def _follow_mimics(self) -> None:
        joints = self.info.joints
        for mimic in self.info.mimic_joints:
            src = self._states[joints[mimic.mimicked_joint_index].name]
            dst = self._states[joints[mimic.joint_index].name]
            for iface, handle in dst.items():
                if iface not in src:
                    continue
                value = mimic.multiplier * src[iface].get_value()
                if iface == HW_IF_POSITION:
                    value += mimic.offset
                handle.set_value(value)
