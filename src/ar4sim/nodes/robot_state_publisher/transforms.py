"""The transforms robot_state_publisher sends: one per joint, parent link → child link.

Fixed joints give static transforms (their origin); moving joints give origin ∘ motion at the
joint's value. Mimic joints take multiplier · source + offset unless their value is given.
Quaternions here are in ROS order (x, y, z, w).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from ar4sim.description.kinematics import origin_transform
from ar4sim.description.urdf import Joint, UrdfModel
from ar4sim.sim.pose import quat_from_matrix

# Joints whose motion robot_state_publisher cannot express from one value.
_SKIPPED_TYPES = ("floating", "planar")


@dataclass(frozen=True)
class Transform:
    """`child` frame in `parent` frame: translation (m) and rotation quaternion (x, y, z, w)."""

    parent: str
    child: str
    translation: tuple[float, float, float]
    rotation: tuple[float, float, float, float]


def _transform(parent: str, child: str, matrix: np.ndarray) -> Transform:
    w, x, y, z = quat_from_matrix(matrix[:3, :3])
    t = matrix[:3, 3]
    return Transform(
        parent, child, (float(t[0]), float(t[1]), float(t[2])),
        (float(x), float(y), float(z), float(w)),
    )


class JointTransforms:
    """Computes the transforms of one URDF model, with `frame_prefix` on every frame id.

    A moving joint's transform needs no 4×4 product: a revolute or continuous joint keeps its
    origin's translation and turns its origin's rotation q0 by q_axis(θ) = (cos θ/2,
    axis · sin θ/2); a prismatic joint keeps q0 and slides along its axis as q0 carries it.
    Both are a few float operations on numbers worked out once per model. (A numpy pass over
    all joints at once was measured too: for an arm's 8 joints its fixed cost per call made
    it five times slower than this.)
    """

    def __init__(self, model: UrdfModel, frame_prefix: str = "") -> None:
        self.model = model
        self.frame_prefix = frame_prefix
        self._origins = {name: origin_transform(j.origin) for name, j in model.joints.items()}
        self.moving: dict[str, Joint] = {
            name: j for name, j in model.joints.items() if j.moves
        }
        self.mimics: dict[str, Joint] = {
            name: j for name, j in self.moving.items() if j.mimic is not None
        }
        self._solved: dict[str, _MovingJoint] = {}
        for name, joint in self.moving.items():
            if joint.type in _SKIPPED_TYPES:
                continue
            origin = self._origins[name]
            w0, x0, y0, z0 = (float(v) for v in quat_from_matrix(origin[:3, :3]))
            axis = tuple(float(v) for v in joint.axis)
            slide = tuple(float(v) for v in origin[:3, :3] @ np.asarray(axis))
            self._solved[name] = _MovingJoint(
                frame_prefix + joint.parent, frame_prefix + joint.child,
                joint.type in ("revolute", "continuous"), (w0, x0, y0, z0), axis,
                (float(origin[0, 3]), float(origin[1, 3]), float(origin[2, 3])), slide,
            )

    def static_transforms(self) -> list[Transform]:
        """Return the transform of every fixed joint, in document order."""
        return [
            _transform(self.frame_prefix + j.parent, self.frame_prefix + j.child,
                       self._origins[name])
            for name, j in self.model.joints.items()
            if j.type == "fixed"
        ]

    def values_with_mimics(self, positions: Mapping[str, float]) -> dict[str, float]:
        """Return `positions` plus each mimic joint whose source is given (given values win)."""
        values = dict(positions)
        for name, joint in self.mimics.items():
            assert joint.mimic is not None
            if name not in values and joint.mimic.joint in values:
                source = values[joint.mimic.joint]
                values[name] = joint.mimic.multiplier * source + joint.mimic.offset
        return values

    def moving_transforms(self, positions: Mapping[str, float]) -> list[Transform]:
        """Return one transform per moving joint that has a value (unknown names are ignored).

        In the order the values come (the joint state's, then mimics).
        """
        solved = self._solved
        out: list[Transform] = []
        cos, sin, sqrt, isfinite = math.cos, math.sin, math.sqrt, math.isfinite
        for name, value in self.values_with_mimics(positions).items():
            joint = solved.get(name)
            if joint is None or not isfinite(value):
                continue
            w0, x0, y0, z0 = joint.q0
            if not joint.turns:
                tx, ty, tz = joint.t0
                sx, sy, sz = joint.slide
                out.append(Transform(joint.parent, joint.child,
                                     (tx + sx * value, ty + sy * value, tz + sz * value),
                                     (x0, y0, z0, w0)))
                continue
            half = 0.5 * value
            wa, s = cos(half), sin(half)
            ax, ay, az = (c * s for c in joint.axis)
            # q0 ⊗ (wa, ax, ay, az): the origin's rotation, then the joint's own.
            w = w0 * wa - x0 * ax - y0 * ay - z0 * az
            x = w0 * ax + wa * x0 + y0 * az - z0 * ay
            y = w0 * ay + wa * y0 + z0 * ax - x0 * az
            z = w0 * az + wa * z0 + x0 * ay - y0 * ax
            k = (1.0 if w >= 0.0 else -1.0) / sqrt(w * w + x * x + y * y + z * z)  # w ≥ 0
            out.append(Transform(joint.parent, joint.child, joint.t0,
                                 (x * k, y * k, z * k, w * k)))
        return out


@dataclass(frozen=True)
class _MovingJoint:
    """What a moving joint's transform is made from, worked out once per model."""

    parent: str
    child: str
    turns: bool
    """Revolute or continuous (else prismatic)."""
    q0: tuple[float, float, float, float]
    """The origin's rotation, w x y z with w ≥ 0."""
    axis: tuple[float, ...]
    t0: tuple[float, float, float]
    """The origin's translation (m)."""
    slide: tuple[float, ...]
    """The axis in the parent frame: a prismatic joint's translation per metre."""


class PublishRateLimit:
    """robot_state_publisher's rate limit, by the stamps of the joint states, not a timer.

    A message is published when its stamp is at least floor(1000 / publish_frequency) ms after
    the oldest last-publish stamp among its joints (0 for joints never seen), or always with
    `ignore_timestamp`. Zero stamps therefore never publish unless `ignore_timestamp` is set. A
    stamp older than one already published means time jumped back: the history starts over.
    """

    def __init__(self, publish_frequency_hz: float, ignore_timestamp: bool = False) -> None:
        self.ignore_timestamp = ignore_timestamp
        self.interval_ns = (
            int(math.floor(1000.0 / publish_frequency_hz)) * 1_000_000
            if publish_frequency_hz > 0 else 0
        )
        self._last: dict[str, int] = {}

    def accept(self, names: list[str], stamp_ns: int) -> bool:
        """Return whether a message with these joints and stamp is published (and record it)."""
        last = self._last
        if any(stamp_ns < last.get(n, 0) for n in names):
            # Stamps went backwards: the clock jumped back (a world reset, a bag replay).
            last.clear()
        oldest = min((self._last.get(n, 0) for n in names), default=0)
        if not self.ignore_timestamp and stamp_ns < oldest + self.interval_ns:
            return False
        if not self.ignore_timestamp and stamp_ns == 0:
            return False
        for n in names:
            self._last[n] = stamp_ns
        return True

    def clear(self) -> None:
        """Forget the history (the node's clock jumped backwards)."""
        self._last.clear()
