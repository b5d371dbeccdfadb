"""tf2's BufferCore: every frame's transform history, and lookups along the tree at a time.

Frames are kept by name, each with the cache of its transform in its parent (see time_cache.py).
A lookup walks from the source frame and from the target frame towards the root until the two
walks meet, composing each frame's pose at the asked time; time 0 asks for the latest time at
which every frame on the way has data. Errors are tf2's exceptions with tf2's messages.
"""

from __future__ import annotations

import logging
import math
import numbers
import threading
from typing import Any

from ar4sim.sim.pose import Pose

from .exceptions import (
    ConnectivityException,
    ExtrapolationException,
    InvalidArgumentException,
    LookupException,
    TransformException,
)
from .time_cache import Sample, StaticCache, TimeCache

NS_PER_S = 1_000_000_000
DEFAULT_CACHE_TIME_NS = 10 * NS_PER_S
"""tf2's default history per frame: 10 s behind its newest sample."""
MAX_GRAPH_DEPTH = 1000
"""A walk longer than this has met a loop in the tree."""
QUATERNION_TOLERANCE = 10e-3
"""How far from 1 a quaternion's squared norm may be before tf2 refuses the transform."""

_log = logging.getLogger("ar4sim.tf2")


def time_to_ns(value: Any, what: str = "time") -> int:
    """Return integer nanoseconds of an rclpy Time/Duration or a builtin_interfaces Time/Duration.

    Raises TypeError naming `what` for anything else.
    """
    ns = getattr(value, "nanoseconds", None)
    if isinstance(ns, numbers.Integral):
        return int(ns)
    sec, nanosec = getattr(value, "sec", None), getattr(value, "nanosec", None)
    if isinstance(sec, numbers.Integral) and isinstance(nanosec, numbers.Integral):
        return int(sec) * NS_PER_S + int(nanosec)
    raise TypeError(
        f"{what} must be an rclpy.time.Time/Duration or a builtin_interfaces/msg/Time/Duration "
        f"(with sec and nanosec), got {value!r}"
    )


def _frame_id_problem(where: str, frame_id: Any) -> str | None:
    """Return tf2's complaint about a frame id passed as `where`, or None where it is valid."""
    if not isinstance(frame_id, str):
        raise TypeError(f"{where} must be a str, got {frame_id!r}")
    if not frame_id:
        return f"Invalid argument passed to {where} in tf2 frame_ids cannot be empty"
    if frame_id.startswith("/"):
        return (
            f'Invalid argument "{frame_id}" passed to {where} in tf2 frame_ids cannot start '
            "with a '/' like: "
        )
    return None


def _connectivity_error(target: str, source: str) -> ConnectivityException:
    return ConnectivityException(
        f"Could not find a connection between '{target}' and '{source}' because they are not "
        "part of the same tree.Tf has two or more unconnected trees."
    )


def _loop_error() -> LookupException:
    return LookupException("The tf tree is invalid because it contains a loop.")


Cache = TimeCache | StaticCache


