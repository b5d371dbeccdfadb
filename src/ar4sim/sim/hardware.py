"""Hardware components backed by the MuJoCo world, one per `<ros2_control>` block.

They stand in for gz_ros2_control's GazeboSimSystem and the AR4 gripper's simulation system.

A joint with a MuJoCo servo in the robot's model (the description adds them) gets its position
command (else its velocity command) as the servo's set-point. A position servo given a velocity
command too gets it as the damping term's reference: a PD servo's force kp·(u − q) − kv·q̇ with
the set-point u = p + (kv/kp)·v is kp·(p − q) + kv·(v − q̇), so a moving reference is followed
without the servo's lag of kv/kp seconds × velocity. A joint without one is driven the
way Gazebo's joint velocity command works: each physics step its velocity is set to the velocity
command plus a correction towards the position command, clamped to the URDF velocity limit and
never past the position limits. Position commands are clamped to the `min`/`max` params of the
command interface and the URDF limits. A mimic joint follows its source (multiplier · source +
offset), through the model's equality constraint where there is one. An effort command is
applied as a generalised force. This module and the World are the only code
that touches `MjData`; the components touch it only from inside the world's step.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ar4sim.control.hardware.component import HardwareComponent
from ar4sim.control.hardware.component_parser import JointLimits
from ar4sim.control.hardware.info import HardwareInfo
from ar4sim.control.interfaces import (
    HW_IF_EFFORT,
    HW_IF_POSITION,
    HW_IF_VELOCITY,
    CommandInterface,
    StateInterface,
)
from ar4sim.control.return_type import CallbackReturn, ReturnType
from ar4sim.sim.world import HookHandle, HookStage, World

if TYPE_CHECKING:
    from ar4sim.control.hardware.plugins import HardwareFactory

GAZEBO_SIM_SYSTEM = "gz_ros2_control/GazeboSimSystem"
# The gripper's simulation plugin, under the names the AR4 descriptions give it.
GRIPPER_SIM_SYSTEMS = ("annin_ar4_gazebo/ARGripperGazeboSystem", "ARGripperGazeboSystem")
# Position error is closed over this time constant (s): a little longer than one 60 Hz control
# period, so a trajectory sampled at that rate is followed without overshoot.
POSITION_TIME_CONSTANT_S = 0.02
_SUPPORTED_COMMANDS = (HW_IF_POSITION, HW_IF_VELOCITY, HW_IF_EFFORT)
_SUPPORTED_STATES = (HW_IF_POSITION, HW_IF_VELOCITY, HW_IF_EFFORT)


@dataclass
class _Joint:
    """One simulated joint: its handles, limits and MuJoCo addresses."""

    name: str
    lower: float
    upper: float
    max_velocity: float
    states: dict[str, StateInterface]
    commands: dict[str, CommandInterface]
    mimic_of: int = -1
    multiplier: float = 1.0
    offset: float = 0.0
    qpos: int = -1
    dof: int = -1
    # The joint's MuJoCo servo, where the robot's model has one (-1: driven by velocity).
    actuator: int = -1
    # kv/kp of a position servo (s): how far ahead of the position the velocity command puts
    # the set-point (0: a velocity servo, or no servo).
    servo_lead_s: float = 0.0
    # A mimic joint held by an equality constraint of the model needs no driving.
    constrained: bool = False
    # The handles, looked up once: the loop runs 60+ times a second per robot.
    position_state: StateInterface | None = None
    velocity_state: StateInterface | None = None
    effort_state: StateInterface | None = None
    position_command: CommandInterface | None = None
    velocity_command: CommandInterface | None = None
    effort_command: CommandInterface | None = None
    # Command values copied at `write`, applied every physics step until the next write.
    position_target: float = math.nan
    velocity_target: float = math.nan
    effort_target: float = math.nan


class MujocoSystem(HardwareComponent):
    """A ros2_control system whose joints are joints of a robot in the MuJoCo world.

    `joint_prefix` is put in front of each URDF joint name to find the MuJoCo joint (the robot's
    model scope); `joint_limits` are the URDF limits (`parse_joint_limits`).
    """

    def __init__(
        self,
        world: World,
        joint_limits: Mapping[str, JointLimits],
        joint_prefix: str = "",
        position_time_constant_s: float = POSITION_TIME_CONSTANT_S,
    ) -> None:
        super().__init__()
        self._world = world
        self._limits = dict(joint_limits)
        self._prefix = joint_prefix
        self._tau = position_time_constant_s
        self._joints: list[_Joint] = []
        self._generation = -1
        self._qpos = self._qvel = self._ctrl = np.zeros(0)
        self._qfrc_actuator = self._qfrc_applied = np.zeros(0)
        # What `read` takes from the world's arrays (only this arm's part of them) and where
        # each state's value lands in what it took.
        self._qpos_take: _Take = slice(0, 0)
        self._qvel_take: _Take = slice(0, 0)
        self._effort_take: _Take = slice(0, 0)
        self._position_reads: _Reads = []
        self._velocity_reads: _Reads = []
        self._effort_reads: _Reads = []
        self._servo_writes: list[tuple[int, CommandInterface | None, CommandInterface | None,
                                       float, float, float, float]] = []
        self._driven: list[_Joint] = []
        self._hook: HookHandle | None = None
        self.last_error = ""

    # -- lifecycle ----------------------------------------------------------------------
    def on_init(self, info: HardwareInfo) -> CallbackReturn:
        """Allocate the declared interfaces; refuse ones the simulation cannot provide."""
        super().on_init(info)
        joints: list[_Joint] = []
        for joint in info.joints:
            urdf = self._limits.get(joint.name)
            lower, upper = -math.inf, math.inf
            max_velocity = math.inf
            if urdf is not None:
                if urdf.has_position_limits:
                    lower, upper = urdf.lower, urdf.upper
                if urdf.velocity > 0:
                    max_velocity = urdf.velocity
            states: dict[str, StateInterface] = {}
            for s in joint.state_interfaces:
                if s.name not in _SUPPORTED_STATES:
                    self.last_error = (
                        f"joint '{joint.name}': state interface '{s.name}' is not simulated; "
                        f"valid: {', '.join(_SUPPORTED_STATES)}"
                    )
                    return CallbackReturn.ERROR
                init = 0.0 if math.isnan(s.initial_value) else s.initial_value
                states[s.name] = StateInterface(joint.name, s.name, init)
            commands: dict[str, CommandInterface] = {}
            for c in joint.command_interfaces:
                if c.name not in _SUPPORTED_COMMANDS:
                    self.last_error = (
                        f"joint '{joint.name}': command interface '{c.name}' is not simulated; "
                        f"valid: {', '.join(_SUPPORTED_COMMANDS)}"
                    )
                    return CallbackReturn.ERROR
                commands[c.name] = CommandInterface(joint.name, c.name, c.initial_value)
                if c.name == HW_IF_POSITION:
                    lower, upper = max(lower, c.min), min(upper, c.max)
            joints.append(_Joint(
                joint.name, lower, upper, max_velocity, states, commands,
                position_state=states.get(HW_IF_POSITION),
                velocity_state=states.get(HW_IF_VELOCITY),
                effort_state=states.get(HW_IF_EFFORT),
                position_command=commands.get(HW_IF_POSITION),
                velocity_command=commands.get(HW_IF_VELOCITY),
                effort_command=commands.get(HW_IF_EFFORT),
            ))
        for mimic in info.mimic_joints:
            joints[mimic.joint_index].mimic_of = mimic.mimicked_joint_index
            joints[mimic.joint_index].multiplier = mimic.multiplier
            joints[mimic.joint_index].offset = mimic.offset
        self._joints = joints
        self._generation = -1  # new joints: look them up in the world again
        return CallbackReturn.SUCCESS

    def on_configure(self) -> CallbackReturn:
        """Find each joint in the world; fail naming the joints the robot has."""
        return CallbackReturn.SUCCESS if self._resolve() else CallbackReturn.ERROR

    def on_activate(self) -> CallbackReturn:
        """Start applying commands every physics step, holding the joints where they are."""
        # No world lock here: the world may be stepping this robot's controller manager.
        if not self._resolve():
            return CallbackReturn.ERROR
        self.read(0.0, 0.0)
        for joint in self._joints:
            joint.position_target = math.nan
            joint.velocity_target = math.nan
            joint.effort_target = math.nan
        # A servo keeps its set-point between writes; only joints without one need a push
        # every physics step.
        per_step = any(
            j.actuator < 0 and (j.mimic_of < 0 or not j.constrained) for j in self._joints
        )
        if per_step and self._hook is None:
            self._hook = self._world.add_hook(
                HookStage.BEFORE_STEP, self._apply, f"hardware {self.info.name}"
            )
        return CallbackReturn.SUCCESS

    def on_deactivate(self) -> CallbackReturn:
        """Stop applying commands."""
        if self._hook is not None:
            self._world.remove_hook(self._hook)
            self._hook = None
        return CallbackReturn.SUCCESS

    def on_shutdown(self) -> CallbackReturn:
        """Stop applying commands."""
        return self.on_deactivate()

    # -- interfaces ---------------------------------------------------------------------------
    def export_state_interfaces(self) -> list[StateInterface]:
        """Return the declared state interfaces, in description order."""
        return [h for j in self._joints for h in j.states.values()]

    def export_command_interfaces(self) -> list[CommandInterface]:
        """Return the declared command interfaces, in description order."""
        return [h for j in self._joints for h in j.commands.values()]

    # -- loop -------------------------------------------------------------------------------
    def read(self, time_s: float, period_s: float) -> ReturnType:
        """Copy joint positions, velocities and efforts from the world into the states."""
        if self._generation != self._world.generation and not self._resolve():
            return ReturnType.ERROR
        # This arm's part of the world's arrays as floats at once: cheaper than a numpy scalar
        # per value, and independent of how many other arms the world holds.
        qpos, qvel = self._qpos[self._qpos_take].tolist(), self._qvel[self._qvel_take].tolist()
        for handle, k in self._position_reads:
            handle.set_value(qpos[k])
        for handle, k in self._velocity_reads:
            handle.set_value(qvel[k])
        if self._effort_reads:
            take = self._effort_take
            effort = (self._qfrc_actuator[take] + self._qfrc_applied[take]).tolist()
            for handle, k in self._effort_reads:
                handle.set_value(effort[k])
        return ReturnType.OK

    def write(self, time_s: float, period_s: float) -> ReturnType:
        """Take the commands: servo set-points now, per-step drives from the next step on."""
        if self._generation != self._world.generation and not self._resolve():
            return ReturnType.ERROR
        ctrl = self._ctrl
        isnan = math.isnan
        nan = math.nan
        # min(max(·)) is written as comparisons (this runs per joint per cycle); NaN compares
        # false and passes through.
        for actuator, position_command, velocity_command, lead_s, lower, upper, limit in (
            self._servo_writes
        ):
            position = nan if position_command is None else position_command.get_value()
            velocity = nan if velocity_command is None else velocity_command.get_value()
            # The model's servo does the driving: position set-point, else velocity.
            if isnan(position):
                if not isnan(velocity):
                    ctrl[actuator] = velocity
                continue
            if position > upper:
                position = upper
            elif position < lower:
                position = lower if lower <= upper else upper
            if lead_s > 0.0 and not isnan(velocity):
                if velocity > limit:
                    velocity = limit
                elif velocity < -limit:
                    velocity = -limit
                position += lead_s * velocity
                if position > upper:
                    position = upper
                elif position < lower:
                    position = lower if lower <= upper else upper
            ctrl[actuator] = position
        # Joints without a servo are driven every physics step from these targets (`_apply`).
        for joint in self._driven:
            lower, upper = joint.lower, joint.upper
            handle = joint.position_command
            position = nan if handle is None else handle.get_value()
            if position > upper:
                position = upper
            elif position < lower:
                position = lower if lower <= upper else upper
            joint.position_target = position
            handle = joint.velocity_command
            joint.velocity_target = nan if handle is None else handle.get_value()
            handle = joint.effort_command
            joint.effort_target = nan if handle is None else handle.get_value()
        return ReturnType.OK

    def _apply(self, world: World) -> None:
        """Drive each commanded joint for one physics step (a BEFORE_STEP hook)."""
        if not self._resolve():
            return
        data = world.data
        dt = world.step_size_s
        tau = max(self._tau, dt)
        for joint in self._joints:
            if joint.mimic_of >= 0:
                continue
            if joint.actuator >= 0:
                continue
            q = float(data.qpos[joint.qpos])
            if not math.isnan(joint.effort_target):
                data.qfrc_applied[joint.dof] = joint.effort_target
            elif not math.isnan(joint.position_target):
                feed = 0.0 if math.isnan(joint.velocity_target) else joint.velocity_target
                self._drive(data, joint, q, feed + (joint.position_target - q) / tau, dt)
            elif not math.isnan(joint.velocity_target):
                self._drive(data, joint, q, joint.velocity_target, dt)
        # Mimic joints last, so that they follow the velocity their source got this step.
        for joint in self._joints:
            if joint.mimic_of < 0 or joint.constrained:
                continue
            source = self._joints[joint.mimic_of]
            q = float(data.qpos[joint.qpos])
            target = joint.multiplier * float(data.qpos[source.qpos]) + joint.offset
            feed = joint.multiplier * float(data.qvel[source.dof])
            self._drive(data, joint, q, feed + (target - q) / tau, dt)

    @staticmethod
    def _drive(data: object, joint: _Joint, q: float, velocity: float, dt: float) -> None:
        """Set the joint velocity, clamped to the velocity limit and stopping at position limits."""
        velocity = min(max(velocity, -joint.max_velocity), joint.max_velocity)
        if q + velocity * dt > joint.upper:
            velocity = max(0.0, (joint.upper - q) / dt) if q <= joint.upper else 0.0
        elif q + velocity * dt < joint.lower:
            velocity = min(0.0, (joint.lower - q) / dt) if q >= joint.lower else 0.0
        data.qvel[joint.dof] = velocity  # type: ignore[attr-defined]

    def _resolve(self) -> bool:
        """Look the joints up in the world's current model (once per recompile)."""
        world = self._world
        if self._generation == world.generation:
            return True
        import mujoco

        model = world.model
        for joint in self._joints:
            jid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, self._prefix + joint.name)
            if jid < 0 or int(model.jnt_type[jid]) not in (
                int(mujoco.mjtJoint.mjJNT_HINGE), int(mujoco.mjtJoint.mjJNT_SLIDE)
            ):
                self.last_error = (
                    f"hardware '{self.info.name}': joint '{joint.name}' is not a hinge or slide "
                    f"joint '{self._prefix}{joint.name}' of the world"
                )
                return False
            joint.qpos = int(model.jnt_qposadr[jid])
            joint.dof = int(model.jnt_dofadr[jid])
            full = self._prefix + joint.name
            joint.actuator = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, full)
            joint.servo_lead_s = _servo_lead_s(model, joint.actuator)
            joint.constrained = joint.mimic_of >= 0 and (
                mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_EQUALITY, full + "/mimic") >= 0
            )
        # Views into the state's arrays, valid until the world replaces its state (which
        # bumps the generation): MjData builds a new view on every attribute access.
        data = world.data
        self._qpos, self._qvel, self._ctrl = data.qpos, data.qvel, data.ctrl
        self._qfrc_actuator, self._qfrc_applied = data.qfrc_actuator, data.qfrc_applied
        # What `read` copies, as (state, place in what it took) pairs: no per-joint attribute
        # lookups there.
        positions = [(j.position_state, j.qpos) for j in self._joints
                     if j.position_state is not None]
        velocities = [(j.velocity_state, j.dof) for j in self._joints
                      if j.velocity_state is not None]
        efforts = [(j.effort_state, j.dof) for j in self._joints if j.effort_state is not None]
        self._qpos_take, self._position_reads = _take(positions)
        self._qvel_take, self._velocity_reads = _take(velocities)
        self._effort_take, self._effort_reads = _take(efforts)
        # What `write` sets: each servo's input from its joint's commands, and the joints
        # driven per step instead.
        self._servo_writes = [
            (j.actuator, j.position_command, j.velocity_command, j.servo_lead_s, j.lower,
             j.upper, j.max_velocity)
            for j in self._joints if j.actuator >= 0
        ]
        self._driven = [j for j in self._joints if j.actuator < 0]
        self._generation = world.generation
        return True


