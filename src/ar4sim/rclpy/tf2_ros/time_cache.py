"""The history of one frame's transform in its parent: samples ordered by stamp, interpolated.

A dynamic frame keeps `max_storage_ns` of samples behind its newest one and interpolates between
the two that bracket a time (translation linearly, rotation by slerp), as tf2's `TimeCache`; a
static frame keeps one sample that holds at every time, as tf2's `StaticCache`. Time 0 means the
newest sample. Stamps are integer nanoseconds.
"""

from __future__ import annotations

import bisect
import math
from dataclasses import dataclass

import numpy as np

from ar4sim.sim.pose import Pose

from .exceptions import ExtrapolationException

_NS_PER_S = 1_000_000_000


def display_time(stamp_ns: int) -> str:
    """Return a stamp as tf2 prints it in its messages: seconds with six decimals."""
    return f"{stamp_ns / _NS_PER_S:.6f}"


def slerp(q0: tuple[float, ...], q1: tuple[float, ...], ratio: float) -> tuple[float, ...]:
    """Return the rotation `ratio` of the way from q0 to q1 (w x y z), on the shorter arc."""
    a = np.asarray(q0, dtype=float)
    b = np.asarray(q1, dtype=float)
    dot = float(a @ b)
    if dot < 0.0:  # q and -q are one rotation: turn the short way, as tf2 does
        b, dot = -b, -dot
    if dot > 0.9995:
        # Nearly the same rotation: sin(θ) is too small to divide by; a normalised lerp is exact
        # to within rounding there.
        out = a + ratio * (b - a)
    else:
        theta = math.acos(dot)
        out = (math.sin((1.0 - ratio) * theta) * a + math.sin(ratio * theta) * b) / math.sin(theta)
    out /= np.linalg.norm(out)
    return (float(out[0]), float(out[1]), float(out[2]), float(out[3]))


def interpolate(older: Sample, newer: Sample, time_ns: int) -> Sample:
    """Return the sample at `time_ns` between two samples of one frame."""
    if older.parent != newer.parent or newer.stamp_ns == older.stamp_ns:
        # The frame changed parent between the two: there is nothing to blend.
        return Sample(time_ns, newer.parent, newer.pose)
    ratio = (time_ns - older.stamp_ns) / (newer.stamp_ns - older.stamp_ns)
    p0, p1 = older.pose.position, newer.pose.position
    position = tuple(a + ratio * (b - a) for a, b in zip(p0, p1, strict=True))
    rotation = slerp(older.pose.quaternion, newer.pose.quaternion, ratio)
    return Sample(time_ns, newer.parent, Pose(
        (position[0], position[1], position[2]),
        (rotation[0], rotation[1], rotation[2], rotation[3]),
    ))


@dataclass(frozen=True, slots=True)
class Sample:
    """The pose of a frame in `parent` at `stamp_ns`."""

    stamp_ns: int
    parent: str
    pose: Pose


class TimeCache:
    """The samples of one dynamic frame within `max_storage_ns` of its newest."""

    is_static = False

    def __init__(self, max_storage_ns: int) -> None:
        self.max_storage_ns = max_storage_ns
        self._stamps: list[int] = []
        self._samples: list[Sample] = []

    def __len__(self) -> int:
        return len(self._samples)

    def insert(self, sample: Sample) -> bool:
        """Add `sample`; return False (keeping nothing) where it is older than the cache spans.

        A sample with the stamp of one already held replaces it.
        """
        stamps = self._stamps
        if stamps and sample.stamp_ns < stamps[-1] - self.max_storage_ns:
            return False
        at = bisect.bisect_left(stamps, sample.stamp_ns)
        if at < len(stamps) and stamps[at] == sample.stamp_ns:
            self._samples[at] = sample
        else:
            stamps.insert(at, sample.stamp_ns)
            self._samples.insert(at, sample)
        # Forget what fell out of the window behind the newest sample.
        keep_from = bisect.bisect_left(stamps, stamps[-1] - self.max_storage_ns)
        if keep_from:
            del stamps[:keep_from]
            del self._samples[:keep_from]
        return True

    def latest_ns(self) -> int:
        """Return the newest stamp (0 where empty)."""
        return self._stamps[-1] if self._stamps else 0

    def oldest_ns(self) -> int:
        """Return the oldest stamp (0 where empty)."""
        return self._stamps[0] if self._stamps else 0

    def latest(self) -> Sample | None:
        """Return the newest sample, or None where empty."""
        return self._samples[-1] if self._samples else None

    def get(self, time_ns: int) -> Sample:
        """Return the sample at `time_ns` (0: the newest), interpolated between its neighbours.

        Raises ExtrapolationException, with tf2's message, where `time_ns` lies outside the
        samples held.
        """
        samples = self._samples
        if not samples:
            raise ExtrapolationException(
                f"Lookup would require extrapolation at time {display_time(time_ns)}, "
                "but the buffer holds no data for this frame"
            )
        if time_ns == 0:
            return samples[-1]
        if len(samples) == 1:
            if samples[0].stamp_ns == time_ns:
                return samples[0]
            raise ExtrapolationException(
                f"Lookup would require extrapolation at time {display_time(time_ns)}, "
                f"but only time {display_time(samples[0].stamp_ns)} is in the buffer"
            )
        stamps = self._stamps
        if time_ns > stamps[-1]:
            raise ExtrapolationException(
                "Lookup would require extrapolation into the future.  Requested time "
                f"{display_time(time_ns)} but the latest data is at time "
                f"{display_time(stamps[-1])}"
            )
        if time_ns < stamps[0]:
            raise ExtrapolationException(
                "Lookup would require extrapolation into the past.  Requested time "
                f"{display_time(time_ns)} but the earliest data is at time "
                f"{display_time(stamps[0])}"
            )
        at = bisect.bisect_left(stamps, time_ns)
        if stamps[at] == time_ns:
            return samples[at]
        return interpolate(samples[at - 1], samples[at], time_ns)


class StaticCache:
    """The one sample of a static frame: it holds at every time."""

    is_static = True

    def __init__(self) -> None:
        self._sample: Sample | None = None

    def __len__(self) -> int:
        return 0 if self._sample is None else 1

    def insert(self, sample: Sample) -> bool:
        """Replace the sample."""
        self._sample = sample
        return True

    def latest_ns(self) -> int:
        """Return 0: a static frame never limits the latest common time of a chain."""
        return 0

    def oldest_ns(self) -> int:
        """Return 0, as for the newest."""
        return 0

    def latest(self) -> Sample | None:
        """Return the sample, or None where none was set."""
        return self._sample

    def get(self, time_ns: int) -> Sample:
        """Return the sample, stamped `time_ns`."""
        if self._sample is None:
            raise ExtrapolationException(
                f"Lookup would require extrapolation at time {display_time(time_ns)}, "
                "but the buffer holds no data for this frame"
            )
        return Sample(time_ns, self._sample.parent, self._sample.pose)
