"""move_group's `ompl` planning pipeline for one group, as plain data in and plain data out.

One request runs what the AR4 configuration runs, in its order: the request adapters
(CheckStartStateBounds, CheckStartStateCollision), OMPL on a frozen copy of the scene (joint
goals planned directly, pose goals through goal states drawn by collision-aware IK), then the
response adapters (AddTimeOptimalParameterization, ValidateSolution). Each failure is the
moveit_msgs/MoveItErrorCodes value the upstream pipeline gives for it, with a message naming
what was wrong; `MotionPlanner.plan` never raises for a request's content.

Where this differs from upstream, on purpose:
- A goal state that is unusable (a joint goal in collision, a pose no collision-free IK
  solution reaches) answers GOAL_STATE_INVALID at once; upstream's RRTConnect waits for goal
  samples, logs "Unable to sample any valid states for goal tree" and reports a timeout.
- A constraint that cannot be evaluated (unknown link, negative tolerance) refuses the request
  (PLANNING_FAILED, as upstream's INVALID_GOAL_CONSTRAINTS is reported) instead of being
  dropped, so no plan ever ignores part of its goal.
- The timed trajectory is validated densely (ValidateSolution looks only at its samples); a
  plan that fails is planned again with finer motion checks while time remains.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, replace

import numpy as np

from ar4sim.planning.collision import StateValidityChecker
from ar4sim.planning.constraints import (
    ConstraintError,
    Constraints,
    ConstraintSet,
    GoalSampler,
    JointConstraint,
    OrientationConstraint,
    PositionConstraint,
    merge_constraints,
)
from ar4sim.planning.error_codes import MoveItErrorCodes
from ar4sim.planning.errors import PlanningError
from ar4sim.planning.kinematics import GroupKinematics
from ar4sim.planning.ompl_planner import (
    DEFAULT_LONGEST_VALID_SEGMENT_FRACTION,
    GoalRegion,
    PlanningRequest,
    PlanStatus,
    plan,
)
from ar4sim.planning.ompl_planner import PlanResult as OmplResult
from ar4sim.planning.planner_config import OmplPipelineConfig, PlannerConfig, PlannerConfigError
from ar4sim.planning.scene import GroupScene, PlanningScene
from ar4sim.planning.time_parameterization import (
    TimedPoint,
    TimeOptimalParameterization,
    TimingStatus,
)

__all__ = [
    "Constraints",
    "JointConstraint",
    "MotionPlanner",
    "MoveItErrorCodes",
    "OrientationConstraint",
    "PlanRequest",
    "PlanResult",
    "PositionConstraint",
]

PIPELINE_ID = "ompl"
"""The only pipeline the AR4 configuration loads (and the default one)."""
_Check = Callable[[Sequence[float]], bool]
"""Says whether group positions are a valid state."""

# Share of the planning time that drawing pose-goal states may take before OMPL solves.
_GOAL_SAMPLING_SHARE = 0.5
# A plan whose timed path fails the dense check is planned again with motion checks this much
# finer, at most this many rounds in all (within the planning time).
_REPLAN_ROUNDS = 3
_FRACTION_REFINEMENT = 4.0
# The timed path is checked with no joint moving more than this (rad) between checked states:
# under 4 mm at the AR4's full reach (0.75 m). OMPL checks its motions about 20 times more
# coarsely (1 % of the joint space's extent), MoveIt the samples alone. These checks are most
# of a plan's time; bench/planning.py's executions watch for contacts that this would miss.
VALIDATION_RESOLUTION = 0.005
# How far (rad or m) a start state may lie beyond a joint's bound and be put on it.
START_BOUNDS_SLACK = 1e-4
# If the timed path's corner blends cut into an obstacle, it is timed again with tighter
# blends (path_tolerance divided by this), at most this many times.
_BLEND_TIGHTENING = 10.0
_BLEND_RETRIES = 2


@dataclass(frozen=True)
class PlanRequest:
    """A MotionPlanRequest as the pipeline needs it.

    `start` is the full start state by joint name (the caller has merged an `is_diff` start
    with the current state); group joints it lacks keep the scene's current values. A goal is
    reached when any one element of `goals` holds; `path_constraints` hold everywhere. Times
    in seconds; scaling factors outside (0, 1] mean 1.0, as in MoveIt.
    """

    group: str
    start: Mapping[str, float]
    goals: tuple[Constraints, ...]
    path_constraints: Constraints = Constraints()
    planner_id: str = ""
    pipeline_id: str = ""
    num_planning_attempts: int = 1
    allowed_planning_time_s: float = 5.0
    max_velocity_scaling_factor: float = 0.0
    max_acceleration_scaling_factor: float = 0.0


@dataclass(frozen=True)
class PlanResult:
    """What the pipeline answers: an error code, why, and the timed trajectory when there is one.

    `points` are in `joint_names` order, `resample_dt` apart from t = 0; they are also filled
    when the final validation rejected them (INVALID_MOTION_PLAN), as MoveIt fills them.
    `planning_time_s` is the wall time of the whole request.
    """

    error_code: int
    message: str
    joint_names: tuple[str, ...]
    points: tuple[TimedPoint, ...]
    start: Mapping[str, float]
    planning_time_s: float
    planner_id: str

    @property
    def success(self) -> bool:
        """Return True when the code is SUCCESS."""
        return self.error_code == MoveItErrorCodes.SUCCESS


_Answer = Callable[..., PlanResult]
"""`plan`'s answer helper: (code, message, points=()) -> PlanResult."""


