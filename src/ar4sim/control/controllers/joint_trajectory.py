"""`joint_trajectory_controller/JointTrajectoryController`: follow joint trajectories.

Trajectories come from a topic (`submit_trajectory`) or an action goal (`accept_goal`); both are
validated, reordered to `joints` (missing joints filled when partial goals are allowed) and handed
to the loop through a one-slot mailbox. Each cycle samples the reference at the trajectory time
and the command one period ahead, checks path and goal tolerances, writes the command and ends
the goal: success keeps the last point, a violation or cancel holds the measured position.
"""

from __future__ import annotations

import math
import threading
from collections.abc import Callable
from dataclasses import dataclass, field

from ar4sim.control.controllers.base import ControllerInterface
from ar4sim.control.goal_handle import GoalHandle
from ar4sim.control.interfaces import (
    HW_IF_ACCELERATION,
    HW_IF_EFFORT,
    HW_IF_POSITION,
    HW_IF_VELOCITY,
    InterfaceConfiguration,
    LoanedCommandInterface,
    LoanedStateInterface,
)
from ar4sim.control.lifecycle import LifecycleState
from ar4sim.control.parameters import (
    ParameterSchema,
    ParameterSpec,
    at_least,
    one_of,
    subset_of,
    unique_non_empty,
)
from ar4sim.control.return_type import CallbackReturn, ReturnType
from ar4sim.control.trajectory.point import JointTolerance, JointTrajectory, TrajectoryPoint
from ar4sim.control.trajectory.tolerances import (
    SegmentTolerances,
    any_outside,
    default_tolerances,
    goal_tolerances,
)
from ar4sim.control.trajectory.trajectory import SPLINES, Trajectory
from ar4sim.control.trajectory.validation import TrajectoryRules, validate_trajectory

SUCCESSFUL = 0
INVALID_GOAL = -1
INVALID_JOINTS = -2
OLD_HEADER_TIMESTAMP = -3
PATH_TOLERANCE_VIOLATED = -4
GOAL_TOLERANCE_VIOLATED = -5

_INF = math.inf
_LEGAL_COMMANDS = (
    (HW_IF_POSITION,),
    (HW_IF_POSITION, HW_IF_VELOCITY),
    (HW_IF_POSITION, HW_IF_VELOCITY, HW_IF_ACCELERATION),
    (HW_IF_VELOCITY,),
    (HW_IF_EFFORT,),
    (HW_IF_POSITION, HW_IF_EFFORT),
)


@dataclass
class TrajectoryGoal:
    """A FollowJointTrajectory goal in seconds."""

    trajectory: JointTrajectory
    path_tolerance: list[JointTolerance] = field(default_factory=list)
    goal_tolerance: list[JointTolerance] = field(default_factory=list)
    goal_time_tolerance_s: float = 0.0


@dataclass(frozen=True)
class TrajectoryResult:
    """A FollowJointTrajectory result."""

    error_code: int
    error_string: str


@dataclass(frozen=True)
class TrajectoryFeedback:
    """A FollowJointTrajectory feedback sample."""

    stamp_s: float
    joint_names: list[str]
    desired: TrajectoryPoint
    actual: TrajectoryPoint
    error: TrajectoryPoint


@dataclass(frozen=True)
class ControllerStateSample:
    """What `~/controller_state` publishes each cycle."""

    stamp_s: float
    joint_names: list[str]
    reference: TrajectoryPoint
    feedback: TrajectoryPoint
    error: TrajectoryPoint
    output: TrajectoryPoint
    speed_scaling_factor: float


@dataclass(frozen=True)
class QueryStateResult:
    """A QueryTrajectoryState response."""

    success: bool
    message: str
    name: list[str] = field(default_factory=list)
    point: TrajectoryPoint | None = None


TrajectoryGoalHandle = GoalHandle[TrajectoryGoal, TrajectoryResult, TrajectoryFeedback]
# stamp, reference, error, measured state, command values by type, speed scaling, start time
_StateParts = tuple[float, TrajectoryPoint, TrajectoryPoint, TrajectoryPoint,
                    dict[str, list[float]], float, float | None]


