"""One servo step: a command and the group's state in, the next joint state and a status out.

The command becomes a joint delta (joint jog directly; twist and pose through the planning
frame's Jacobian, least squares by numpy, scaled near singularities), then every kind is
limited alike: one uniform speed scale for the velocity bounds, the collision scale, the
smoothing filter, and holding the joints that would run into a position bound.

Smoothing filters joint velocities, not positions as moveit_servo's Butterworth plugin does:
filtering positions that servo itself feeds back as the next start state settles at
2/(2 + c) of the commanded speed (57 % with c = 1.5), while the same filter on velocities has
unit gain, so a constant twist is tracked at its speed and steps are still smoothed.

The step never raises for a command's content: a bad command gives INVALID and a warning.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable

import numpy as np

from ar4sim.servo.collision import CollisionScale
from ar4sim.servo.commands import (
    Command,
    CommandType,
    JointJogCommand,
    PoseCommand,
    TwistCommand,
)
from ar4sim.servo.limits import hold_at_bound, joints_at_bound, velocity_scale
from ar4sim.servo.parameters import ServoParameters
from ar4sim.servo.robot import Matrix, ServoRobot
from ar4sim.servo.singularity import singularity_scale
from ar4sim.servo.smoothing import ButterworthFilter
from ar4sim.servo.status import ServoStatus
from ar4sim.servo.window import JointState

# A halt is over once every joint is slower than this (rad/s): moveit_servo's threshold.
STOPPED_VELOCITY = 1e-4
# The same warning at most once per this many seconds: a stream of bad commands at 25 Hz
# would otherwise bury the log.
WARN_EVERY_S = 1.0

Warn = Callable[[str], object]


class Servo:
    """The step computation of one group; its state is the filter, the command type, the status."""

    def __init__(self, params: ServoParameters, robot: ServoRobot,
                 collision: CollisionScale | None = None, warn: Warn | None = None) -> None:
        self.params = params
        self.robot = robot
        self.collision = collision
        self.margins = np.array(params.margins_for(robot.dof))
        self.command_type = CommandType.JOINT_JOG
        self.status = ServoStatus.NO_WARNING
        self._warn = warn or (lambda _text: None)
        self._warned: dict[str, float] = {}
        self._filter = ButterworthFilter(params.butterworth_filter_coeff, np.zeros(robot.dof)) \
            if params.use_smoothing else None

    # -- what the node asks ---------------------------------------------------------------

    def set_command_type(self, value: int) -> bool:
        """Follow commands of type `value` (0 JOINT_JOG, 1 TWIST, 2 POSE); False if unknown."""
        try:
            self.command_type = CommandType(value)
        except ValueError:
            self.warn(f"unknown command type {value}; valid: "
                      + ", ".join(f"{t.value} ({t.name})" for t in CommandType))
            return False
        return True

    def reset_smoothing(self, state: JointState) -> None:
        """Make the filter rest at `state` (servo idles or resumes there)."""
        if self._filter is not None:
            self._filter.reset(state.velocities)

    def warn(self, text: str) -> None:
        """Log `text` as a warning, once per second at most for the same text."""
        now = time.monotonic()
        if now - self._warned.get(text, -math.inf) >= WARN_EVERY_S:
            self._warned[text] = now
            self._warn(text)

    # -- the step -------------------------------------------------------------------------

    def next_state(self, current: JointState, command: Command) -> JointState | None:
        """Return the state one period after `current` under `command`; None when INVALID."""
        q = current.positions
        delta = self._delta(command, q)
        if delta is None:
            self.status = ServoStatus.INVALID
            return None
        period = self.params.publish_period
        velocity = delta / period
        velocity *= velocity_scale(velocity, self.robot.max_velocity,
                                   self.params.override_velocity_scaling_factor)
        target = q + velocity * period
        if self.collision is not None:
            c = self.collision.update(q, target)
            target = q + c * (target - q)
            if c == 0.0:
                self.status = ServoStatus.HALT_FOR_COLLISION
            elif c < 1.0:
                self.status = ServoStatus.DECELERATE_FOR_COLLISION
        velocity = (target - q) / period
        if self._filter is not None:
            velocity = self._filter.filter(velocity)
            target = q + velocity * period
        return self._limit_positions(current, target)

    def smooth_halt(self, last: JointState) -> tuple[bool, JointState]:
        """Return (stopped, the next state) decelerating from the last commanded state."""
        velocity = np.zeros(self.robot.dof)
        if self._filter is not None:
            velocity = self._filter.filter(velocity)
        state = JointState(last.positions + velocity * self.params.publish_period, velocity)
        return bool(np.all(np.abs(velocity) < STOPPED_VELOCITY)), state

    def _limit_positions(self, current: JointState, target: Matrix) -> JointState:
        q, period, robot = current.positions, self.params.publish_period, self.robot
        velocity = (target - q) / period
        bound = joints_at_bound(target, velocity, robot.lower, robot.upper, self.margins)
        if bound:
            self.status = ServoStatus.JOINT_BOUND
            names = ", ".join(robot.joint_names[i] for i in bound)
            self.warn(f"joint(s) {names} close to a position limit; halting them")
            all_joints = (
                (self.command_type is CommandType.JOINT_JOG
                 and self.params.halt_all_joints_in_joint_mode)
                or (self.command_type is CommandType.TWIST
                    and self.params.halt_all_joints_in_cartesian_mode))
            target = hold_at_bound(q, target, robot.lower, robot.upper, self.margins, bound,
                                   all_joints)
            velocity = (target - q) / period
            if self._filter is not None:
                # The held joints stop here: the filter must not carry their speed on.
                self._filter.reset(velocity)
        return JointState(target, velocity)

    # -- command → joint delta --------------------------------------------------------------

    def _delta(self, command: Command, q: Matrix) -> Matrix | None:
        """Return the joint delta of one period for `command`, None (with a warning) if invalid."""
        self.status = ServoStatus.NO_WARNING
        if command.kind is not self.command_type:
            self.warn(f"a {command.kind.name} command while servo follows "
                      f"{self.command_type.name} commands; switch with ~/switch_command_type")
            return None
        if isinstance(command, JointJogCommand):
            return self._joint_jog_delta(command)
        if isinstance(command, TwistCommand):
            dx = self._twist_step(command, q)
        else:
            dx = self._pose_step(command, q)
        if dx is None:
            return None
        if not dx.any():
            return np.zeros(self.robot.dof)
        dq = np.linalg.lstsq(self.robot.jacobian(q), dx, rcond=None)[0]
        singular = singularity_scale(self.robot, q, dx, self.params)
        if singular.status is not ServoStatus.NO_WARNING:
            self.status = singular.status
            if singular.status is ServoStatus.HALT_FOR_SINGULARITY:
                self.warn(f"very close to a singularity (condition number "
                          f"{singular.condition_number:.1f} ≥ "
                          f"{self.params.hard_stop_singularity_threshold:g}); halting")
        return np.asarray(dq * singular.scale)

    def _joint_jog_delta(self, command: JointJogCommand) -> Matrix | None:
        index = {name: i for i, name in enumerate(self.robot.joint_names)}
        unknown = [n for n in command.names if n not in index]
        if unknown:
            self.warn(f"joint jog for unknown joint(s) {', '.join(unknown)}; the group "
                      f"'{self.robot.group}' moves {', '.join(self.robot.joint_names)}")
            return None
        if len(command.velocities) != len(command.names):
            self.warn(f"joint jog with {len(command.names)} joint names and "
                      f"{len(command.velocities)} velocities; give one velocity per name")
            return None
        velocities = np.zeros(self.robot.dof)
        for name, v in zip(command.names, command.velocities, strict=True):
            velocities[index[name]] = v
        if not np.all(np.isfinite(velocities)):
            self.warn("joint jog with a NaN or infinite velocity; ignored")
            return None
        delta = velocities * self.params.publish_period
        return delta if self.params.speed_units else delta * self.params.scale.joint

    def _twist_step(self, command: TwistCommand, q: Matrix) -> Matrix | None:
        """Return [Δp, Δθ] (m, rad) of one period in the planning frame."""
        twist = np.asarray(command.velocities, dtype=float)
        if twist.shape != (6,) or not np.all(np.isfinite(twist)):
            self.warn("twist with a NaN or infinite component; ignored")
            return None
        in_planning = self._to_planning_frame(command.frame_id, twist, q)
        if in_planning is None:
            return None
        dx = in_planning * self.params.publish_period
        scale = self.params.scale
        if not self.params.speed_units:
            dx[:3] *= scale.linear
            dx[3:] *= scale.rotational
        else:  # speed_units: the scales cap the speeds
            dx[:3] /= max(1.0, float(np.linalg.norm(in_planning[:3])) / scale.linear)
            dx[3:] /= max(1.0, float(np.linalg.norm(in_planning[3:])) / scale.rotational)
        return dx

    def _to_planning_frame(self, frame: str, twist: Matrix, q: Matrix) -> Matrix | None:
        if not frame:
            self.warn("twist with an empty header.frame_id; give the frame it is expressed in")
            return None
        pose = self.robot.frame_pose(q, frame)
        if pose is None:
            self.warn(f"twist in unknown frame '{frame}'; known frames are the arm's links: "
                      f"{', '.join(sorted(self.robot.frames))}")
            return None
        rotation = pose[:3, :3]
        linear, angular = rotation @ twist[:3], rotation @ twist[3:]
        if not self.params.apply_twist_commands_about_ee_frame:
            # A spatial twist about the command frame's origin: the tip point's velocity
            # gains the lever-arm term ω × (p_tip − p_frame).
            lever = self.robot.tip_pose(q)[:3, 3] - pose[:3, 3]
            linear = linear + np.cross(angular, lever)
        return np.concatenate((linear, angular))

    def _pose_step(self, command: PoseCommand, q: Matrix) -> Matrix | None:
        target = np.asarray(command.T_frame_target, dtype=float)
        if target.shape != (4, 4) or not np.all(np.isfinite(target)):
            self.warn("pose target with a NaN or infinite value; ignored")
            return None
        if not command.frame_id:
            self.warn("pose target with an empty header.frame_id; give its frame")
            return None
        frame = self.robot.frame_pose(q, command.frame_id)
        if frame is None:
            self.warn(f"pose target in unknown frame '{command.frame_id}'; known frames are "
                      f"the arm's links: {', '.join(sorted(self.robot.frames))}")
            return None
        t_target = frame @ target
        t_tip = self.robot.tip_pose(q)
        dp = t_target[:3, 3] - t_tip[:3, 3]
        dtheta = _rotation_vector(t_target[:3, :3] @ t_tip[:3, :3].T)
        p = self.params
        if float(np.linalg.norm(dp)) <= p.pose_linear_tolerance and \
                float(np.linalg.norm(dtheta)) <= p.pose_angular_tolerance:
            return np.zeros(6)
        # Per period at most the scale speeds.
        dp /= max(1.0, float(np.linalg.norm(dp)) / (p.scale.linear * p.publish_period))
        dtheta /= max(1.0, float(np.linalg.norm(dtheta))
                      / (p.scale.rotational * p.publish_period))
        return np.concatenate((dp, dtheta))


def _rotation_vector(rotation: Matrix) -> Matrix:
    """Return axis·angle (rad) of a rotation matrix, angle in [0, π]."""
    cos = max(-1.0, min(1.0, (float(np.trace(rotation)) - 1.0) / 2.0))
    angle = math.acos(cos)
    if angle < 1e-9:
        return np.zeros(3)
    axis = np.array([rotation[2, 1] - rotation[1, 2], rotation[0, 2] - rotation[2, 0],
                     rotation[1, 0] - rotation[0, 1]])
    norm = float(np.linalg.norm(axis))
    if norm < 1e-9:  # angle ≈ π: the axis is the dominant column of R + I
        column = rotation + np.eye(3)
        axis = column[:, int(np.argmax(np.linalg.norm(column, axis=0)))]
        norm = float(np.linalg.norm(axis))
    return np.asarray(axis / norm * angle)
