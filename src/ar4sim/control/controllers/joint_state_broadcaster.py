"""`joint_state_broadcaster/JointStateBroadcaster`: publish every joint's state each cycle.

It claims no command interface. Each cycle it takes the state values and tells `on_state`; the
graph side then reads the `/joint_states` sample (position, velocity and effort per joint, NaN
where an interface is missing) and the `/dynamic_joint_states` sample (every state interface of
every component it reads), each built only when read, so a topic nobody subscribes to costs
nothing.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

from ar4sim.control.controllers.base import ControllerInterface
from ar4sim.control.interfaces import (
    HW_IF_EFFORT,
    HW_IF_POSITION,
    HW_IF_VELOCITY,
    InterfaceConfiguration,
)
from ar4sim.control.parameters import ParameterSchema, ParameterSpec
from ar4sim.control.return_type import CallbackReturn, ReturnType


@dataclass(frozen=True)
class JointStateSample:
    """One sensor_msgs/JointState."""

    stamp_s: float
    frame_id: str
    name: list[str]
    position: list[float]
    velocity: list[float]
    effort: list[float]


@dataclass(frozen=True)
class DynamicJointStateSample:
    """One control_msgs/DynamicJointState: interface names and values per joint."""

    stamp_s: float
    frame_id: str
    joint_names: list[str]
    interface_names: list[list[str]]
    values: list[list[float]]


# field index lists, dynamic rows, dynamic joint names, dynamic interface names (activation)
_Slots = tuple[tuple[list[int], list[int], list[int]], list[list[int]], list[str], list[list[str]]]
# stamp, values, (names, extra joint count, frame, dynamic flag) of the parameters, slots
_Taken = tuple[float, list[float], tuple[list[str], int, str, bool], _Slots]


class JointStateBroadcaster(ControllerInterface):
    """Reads state interfaces and reports them as joint states."""

    PARAMETERS = ParameterSchema(
        [
            ParameterSpec("use_local_topics", "bool", False, "publish under ~/ instead of /"),
            ParameterSpec("joints", "string_array", [], "joints to publish (with interfaces)"),
            ParameterSpec("interfaces", "string_array", [], "interfaces to publish (with joints)"),
            ParameterSpec("extra_joints", "string_array", [], "names published with zeros"),
            ParameterSpec("map_interface_to_joint_state.position", "string", HW_IF_POSITION,
                          "interface shown as position"),
            ParameterSpec("map_interface_to_joint_state.velocity", "string", HW_IF_VELOCITY,
                          "interface shown as velocity"),
            ParameterSpec("map_interface_to_joint_state.effort", "string", HW_IF_EFFORT,
                          "interface shown as effort"),
            ParameterSpec("use_urdf_to_filter", "bool", True,
                          "without `joints`, publish only the URDF's moving joints"),
            ParameterSpec("frame_id", "string", "base_link", "header.frame_id"),
            ParameterSpec("publish_dynamic_joint_states", "bool", True,
                          "also publish dynamic_joint_states"),
        ]
    )

    def __init__(self) -> None:
        super().__init__()
        # The last cycle's raw values; the samples are built from them when first asked for,
        # so a cycle nobody listens to costs a copy of the values and no messages.
        self._taken: _Taken | None = None
        # Each sample with the values it was built from: a reader in another thread never
        # keeps a sample of an older cycle.
        self._joint_state: tuple[_Taken, JointStateSample] | None = None
        self._dynamic_joint_state: tuple[_Taken, DynamicJointStateSample] | None = None
        self.on_state: Callable[[], None] | None = None
        """Called after each cycle (the graph side reads the samples it publishes); must not
        block."""
        self._names: list[str] = []
        self._slots_by_joint: list[dict[int, int]] = []
        self._dyn_names: list[str] = []
        self._dyn_ifaces: list[list[str]] = []
        self._dyn_slots: list[tuple[int, int]] = []
        # Built at activation for the loop: per published field, the index of each joint's
        # value in the state values (the index past the end reads NaN), and per dynamic row
        # the indices of its values.
        self._slots: _Slots = (([], [], []), [], [], [])
        self._layout_key: object = None
        self._layout: tuple[list[str], int, str, bool] = ([], 0, "", False)

    def _by_interfaces(self) -> bool:
        return bool(self.params.strings("joints")) and bool(self.params.strings("interfaces"))

    def command_interface_configuration(self) -> InterfaceConfiguration:
        """Claim nothing."""
        return InterfaceConfiguration.none()

    def state_interface_configuration(self) -> InterfaceConfiguration:
        """Read joints × interfaces when both are given, otherwise every state interface."""
        if self._by_interfaces():
            return InterfaceConfiguration.individual(
                [f"{j}/{i}" for j in self.params.strings("joints")
                 for i in self.params.strings("interfaces")]
            )
        return InterfaceConfiguration.all()

    def on_activate(self) -> CallbackReturn:
        """Work out the published joints, their order, and where each value comes from."""
        # field index (0 position, 1 velocity, 2 effort) → interface shown in that field
        shown: dict[int, str] = {
            0: self.params.text("map_interface_to_joint_state.position"),
            1: self.params.text("map_interface_to_joint_state.velocity"),
            2: self.params.text("map_interface_to_joint_state.effort"),
        }
        listed = self.params.strings("interfaces") if self._by_interfaces() else []
        for standard, field_index in ((HW_IF_POSITION, 0), (HW_IF_VELOCITY, 1),
                                      (HW_IF_EFFORT, 2)):
            if standard in listed:
                shown[field_index] = standard
        per_joint: dict[str, dict[int, int]] = {}
        self._dyn_names, self._dyn_ifaces, self._dyn_slots = [], [], []
        for k, state in enumerate(self.state_interfaces):
            joint = state.prefix_name
            if joint not in self._dyn_names:
                self._dyn_names.append(joint)
                self._dyn_ifaces.append([])
            row = self._dyn_names.index(joint)
            self._dyn_ifaces[row].append(state.interface_name)
            self._dyn_slots.append((row, len(self._dyn_ifaces[row]) - 1))
            for field_index, iface in shown.items():
                if iface == state.interface_name:
                    per_joint.setdefault(joint, {})[field_index] = k
        if self.params.strings("joints"):
            names = [j for j in self.params.strings("joints") if j in per_joint]
        else:
            names = list(per_joint)
            moving = {n for n, lim in self.joint_limits.items() if lim.type != "fixed"}
            if self.params.flag("use_urdf_to_filter") and self.joint_limits:
                # urdfdom keeps joints in a name-keyed map, so "URDF order" is sorted by name
                names = sorted(n for n in names if n in moving)
        self._names = names
        self._slots_by_joint = [per_joint[n] for n in names]
        missing = len(self.state_interfaces)
        by_field = [[slots.get(field_index, missing) for slots in self._slots_by_joint]
                    for field_index in range(3)]
        dyn_rows: list[list[int]] = [[] for _ in self._dyn_ifaces]
        for k, (row, _col) in enumerate(self._dyn_slots):
            dyn_rows[row].append(k)
        self._slots = ((by_field[0], by_field[1], by_field[2]), dyn_rows, self._dyn_names,
                       self._dyn_ifaces)
        self._layout_key = None
        return CallbackReturn.SUCCESS

    def _current_layout(self) -> tuple[list[str], int, str, bool]:
        """Return names, extra joint count, frame and the dynamic flag of the parameters now."""
        if self._layout_key is not self.params:
            extra = self.params.strings("extra_joints")
            self._layout = (self.joint_names, len(extra), self.params.text("frame_id"),
                            self.params.flag("publish_dynamic_joint_states"))
            self._layout_key = self.params
        return self._layout

    @property
    def joint_names(self) -> list[str]:
        """Return the names `/joint_states` carries, extra joints included."""
        return [*self._names, *self.params.strings("extra_joints")]

    @property
    def joint_state(self) -> JointStateSample | None:
        """Return the last cycle's `/joint_states` sample (None before the first cycle)."""
        taken, built = self._taken, self._joint_state
        if taken is None:
            return None
        if built is not None and built[0] is taken:
            return built[1]
        time_s, values, (names, extra, frame, _dynamic), (by_field, _, _, _) = taken
        zeros = [0.0] * extra
        position, velocity, effort = ([values[k] for k in slots] + zeros for slots in by_field)
        sample = JointStateSample(time_s, frame, list(names), position, velocity, effort)
        self._joint_state = (taken, sample)
        return sample

    @property
    def dynamic_joint_state(self) -> DynamicJointStateSample | None:
        """Return the last cycle's `/dynamic_joint_states` sample (None when not published)."""
        taken, built = self._taken, self._dynamic_joint_state
        if taken is None or not taken[2][3]:
            return None
        if built is not None and built[0] is taken:
            return built[1]
        time_s, values, (_names, _extra, frame, _dynamic), (_, dyn_rows, joints, ifaces) = taken
        rows = [[values[k] for k in row] for row in dyn_rows]
        sample = DynamicJointStateSample(time_s, frame, list(joints), [list(i) for i in ifaces],
                                         rows)
        self._dynamic_joint_state = (taken, sample)
        return sample

    def update(self, time_s: float, period_s: float) -> ReturnType:
        """Take this cycle's state values; the joint-state samples are built from them."""
        values = [s.get_value() for s in self.state_interfaces]
        values.append(math.nan)  # what a joint without the field's interface reads
        self._taken = (time_s, values, self._current_layout(), self._slots)
        if self.on_state is not None:
            try:
                self.on_state()
            except Exception as exc:  # publishing is best effort, the loop goes on
                self.logger.debug("joint state hook failed: %s", exc)
        return ReturnType.OK
