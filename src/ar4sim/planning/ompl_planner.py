"""Sampling-based planning in a group's joint space with OMPL, as MoveIt's OMPL interface does it.

A request gives the joint bounds, a state validity checker, a start and a goal (joint positions,
or a region given by a sampler and a distance); `plan` solves it with the named planner config,
simplifies the path in the time left and interpolates it to the motion-check resolution. `plan`
never raises: every outcome is a `PlanStatus`.
"""

from __future__ import annotations

import enum
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou

from ar4sim.planning.error_codes import MoveItErrorCodes
from ar4sim.planning.errors import PlanningError
from ar4sim.planning.planner_config import PlannerConfig

JointPositions = tuple[float, ...]
ValidityChecker = Callable[[Sequence[float]], bool]

DEFAULT_LONGEST_VALID_SEGMENT_FRACTION = 0.01
"""OMPL's and MoveIt's default motion-check resolution, as a fraction of the largest extent."""
MIN_WAYPOINTS = 2
GOAL_SAMPLES = 10
"""How many goal states a region goal is sampled into, as MoveIt's goal sampler keeps."""
GOAL_SAMPLING_ATTEMPTS = 1000


class PlanningRequestError(PlanningError):
    """A planning request that cannot be posed (wrong sizes, empty bounds, bad time budget)."""


class PlanStatus(enum.Enum):
    """How a planning request ended."""

    SOLVED = "solved"
    APPROXIMATE = "approximate"
    """The planner ran out of time with a path that ends near, not at, the goal."""
    TIMED_OUT = "timed_out"
    INVALID_START = "invalid_start"
    INVALID_GOAL = "invalid_goal"
    FAILED = "failed"
    """No solution for another reason (planner unavailable, planner error); see `message`."""


@dataclass(frozen=True)
class GoalRegion:
    """A goal as a set: states within `threshold` of it by `distance` satisfy it.

    `sample` returns joint positions inside the region (e.g. an IK solution), or None when it
    could not find one; `distance` gives how far joint positions are from the region (0 inside).
    """

    sample: Callable[[], Sequence[float] | None]
    distance: Callable[[Sequence[float]], float]
    threshold: float = 1e-4

    def __post_init__(self) -> None:
        if not self.threshold > 0.0:
            raise PlanningRequestError(f"goal region: threshold must be > 0, got {self.threshold}")


Goal = Sequence[float] | GoalRegion


@dataclass(frozen=True)
class PlanningRequest:
    """One query in joint space: bounds (rad or m), validity, start, goal and the time budget."""

    bounds: Sequence[tuple[float, float]]
    is_valid: ValidityChecker
    start: Sequence[float]
    goal: Goal
    allowed_planning_time_s: float = 1.0
    num_planning_attempts: int = 1
    goal_tolerance: float = 1e-4
    """For a joint goal: how far (Euclidean, joint space) the path end may be from it."""
    longest_valid_segment_fraction: float | None = None
    """Overrides the planner config's resolution; None = the config's, else OMPL's 0.01."""

    def __post_init__(self) -> None:
        dimension = len(self.bounds)
        if dimension == 0:
            raise PlanningRequestError("planning request: no joints (bounds is empty)")
        for index, (low, high) in enumerate(self.bounds):
            if not (math.isfinite(low) and math.isfinite(high) and low < high):
                raise PlanningRequestError(
                    f"planning request: bounds[{index}] = ({low}, {high}); "
                    "need finite low < high (rad or m)"
                )
        if len(self.start) != dimension:
            raise PlanningRequestError(
                f"planning request: start has {len(self.start)} values for {dimension} joints"
            )
        if not isinstance(self.goal, GoalRegion) and len(self.goal) != dimension:
            raise PlanningRequestError(
                f"planning request: goal has {len(self.goal)} values for {dimension} joints"
            )
        if not self.goal_tolerance > 0.0:
            raise PlanningRequestError(
                f"planning request: goal_tolerance must be > 0, got {self.goal_tolerance}"
            )
        fraction = self.longest_valid_segment_fraction
        if fraction is not None and not 0.0 < fraction <= 1.0:
            raise PlanningRequestError(
                "planning request: longest_valid_segment_fraction must be in (0, 1], "
                f"got {fraction}"
            )

    @property
    def planning_time_s(self) -> float:
        """The time budget actually used: ≤ 0 means 1.0 s, as MoveIt's pipeline does."""
        return self.allowed_planning_time_s if self.allowed_planning_time_s > 0.0 else 1.0

    @property
    def attempts(self) -> int:
        """Number of solves: < 1 means 1, as MoveIt does."""
        return max(1, self.num_planning_attempts)


