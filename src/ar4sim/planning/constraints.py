"""Kinematic constraints of a motion plan request, evaluated on group states.

Whether a state satisfies them, how far it is from doing so, and goal states drawn from them
(joint windows directly, poses by IK).

The constraint types carry what moveit_msgs/Constraints carries, as plain data. A `Constraints`
is compiled once per request against the group (`ConstraintSet`), which is when an unusable
constraint (unknown joint or link, negative tolerance, empty region) is refused with a
`ConstraintError`; evaluating the compiled set never raises.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from ar4sim.planning.errors import PlanningError
from ar4sim.planning.kinematics import GroupKinematics, IkStatus, pose_matrix
from ar4sim.planning.scene import JointBounds
from ar4sim.sim.pose import Pose

Matrix = NDArray[np.float64]
Region = tuple[str, tuple[float, ...], Pose]
"""One primitive of a position constraint's region: ("box", (x, y, z), pose) with full edge
lengths, ("sphere", (radius,), pose) or ("cylinder", (height, radius), pose) along its z axis;
the pose is in the constraint's frame."""

# MoveIt accepts a joint value within 2·ε of a window edge (ε = double epsilon).
_JOINT_EPSILON = 2.0 * np.finfo(float).eps
# Containment and angle checks allow the same rounding slack MoveIt's do.
_EPSILON = np.finfo(float).eps
_REGION_DIMENSIONS = {"box": 3, "sphere": 1, "cylinder": 2}
XYZ_EULER_ANGLES = 0
ROTATION_VECTOR = 1


class ConstraintError(PlanningError):
    """A constraint that cannot be evaluated: unknown joint, link or frame, or a bad value."""


@dataclass(frozen=True)
class JointConstraint:
    """`joint_name` within [position − tolerance_below, position + tolerance_above] (rad or m)."""

    joint_name: str
    position: float
    tolerance_above: float
    tolerance_below: float
    weight: float = 1.0


@dataclass(frozen=True)
class PositionConstraint:
    """The point `target_point_offset` (m, in `link_name`'s frame) lies inside `region`.

    `region` is a union of primitives whose poses are in `frame_id`.
    """

    link_name: str
    frame_id: str
    target_point_offset: tuple[float, float, float]
    region: tuple[Region, ...]
    weight: float = 1.0


@dataclass(frozen=True)
class OrientationConstraint:
    """`link_name`'s orientation within per-axis tolerances (rad) of `orientation` (x y z w).

    `orientation` is in `frame_id`; `parameterization` is 0 (XYZ Euler angles) or 1 (rotation
    vector), as moveit_msgs/OrientationConstraint defines them.
    """

    link_name: str
    frame_id: str
    orientation: tuple[float, float, float, float]
    absolute_x_axis_tolerance: float
    absolute_y_axis_tolerance: float
    absolute_z_axis_tolerance: float
    parameterization: int = XYZ_EULER_ANGLES
    weight: float = 1.0


@dataclass(frozen=True)
class Constraints:
    """Constraints that must all hold together (one goal, or the path constraints)."""

    name: str = ""
    joints: tuple[JointConstraint, ...] = ()
    positions: tuple[PositionConstraint, ...] = ()
    orientations: tuple[OrientationConstraint, ...] = ()

    @property
    def empty(self) -> bool:
        """Return True when there is no constraint at all."""
        return not (self.joints or self.positions or self.orientations)


