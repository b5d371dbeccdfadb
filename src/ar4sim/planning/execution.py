"""The checks move_group's trajectory execution manager makes around one execution.

Before sending: does the trajectory start where the arm is (`allowed_start_tolerance`)? While
it runs: how long may it take (`allowed_execution_duration_scaling`, `…_goal_duration_margin`),
and is what is left of it still free after the scene changed? Plain functions over plain data;
the node that executes calls them from its monitor loop, so none of them raises for its input.
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from ar4sim.planning.collision import PathValidity, StateValidityChecker
from ar4sim.planning.error_codes import MoveItErrorCodes
from ar4sim.planning.errors import PlanningError
from ar4sim.planning.time_parameterization import TimedPoint

PARAMETER_PREFIX = "trajectory_execution."


class ExecutionConfigError(PlanningError):
    """Execution settings that cannot be used; the message names the parameter and valid values."""


@dataclass(frozen=True)
class ExecutionSettings:
    """The `trajectory_execution.*` parameters (code defaults; the AR4 launch sets scaling 1.2).

    `allowed_start_tolerance` (rad or m) of 0 disables the start check; with
    `execution_duration_monitoring` false an execution may take any time.
    """

    allowed_execution_duration_scaling: float = 1.1
    allowed_goal_duration_margin: float = 0.5
    allowed_start_tolerance: float = 0.01
    execution_duration_monitoring: bool = True

    def __post_init__(self) -> None:
        checks = (
            ("allowed_execution_duration_scaling", self.allowed_execution_duration_scaling > 0.0,
             "a factor > 0"),
            ("allowed_goal_duration_margin", self.allowed_goal_duration_margin >= 0.0,
             "seconds ≥ 0"),
            ("allowed_start_tolerance", self.allowed_start_tolerance >= 0.0,
             "rad ≥ 0 (0 disables the check)"),
        )
        for name, ok, valid in checks:
            value = getattr(self, name)
            if not (ok and math.isfinite(value)):
                raise ExecutionConfigError(
                    f"{PARAMETER_PREFIX}{name}: expected {valid}, got {value!r}"
                )

    @classmethod
    def from_parameters(cls, parameters: Mapping[str, object]) -> ExecutionSettings:
        """Return the settings from move_group's flattened parameters (others are ignored)."""
        values: dict[str, object] = {}
        for name, default in (
            ("allowed_execution_duration_scaling", 1.1),
            ("allowed_goal_duration_margin", 0.5),
            ("allowed_start_tolerance", 0.01),
        ):
            value = parameters.get(PARAMETER_PREFIX + name, default)
            if isinstance(value, bool) or not isinstance(value, int | float):
                raise ExecutionConfigError(
                    f"{PARAMETER_PREFIX}{name}: expected a number, got {value!r}"
                )
            values[name] = float(value)
        monitoring = parameters.get(PARAMETER_PREFIX + "execution_duration_monitoring", True)
        if not isinstance(monitoring, bool):
            raise ExecutionConfigError(
                f"{PARAMETER_PREFIX}execution_duration_monitoring: expected true or false, "
                f"got {monitoring!r}"
            )
        return cls(execution_duration_monitoring=monitoring, **values)  # type: ignore[arg-type]


def start_deviation(planned_start: Sequence[float], current: Sequence[float]) -> float:
    """Return the largest |planned − current| over the joints (rad or m).

    Sequences of different lengths, or a non-finite value, deviate infinitely.
    """
    if len(planned_start) != len(current):
        return math.inf
    return max(
        (_deviation(p, c) for p, c in zip(planned_start, current, strict=True)), default=0.0
    )


def check_start(
    planned_start: Sequence[float],
    current: Sequence[float],
    settings: ExecutionSettings,
    joint_names: Sequence[str] = (),
) -> tuple[int, str]:
    """Return (SUCCESS, "") if the trajectory starts where the arm is, else (CONTROL_FAILED, why).

    Upstream validation aborts the execution and move_group reports CONTROL_FAILED.
    """
    tolerance = settings.allowed_start_tolerance
    if tolerance == 0.0 or start_deviation(planned_start, current) <= tolerance:
        return int(MoveItErrorCodes.SUCCESS), ""
    if len(planned_start) != len(current):
        return int(MoveItErrorCodes.CONTROL_FAILED), (
            f"the trajectory starts with {len(planned_start)} joint values, the current state"
            f" has {len(current)}"
        )
    index = max(
        range(len(current)),
        key=lambda i: _deviation(planned_start[i], current[i]),
    )
    name = joint_names[index] if index < len(joint_names) else f"joint {index}"
    return int(MoveItErrorCodes.CONTROL_FAILED), (
        f"start point deviates from current robot state more than {tolerance:g} at {name}: "
        f"planned {float(planned_start[index]):.6g}, current {float(current[index]):.6g}"
    )


def _deviation(planned: float, current: float) -> float:
    delta = abs(float(planned) - float(current))
    return delta if math.isfinite(delta) else math.inf


def allowed_duration_s(trajectory_duration_s: float, settings: ExecutionSettings) -> float:
    """Return how long an execution may take (s): duration × scaling + margin.

    Infinite when `execution_duration_monitoring` is off.
    """
    if not settings.execution_duration_monitoring:
        return math.inf
    return (
        max(0.0, trajectory_duration_s) * settings.allowed_execution_duration_scaling
        + settings.allowed_goal_duration_margin
    )


def remaining_positions(points: Sequence[TimedPoint], elapsed_s: float) -> list[tuple[float, ...]]:
    """Return the rest of a timed trajectory after `elapsed_s`: where it is now, then what follows.

    The current position is interpolated linearly between the samples around `elapsed_s`;
    past the end the rest is the final position alone, and nothing is left of no points.
    """
    if not points:
        return []
    times = [p.time_from_start_s for p in points]
    after = bisect.bisect_right(times, elapsed_s)
    if after >= len(points):
        return [points[-1].positions]
    if after == 0:
        return [p.positions for p in points]
    before = points[after - 1]
    nxt = points[after]
    span = nxt.time_from_start_s - before.time_from_start_s
    share = (elapsed_s - before.time_from_start_s) / span if span > 0.0 else 1.0
    now = tuple(a + (b - a) * share for a, b in zip(before.positions, nxt.positions, strict=True))
    return [now] + [p.positions for p in points[after:]]


def remaining_path_valid(
    checker: StateValidityChecker,
    remaining_positions: Sequence[Sequence[float]],
    resolution: float,
) -> bool:
    """Return True if the remaining path is still collision-free in `checker`'s scene.

    `checker` holds the changed scene (other arms where they are now); states are checked at
    most `resolution` (rad or m) apart. Nothing left is valid.
    """
    return remaining_path_check(checker, remaining_positions, resolution).valid


def remaining_path_check(
    checker: StateValidityChecker,
    remaining_positions: Sequence[Sequence[float]],
    resolution: float,
) -> PathValidity:
    """Like `remaining_path_valid`, with the first invalid state and its contacts."""
    if len(remaining_positions) == 0:
        return PathValidity(True)
    return checker.check_path(remaining_positions, resolution)