@dataclass(frozen=True)
class PlanResult:
    """The outcome of `plan`: status, the joint-space path and how long it took."""

    status: PlanStatus
    path: tuple[JointPositions, ...] = ()
    planning_time_s: float = 0.0
    """Solve + simplification time, what MoveIt reports as planning_time."""
    planner_id: str = ""
    message: str = ""
    attempts_solved: int = 0
    error_code: MoveItErrorCodes = MoveItErrorCodes.PLANNING_FAILED
    """What MoveIt's OMPL interface reports for this outcome (single-attempt rule)."""
    invalid_state_checks: int = 0
    """Validity checks whose checker raised (counted as invalid states)."""

    @property
    def solved(self) -> bool:
        """Whether the path reaches the goal."""
        return self.status is PlanStatus.SOLVED


def set_ompl_log_level(level: str) -> None:
    """Set OMPL's console output for the whole process: 'debug', 'info', 'warn', 'error', 'none'.

    OMPL's log level is one process-wide setting of the C++ library; whoever owns the process
    (a node's main) sets it once.
    """
    levels = {
        "debug": ou.LOG_DEBUG,
        "info": ou.LOG_INFO,
        "warn": ou.LOG_WARN,
        "error": ou.LOG_ERROR,
        "none": ou.LOG_NONE,
    }
    if level not in levels:
        raise PlanningRequestError(f"OMPL log level {level!r}; valid: {sorted(levels)}")
    ou.setLogLevel(levels[level])


@dataclass
class _CheckerStats:
    raised: int = 0
    last_error: str = ""


@dataclass
class _Space:
    """The OMPL objects for one request; they live only as long as the request."""

    space: Any
    info: Any
    stats: _CheckerStats = field(default_factory=_CheckerStats)


def _state_values(state: Any, dimension: int) -> list[float]:
    return [state[i] for i in range(dimension)]


def _build_space(request: PlanningRequest, fraction: float) -> _Space:
    dimension = len(request.bounds)
    space = ob.RealVectorStateSpace(dimension)
    bounds = ob.RealVectorBounds(dimension)
    for index, (low, high) in enumerate(request.bounds):
        bounds.setLow(index, float(low))
        bounds.setHigh(index, float(high))
    space.setBounds(bounds)
    space.setLongestValidSegmentFraction(fraction)
    info = ob.SpaceInformation(space)
    built = _Space(space, info)
    checker = request.is_valid
    stats = built.stats

    def is_valid(state: Any) -> bool:
        # OMPL calls this from C++: an exception must not cross it, so a raising checker
        # counts the state as invalid and is reported in the result.
        try:
            return bool(checker(_state_values(state, dimension)))
        except Exception as error:  # noqa: BLE001 - any checker failure means "not valid"
            stats.raised += 1
            stats.last_error = f"{type(error).__name__}: {error}"
            return False

    info.setStateValidityChecker(is_valid)
    info.setup()
    return built


def _make_state(built: _Space, values: Sequence[float]) -> Any:
    state = built.info.allocState()
    for index, value in enumerate(values):
        state[index] = float(value)
    return state


class _RegionGoal(ob.GoalSampleableRegion):  # type: ignore[misc]
    """A GoalSampleableRegion over pre-drawn samples and the caller's distance."""

    def __init__(self, built: _Space, region: GoalRegion, samples: list[list[float]]) -> None:
        super().__init__(built.info)
        self.setThreshold(region.threshold)
        self._dimension = len(samples[0])
        self._region = region
        self._samples = samples
        self._next = 0
        self._stats = built.stats

    def distanceGoal(self, state: Any) -> float:  # noqa: N802 - OMPL's name
        """Return the caller's distance to the region; a failing distance is infinitely far."""
        try:
            return float(self._region.distance(_state_values(state, self._dimension)))
        except Exception as error:  # noqa: BLE001
            self._stats.raised += 1
            self._stats.last_error = f"{type(error).__name__}: {error}"
            return math.inf

    def sampleGoal(self, state: Any) -> None:  # noqa: N802 - OMPL's name
        """Write the next pre-drawn goal sample into `state`, cycling through them."""
        values = self._samples[self._next % len(self._samples)]
        self._next += 1
        for index, value in enumerate(values):
            state[index] = value

    def maxSampleCount(self) -> int:  # noqa: N802 - OMPL's name
        """Return how many distinct goal states there are."""
        return len(self._samples)