def merge_constraints(goal: Constraints, path: Constraints) -> Constraints:
    """Return `goal` ⊕ `path` as MoveIt's mergeConstraints does.

    Constraints on the same joint become one on the intersection of their windows (position
    weighted by the weights, weights averaged); an empty intersection is refused. Everything
    else is concatenated.
    """
    joints = {c.joint_name: c for c in goal.joints}
    merged: list[JointConstraint] = []
    taken: set[str] = set()
    for extra in path.joints:
        own = joints.get(extra.joint_name)
        if own is None:
            merged.append(extra)
            continue
        taken.add(own.joint_name)
        low = max(own.position - own.tolerance_below, extra.position - extra.tolerance_below)
        high = min(own.position + own.tolerance_above, extra.position + extra.tolerance_above)
        if low > high:
            raise ConstraintError(
                f"joint {own.joint_name!r}: the goal window [{own.position - own.tolerance_below},"
                f" {own.position + own.tolerance_above}] and the path window "
                f"[{extra.position - extra.tolerance_below}, "
                f"{extra.position + extra.tolerance_above}] do not overlap"
            )
        w1, w2 = _weight(own.weight), _weight(extra.weight)
        position = (own.position * w1 + extra.position * w2) / (w1 + w2)
        position = min(max(position, low), high)
        merged.append(
            JointConstraint(own.joint_name, position, high - position, position - low,
                            (w1 + w2) / 2.0)
        )
    kept = tuple(c for c in goal.joints if c.joint_name not in taken)
    return Constraints(
        goal.name,
        kept + tuple(merged),
        goal.positions + path.positions,
        goal.orientations + path.orientations,
    )


def _weight(weight: float) -> float:
    # MoveIt: a weight ≤ ε counts as 1.
    return weight if weight > _EPSILON else 1.0


@dataclass(frozen=True)
class _JointCheck:
    index: int
    low: float
    high: float
    continuous: bool
    target: float


@dataclass(frozen=True)
class _PositionCheck:
    link: str
    frame: str
    offset: Matrix
    regions: tuple[tuple[str, tuple[float, ...], Matrix], ...]


@dataclass(frozen=True)
class _OrientationCheck:
    link: str
    frame: str
    rotation: Matrix  # R_frame_desired
    tolerance: Matrix
    parameterization: int


