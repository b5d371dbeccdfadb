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

    The moving joints' transforms come from one vectorised pass over all of them: a revolute
    or continuous joint keeps its origin's translation and turns its origin's rotation by
    q_axis(θ); a prismatic joint keeps the rotation and slides along its axis in the parent
    frame. So each joint costs a few array elements, not a 4×4 product of its own.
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
        solved = [(name, j) for name, j in self.moving.items() if j.type not in _SKIPPED_TYPES]
        self._index = {name: i for i, (name, _) in enumerate(solved)}
        self._frames = [(frame_prefix + j.parent, frame_prefix + j.child) for _, j in solved]
        origins = [self._origins[name] for name, _ in solved]
        self._t0 = np.array([o[:3, 3] for o in origins]).reshape(-1, 3)
        self._q0 = np.array([quat_from_matrix(o[:3, :3]) for o in origins]).reshape(-1, 4)
        axes = np.array([j.axis for _, j in solved], dtype=float).reshape(-1, 3)
        self._turns = np.array([j.type in ("revolute", "continuous") for _, j in solved])
        # A revolute joint turns about its axis: q_axis(θ) = (cos θ/2, axis · sin θ/2).
        self._half_axis = np.where(self._turns[:, None], axes, 0.0)
        # A prismatic joint slides along its axis as its origin's rotation carries it.
        self._slide = np.array([
            o[:3, :3] @ a if not turns else np.zeros(3)
            for o, a, turns in zip(origins, axes, self._turns, strict=True)
        ]).reshape(-1, 3)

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
        index = self._index
        rows: list[int] = []
        values: list[float] = []
        for name, value in self.values_with_mimics(positions).items():
            row = index.get(name)
            if row is not None and math.isfinite(value):
                rows.append(row)
                values.append(value)
        if not rows:
            return []
        q = np.asarray(values)
        pick = np.asarray(rows)
        turns = self._turns[pick]
        half = 0.5 * np.where(turns, q, 0.0)
        wa, sa = np.cos(half), np.sin(half)
        ax, ay, az = self._half_axis[pick].T * sa
        w0, x0, y0, z0 = self._q0[pick].T
        # q0 ⊗ qa, with qa = (wa, ax, ay, az): the origin's rotation, then the joint's own.
        w = w0 * wa - x0 * ax - y0 * ay - z0 * az
        x = w0 * ax + wa * x0 + y0 * az - z0 * ay
        y = w0 * ay + wa * y0 + z0 * ax - x0 * az
        z = w0 * az + wa * z0 + x0 * ay - y0 * ax
        scale = np.where(w < 0.0, -1.0, 1.0) / np.sqrt(w * w + x * x + y * y + z * z)
        t = self._t0[pick] + self._slide[pick] * np.where(turns, 0.0, q)[:, None]
        quats = (np.stack((x, y, z, w)) * scale).T  # w ≥ 0, as quat_from_matrix gives it
        frames = self._frames
        return [
            Transform(frames[row][0], frames[row][1], (tx, ty, tz), (qx, qy, qz, qw))
            for row, (tx, ty, tz), (qx, qy, qz, qw) in zip(
                rows, t.tolist(), quats.tolist(), strict=True
            )
        ]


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