def _draw_goal_samples(
    request: PlanningRequest, region: GoalRegion, built: _Space
) -> tuple[list[list[float]], str]:
    """Draw up to GOAL_SAMPLES valid states of the region; return them and why none, if none."""
    samples: list[list[float]] = []
    reason = "the sampler found no state in the region"
    dimension = len(request.bounds)
    for _ in range(GOAL_SAMPLING_ATTEMPTS):
        if len(samples) >= GOAL_SAMPLES:
            break
        try:
            drawn = region.sample()
        except Exception as error:  # noqa: BLE001 - a failing sampler is a failed draw
            reason = f"the goal sampler raised {type(error).__name__}: {error}"
            continue
        if drawn is None:
            continue
        if len(drawn) != dimension:
            reason = f"the goal sampler returned {len(drawn)} values for {dimension} joints"
            continue
        state = _make_state(built, drawn)
        if not built.info.satisfiesBounds(state):
            reason = "every goal sample was out of bounds"
        elif not built.info.isValid(state):
            reason = "every goal sample was invalid"
        else:
            samples.append([float(v) for v in drawn])
    return samples, reason


def _make_planner(config: PlannerConfig, built: _Space) -> tuple[Any | None, str]:
    """Return the configured OMPL planner, or None and why it cannot be built."""
    planner_type = config.planner_type
    if planner_type.ompl_class is None:
        return None, (
            f"planner type {planner_type.name} (config {config.name}) is not in this OMPL "
            "build's Python bindings"
        )
    planner = getattr(og, planner_type.ompl_class)(built.info)
    for name, value in config.parameters.items():
        setter = planner_type.parameters[name].setter
        if setter is None:
            continue
        try:
            getattr(planner, setter)(value)
        except Exception as error:  # noqa: BLE001 - OMPL rejects some values at runtime
            return None, f"{config.name}: OMPL refused {name}={value!r}: {error}"
    return planner, ""


_OMPL_STATUS = {
    "EXACT_SOLUTION": PlanStatus.SOLVED,
    "APPROXIMATE_SOLUTION": PlanStatus.APPROXIMATE,
    "TIMEOUT": PlanStatus.TIMED_OUT,
    "INVALID_START": PlanStatus.INVALID_START,
    "INVALID_GOAL": PlanStatus.INVALID_GOAL,
}


@dataclass
class _Attempt:
    status: PlanStatus
    path: Any = None
    length: float = math.inf


def _solve_once(
    config: PlannerConfig, built: _Space, problem: Any, deadline: float
) -> tuple[_Attempt, str]:
    planner, why = _make_planner(config, built)
    if planner is None:
        return _Attempt(PlanStatus.FAILED), why
    planner.setProblemDefinition(problem)
    planner.setup()
    budget = max(0.0, deadline - time.perf_counter())
    try:
        outcome = planner.solve(ob.timedPlannerTerminationCondition(budget))
    except Exception as error:  # noqa: BLE001 - report, never raise out of plan()
        return _Attempt(PlanStatus.FAILED), f"{config.name}: OMPL raised {error}"
    status = _OMPL_STATUS.get(outcome.getStatus().name, PlanStatus.FAILED)
    if status in (PlanStatus.SOLVED, PlanStatus.APPROXIMATE) and problem.hasSolution():
        path = og.PathGeometric(problem.getSolutionPath())
        return _Attempt(status, path, path.length()), ""
    return _Attempt(status), outcome.asString()


def _error_code(status: PlanStatus, solve_time_s: float, budget_s: float) -> MoveItErrorCodes:
    """Map a status to MoveIt's code for one solve (approximate is a timeout only past budget)."""
    if status is PlanStatus.SOLVED:
        return MoveItErrorCodes.SUCCESS
    if status is PlanStatus.TIMED_OUT:
        return MoveItErrorCodes.TIMED_OUT
    if status is PlanStatus.APPROXIMATE:
        return (
            MoveItErrorCodes.TIMED_OUT
            if solve_time_s >= budget_s
            else MoveItErrorCodes.PLANNING_FAILED
        )
    if status is PlanStatus.INVALID_START:
        return MoveItErrorCodes.START_STATE_INVALID
    if status is PlanStatus.INVALID_GOAL:
        return MoveItErrorCodes.GOAL_STATE_INVALID
    return MoveItErrorCodes.PLANNING_FAILED