class ConstraintSet:
    """A `Constraints` compiled for one group: satisfaction, distance and goal sampling.

    Joint values are in the group's order (`kinematics.joint_names`); link poses come from the
    group's forward kinematics in the planning frame `frame`. One instance serves one thread
    (it holds the kinematics it was given).
    """

    def __init__(
        self,
        constraints: Constraints,
        kinematics: GroupKinematics,
        bounds: Sequence[JointBounds],
        *,
        frame: str = "world",
        continuous_joints: frozenset[str] = frozenset(),
    ) -> None:
        """Compile `constraints`; raise ConstraintError naming what cannot be evaluated."""
        self.constraints = constraints
        self.frame = frame
        self._kin = kinematics
        self._bounds = tuple(bounds)
        names = [b.name for b in self._bounds]
        if tuple(names) != kinematics.joint_names:
            raise ConstraintError(
                f"bounds are for joints {names}, the kinematics for {list(kinematics.joint_names)}"
            )
        self.joints = tuple(
            self._joint(c, names, continuous_joints) for c in constraints.joints
        )
        self.positions = tuple(self._position(c) for c in constraints.positions)
        self.orientations = tuple(self._orientation(c) for c in constraints.orientations)
        pose_links = {c.link for c in self.positions} | {c.link for c in self.orientations}
        self.pose_links = tuple(sorted(pose_links))

    @property
    def empty(self) -> bool:
        """Return True when there is nothing to check."""
        return not (self.joints or self.positions or self.orientations)

    @property
    def fixes_all_joints(self) -> bool:
        """Return True when every group joint has a joint constraint (IK has nothing to add)."""
        return len({j.index for j in self.joints}) == len(self._bounds)

    def joint_target(self) -> tuple[float, ...]:
        """Return the constrained joints' targets (clamped into the bounds), 0 for the others."""
        target = [0.0] * len(self._bounds)
        for j in self.joints:
            target[j.index] = j.target
        return tuple(target)

    # -- compiling ------------------------------------------------------------------------------

    def _joint(
        self, c: JointConstraint, names: list[str], continuous: frozenset[str]
    ) -> _JointCheck:
        if c.joint_name not in names:
            raise ConstraintError(
                f"joint constraint on {c.joint_name!r}: not a joint of the planning group; "
                f"valid: {', '.join(names)}"
            )
        if not (math.isfinite(c.position) and c.tolerance_above >= 0.0
                and c.tolerance_below >= 0.0):
            raise ConstraintError(
                f"joint constraint on {c.joint_name!r}: position must be finite and tolerances"
                f" ≥ 0 (got position {c.position}, above {c.tolerance_above}, below"
                f" {c.tolerance_below})"
            )
        index = names.index(c.joint_name)
        bound = self._bounds[index]
        # MoveIt clamps a target outside the joint's bounds onto the bound (with a warning).
        target = min(max(c.position, bound.lower), bound.upper)
        if c.joint_name in continuous:
            return _JointCheck(index, -c.tolerance_below, c.tolerance_above, True, target)
        low = max(target - c.tolerance_below, bound.lower)
        high = min(target + c.tolerance_above, bound.upper)
        return _JointCheck(index, low, high, False, target)

    def _check_link(self, link: str, what: str) -> None:
        if link not in self._kin.links:
            raise ConstraintError(
                f"{what}: unknown link {link!r}; valid: {', '.join(self._kin.links)}"
            )

    def _frame(self, frame_id: str, what: str) -> str:
        # An empty frame is the planning frame (MoveIt warns and does the same).
        if frame_id in ("", self.frame):
            return ""
        self._check_link(frame_id, f"{what}: frame")
        return frame_id

    def _position(self, c: PositionConstraint) -> _PositionCheck:
        what = f"position constraint on {c.link_name!r}"
        self._check_link(c.link_name, what)
        frame = self._frame(c.frame_id, what)
        if not c.region:
            raise ConstraintError(f"{what}: the region has no primitive")
        regions = []
        for kind, dims, pose in c.region:
            count = _REGION_DIMENSIONS.get(kind)
            if count is None:
                raise ConstraintError(
                    f"{what}: region primitive {kind!r}; valid: {', '.join(_REGION_DIMENSIONS)}"
                )
            if len(dims) != count or not all(math.isfinite(d) and d > 0.0 for d in dims):
                raise ConstraintError(
                    f"{what}: a {kind} needs {count} dimensions > 0 (m), got {tuple(dims)}"
                )
            regions.append((kind, tuple(float(d) for d in dims), pose_matrix(pose)))
        offset = np.array([*map(float, c.target_point_offset), 1.0])
        return _PositionCheck(c.link_name, frame, offset, tuple(regions))

    def _orientation(self, c: OrientationConstraint) -> _OrientationCheck:
        what = f"orientation constraint on {c.link_name!r}"
        self._check_link(c.link_name, what)
        frame = self._frame(c.frame_id, what)
        x, y, z, w = (float(v) for v in c.orientation)
        norm = math.sqrt(x * x + y * y + z * z + w * w)
        if not (math.isfinite(norm) and norm > 1e-9):
            raise ConstraintError(f"{what}: orientation {tuple(c.orientation)} is no rotation")
        rotation = Pose((0.0, 0.0, 0.0), (w / norm, x / norm, y / norm, z / norm)).rotation()
        tolerance = np.abs(np.array([c.absolute_x_axis_tolerance, c.absolute_y_axis_tolerance,
                                     c.absolute_z_axis_tolerance], dtype=float))
        # MoveIt treats an unknown parameterization as XYZ Euler angles.
        kind = c.parameterization if c.parameterization == ROTATION_VECTOR else XYZ_EULER_ANGLES
        return _OrientationCheck(c.link_name, frame, rotation, tolerance, kind)

    # -- evaluating -----------------------------------------------------------------------------

    def satisfied(self, q: Sequence[float]) -> bool:
        """Return True if the group state `q` satisfies every constraint."""
        return self.distance(q) == 0.0

    def distance(self, q: Sequence[float]) -> float:
        """Return 0 if `q` satisfies every constraint, else the summed violations (rad and m)."""
        total = 0.0
        for j in self.joints:
            total += _joint_violation(j, float(q[j.index]))
        if self.positions or self.orientations:
            poses = self._poses(q)
            for p in self.positions:
                total += _position_violation(p, poses)
            for o in self.orientations:
                total += _orientation_violation(o, poses)
        return total

    def _poses(self, q: Sequence[float]) -> dict[str, Matrix]:
        poses = self._kin.link_poses(q)
        poses[""] = np.eye(4)
        return poses

    # -- goal sampling --------------------------------------------------------------------------

    def sampler(
        self,
        seed: Sequence[float],
        is_valid: Callable[[Sequence[float]], bool],
        deadline_s: float,
        rng: np.random.Generator,
        ik_timeout_s: float | None = None,
    ) -> GoalSampler:
        """Return a sampler of valid group states that satisfy this set (a goal element).

        The first draw starts IK from `seed` (the start state); later ones from random states.
        `deadline_s` (time.perf_counter) ends sampling: draws after it return None at once.
        """
        return GoalSampler(self, seed, is_valid, deadline_s, rng, ik_timeout_s)

    def ik_target(self, q: Sequence[float]) -> tuple[str, Matrix, bool] | None:
        """Return (link, T_world_link target, position only) for IK, or None without a pose goal.

        Pose constraints on one link give the target: the centre of the first region primitive
        (minus the offset) and the desired orientation. Frames that move with the robot are
        taken at `q`; the drawn solution is checked against the full set afterwards.
        """
        if len(self.pose_links) != 1:
            return None
        link = self.pose_links[0]
        position = next((p for p in self.positions if p.link == link), None)
        orientation = next((o for o in self.orientations if o.link == link), None)
        if position is None:
            return None  # an orientation alone leaves the position free: no IK target
        poses = self._poses(q)
        centre = poses[position.frame] @ position.regions[0][2]
        target = np.eye(4)
        if orientation is not None:
            target[:3, :3] = poses[orientation.frame][:3, :3] @ orientation.rotation
        target[:3, 3] = centre[:3, 3] - target[:3, :3] @ position.offset[:3]
        return link, target, orientation is None