_Take = slice | np.ndarray
"""How to index a world array for one arm's entries: a slice (a view) or the indices."""
_Reads = list[tuple[StateInterface, int]]
"""(state, place) pairs: each state and where its value lies in what `read` took."""


def _take(reads: _Reads) -> tuple[_Take, _Reads]:
    """Return how to take `reads`' indices from a world array, and where each value lands.

    An arm's joints sit next to each other in the world's arrays, so a slice (a view, no copy)
    usually covers them; a gather of the indices serves the rest.
    """
    if not reads:
        return slice(0, 0), []
    indices = [index for _, index in reads]
    low, high = min(indices), max(indices) + 1
    if high - low <= 2 * len(indices):
        return slice(low, high), [(state, index - low) for state, index in reads]
    return np.array(indices, dtype=np.intp), [(state, k) for k, (state, _) in enumerate(reads)]


def _servo_lead_s(model: object, actuator: int) -> float:
    """Return kv/kp (s) of `actuator` when it is a position servo, else 0.

    Position servos (position and PID actuators alike) carry their gains in the bias,
    force = gain·u − kp·q − kv·q̇ with biasprm = (0, −kp, −kv).
    """
    import mujoco

    if actuator < 0:
        return 0.0
    m: mujoco.MjModel = model  # type: ignore[assignment]
    if int(m.actuator_biastype[actuator]) != int(mujoco.mjtBias.mjBIAS_AFFINE):
        return 0.0
    kp, kv = -float(m.actuator_biasprm[actuator][1]), -float(m.actuator_biasprm[actuator][2])
    return kv / kp if kp > 0.0 and kv > 0.0 else 0.0


def sim_hardware(
    world: World, joint_limits: Mapping[str, JointLimits], joint_prefix: str = ""
) -> dict[str, HardwareFactory]:
    """Return the simulated plugins by name, bound to one robot of `world`."""

    def factory() -> HardwareComponent:
        return MujocoSystem(world, joint_limits, joint_prefix)

    return {GAZEBO_SIM_SYSTEM: factory, **{name: factory for name in GRIPPER_SIM_SYSTEMS}}