@dataclass
class _Pending:
    """A trajectory waiting for the next cycle, with the tolerances to judge it by."""

    trajectory: JointTrajectory
    tolerances: SegmentTolerances | None
    holding: bool


@dataclass(frozen=True)
class _LoopSettings:
    """What the loop reads of the parameters each cycle, taken once per parameter set."""

    method: str
    speed_scaling: float
    start_from_command: bool
    integrate: bool
    use_pid: bool
    period_s: float
    gains: tuple[dict[str, float], ...]
    velocity_error: bool
    acceleration_error: bool


_GAINS = ("p", "i", "d", "i_clamp", "i_clamp_max", "i_clamp_min", "ff_velocity_scale",
          "u_clamp_max", "u_clamp_min")


class _Pid:
    """control_toolbox PID with the legacy anti-windup: integral clamped, d on velocity error."""

    def __init__(self) -> None:
        self.integral = 0.0

    def compute(self, gains: dict[str, float], error: float, error_dot: float, dt: float) -> (
        float
    ):
        i_max, i_min = gains["i_clamp_max"], gains["i_clamp_min"]
        if math.isinf(i_max) and math.isinf(i_min) and math.isfinite(gains["i_clamp"]):
            i_max, i_min = abs(gains["i_clamp"]), -abs(gains["i_clamp"])
        self.integral = min(max(self.integral + gains["i"] * dt * error, i_min), i_max)
        u = gains["p"] * error + self.integral + gains["d"] * error_dot
        return min(max(u, gains["u_clamp_min"]), gains["u_clamp_max"])


def _joint_specs() -> list[ParameterSpec]:
    specs = [
        ParameterSpec("constraints.{joint}.trajectory", "double", 0.0,
                      "path position tolerance (0 = unchecked)", at_least(0.0), per="joints"),
        ParameterSpec("constraints.{joint}.goal", "double", 0.0,
                      "goal position tolerance (0 = unchecked)", at_least(0.0), per="joints"),
    ]
    for gain, default in (("p", 0.0), ("i", 0.0), ("d", 0.0), ("i_clamp", _INF),
                          ("i_clamp_max", _INF), ("i_clamp_min", -_INF),
                          ("ff_velocity_scale", 0.0), ("u_clamp_max", _INF),
                          ("u_clamp_min", -_INF)):
        specs.append(ParameterSpec(f"gains.{{joint}}.{gain}", "double", default,
                                   f"PID {gain} (velocity/effort-only command interfaces)",
                                   per="joints"))
    return specs


