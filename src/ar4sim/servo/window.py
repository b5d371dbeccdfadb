"""The rolling window of commanded states that servo publishes as a JointTrajectory.

Each new state is stamped `now + max_expected_latency`, so the controller receives points a
little in the future and the arm moves smoothly across late messages; states older than
`now − max_expected_latency` leave the window. A message needs three points: all but the
newest are sent, the newest being the one whose velocity is not yet known from both sides.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass, replace

import numpy as np

from ar4sim.servo.robot import Matrix

MIN_POINTS = 3


@dataclass(frozen=True)
class JointState:
    """Group joint positions (rad) and velocities (rad/s), at `stamp_s` of the node's clock."""

    positions: Matrix
    velocities: Matrix
    stamp_s: float = 0.0


@dataclass(frozen=True)
class TrajectoryOut:
    """What a JointTrajectory message carries: its stamp and points (time from that stamp)."""

    stamp_s: float
    points: tuple[JointState, ...]
    """Each with `stamp_s` = time_from_start (s)."""


class OutputWindow:
    """The states of the last ±max_expected_latency, newest last."""

    def __init__(self, latency_s: float) -> None:
        self.latency_s = latency_s
        self._states: deque[JointState] = deque()

    def __len__(self) -> int:
        return len(self._states)

    def clear(self) -> None:
        """Forget every state."""
        self._states.clear()

    def newest_after(self, now_s: float) -> JointState | None:
        """Return the newest state when it still lies in the future of `now_s`, else None."""
        if self._states and self._states[-1].stamp_s > now_s:
            return self._states[-1]
        return None

    def add(self, state: JointState, now_s: float) -> None:
        """Append `state`, stamped now + latency, dropping states too old or not older."""
        stamped = replace(state, stamp_s=now_s + self.latency_s)
        while self._states and self._states[0].stamp_s < now_s - self.latency_s:
            self._states.popleft()
        while self._states and self._states[-1].stamp_s >= stamped.stamp_s:
            self._states.pop()
        self._states.append(stamped)
        if len(self._states) >= MIN_POINTS:
            self._reestimate_previous_velocity()

    def _reestimate_previous_velocity(self) -> None:
        """Give the second newest state the velocity its neighbours imply.

        The smaller of the backward and forward differences, or 0 where the motion reverses,
        so the controller's interpolation never overshoots a turning point.
        """
        before, middle, after = self._states[-3], self._states[-2], self._states[-1]
        backward = (middle.positions - before.positions) / (middle.stamp_s - before.stamp_s)
        forward = (after.positions - middle.positions) / (after.stamp_s - middle.stamp_s)
        smaller = np.where(np.abs(backward) < np.abs(forward), backward, forward)
        velocity = np.where(backward * forward <= 0.0, 0.0, smaller)
        self._states[-2] = replace(middle, velocities=velocity)

    def trajectory(self) -> TrajectoryOut | None:
        """Return the message of the window now; None while it holds fewer than three states."""
        if len(self._states) < MIN_POINTS:
            return None
        start = self._states[0].stamp_s
        points = tuple(replace(s, stamp_s=s.stamp_s - start) for s in list(self._states)[:-1])
        return TrajectoryOut(start, points)