@dataclass
class SamplerStats:
    """What goal sampling ran into, for the message of a failed request."""

    draws: int = 0
    ik_failures: int = 0
    rejected: int = 0
    """IK solutions or drawn states that were invalid (collision, path constraints)."""
    unsatisfied: int = 0
    """Drawn states that missed some constraint of the goal."""


@dataclass
class GoalSampler:
    """Draws states of one goal element; call it for the next one (None when none was found)."""

    constraints: ConstraintSet
    seed: Sequence[float]
    is_valid: Callable[[Sequence[float]], bool]
    deadline_s: float
    rng: np.random.Generator
    ik_timeout_s: float | None = None
    stats: SamplerStats = field(default_factory=SamplerStats)
    found: list[tuple[float, ...]] = field(default_factory=list)
    _replayed: int = 0

    def rewind(self) -> None:
        """Make the next calls of `replay_or_draw` return the states found so far first."""
        self._replayed = 0

    def replay_or_draw(self) -> tuple[float, ...] | None:
        """Return the next state found earlier, else draw (and keep) a new one."""
        if self._replayed < len(self.found):
            self._replayed += 1
            return self.found[self._replayed - 1]
        drawn = self()
        if drawn is not None:
            self.found.append(drawn)
            self._replayed = len(self.found)
        return drawn

    def __call__(self) -> tuple[float, ...] | None:
        """Return a valid state satisfying the element, or None; never raises."""
        if time.perf_counter() >= self.deadline_s:
            return None
        s = self.stats
        s.draws += 1
        cs = self.constraints
        kin = cs._kin
        first = s.draws == 1
        start = np.asarray(self.seed if first else kin.random_positions(), dtype=float)
        for j in cs.joints:
            # Constrained joints start inside their windows: the seed's value if it is, else
            # the target on the first draw and a uniform draw in the window later.
            if first and _joint_violation(j, float(start[j.index])) == 0.0:
                continue
            if first:
                start[j.index] = j.target
            elif j.continuous:
                start[j.index] = j.target + self.rng.uniform(j.low, j.high)
            else:
                start[j.index] = self.rng.uniform(j.low, j.high)
        target = None if cs.fixes_all_joints else cs.ik_target(tuple(float(v) for v in start))
        if target is not None:
            link, t_target, position_only = target
            timeout = self.ik_timeout_s
            left = self.deadline_s - time.perf_counter()
            result = kin.solve_ik(
                t_target, link=link, seed=tuple(start), position_only=position_only,
                timeout_s=max(1e-4, min(left, timeout if timeout is not None else left)),
                validity=self._acceptable,
            )
            if result.status is not IkStatus.FOUND:
                s.ik_failures += 1
                return None
            return result.positions
        q = tuple(float(v) for v in start)
        return q if self._acceptable(q) else None

    def _acceptable(self, q: Sequence[float]) -> bool:
        if not self.constraints.satisfied(q):
            self.stats.unsatisfied += 1
            return False
        if not self.is_valid(q):
            self.stats.rejected += 1
            return False
        return True