class JointTrajectoryController(ControllerInterface):
    """Follows trajectories on `joints` through position/velocity/acceleration/effort commands."""

    PARAMETERS = ParameterSchema(
        [
            ParameterSpec("joints", "string_array", [], "joints to control", unique_non_empty,
                          read_only=True),
            ParameterSpec("command_joints", "string_array", [], "joints commanded (= joints)",
                          read_only=True),
            ParameterSpec("command_interfaces", "string_array", [], "command interface types",
                          subset_of(HW_IF_POSITION, HW_IF_VELOCITY, HW_IF_ACCELERATION,
                                    HW_IF_EFFORT), read_only=True),
            ParameterSpec("state_interfaces", "string_array", [], "state interface types",
                          subset_of(HW_IF_POSITION, HW_IF_VELOCITY, HW_IF_ACCELERATION),
                          read_only=True),
            ParameterSpec("allow_partial_joints_goal", "bool", False, "accept goals on a subset"),
            ParameterSpec("allow_nonzero_velocity_at_trajectory_end", "bool", False,
                          "accept a last point that still moves"),
            ParameterSpec("allow_integration_in_goal_trajectories", "bool", False,
                          "deduce missing positions from velocities/accelerations"),
            ParameterSpec("open_loop_control", "bool", False, "start from the last command"),
            ParameterSpec("interpolate_from_desired_state", "bool", False,
                          "start new trajectories from the last command, not the measurement"),
            ParameterSpec("set_last_command_interface_value_as_state_on_activation", "bool",
                          True, "on activation, finite commands are the current state"),
            ParameterSpec("action_monitor_rate", "double", 20.0, "Hz of goal feedback/results",
                          at_least(0.1)),
            ParameterSpec("interpolation_method", "string", SPLINES, "how to sample",
                          one_of(SPLINES, "none")),
            ParameterSpec("cmd_timeout", "double", 0.0, "s past the end before holding (0 off)",
                          at_least(0.0)),
            ParameterSpec("constraints.stopped_velocity_tolerance", "double", 0.01,
                          "goal velocity tolerance of every joint", at_least(0.0)),
            ParameterSpec("constraints.goal_time", "double", 0.0,
                          "s allowed past the end to reach the goal (0 = forever)", at_least(0.0)),
            ParameterSpec("speed_scaling.initial_scaling_factor", "double", 1.0,
                          "trajectory time per controller time", at_least(0.0)),
            *_joint_specs(),
        ]
    )

    def __init__(self) -> None:
        super().__init__()
        self._lock = threading.Lock()
        self._pending: _Pending | None = None
        self._goal: TrajectoryGoalHandle | None = None
        self._traj: Trajectory | None = None
        self._tolerances = SegmentTolerances()
        self._tolerances_active = SegmentTolerances()
        self._holding = True
        self._traj_time_s = 0.0
        self._now_s = 0.0
        self._joints: list[str] = []
        self._cmd_types: list[str] = []
        self._state_types: list[str] = []
        self._cmd: dict[str, list[LoanedCommandInterface]] = {}
        self._state: dict[str, list[LoanedStateInterface]] = {}
        self._current = TrajectoryPoint()
        self._last_command = TrajectoryPoint()
        self._pids: list[_Pid] = []
        self._cmd_timeout_s = 0.0
        # Per parameter set (and manager rate) and per joint limits: the loop runs 60+ times a
        # second and would otherwise look the same names up every cycle.
        self._settings_key: tuple[object, int] | None = None
        self._settings_cache: _LoopSettings | None = None
        self._wraps_key: tuple[object, object] | None = None
        self._wraps: list[bool] = []
        # The last cycle's parts of `state_sample`, which is built from them when first asked
        # for (a cycle nobody listens to builds no message), with the sample built from them.
        self._state_parts: _StateParts | None = None
        # The command values `_write` set this cycle, by interface type (None: nothing written).
        self._written: dict[str, list[float]] | None = None
        self._state_built: tuple[_StateParts, ControllerStateSample] | None = None
        self.on_state: Callable[[], None] | None = None
        """Called after each cycle; the graph side reads `state_sample` (built when first read)
        where someone subscribes to it. Must not block."""

    # configuration --------------------------------------------------------------------------
    @property
    def joints(self) -> list[str]:
        """Return the controlled joints, in order."""
        return list(self._joints)

    @property
    def _use_pid(self) -> bool:
        cmds = tuple(self._cmd_types)
        return (cmds == (HW_IF_VELOCITY,) and not self.params.flag("open_loop_control")) or (
            cmds == (HW_IF_EFFORT,)
        )

    def on_configure(self) -> CallbackReturn:
        """Check the interface combination and prepare tolerances and gains."""
        self._joints = self.params.strings("joints")
        command_joints = self.params.strings("command_joints")
        if command_joints and command_joints != self._joints:
            return self._fail("command_joints different from joints is not supported; leave it "
                              "empty or equal to joints")
        self._cmd_types = self.params.strings("command_interfaces")
        self._state_types = self.params.strings("state_interfaces")
        order = (HW_IF_POSITION, HW_IF_VELOCITY, HW_IF_ACCELERATION, HW_IF_EFFORT)
        cmds = tuple(sorted(self._cmd_types, key=order.index))
        if cmds not in _LEGAL_COMMANDS:
            return self._fail(f"command_interfaces {list(self._cmd_types)} is not a legal "
                              f"combination; valid: {[list(c) for c in _LEGAL_COMMANDS]}")
        states = set(self._state_types)
        if HW_IF_POSITION not in states:
            return self._fail("state_interfaces must include 'position'")
        if cmds in ((HW_IF_VELOCITY,), (HW_IF_EFFORT,)) and HW_IF_VELOCITY not in states:
            return self._fail(f"command_interfaces {list(cmds)} need state_interfaces "
                              "[position, velocity]")
        if HW_IF_ACCELERATION in states and HW_IF_VELOCITY not in states:
            return self._fail("an 'acceleration' state interface needs 'velocity' too")
        self._cmd_types = list(cmds)
        self._state_types = [s for s in order if s in states]
        self._pids = [_Pid() for _ in self._joints]
        self._tolerances = default_tolerances(self.params, self._joints)
        self._settings_key = None
        return CallbackReturn.SUCCESS

    def command_interface_configuration(self) -> InterfaceConfiguration:
        """Claim every joint × command interface type."""
        return InterfaceConfiguration.individual(
            [f"{j}/{t}" for t in self._cmd_types for j in self._joints]
        )

    def state_interface_configuration(self) -> InterfaceConfiguration:
        """Read every joint × state interface type."""
        return InterfaceConfiguration.individual(
            [f"{j}/{t}" for t in self._state_types for j in self._joints]
        )

    def on_parameters_changed(self) -> None:
        """Pick up new default tolerances."""
        if self._joints:
            self._tolerances = default_tolerances(self.params, self._joints)

    # lifecycle ------------------------------------------------------------------------------
    def on_activate(self) -> CallbackReturn:
        """Sort the loaned interfaces, take the current state, and hold it."""
        by_name_c = {c.name: c for c in self.command_interfaces}
        by_name_s = {s.name: s for s in self.state_interfaces}
        try:
            self._cmd = {t: [by_name_c[f"{j}/{t}"] for j in self._joints] for t in self._cmd_types}
            self._state = {t: [by_name_s[f"{j}/{t}"] for j in self._joints]
                           for t in self._state_types}
        except KeyError as exc:
            return self._fail(f"interface {exc} was not assigned")
        for pid in self._pids:
            pid.integral = 0.0
        self._current = self._read_state()
        if self.params.flag("set_last_command_interface_value_as_state_on_activation"):
            values = {t: [c.get_value() for c in cs] for t, cs in self._cmd.items()}
            if all(math.isfinite(v) for vs in values.values() for v in vs):
                if HW_IF_POSITION in values:
                    self._current.positions = values[HW_IF_POSITION]
                if HW_IF_VELOCITY in values and self._current.velocities:
                    self._current.velocities = values[HW_IF_VELOCITY]
        self._last_command = self._current.copy()
        timeout = self.params.double("cmd_timeout")
        goal_time = self.params.double("constraints.goal_time")
        self._cmd_timeout_s = timeout if timeout > goal_time else 0.0
        if 0.0 < timeout <= goal_time:
            self.logger.warning("cmd_timeout %.3f s is not above constraints.goal_time %.3f s: "
                                "disabled", timeout, goal_time)
        with self._lock:
            self._traj = None
            self._pending = _Pending(self._hold_trajectory(), None, True)
            self._holding = True
        return CallbackReturn.SUCCESS

    def on_deactivate(self) -> CallbackReturn:
        """Abort the goal, keep position commands, zero the others, drop the trajectory."""
        with self._lock:
            goal, self._goal = self._goal, None
            self._pending = None
            self._traj = None
        if goal is not None:
            goal.abort(TrajectoryResult(INVALID_GOAL,
                                        "Current goal cancelled during deactivate transition."))
        for t, handles in self._cmd.items():
            for h in handles:
                h.set_value(h.get_value() if t == HW_IF_POSITION else 0.0)
        return CallbackReturn.SUCCESS

    # inputs from the graph side -------------------------------------------------------------
    def _rules(self) -> TrajectoryRules:
        return TrajectoryRules(
            joints=self._joints,
            allow_partial_joints_goal=self.params.flag("allow_partial_joints_goal"),
            allow_nonzero_velocity_at_trajectory_end=self.params.flag(
                "allow_nonzero_velocity_at_trajectory_end"),
            allow_integration_in_goal_trajectories=self.params.flag(
                "allow_integration_in_goal_trajectories"),
            has_effort_command=HW_IF_EFFORT in self._cmd_types,
        )

    def validate(self, traj: JointTrajectory, now_s: float | None = None) -> str | None:
        """Return None when `traj` would be accepted now, otherwise why not."""
        now = self._now_s if now_s is None else now_s
        return validate_trajectory(traj, self._rules(), now, self.joint_limits)

    def submit_trajectory(self, traj: JointTrajectory, now_s: float | None = None) -> str | None:
        """Take a topic trajectory; return None when installed, otherwise why it was ignored."""
        if self.state is not LifecycleState.ACTIVE:
            return "the controller is not active"
        why = self.validate(traj, now_s)
        if why is not None:
            self.logger.error("trajectory rejected: %s", why)
            return why
        ordered = self._normalise(traj)
        with self._lock:
            self._pending = _Pending(ordered, None, False)
            self._holding = False
        return None

    def check_goal(self, goal: TrajectoryGoal, now_s: float | None = None) -> str | None:
        """Return None when the goal would be accepted, otherwise why it is rejected."""
        if self.state is not LifecycleState.ACTIVE:
            return "the controller is not active"
        return self.validate(goal.trajectory, now_s)

    def accept_goal(self, handle: TrajectoryGoalHandle) -> None:
        """Make `handle` the active goal (ending the previous one) and start its trajectory."""
        goal = handle.request
        tolerances = goal_tolerances(self._tolerances, self._joints, goal.path_tolerance,
                                     goal.goal_tolerance, goal.goal_time_tolerance_s)
        ordered = self._normalise(goal.trajectory)
        with self._lock:
            old, self._goal = self._goal, handle
            self._pending = _Pending(ordered, tolerances, False)
            self._holding = False
        if old is not None and old is not handle:
            old.abort(TrajectoryResult(INVALID_GOAL,
                                       "Current goal preempted by new incoming action."))

    def cancel_goal(self, handle: TrajectoryGoalHandle) -> bool:
        """Cancel `handle` if it is the active goal and hold position; return whether it was."""
        with self._lock:
            if handle is not self._goal:
                return False
            self._goal = None
            self._pending = _Pending(self._hold_trajectory(), None, True)
            self._holding = True
        handle.cancel(None)
        return True

    @property
    def state_sample(self) -> ControllerStateSample | None:
        """Return what `~/controller_state` carries for the last cycle (None before one)."""
        parts, built = self._state_parts, self._state_built
        if parts is None:
            return None
        if built is not None and built[0] is parts:
            return built[1]
        time_s, reference, error, current, taken, speed_scaling, start_s = parts
        # As the handles hold them: floats, in lists of the sample's own.
        outputs = {t: [float(v) for v in vs] for t, vs in taken.items()}
        output = TrajectoryPoint()
        isfinite = math.isfinite
        if all(all(map(isfinite, vs)) for vs in outputs.values()):
            output = TrajectoryPoint(outputs.get(HW_IF_POSITION, []),
                                     outputs.get(HW_IF_VELOCITY, []),
                                     outputs.get(HW_IF_ACCELERATION, []),
                                     outputs.get(HW_IF_EFFORT, []))
        feedback = current.copy()
        if start_s is not None:
            feedback.time_from_start_s = time_s - start_s
        sample = ControllerStateSample(time_s, list(self._joints), reference, feedback, error,
                                       output, speed_scaling)
        self._state_built = (parts, sample)
        return sample

    @property
    def active_goal(self) -> TrajectoryGoalHandle | None:
        """Return the goal being executed, if any."""
        return self._goal

    @property
    def is_holding(self) -> bool:
        """Return True while holding a position (no tolerance checks)."""
        return self._holding

    def query_state(self, time_s: float) -> QueryStateResult:
        """Return the trajectory's state at `time_s` (only times inside the trajectory)."""
        if self.state is not LifecycleState.ACTIVE:
            return QueryStateResult(False, "the controller is not active")
        traj = self._traj
        if traj is None or not traj.sampled_already:
            return QueryStateResult(False, "no trajectory is being executed")
        sample = traj.sample(time_s, self.params.text("interpolation_method"))
        if sample is None:
            return QueryStateResult(False, f"time {time_s:.6f} s is before the trajectory starts")
        if sample.past_end:
            return QueryStateResult(False, f"time {time_s:.6f} s is at or after the last point")
        return QueryStateResult(True, "", list(self._joints), sample.point)

    def _normalise(self, traj: JointTrajectory) -> JointTrajectory:
        """Reorder to `joints`, filling joints a partial goal leaves out."""
        index = {n: i for i, n in enumerate(traj.joint_names)}
        fill_pos: list[float] = []
        for k in range(len(self._joints)):
            value = math.nan
            if HW_IF_POSITION in self._cmd and self._cmd[HW_IF_POSITION]:
                value = self._cmd[HW_IF_POSITION][k].get_value()
            if math.isnan(value):
                positions = self._current.positions
                value = positions[k] if k < len(positions) else 0.0
            fill_pos.append(value)

        def pick(values: list[float], fill: list[float]) -> list[float]:
            if not values:
                return []
            return [values[index[j]] if j in index else fill[k]
                    for k, j in enumerate(self._joints)]

        zeros = [0.0] * len(self._joints)
        points = [
            TrajectoryPoint(pick(p.positions, fill_pos), pick(p.velocities, zeros),
                            pick(p.accelerations, zeros), pick(p.effort, zeros),
                            p.time_from_start_s)
            for p in traj.points
        ]
        return JointTrajectory(list(self._joints), points, traj.stamp_s)

    def _hold_trajectory(self) -> JointTrajectory:
        dim = len(self._joints)
        positions = list(self._current.positions) or [0.0] * dim
        point = TrajectoryPoint(
            positions,
            [0.0] * dim if HW_IF_VELOCITY in self._cmd_types else [],
            [0.0] * dim if HW_IF_ACCELERATION in self._cmd_types else [],
        )
        return JointTrajectory(list(self._joints), [point], 0.0)

    def _success_trajectory(self) -> JointTrajectory:
        assert self._traj is not None
        last = self._traj.points[-1].copy()
        last.time_from_start_s = 0.0
        return JointTrajectory(list(self._joints), [last], 0.0)

    # loop -----------------------------------------------------------------------------------
    def _read_state(self) -> TrajectoryPoint:
        state = self._state
        positions = [s.get_value() for s in state.get(HW_IF_POSITION, ())]
        velocities: list[float] = []
        accelerations: list[float] = []
        if HW_IF_VELOCITY in state:
            velocities = [s.get_value() for s in state[HW_IF_VELOCITY]]
            if HW_IF_ACCELERATION in state:
                accelerations = [s.get_value() for s in state[HW_IF_ACCELERATION]]
        return TrajectoryPoint(positions, velocities, accelerations, [], 0.0)

    def _continuous(self) -> list[bool]:
        key = self._wraps_key
        # The limits and the joint list are replaced, never changed in place: identity says
        # whether the flags still hold.
        if key is None or key[0] is not self.joint_limits or key[1] is not self._joints:
            self._wraps = [bool(self.joint_limits.get(j) and self.joint_limits[j].is_continuous)
                           for j in self._joints]
            self._wraps_key = (self.joint_limits, self._joints)
        return self._wraps

    def _settings(self) -> _LoopSettings:
        """Return the loop's parameters, read again only when the parameters were replaced."""
        key = self._settings_key
        if (key is not None and key[0] is self.params and key[1] == self.cm_update_rate
                and self._settings_cache is not None):
            return self._settings_cache
        params = self.params
        use_pid = self._use_pid
        settings = _LoopSettings(
            method=params.text("interpolation_method"),
            speed_scaling=params.double("speed_scaling.initial_scaling_factor"),
            start_from_command=(params.flag("interpolate_from_desired_state")
                                or params.flag("open_loop_control")),
            integrate=params.flag("allow_integration_in_goal_trajectories"),
            use_pid=use_pid,
            period_s=self.update_period_s,
            gains=tuple({g: params.double(f"gains.{joint}.{g}") for g in _GAINS}
                        for joint in self._joints) if use_pid else (),
            velocity_error=(HW_IF_VELOCITY in self._cmd_types
                            or HW_IF_EFFORT in self._cmd_types),
            acceleration_error=HW_IF_ACCELERATION in self._cmd_types,
        )
        self._settings_key = (params, self.cm_update_rate)
        self._settings_cache = settings
        return settings

    def _error(self, desired: TrajectoryPoint, current: TrajectoryPoint) -> TrajectoryPoint:
        # Both points hold one value per joint (normalised trajectory, loaned states), so the
        # loops zip without the length check, which costs more than the subtraction.
        dim = len(self._joints)
        wraps = self._continuous()
        pos = [d - c for d, c in zip(desired.positions, current.positions, strict=False)]
        if True in wraps:
            for k in range(dim):
                if wraps[k]:
                    pos[k] = math.remainder(pos[k], 2.0 * math.pi)
        settings = self._settings()
        vel = [0.0] * dim
        acc = [0.0] * dim
        if current.velocities and settings.velocity_error:
            vel = [d - c for d, c in zip(desired.velocities, current.velocities, strict=False)]
        if current.accelerations and settings.acceleration_error:
            acc = [d - c for d, c in zip(desired.accelerations, current.accelerations,
                                         strict=False)]
        return TrajectoryPoint(pos, vel, acc, [], desired.time_from_start_s)

    def _set_hold(self) -> None:
        with self._lock:
            self._pending = _Pending(self._hold_trajectory(), None, True)
            self._holding = True

    def update(self, time_s: float, period_s: float) -> ReturnType:
        """Run one cycle of the trajectory controller."""
        self._now_s = time_s
        settings = self._settings()
        with self._lock:
            pending, self._pending = self._pending, None
            if pending is not None:
                self._traj = Trajectory(pending.trajectory, list(self._continuous()),
                                        settings.integrate)
                if pending.tolerances is not None:
                    self._tolerances_active = pending.tolerances
                else:
                    self._tolerances_active = self._tolerances
            goal = self._goal
            holding = self._holding
        self._current = self._read_state()
        self._written = None
        traj = self._traj
        reference: TrajectoryPoint | None = None
        error: TrajectoryPoint | None = None
        if traj is not None:
            first_sample = False
            if not traj.sampled_already:
                first_sample = True
                traj.set_point_before(
                    time_s, self._last_command if settings.start_from_command else self._current)
                self._traj_time_s = time_s
            else:
                self._traj_time_s += period_s * settings.speed_scaling
            method = settings.method
            ref_sample = traj.sample(self._traj_time_s, method)
            step = settings.period_s or period_s
            next_sample = traj.sample(self._traj_time_s + step, method)
            if ref_sample is not None and next_sample is not None:
                reference = ref_sample.point
                reference.time_from_start_s = self._traj_time_s - traj.start_time_s
                error = self._error(reference, self._current)
                self._cycle(time_s, period_s, traj, ref_sample.segment_start_s,
                            ref_sample.past_end, first_sample, reference, error,
                            next_sample.point, goal, holding)
        if reference is None or error is None:
            dim = len(self._joints)
            reference = TrajectoryPoint(list(self._current.positions), [0.0] * dim, [0.0] * dim)
            error = TrajectoryPoint([0.0] * dim, [0.0] * dim, [0.0] * dim)
        self._publish(time_s, reference, error, settings)
        return ReturnType.OK

    def _cycle(
        self,
        time_s: float,
        period_s: float,
        traj: Trajectory,
        segment_start_s: float,
        past_end: bool,
        first_sample: bool,
        reference: TrajectoryPoint,
        error: TrajectoryPoint,
        command: TrajectoryPoint,
        goal: TrajectoryGoalHandle | None,
        holding: bool,
    ) -> None:
        tol = self._tolerances_active
        time_past_end = self._traj_time_s - traj.end_time_s
        if (past_end and not holding and self._cmd_timeout_s > 0.0
                and time_s - segment_start_s > self._cmd_timeout_s):
            self.logger.warning("Aborted due to command timeout")
            self._set_hold()
        path_violated = False
        outside_goal = False
        within_goal_time = True
        check_path = (not past_end or first_sample) and not holding
        check_goal = past_end and not holding
        ep, ev, ea = error.positions, error.velocities, error.accelerations
        if check_path:
            path_violated = any_outside(ep, ev, ea, tol.state)
        if check_goal:
            outside_goal = any_outside(ep, ev, ea, tol.goal)
            if outside_goal and tol.goal_time_s > 0.0 and time_past_end > tol.goal_time_s:
                within_goal_time = False
        if not path_violated and within_goal_time:
            self._write(command, reference, error, period_s)
            self._last_command = command
        if goal is not None:
            goal.set_feedback(TrajectoryFeedback(time_s, list(self._joints), reference,
                                                 self._current.copy(), error))
            if path_violated:
                self._end_goal(goal, "abort", TrajectoryResult(
                    PATH_TOLERANCE_VIOLATED, "Aborted due to path tolerance violation"))
                self.logger.warning("Aborted due to path tolerance violation")
                self._set_hold()
            elif past_end and not outside_goal:
                self._end_goal(goal, "succeed", TrajectoryResult(SUCCESSFUL,
                                                                 "Goal successfully reached!"))
                with self._lock:
                    self._pending = _Pending(self._success_trajectory(), None, True)
                    self._holding = True
            elif past_end and not within_goal_time:
                self._end_goal(goal, "abort", TrajectoryResult(
                    GOAL_TOLERANCE_VIOLATED,
                    f"Aborted due to goal_time_tolerance exceeding by {time_past_end:f} seconds"))
                self._set_hold()
        elif path_violated and not holding:
            self.logger.error("Holding position due to state tolerance violation")
            self._set_hold()
        elif past_end and not within_goal_time and not holding:
            self.logger.error("Exceeded goal_time_tolerance: holding position")
            self._set_hold()

    def _end_goal(self, goal: TrajectoryGoalHandle, how: str, result: TrajectoryResult) -> None:
        with self._lock:
            if self._goal is goal:
                self._goal = None
        getattr(goal, how)(result)

    def _write(self, command: TrajectoryPoint, reference: TrajectoryPoint,
               error: TrajectoryPoint, period_s: float) -> None:
        dim = len(self._joints)
        vel_next = command.velocities or [0.0] * dim
        settings = self._settings()
        if settings.use_pid:
            out = []
            for k in range(dim):
                gains = settings.gains[k]
                u = gains["ff_velocity_scale"] * vel_next[k] + self._pids[k].compute(
                    gains, error.positions[k], error.velocities[k], period_s)
                if self._cmd_types == [HW_IF_EFFORT] and command.effort:
                    u += command.effort[k]
                out.append(u)
            kind = HW_IF_VELOCITY if self._cmd.get(HW_IF_VELOCITY) else HW_IF_EFFORT
            for h, u in zip(self._cmd[kind], out, strict=True):
                h.set_value(u)
            self._written = {kind: out}
            return
        written: dict[str, list[float]] = {}
        for t, handles in self._cmd.items():
            if t == HW_IF_POSITION:
                values = command.positions
            elif t == HW_IF_VELOCITY:
                values = vel_next
            elif t == HW_IF_ACCELERATION:
                values = command.accelerations or [0.0] * dim
            else:
                values = command.effort or [0.0] * dim
            # One value per joint (the trajectory was normalised to the joints).
            for h, v in zip(handles, values, strict=False):
                h.set_value(v)
            written[t] = values
        self._written = written

    def _publish(self, time_s: float, reference: TrajectoryPoint, error: TrajectoryPoint,
                 settings: _LoopSettings) -> None:
        # The command values are taken now (the resource manager may clamp them after update):
        # those written this cycle, else what the handles hold.
        outputs = self._written
        if outputs is None:
            outputs = {t: [h.get_value() for h in hs] for t, hs in self._cmd.items()}
        traj = self._traj
        start_s = traj.start_time_s if traj is not None and traj.sampled_already else None
        self._state_parts = (time_s, reference, error, self._current, outputs,
                             settings.speed_scaling, start_s)
        if self.on_state is not None:
            try:
                self.on_state()
            except Exception as exc:  # publishing is best effort, the loop goes on
                self.logger.debug("controller_state hook failed: %s", exc)
