"""Collision scaling of servo's steps against the arm's planning scene (self and world).

moveit_servo measures the distance to the nearest contact and slows down as
c = exp(k·(d − threshold)), k = −ln(0.001)/threshold, halting (c = 0) in contact. The scene
here answers validity, not distances, so the distance is approximated: it is how far the tip
would travel along the current motion before the first contact, found by bisection on the
extrapolated joint path (a real distance, but along the motion rather than the shortest one).

The check runs at `collision_check_rate` of *wall* time, as moveit_servo's collision monitor
does (a WallRate), because servo's own loop runs on wall time too: a fixed number of servo
steps between checks, whatever the simulation's speed. Timed on the node's (simulated) clock,
a slow simulation would let many wall-timed steps pass unchecked and carry the arm past the
look-ahead into contact.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence

import numpy as np

from ar4sim.planning.collision import Validity
from ar4sim.servo.robot import Matrix, ServoRobot

# Bisection steps on the extrapolated path: 1/32 of the look-ahead is finer than needed.
_BISECTIONS = 5


class CollisionScale:
    """The factor (0..1) servo applies to its steps, re-checked at `rate_hz` at most.

    `clock` gives wall seconds (monotonic); tests pass their own.
    """

    def __init__(self, is_valid: Callable[[Sequence[float]], Validity], robot: ServoRobot,
                 self_threshold_m: float, scene_threshold_m: float, rate_hz: float,
                 clock: Callable[[], float] = time.monotonic) -> None:
        self._is_valid = is_valid
        self._robot = robot
        self._own_links = frozenset(robot.kinematics.links)
        self._self_m = self_threshold_m
        self._scene_m = scene_threshold_m
        self._period_s = 1.0 / rate_hz
        self._clock = clock
        self._checked_s = -math.inf
        self.scale = 1.0

    def update(self, current: Matrix, target: Matrix) -> float:
        """Return the scale for the step current → target (the last one between checks)."""
        now_s = self._clock()
        if now_s - self._checked_s < self._period_s:
            return self.scale
        self._checked_s = now_s
        self.scale = self._compute(current, target)
        return self.scale

    def _compute(self, current: Matrix, target: Matrix) -> float:
        here = self._is_valid(current.tolist())
        if not here.valid:
            return 0.0
        tip_step = float(np.linalg.norm(self._robot.tip_pose(target)[:3, 3]
                                        - self._robot.tip_pose(current)[:3, 3]))
        if tip_step <= 0.0:
            return 1.0
        reach = self._scene_m / tip_step  # steps that move the tip one scene threshold
        ahead = self._is_valid((current + reach * (target - current)).tolist())
        if ahead.valid:
            return 1.0
        threshold = self._threshold(ahead)
        free, hit = 0.0, reach
        for _ in range(_BISECTIONS):
            middle = 0.5 * (free + hit)
            if self._is_valid((current + middle * (target - current)).tolist()).valid:
                free = middle
            else:
                hit = middle
        distance = free * tip_step
        if distance >= threshold:
            return 1.0
        k = -math.log(0.001) / threshold
        return math.exp(k * (distance - threshold))

    def _threshold(self, validity: Validity) -> float:
        """Return the self threshold for a contact of the arm with itself, else the scene's."""
        own = all(c.first in self._own_links and c.second in self._own_links
                  for c in validity.contacts)
        return self._self_m if own and validity.contacts else self._scene_m
