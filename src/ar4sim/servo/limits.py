"""Joint limits in the servo step: a uniform speed scale, and holding joints at position bounds.

Velocity bounds scale every joint alike; a joint that would come within `joint_limit_margins`
of the position bound it moves towards is held.
"""

from __future__ import annotations

import numpy as np

from ar4sim.servo.robot import Matrix

# override_velocity_scaling_factor below this means "not overridden" (moveit_servo's threshold).
OVERRIDE_THRESHOLD = 0.01


def velocity_scale(velocities: Matrix, max_velocity: Matrix, override: float = 0.0) -> float:
    """Return the factor (≤ 1) that keeps every joint within its speed bound.

    All joints share it, so a Cartesian command keeps its direction; an override ≥ 0.01 is
    used as the factor instead, as upstream.
    """
    if override >= OVERRIDE_THRESHOLD:
        return override
    moving = (velocities != 0.0) & np.isfinite(max_velocity)
    if not moving.any():
        return 1.0
    ratios = np.clip(velocities[moving], -max_velocity[moving], max_velocity[moving]) \
        / velocities[moving]
    return float(min(1.0, ratios.min()))


def joints_at_bound(target: Matrix, velocities: Matrix, lower: Matrix, upper: Matrix,
                    margins: Matrix) -> list[int]:
    """Return the joints whose target lies within the margin of the bound they move towards."""
    towards_lower = (velocities < 0.0) & (target < lower + margins)
    towards_upper = (velocities > 0.0) & (target > upper - margins)
    return [int(i) for i in np.flatnonzero(towards_lower | towards_upper)]


def hold_at_bound(current: Matrix, target: Matrix, lower: Matrix, upper: Matrix,
                  margins: Matrix, joints: list[int], all_joints: bool) -> Matrix:
    """Return `target` with the bounded joints stopped at the edge of their margin.

    A joint still short of the edge takes the part of its step that reaches it (it slows into
    the edge rather than stopping a whole step early, as upstream does); one already past it
    holds where it is. With `all_joints`, every other joint holds as well.
    """
    held = current.copy() if all_joints else target.copy()
    for i in joints:
        edge_low, edge_high = lower[i] + margins[i], upper[i] - margins[i]
        if target[i] > current[i]:
            held[i] = max(current[i], min(target[i], edge_high))
        else:
            held[i] = min(current[i], max(target[i], edge_low))
    return held