class BufferCore:
    """The frames of one tf tree over time (tf2_py's `BufferCore`)."""

    def __init__(self, cache_time: Any = None) -> None:
        cache_ns = DEFAULT_CACHE_TIME_NS if cache_time is None else time_to_ns(
            cache_time, "cache_time")
        if cache_ns < 0:
            raise ValueError(f"cache_time must not be negative, got {cache_ns} ns")
        self._cache_ns = cache_ns
        self._lock = threading.Lock()
        # None: a frame known only as some frame's parent (a root, or not yet published).
        self._frames: dict[str, Cache | None] = {}
        self._authority: dict[str, str] = {}

    # -- storing -------------------------------------------------------------------------------

    def set_transform(self, transform: Any, authority: str) -> None:
        """Store a geometry_msgs/TransformStamped of a dynamic frame (tf2 logs what it refuses)."""
        self._insert(transform, authority, False)

    def set_transform_static(self, transform: Any, authority: str) -> None:
        """Store a geometry_msgs/TransformStamped that holds at every time."""
        self._insert(transform, authority, True)

    def _insert(self, transform: Any, authority: str, static: bool) -> bool:
        # tf2 strips leading slashes from what it stores (but refuses them in lookups).
        child = str(transform.child_frame_id).lstrip("/")
        parent = str(transform.header.frame_id).lstrip("/")
        t, r = transform.transform.translation, transform.transform.rotation
        values = (float(t.x), float(t.y), float(t.z), float(r.x), float(r.y), float(r.z),
                  float(r.w))
        problem = None
        if child == parent:
            problem = (
                f'TF_SELF_TRANSFORM: Ignoring transform from authority "{authority}" with '
                f'frame_id and child_frame_id  "{child}" because they are the same'
            )
        elif not child:
            problem = (
                f'TF_NO_CHILD_FRAME_ID: Ignoring transform from authority "{authority}" because '
                "child_frame_id not set "
            )
        elif not parent:
            problem = (
                f'TF_NO_FRAME_ID: Ignoring transform with child_frame_id "{child}"  from '
                f'authority "{authority}" because frame_id not set'
            )
        elif not all(math.isfinite(v) for v in values):
            problem = (
                f'TF_NAN_INPUT: Ignoring transform for child_frame_id "{child}" from authority '
                f'"{authority}" because of a nan value in the transform '
                "({:f} {:f} {:f}) ({:f} {:f} {:f} {:f})".format(*values)
            )
        elif abs(sum(v * v for v in values[3:]) - 1.0) >= QUATERNION_TOLERANCE:
            problem = (
                f'TF_DENORMALIZED_QUATERNION: Ignoring transform for child_frame_id "{child}" '
                f'from authority "{authority}" because of an invalid quaternion in the '
                "transform ({:f} {:f} {:f} {:f})".format(*values[3:])
            )
        if problem is not None:
            _log.error(problem)
            return False
        stamp_ns = time_to_ns(transform.header.stamp, "header.stamp")
        x, y, z, qx, qy, qz, qw = values
        norm = math.sqrt(qw * qw + qx * qx + qy * qy + qz * qz)
        sample = Sample(stamp_ns, parent,
                        Pose((x, y, z), (qw / norm, qx / norm, qy / norm, qz / norm)))
        with self._lock:
            cache = self._frames.get(child)
            if cache is None or cache.is_static != static:
                cache = StaticCache() if static else TimeCache(self._cache_ns)
                self._frames[child] = cache
            if not cache.insert(sample):
                _log.warning(
                    "TF_OLD_DATA ignoring data from the past for frame %s at time %g according "
                    "to authority %s", child, stamp_ns / NS_PER_S, authority,
                )
                return False
            self._frames.setdefault(parent, None)
            self._authority[child] = authority
        return True

    def clear(self) -> None:
        """Forget every frame."""
        with self._lock:
            self._frames.clear()
            self._authority.clear()

    # -- looking up ----------------------------------------------------------------------------

    def lookup_transform_core(self, target_frame: str, source_frame: str, time: Any) -> Any:
        """Return the TransformStamped of `source_frame` in `target_frame` at `time` (0: latest).

        Raises LookupException, ConnectivityException, ExtrapolationException or
        InvalidArgumentException as tf2 does.
        """
        time_ns = time_to_ns(time)
        with self._lock:
            stamp_ns, pose = self._lookup(target_frame, source_frame, time_ns, validate=True)
        return _transform_stamped(target_frame, source_frame, stamp_ns, pose)

    def lookup_transform_full_core(
        self, target_frame: str, target_time: Any, source_frame: str, source_time: Any,
        fixed_frame: str,
    ) -> Any:
        """Return `source_frame` at `source_time` in `target_frame` at `target_time`.

        The two times meet in `fixed_frame`, a frame assumed not to move between them.
        """
        source_ns = time_to_ns(source_time, "source_time")
        target_ns = time_to_ns(target_time, "target_time")
        with self._lock:
            stamp_ns, pose = self._lookup_full(
                target_frame, target_ns, source_frame, source_ns, fixed_frame)
        return _transform_stamped(target_frame, source_frame, stamp_ns, pose)

    def can_transform_core(
        self, target_frame: str, source_frame: str, time: Any
    ) -> tuple[bool, str]:
        """Return (whether the lookup would succeed, why not)."""
        time_ns = time_to_ns(time)
        if target_frame == source_frame:
            return True, ""
        for where, frame in (("canTransform argument target_frame", target_frame),
                             ("canTransform argument source_frame", source_frame)):
            problem = _frame_id_problem(where, frame)
            if problem is not None:
                _log.warning(problem)
                return False, problem
        with self._lock:
            missing = [
                f"canTransform: {role} {frame} does not exist."
                for role, frame in (("target_frame", target_frame), ("source_frame", source_frame))
                if frame not in self._frames
            ]
            if missing:
                return False, " ".join(missing)
            try:
                self._walk(target_frame, source_frame, time_ns)
            except TransformException as exc:
                return False, str(exc)
        return True, ""

    def can_transform_full_core(
        self, target_frame: str, target_time: Any, source_frame: str, source_time: Any,
        fixed_frame: str,
    ) -> tuple[bool, str]:
        """Return (whether the full lookup would succeed, why not)."""
        source_ns = time_to_ns(source_time, "source_time")
        target_ns = time_to_ns(target_time, "target_time")
        with self._lock:
            try:
                self._lookup_full(target_frame, target_ns, source_frame, source_ns, fixed_frame)
            except TransformException as exc:
                return False, str(exc)
        return True, ""

    def _lookup_full(
        self, target: str, target_ns: int, source: str, source_ns: int, fixed: str
    ) -> tuple[int, Pose]:
        for role, frame in (("target_frame", target), ("source_frame", source),
                            ("fixed_frame", fixed)):
            self._validate(f"lookupTransform argument {role}", frame)
        _, T_fixed_source = self._lookup(fixed, source, source_ns, validate=False)
        stamp_ns, T_target_fixed = self._lookup(target, fixed, target_ns, validate=False)
        return stamp_ns, T_target_fixed.compose(T_fixed_source)

    def _validate(self, where: str, frame_id: str) -> None:
        problem = _frame_id_problem(where, frame_id)
        if problem is not None:
            raise InvalidArgumentException(problem)
        if frame_id not in self._frames:
            raise LookupException(f'"{frame_id}" passed to {where} does not exist. ')

    def _lookup(
        self, target: str, source: str, time_ns: int, *, validate: bool
    ) -> tuple[int, Pose]:
        """Return (stamp, T_target_source); the lock is held."""
        if target == source:
            # tf2 answers the identity without checking that the frame exists.
            if time_ns == 0:
                cache = self._frames.get(target)
                time_ns = cache.latest_ns() if cache is not None else 0
            return time_ns, Pose()
        if validate:
            self._validate("lookupTransform argument target_frame", target)
            self._validate("lookupTransform argument source_frame", source)
        return self._walk(target, source, time_ns)

    def _walk(self, target: str, source: str, time_ns: int) -> tuple[int, Pose]:
        """Compose the transforms between two known frames at `time_ns`; the lock is held."""
        if time_ns == 0:
            time_ns = self._latest_common_time(target, source)
        frames = self._frames
        # Up from the source: T_frame_source of every frame reached.
        reached: dict[str, Pose] = {source: Pose()}
        frame, pose = source, Pose()
        extrapolation: str | None = None
        for _ in range(MAX_GRAPH_DEPTH):
            cache = frames.get(frame)
            if cache is None:
                break
            try:
                sample = cache.get(time_ns)
            except ExtrapolationException as exc:
                # The target's walk may still meet the part below this frame.
                extrapolation = str(exc)
                break
            pose = sample.pose.compose(pose)
            frame = sample.parent
            if frame == target:
                return time_ns, pose
            reached[frame] = pose
        else:
            raise _loop_error()
        # Up from the target until a frame of the source's walk: T_frame_target.
        frame, pose = target, Pose()
        for _ in range(MAX_GRAPH_DEPTH):
            if frame in reached:
                return time_ns, pose.inverse().compose(reached[frame])
            cache = frames.get(frame)
            if cache is None:
                break
            try:
                sample = cache.get(time_ns)
            except ExtrapolationException as exc:
                raise ExtrapolationException(
                    f"{exc}, when looking up transform from frame [{source}] to frame [{target}]"
                ) from None
            pose = sample.pose.compose(pose)
            frame = sample.parent
        else:
            raise _loop_error()
        if extrapolation is not None:
            raise ExtrapolationException(
                f"{extrapolation}, when looking up transform from frame [{source}] to frame "
                f"[{target}]"
            )
        raise _connectivity_error(target, source)

    def _latest_common_time(self, target: str, source: str) -> int:
        """Return the newest time at which every dynamic frame between the two has data.

        Static frames do not limit it; a chain of static frames only gives 0. The lock is held.
        """
        frames = self._frames
        # Up from the source: the oldest newest-stamp seen below each frame reached.
        below: dict[str, int | None] = {source: None}
        frame, common = source, None
        for _ in range(MAX_GRAPH_DEPTH):
            cache = frames.get(frame)
            sample = cache.latest() if cache is not None else None
            if cache is None or sample is None:
                break
            if not cache.is_static:
                common = _earlier(common, cache.latest_ns())
            frame = sample.parent
            if frame == target:
                return common or 0
            below[frame] = common
        else:
            raise _loop_error()
        frame, common = target, None
        for _ in range(MAX_GRAPH_DEPTH):
            if frame in below:
                return _earlier(common, below[frame]) or 0
            cache = frames.get(frame)
            sample = cache.latest() if cache is not None else None
            if cache is None or sample is None:
                break
            if not cache.is_static:
                common = _earlier(common, cache.latest_ns())
            frame = sample.parent
        else:
            raise _loop_error()
        raise _connectivity_error(target, source)

    # -- describing ----------------------------------------------------------------------------

    def all_frames_as_string(self) -> str:
        """Return one line per frame with a parent: `Frame a exists with parent b.`."""
        with self._lock:
            lines = []
            for frame, cache in self._frames.items():
                sample = cache.latest() if cache is not None else None
                if sample is not None:
                    lines.append(f"Frame {frame} exists with parent {sample.parent}.\n")
        return "".join(lines)

    def all_frames_as_yaml(self) -> str:
        """Return each frame's parent, broadcaster, rate and time span, as tf2's YAML."""
        with self._lock:
            parts = []
            for frame, cache in self._frames.items():
                sample = cache.latest() if cache is not None else None
                if cache is None or sample is None:
                    continue
                latest_s, oldest_s = cache.latest_ns() / NS_PER_S, cache.oldest_ns() / NS_PER_S
                rate = len(cache) / max(latest_s - oldest_s, 0.0001)
                parts.append(
                    f"{frame}: \n"
                    f"  parent: '{sample.parent}'\n"
                    f"  broadcaster: '{self._authority.get(frame, '')}'\n"
                    f"  rate: {rate:.3f}\n"
                    f"  most_recent_transform: {latest_s:.3f}\n"
                    f"  oldest_transform: {oldest_s:.3f}\n"
                    f"  buffer_length: {latest_s - oldest_s:.3f}\n"
                )
        return "".join(parts) if parts else "[]"


def _earlier(a: int | None, b: int | None) -> int | None:
    """Return the smaller of two stamps, where None stands for 'no limit'."""
    if a is None:
        return b
    if b is None:
        return a
    return min(a, b)


def _transform_stamped(target: str, source: str, stamp_ns: int, pose: Pose) -> Any:
    """Return a geometry_msgs.msg.TransformStamped of `source` in `target`."""
    from ar4sim.rclpy.rosidl import interface_class

    out = interface_class("geometry_msgs/msg/TransformStamped")()
    out.header.frame_id = target
    out.child_frame_id = source
    out.header.stamp.sec, out.header.stamp.nanosec = divmod(stamp_ns, NS_PER_S)
    translation, rotation = out.transform.translation, out.transform.rotation
    translation.x, translation.y, translation.z = pose.position
    rotation.w, rotation.x, rotation.y, rotation.z = pose.quaternion
    return out