class _Refusal(Exception):
    """A request stopped at some stage: the code and message to answer with."""

    def __init__(self, code: MoveItErrorCodes, message: str) -> None:
        super().__init__(message)
        self.code = code
        self.message = message


class MotionPlanner:
    """Plans requests for the scene's group with the OMPL configs and times the result.

    The scene is read only at the start of each `plan` (a frozen checker copy and the current
    joint values); whoever owns the scene serialises its changes with that read. Everything
    else a request uses is its own, so requests may be planned from several threads.
    """

    def __init__(
        self,
        scene: PlanningScene | GroupScene,
        kinematics: GroupKinematics,
        timing: TimeOptimalParameterization,
        planners: OmplPipelineConfig,
        *,
        frame: str = "world",
    ) -> None:
        """Check that the parts agree on the group, its joints and the frame; raise if not."""
        joints = scene.group_joints
        mismatched = [
            (what, names)
            for what, names in (("kinematics", kinematics.joint_names),
                                ("time parameterisation", timing.joint_names))
            if tuple(names) != joints
        ]
        if mismatched:
            what, names = mismatched[0]
            raise PlanningError(
                f"motion planner for group {scene.group!r}: the {what} is for joints "
                f"{list(names)}, the scene's group has {list(joints)}"
            )
        if kinematics.group != scene.group:
            raise PlanningError(
                f"motion planner: kinematics of group {kinematics.group!r}, scene of "
                f"{scene.group!r}"
            )
        if frame != scene.frame or frame != kinematics.model_frame:
            raise PlanningError(
                f"motion planner: planning frame {frame!r}, but the scene plans in "
                f"{scene.frame!r} and the kinematics in {kinematics.model_frame!r}"
            )
        planners.group(scene.group)  # raises PlannerConfigError naming the configured groups
        self.scene = scene
        self.frame = frame
        self.group = scene.group
        self.joint_names = joints
        self._kinematics = kinematics
        self._timing = timing
        self._planners = planners
        self._continuous = frozenset(j for j in joints if scene.arm.joints[j].type == "continuous")

    @property
    def planners(self) -> OmplPipelineConfig:
        """Return the OMPL configs requests are planned with."""
        return self._planners

    def set_planners(self, planners: OmplPipelineConfig) -> None:
        """Plan later requests with `planners` (set_planner_params); raises for a lost group.

        A request already being planned keeps the configs it resolved at its start.
        """
        planners.group(self.group)
        self._planners = planners

    # -- one request ----------------------------------------------------------------------------

    def plan(self, request: PlanRequest) -> PlanResult:
        """Plan `request`; never raises for its content (the code and message say what failed)."""
        started = time.perf_counter()
        state = dict(request.start)
        planner_id = request.planner_id

        def answer(
            code: MoveItErrorCodes, message: str, points: tuple[TimedPoint, ...] = ()
        ) -> PlanResult:
            return PlanResult(
                int(code), message, self.joint_names, points, state,
                time.perf_counter() - started, planner_id,
            )

        try:
            config = self._config(request)
            planner_id = request.planner_id or config.name
            checker, start, state = self._start(request.start)
            goals, path = self._constraints(request)
            return self._solve(request, config, checker, start, goals, path, started, answer)
        except _Refusal as refusal:
            return answer(refusal.code, refusal.message)
        except PlanningError as error:
            # Anything below that still refuses the request's content (a scene or kinematics
            # check) is answered, not raised.
            return answer(MoveItErrorCodes.FAILURE, str(error))

    def time_path(
        self,
        start: Mapping[str, float],
        waypoints: Sequence[Sequence[float]],
        *,
        max_velocity_scaling_factor: float = 0.0,
        max_acceleration_scaling_factor: float = 0.0,
        path_constraints: Constraints = Constraints(),
    ) -> PlanResult:
        """Time a joint path found elsewhere (a Cartesian one) and validate it as a plan's.

        `waypoints` are group states in `joint_names` order, the first one at `start`. Answers
        SUCCESS, INVALID_MOTION_PLAN (a timed state collides or leaves the path constraints;
        the points are filled), FAILURE (timing failed) or the start state's codes of `plan`.
        """
        started = time.perf_counter()
        state = dict(start)

        def answer(
            code: MoveItErrorCodes, message: str, points: tuple[TimedPoint, ...] = ()
        ) -> PlanResult:
            return PlanResult(int(code), message, self.joint_names, points, state,
                              time.perf_counter() - started, "")

        try:
            checker, _, state = self._start(start)
            path = self._constraints_of(path_constraints)
            return self._time_and_validate(
                waypoints, max_velocity_scaling_factor, max_acceleration_scaling_factor,
                checker, path, answer,
            )
        except _Refusal as refusal:
            return answer(refusal.code, refusal.message)
        except PlanningError as error:
            return answer(MoveItErrorCodes.FAILURE, str(error))

    def _constraints_of(self, constraints: Constraints) -> ConstraintSet:
        try:
            return self._compile(constraints, self._kinematics.fork(), "path constraints")
        except ConstraintError as error:
            raise _Refusal(MoveItErrorCodes.FAILURE, str(error)) from error

    def _config(self, request: PlanRequest) -> PlannerConfig:
        if request.pipeline_id not in ("", PIPELINE_ID):
            raise _Refusal(
                MoveItErrorCodes.FAILURE,
                f"no planning pipeline {request.pipeline_id!r}; valid: '{PIPELINE_ID}' (or '')",
            )
        if request.group != self.group:
            # Upstream: the planning context cannot be created for the group.
            raise _Refusal(
                MoveItErrorCodes.PLANNING_FAILED,
                f"cannot plan for group {request.group!r}: this planner plans group "
                f"{self.group!r}",
            )
        try:
            config, _matched = self._planners.resolve(self.group, request.planner_id)
        except PlannerConfigError as error:
            raise _Refusal(MoveItErrorCodes.PLANNING_FAILED, str(error)) from error
        # An unknown planner_id falls back to the group default, as MoveIt does (it warns).
        return config

    def _start(
        self, requested: Mapping[str, float]
    ) -> tuple[StateValidityChecker, tuple[float, ...], dict[str, float]]:
        """Apply CheckStartStateBounds and CheckStartStateCollision on a frozen scene copy."""
        current = self.scene.positions()
        moving = {j.name for j in self.scene.arm.moving_joints()}
        unknown = sorted(set(requested) - moving)
        if unknown:
            raise _Refusal(
                MoveItErrorCodes.START_STATE_INVALID,
                f"start state names joints the arm does not have: {', '.join(unknown)}; "
                f"valid: {', '.join(current)}",
            )
        # Mimic joints follow their leader: a value given for one (joint_states carry them) is
        # not a degree of freedom of the state.
        given = {k: _number(v) for k, v in requested.items() if k in current}
        state = {**current, **given}
        bad = sorted(k for k, v in state.items() if not math.isfinite(v))
        if bad:
            raise _Refusal(
                MoveItErrorCodes.START_STATE_INVALID,
                f"start state has no finite value for {', '.join(bad)}",
            )
        # A joint driven onto its limit reads a hair beyond it now and then (MuJoCo's joint
        # limits are soft: a jaw closing on its stop passes it by tens of micrometres while it
        # settles): within START_BOUNDS_SLACK of a bound the start is put on the bound instead
        # of refused.
        start = tuple(
            min(max(state[j], b.lower), b.upper)
            if b.lower - START_BOUNDS_SLACK <= state[j] <= b.upper + START_BOUNDS_SLACK
            else state[j]
            for j, b in zip(self.joint_names, self.scene.bounds, strict=True)
        )
        state.update(zip(self.joint_names, start, strict=True))
        outside = [
            f"{b.name} = {v:.6g} not in [{b.lower:.6g}, {b.upper:.6g}]"
            for b, v in zip(self.scene.bounds, start, strict=True)
            if not b.contains(v)
        ]
        if outside:
            raise _Refusal(
                MoveItErrorCodes.START_STATE_INVALID,
                "Start state out of bounds: " + "; ".join(outside),
            )
        checker = self.scene.validity_checker()
        checker.set_joint_positions(state)
        validity = checker.check(start)
        if not validity.valid:
            raise _Refusal(
                MoveItErrorCodes.START_STATE_IN_COLLISION,
                "start state in collision: " + _contacts_text(validity),
            )
        return checker, start, state

    def _constraints(
        self, request: PlanRequest
    ) -> tuple[tuple[ConstraintSet, ...], ConstraintSet]:
        """Compile each goal merged with the path constraints; refuse unusable ones."""
        kin = self._kinematics.fork()
        if not request.goals or all(g.empty for g in request.goals):
            raise _Refusal(
                MoveItErrorCodes.PLANNING_FAILED,
                "the request has no goal constraints (INVALID_GOAL_CONSTRAINTS)",
            )
        try:
            path = self._compile(request.path_constraints, kin, "path constraints")
            goals = tuple(
                self._compile(merge_constraints(goal, request.path_constraints), kin,
                              f"goal {index}")
                for index, goal in enumerate(request.goals)
                if not goal.empty
            )
        except ConstraintError as error:
            # Upstream drops a constraint it cannot configure; planning without it could
            # reach a state the caller did not ask for, so the request is refused instead.
            raise _Refusal(
                MoveItErrorCodes.PLANNING_FAILED, f"{error} (INVALID_GOAL_CONSTRAINTS)"
            ) from error
        return goals, path

    def _compile(self, constraints: Constraints, kin: GroupKinematics, what: str) -> ConstraintSet:
        try:
            return ConstraintSet(
                constraints, kin, self.scene.bounds, frame=self.frame,
                continuous_joints=self._continuous,
            )
        except ConstraintError as error:
            raise ConstraintError(f"{what}: {error}") from error

    def _solve(
        self,
        request: PlanRequest,
        config: PlannerConfig,
        checker: StateValidityChecker,
        start: tuple[float, ...],
        goals: tuple[ConstraintSet, ...],
        path: ConstraintSet,
        started: float,
        answer: _Answer,
    ) -> PlanResult:
        budget_s = (
            request.allowed_planning_time_s if request.allowed_planning_time_s > 0.0 else 1.0
        )

        def is_valid(q: Sequence[float]) -> bool:
            return checker.check(q).valid and (path.empty or path.satisfied(q))

        goal, samplers = self._goal(goals, start, is_valid, started + budget_s)
        fraction = config.longest_valid_segment_fraction or DEFAULT_LONGEST_VALID_SEGMENT_FRACTION
        rejected: PlanResult | None = None
        for _round in range(_REPLAN_ROUNDS):
            left_s = budget_s - (time.perf_counter() - started)
            if rejected is not None and left_s <= 0.0:
                break
            for sampler in samplers:
                sampler.rewind()  # a later round starts from the goal states already found
            outcome = plan(
                PlanningRequest(
                    bounds=[(b.lower, b.upper) for b in self.scene.bounds],
                    is_valid=is_valid,
                    start=start,
                    goal=goal,
                    allowed_planning_time_s=max(1e-3, left_s),
                    num_planning_attempts=request.num_planning_attempts,
                    goal_tolerance=_goal_tolerance(goals),
                    longest_valid_segment_fraction=fraction,
                ),
                config,
            )
            if not outcome.solved:
                if rejected is not None:
                    break  # a finer replan found nothing: the rejected plan is the answer
                why = self._failure(outcome, goals, samplers, checker, budget_s)
                raise _Refusal(self._failure_code(request, outcome.error_code),
                               f"{config.name}: {why}")
            result = self._time_and_validate(
                outcome.path, request.max_velocity_scaling_factor,
                request.max_acceleration_scaling_factor, checker, path, answer,
            )
            if result.error_code != MoveItErrorCodes.INVALID_MOTION_PLAN:
                return result
            # OMPL checks motions only every `fraction` of the space's extent and may have
            # stepped over a thin part; plan again with finer motion checks.
            rejected = result
            fraction /= _FRACTION_REFINEMENT
        assert rejected is not None
        return rejected

    @staticmethod
    def _failure_code(request: PlanRequest, code: int) -> MoveItErrorCodes:
        # Upstream's parallel solve (more than one attempt) reports every failure as FAILURE.
        if request.num_planning_attempts > 1:
            return MoveItErrorCodes.FAILURE
        return MoveItErrorCodes(int(code))

    def _failure(
        self,
        outcome: OmplResult,
        goals: tuple[ConstraintSet, ...],
        samplers: tuple[GoalSampler, ...],
        checker: StateValidityChecker,
        budget_s: float,
    ) -> str:
        """Say why OMPL found no path."""
        if outcome.status is PlanStatus.INVALID_GOAL:
            return self._goal_failure(goals, samplers, checker, outcome.message)
        if outcome.status is PlanStatus.INVALID_START:
            return f"start state invalid: {outcome.message} (path constraints?)"
        if outcome.status is PlanStatus.APPROXIMATE:
            return f"only an approximate path (ending off the goal) in {budget_s:g} s"
        if outcome.status is PlanStatus.TIMED_OUT:
            return f"no path to the goal in {budget_s:g} s"
        return outcome.message or outcome.status.value

    def _goal(
        self,
        goals: tuple[ConstraintSet, ...],
        start: tuple[float, ...],
        is_valid: _Check,
        deadline_s: float,
    ) -> tuple[tuple[float, ...] | GoalRegion, tuple[GoalSampler, ...]]:
        """Return the OMPL goal: joint positions for one full joint goal, else a sampled region."""
        only = goals[0] if len(goals) == 1 else None
        if only is not None and _direct_joint_goal(only):
            target = only.joint_target()
            if not only.satisfied(target):
                raise _Refusal(
                    MoveItErrorCodes.GOAL_STATE_INVALID,
                    "the joint goal misses the goal's own position or orientation constraints",
                )
            return target, ()
        now = time.perf_counter()
        sampling_deadline = now + _GOAL_SAMPLING_SHARE * max(0.0, deadline_s - now)
        rng = np.random.default_rng()
        timeout = self._kinematics.settings.timeout_s
        samplers = tuple(
            g.sampler(start, is_valid, sampling_deadline, rng, ik_timeout_s=timeout)
            for g in goals
        )
        turn = [0]

        def sample() -> tuple[float, ...] | None:
            # Goal elements take turns, so every element of an OR goal gets samples.
            sampler = samplers[turn[0] % len(samplers)]
            turn[0] += 1
            return sampler.replay_or_draw()

        def distance(q: Sequence[float]) -> float:
            best = min(g.distance(q) for g in goals)
            return 0.0 if best == 0.0 else max(best, 2e-9)

        return GoalRegion(sample, distance, threshold=1e-9), samplers

    def _goal_failure(
        self,
        goals: tuple[ConstraintSet, ...],
        samplers: tuple[GoalSampler, ...],
        checker: StateValidityChecker,
        fallback: str,
    ) -> str:
        """Say why no goal state was usable: the goal's contacts, or what IK ran into."""
        if not samplers:
            target = goals[0].joint_target()
            validity = checker.check(target)
            if not validity.valid:
                return "goal state in collision: " + _contacts_text(validity)
            return f"goal state invalid: {fallback} (path constraints?)"
        parts = []
        for index, sampler in enumerate(samplers):
            s = sampler.stats
            links = ", ".join(sampler.constraints.pose_links) or "joints"
            parts.append(
                f"goal {index} ({links}): {s.draws} draws, {s.ik_failures} without an IK "
                f"solution, {s.rejected} in collision or off the path constraints, "
                f"{s.unsatisfied} missing the goal"
            )
        return "no valid goal state found: " + "; ".join(parts)

    def _time_and_validate(
        self,
        waypoints: Sequence[Sequence[float]],
        velocity_scaling: float,
        acceleration_scaling: float,
        checker: StateValidityChecker,
        path: ConstraintSet,
        answer: _Answer,
    ) -> PlanResult:
        """AddTimeOptimalParameterization, then ValidateSolution on the timed samples.

        The samples are checked densely (every VALIDATION_RESOLUTION rad along the straight lines a
        controller follows between them), not only at the samples as upstream does; corner
        blends that cut into an obstacle are retried with tighter blends.
        """
        timing = self._timing
        points: tuple[TimedPoint, ...] = ()
        problem = ""
        for _attempt in range(_BLEND_RETRIES + 1):
            timed = timing.compute(waypoints, velocity_scaling, acceleration_scaling)
            if timed.status is not TimingStatus.SUCCESS:
                raise _Refusal(
                    MoveItErrorCodes.FAILURE, f"time parameterisation failed: {timed.message}"
                )
            points = timed.points
            positions = [p.positions for p in points]
            validity = checker.check_path(positions, VALIDATION_RESOLUTION)
            if validity.valid:
                off = None if path.empty else next(
                    (i for i, q in enumerate(positions) if not path.satisfied(q)), None
                )
                if off is None:
                    return answer(MoveItErrorCodes.SUCCESS, "", points)
                problem = f"point {off} violates the path constraints"
                break
            problem = (
                f"the timed path collides after point {validity.segment}: "
                + _contacts_text(validity.validity)
            )
            timing = TimeOptimalParameterization(
                timing.limits,
                replace(timing.settings,
                        path_tolerance=timing.settings.path_tolerance / _BLEND_TIGHTENING),
            )
        return answer(MoveItErrorCodes.INVALID_MOTION_PLAN, problem, points)


def _number(value: object) -> float:
    """Return `value` as a float, NaN where it is none (refused by the caller's check)."""
    try:
        return float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        return math.nan


def _direct_joint_goal(goal: ConstraintSet) -> bool:
    """Return True when the goal is one joint state (continuous joints wrap: sampled instead)."""
    return goal.fixes_all_joints and not any(j.continuous for j in goal.joints)


def _goal_tolerance(goals: tuple[ConstraintSet, ...]) -> float:
    """Return the Euclidean goal threshold of a full joint goal: its narrowest window half."""
    widths = [
        min(j.target - j.low, j.high - j.target) for g in goals for j in g.joints
    ]
    narrowest = min(widths, default=1e-4)
    return max(narrowest, 1e-9)


def _contacts_text(validity: object) -> str:
    contacts = getattr(validity, "contacts", ())
    if not contacts:
        return getattr(validity, "reason", "") or "invalid"
    pairs = sorted({f"{c.first}–{c.second}" for c in contacts})
    return ", ".join(pairs)