def _joint_violation(j: _JointCheck, value: float) -> float:
    if j.continuous:
        delta = math.remainder(value - j.target, 2.0 * math.pi)
        low, high = j.low, j.high
    else:
        delta, low, high = value, j.low, j.high
    if delta < low - _JOINT_EPSILON:
        return low - delta
    if delta > high + _JOINT_EPSILON:
        return delta - high
    return 0.0


def _position_violation(c: _PositionCheck, poses: Mapping[str, Matrix]) -> float:
    point = poses[c.link] @ c.offset
    t_world_frame = poses[c.frame]
    best = math.inf
    for kind, dims, t_frame_region in c.regions:
        local = np.linalg.solve(t_world_frame @ t_frame_region, point)[:3]
        if kind == "box":
            outside = np.maximum(np.abs(local) - np.asarray(dims) / 2.0, 0.0)
            gap = float(np.linalg.norm(outside))
        elif kind == "sphere":
            gap = max(0.0, float(np.linalg.norm(local)) - dims[0])
        else:  # cylinder: height along z, then radius
            axial = max(0.0, abs(float(local[2])) - dims[0] / 2.0)
            radial = max(0.0, math.hypot(float(local[0]), float(local[1])) - dims[1])
            gap = math.hypot(axial, radial)
        best = min(best, gap if gap > _EPSILON else 0.0)
    return best


def _orientation_violation(c: _OrientationCheck, poses: Mapping[str, Matrix]) -> float:
    r_frame_link = poses[c.frame][:3, :3].T @ poses[c.link][:3, :3]
    diff = c.rotation.T @ r_frame_link
    if c.parameterization == ROTATION_VECTOR:
        errors = np.abs(_rotation_vector(diff))
    else:
        errors = np.array([min(abs(a), math.pi - abs(a)) for a in _euler_xyz(diff)])
    excess = np.maximum(errors - c.tolerance - _EPSILON, 0.0)
    return float(excess.sum())


def _euler_xyz(r: Matrix) -> tuple[float, float, float]:
    """Return intrinsic X-Y-Z Euler angles (a, b, c) with R = Rx(a)·Ry(b)·Rz(c)."""
    b = math.asin(max(-1.0, min(1.0, float(r[0, 2]))))
    a = math.atan2(-float(r[1, 2]), float(r[2, 2]))
    c = math.atan2(-float(r[0, 1]), float(r[0, 0]))
    return a, b, c


def _rotation_vector(r: Matrix) -> Matrix:
    """Return axis·angle (rad) of a rotation matrix."""
    cos = max(-1.0, min(1.0, (float(np.trace(r)) - 1.0) / 2.0))
    angle = math.acos(cos)
    if angle < 1e-9:
        return np.zeros(3)
    axis = np.array([r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]])
    if math.pi - angle < 1e-6:
        # Near π the antisymmetric part vanishes: take the axis from the symmetric part.
        m = (r + np.eye(3)) / 2.0
        axis = np.sqrt(np.maximum(np.diag(m), 0.0))
        k = int(np.argmax(axis))
        axis = m[k] / math.sqrt(max(m[k, k], 1e-12))
        return axis / np.linalg.norm(axis) * angle
    return axis / (2.0 * math.sin(angle)) * angle
