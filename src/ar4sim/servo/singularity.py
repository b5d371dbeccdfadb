"""Velocity scaling near a singularity, by the condition number of the group Jacobian.

moveit_servo's rule: slow down linearly between the lower and the hard-stop condition number,
more gently when moving away (the upper bound stretched by the leaving multiplier), and halt
at or above the hard stop whatever the direction.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ar4sim.servo.parameters import ServoParameters
from ar4sim.servo.robot import Matrix, ServoRobot
from ar4sim.servo.status import ServoStatus


@dataclass(frozen=True)
class SingularityScale:
    """The share of a Cartesian step to keep (0..1), its status, and the condition number."""

    scale: float
    status: ServoStatus
    condition_number: float


def condition_number(jacobian: Matrix) -> float:
    """Return σ_max/σ_min of `jacobian` (inf at an exact singularity)."""
    sigma = np.linalg.svd(jacobian, compute_uv=False)
    return float(sigma[0] / sigma[-1]) if sigma[-1] > 0.0 else float("inf")


def singularity_scale(robot: ServoRobot, q: Matrix, delta_x: Matrix,
                      params: ServoParameters) -> SingularityScale:
    """Return the scaling of the planning-frame step `delta_x` (6) at joint values `q`."""
    jac = robot.jacobian(q)
    u_mat, sigma, _ = np.linalg.svd(jac)
    kappa = float(sigma[0] / sigma[-1]) if sigma[-1] > 0.0 else float("inf")
    lower = params.lower_singularity_threshold
    hard = params.hard_stop_singularity_threshold
    if kappa <= lower:
        return SingularityScale(1.0, ServoStatus.NO_WARNING, kappa)
    if kappa >= hard:
        return SingularityScale(0.0, ServoStatus.HALT_FOR_SINGULARITY, kappa)
    # The least responsive direction; its sign is found by probing a small step along it: if
    # the condition number does not grow, the singularity lies the other way.
    towards = u_mat[:, -1]
    probe = q + np.linalg.lstsq(jac, towards * params.singularity_step_scale,
                                rcond=None)[0]
    if condition_number(robot.jacobian(probe)) <= kappa:
        towards = -towards
    approaching = float(towards @ delta_x) > 0.0
    upper = hard if approaching else \
        lower + (hard - lower) * params.leaving_singularity_threshold_multiplier
    status = ServoStatus.DECELERATE_FOR_APPROACHING_SINGULARITY if approaching else \
        ServoStatus.DECELERATE_FOR_LEAVING_SINGULARITY
    return SingularityScale(1.0 - (kappa - lower) / (upper - lower), status, kappa)
