"""Path and goal tolerances of a trajectory: defaults from parameters, overrides from a goal."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field, replace

from ar4sim.control.parameters import Parameters
from ar4sim.control.trajectory.point import JointTolerance


@dataclass(frozen=True)
class StateTolerance:
    """Bounds on |error| per component; 0 means "not checked"."""

    position: float = 0.0
    velocity: float = 0.0
    acceleration: float = 0.0


@dataclass(frozen=True)
class SegmentTolerances:
    """Per joint path (`state`) and goal tolerances, and the goal time tolerance in seconds."""

    state: list[StateTolerance] = field(default_factory=list)
    goal: list[StateTolerance] = field(default_factory=list)
    goal_time_s: float = 0.0


def default_tolerances(params: Parameters, joints: list[str]) -> SegmentTolerances:
    """Return the tolerances the `constraints.*` parameters define."""
    stopped = params.double("constraints.stopped_velocity_tolerance")
    return SegmentTolerances(
        state=[StateTolerance(params.double(f"constraints.{j}.trajectory")) for j in joints],
        goal=[StateTolerance(params.double(f"constraints.{j}.goal"), stopped) for j in joints],
        goal_time_s=params.double("constraints.goal_time"),
    )


def _merge(value: float, default: float) -> float | None:
    """Return the effective bound, or None when `value` is an invalid negative."""
    if value > 0.0:
        return value
    if math.isclose(value, -1.0, abs_tol=1e-9):
        return 0.0
    if value == 0.0:
        return default
    return None


def _apply(
    base: list[StateTolerance], entries: list[JointTolerance], joints: list[str]
) -> list[StateTolerance] | None:
    out = list(base)
    for entry in entries:
        if entry.name not in joints:
            return None
        i = joints.index(entry.name)
        merged = [
            _merge(entry.position, out[i].position),
            _merge(entry.velocity, out[i].velocity),
            _merge(entry.acceleration, out[i].acceleration),
        ]
        if any(m is None for m in merged):
            return None
        p, v, a = (float(m or 0.0) for m in merged)
        out[i] = replace(out[i], position=p, velocity=v, acceleration=a)
    return out


def goal_tolerances(
    defaults: SegmentTolerances,
    joints: list[str],
    path: list[JointTolerance],
    goal: list[JointTolerance],
    goal_time_s: float,
) -> SegmentTolerances:
    """Return the defaults overridden by a goal's tolerances; any invalid entry ⇒ the defaults."""
    state = _apply(defaults.state, path, joints)
    goal_list = _apply(defaults.goal, goal, joints)
    goal_time = _merge(goal_time_s, defaults.goal_time_s)
    if state is None or goal_list is None or goal_time is None:
        return defaults
    return SegmentTolerances(state, goal_list, goal_time)


def any_outside(
    positions: Sequence[float],
    velocities: Sequence[float],
    accelerations: Sequence[float],
    tolerances: Sequence[StateTolerance],
) -> bool:
    """Return True when a joint's (pos, vel, acc) error is outside a checked bound of its own.

    Joint k's errors are element k of each sequence and its bounds `tolerances[k]`; joints past
    the shortest sequence are not checked. NaN is never inside a bound.
    """
    # Written out: it runs for every joint every control cycle.
    for tolerance, position, velocity, acceleration in zip(
        tolerances, positions, velocities, accelerations, strict=False
    ):
        bound = tolerance.position
        if not (bound <= 0.0 or abs(position) <= bound):
            return True
        bound = tolerance.velocity
        if not (bound <= 0.0 or abs(velocity) <= bound):
            return True
        bound = tolerance.acceleration
        if not (bound <= 0.0 or abs(acceleration) <= bound):
            return True
    return False


def within(error: tuple[float, float, float], tolerance: StateTolerance) -> bool:
    """Return True when every checked component of (pos, vel, acc) `error` is inside its bound."""
    position, velocity, acceleration = error
    return not any_outside((position,), (velocity,), (acceleration,), (tolerance,))
