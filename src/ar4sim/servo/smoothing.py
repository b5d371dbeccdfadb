"""Smoothing of servo's joint motion: moveit_servo's first-order Butterworth low-pass filter.

y_k = (x_k + x_{k−1} − (1 − c)·y_{k−1}) / (1 + c) per joint, with c = butterworth_filter_coeff
(> 1; larger is smoother and slower). Its steady-state gain is 1, so a constant input is
reached exactly. Servo filters joint *velocities* with it (see `servo.py` for why).
"""

from __future__ import annotations

import numpy as np

from ar4sim.servo.robot import Matrix


class ButterworthFilter:
    """The low-pass filter of every joint of the group, reset to a state when servo idles."""

    def __init__(self, coefficient: float, positions: Matrix) -> None:
        if not coefficient > 1.0:
            raise ValueError(f"butterworth_filter_coeff: expected a number > 1, found "
                             f"{coefficient!r}")
        self._scale = 1.0 / (1.0 + coefficient)
        self._feedback = 1.0 - coefficient
        self.reset(positions)

    def reset(self, positions: Matrix) -> None:
        """Make the filter rest at `positions`: its past inputs and output all equal to them."""
        self._previous_input = np.array(positions, dtype=float)
        self._previous_output = np.array(positions, dtype=float)

    def filter(self, positions: Matrix) -> Matrix:
        """Return the filtered positions for the new input `positions`."""
        x = np.asarray(positions, dtype=float)
        y = self._scale * (x + self._previous_input - self._feedback * self._previous_output)
        self._previous_input = x.copy()
        self._previous_output = y.copy()
        return y