def plan(request: PlanningRequest, config: PlannerConfig) -> PlanResult:
    """Solve `request` with `config`; never raises, every outcome is a status.

    With several attempts they run one after another, each given an equal share of the time
    left, and the shortest exact path wins (MoveIt runs them in parallel threads and hybridises
    the paths; here a Python validity checker holds the interpreter lock, so threads would not
    run faster). The winner is simplified in the time that remains and interpolated so that
    consecutive waypoints are at most one motion-check segment apart.
    """
    started = time.perf_counter()
    budget_s = request.planning_time_s
    deadline = started + budget_s
    fraction = request.longest_valid_segment_fraction
    if fraction is None:
        fraction = config.longest_valid_segment_fraction or DEFAULT_LONGEST_VALID_SEGMENT_FRACTION
    built = _build_space(request, fraction)

    def finish(
        status: PlanStatus,
        message: str,
        path: tuple[JointPositions, ...] = (),
        solved: int = 0,
        solve_time_s: float | None = None,
    ) -> PlanResult:
        elapsed = time.perf_counter() - started
        return PlanResult(
            status=status,
            path=path,
            planning_time_s=elapsed,
            planner_id=config.name,
            message=message,
            attempts_solved=solved,
            error_code=_error_code(
                status, elapsed if solve_time_s is None else solve_time_s, budget_s
            ),
            invalid_state_checks=built.stats.raised,
        )

    # The start is checked before any solve: OMPL would only log and skip a bad one.
    start = _make_state(built, request.start)
    if not built.info.satisfiesBounds(start):
        return finish(PlanStatus.INVALID_START, "start state out of bounds")
    if not built.info.isValid(start):
        return finish(PlanStatus.INVALID_START, _invalid("start state is invalid", built))

    problem = ob.ProblemDefinition(built.info)
    problem.addStartState(start)
    goal_keepalive: Any = None  # OMPL holds the Python goal weakly: keep it alive to the end
    if isinstance(request.goal, GoalRegion):
        samples, reason = _draw_goal_samples(request, request.goal, built)
        if not samples:
            return finish(PlanStatus.INVALID_GOAL, reason)
        goal_keepalive = _RegionGoal(built, request.goal, samples)
        problem.setGoal(goal_keepalive)
    else:
        goal = _make_state(built, request.goal)
        if not built.info.satisfiesBounds(goal):
            return finish(PlanStatus.INVALID_GOAL, "goal state out of bounds")
        if not built.info.isValid(goal):
            return finish(PlanStatus.INVALID_GOAL, _invalid("goal state is invalid", built))
        problem.setGoalState(goal, request.goal_tolerance)

    best: _Attempt | None = None
    last_status, last_message, solved = PlanStatus.TIMED_OUT, "", 0
    for attempt in range(request.attempts):
        left = deadline - time.perf_counter()
        if left <= 0.0:
            break
        # Each attempt has its own problem so that solutions of earlier attempts do not leak in.
        attempt_problem = problem if attempt == 0 else problem.clone()
        attempt_problem.clearSolutionPaths()
        outcome, message = _solve_once(
            config,
            built,
            attempt_problem,
            time.perf_counter() + left / (request.attempts - attempt),
        )
        last_status, last_message = outcome.status, message
        if outcome.status is PlanStatus.SOLVED:
            solved += 1
        if outcome.path is not None and _better(outcome, best):
            best = outcome
        if outcome.status in (PlanStatus.INVALID_START, PlanStatus.INVALID_GOAL, PlanStatus.FAILED):
            break  # the same request fails the same way again
    solve_time_s = time.perf_counter() - started

    if best is None:
        return finish(
            last_status, last_message or "no path found", solved=solved, solve_time_s=solve_time_s
        )
    path = best.path
    if config.simplify_solutions and best.status is PlanStatus.SOLVED:
        left = deadline - time.perf_counter()
        if left > 0.0:
            og.PathSimplifier(built.info).simplify(path, ob.timedPlannerTerminationCondition(left))
    if config.interpolate:
        # Each edge is split exactly where the motion validator checked it, so every waypoint
        # is a state that was found valid (a count spread over the whole path would not be).
        path.interpolate()
    dimension = len(request.bounds)
    waypoints = tuple(
        tuple(_state_values(path.getState(i), dimension)) for i in range(path.getStateCount())
    )
    if len(waypoints) < MIN_WAYPOINTS:  # a start that already satisfies the goal
        waypoints = (waypoints[0], waypoints[0])
    return finish(
        best.status,
        "" if best.status is PlanStatus.SOLVED else last_message,
        waypoints,
        solved,
        solve_time_s,
    )


def _better(candidate: _Attempt, best: _Attempt | None) -> bool:
    """Exact beats approximate; among equals the shorter path wins."""
    if best is None:
        return True
    exact_candidate = candidate.status is PlanStatus.SOLVED
    exact_best = best.status is PlanStatus.SOLVED
    if exact_candidate != exact_best:
        return exact_candidate
    return candidate.length < best.length


def _invalid(what: str, built: _Space) -> str:
    if built.stats.last_error:
        return f"{what} (the validity checker raised {built.stats.last_error})"
    return what
