"""compute_cartesian_path: a link moved along straight lines through Cartesian waypoints.

MoveIt's CartesianInterpolator as the Jazzy move_group runs it: each waypoint is reached from
the pose the link has when it sets out, position interpolated linearly and orientation by
slerp, in steps of at most `max_step` m and 3.5·`max_step` rad. Every step is one IK query
seeded by the previous step's solution; collisions (`avoid_collisions`) and the path
constraints decide whether a solution is acceptable. The first step that fails ends the path,
and `fraction` says how much of it was followed: whole waypoints plus the part of the failed one.

Between two steps the joint motion is checked against the line (the link at the joint-space
midpoint must lie within 1 mm / 0.01 rad of the Cartesian midpoint, else the step is halved,
down to 1e-5 of the segment), and, where collisions matter, the joint-space segment itself is
checked. The path is then timed with TOTG and, where collisions matter, validated the way the
planning pipeline validates its plans (`MotionPlanner.time_path`).

Plain data in, plain data out: the node resolves nothing but the message fields; a request's
content never raises here (the error code and message say what was refused).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ar4sim.planning.constraints import ConstraintError, Constraints, ConstraintSet
from ar4sim.planning.error_codes import MoveItErrorCodes
from ar4sim.planning.errors import PlanningError
from ar4sim.planning.kinematics import GroupKinematics
from ar4sim.planning.pipeline import VALIDATION_RESOLUTION, MotionPlanner, PlanResult
from ar4sim.planning.time_parameterization import (
    TimedPoint,
    TimeOptimalParameterization,
    TimingStatus,
)
from ar4sim.sim.pose import quat_from_matrix, quat_to_matrix

Matrix = NDArray[np.float64]
_Solve = Callable[[Matrix, Matrix], "Matrix | None"]

ROTATION_STEP_PER_TRANSLATION_STEP = 3.5
"""Rotation step bound (rad) per metre of `max_step`, as MoveIt's MaxEEFStep(m, 3.5·m)."""
PRECISION_M = 1e-3
PRECISION_RAD = 1e-2
MAX_RESOLUTION = 1e-5
"""A step is halved until its midpoint lies within the precision, down to this share of one."""
MAX_STEP_EPSILON = float(np.finfo(float).eps)
# Each step's IK starts next to its solution, so one descent (no random restarts, which would
# jump to another branch) settles it; the time is only a bound against a stuck descent on a
# loaded machine, well above the few milliseconds a step takes.
STEP_IK_TIMEOUT_S = 0.1
# At a singularity (the AR4's wrist at joint_5 = 0) the descent from the previous state stalls;
# a few seeds jittered around it get it moving while staying on the same branch.
SEED_RETRIES = 4
SEED_JITTER_RAD = 0.05
# Branch-flip guard. MoveIt's Jazzy service applies no jump check (jump_threshold is
# deprecated and ignored), so a step may in principle swap IK branches; here a step whose
# largest joint change exceeds what its Cartesian motion can explain counts as a failing step.
# Generous on purpose: a joint 2 cm from the link turning to follow the step, plus twice the
# step's rotation, plus 0.5 rad of slack. A larger change still passes when the joint-space
# motion keeps the link near the step all the way (samples every JUMP_SAMPLE_RAD): that is the
# wrist turning through a singularity (the AR4's home pose has joint_5 = 0), which the line
# needs; a swap of branches always carries the link far from the line on the way.
JUMP_FLOOR_RAD = 0.5
JUMP_LEVER_M = 0.02
JUMP_ROTATION_GAIN = 2.0
JUMP_SAMPLE_RAD = 0.05


@dataclass(frozen=True)
class CartesianRequest:
    """A GetCartesianPath request as plain data.

    `start` is the full start state by joint name (the caller merged `start_state` with the
    current state). `waypoints` are 4×4 poses of `link` ("" = the group's tip) in `frame_id`:
    "" or the planning frame means as given, `link` itself means each relative to the link's pose
    when it sets out for that waypoint, a link of the arm means in that link's frame at the start
    state. Scaling factors outside (0, 1] mean 1.0.
    """

    group: str
    start: Mapping[str, float]
    waypoints: tuple[Matrix, ...]
    max_step_m: float
    frame_id: str = ""
    link: str = ""
    jump_threshold: float = 0.0
    avoid_collisions: bool = True
    path_constraints: Constraints = Constraints()
    max_velocity_scaling_factor: float = 0.0
    max_acceleration_scaling_factor: float = 0.0


@dataclass(frozen=True)
class CartesianResult:
    """The answer: error code, why, the followed fraction and the timed path (maybe empty)."""

    error_code: int
    message: str
    fraction: float
    path: PlanResult
    waypoints_reached: int = 0

    @property
    def success(self) -> bool:
        """Return True when the code is SUCCESS (also when only part of the path was followed)."""
        return self.error_code == MoveItErrorCodes.SUCCESS


class CartesianPlanner:
    """Cartesian paths of the scene's group, timed like the planning pipeline's plans.

    The scene is read once per `compute` (a frozen checker copy and the current joint values),
    under the caller's lock as for `MotionPlanner.plan`; everything else a request uses is its
    own (forked kinematics), so requests may run from several threads.
    """

    def __init__(
        self,
        planner: MotionPlanner,
        kinematics: GroupKinematics,
        timing: TimeOptimalParameterization,
    ) -> None:
        """Check that the parts agree on the group's joints; raise PlanningError if not."""
        scene = planner.scene
        for what, names in (("kinematics", kinematics.joint_names),
                            ("time parameterisation", timing.joint_names)):
            if tuple(names) != scene.group_joints:
                raise PlanningError(
                    f"Cartesian planner for group {scene.group!r}: the {what} is for joints "
                    f"{list(names)}, the scene's group has {list(scene.group_joints)}")
        self.scene = scene
        self.group = scene.group
        self.joint_names = scene.group_joints
        self._planner = planner
        self._kinematics = kinematics
        self._timing = timing
        self._continuous = frozenset(
            j for j in self.joint_names if scene.arm.joints[j].type == "continuous"
        )

    def compute(self, request: CartesianRequest) -> CartesianResult:
        """Follow `request`'s waypoints; never raises for the request's content."""
        started = time.perf_counter()
        state = {**self.scene.positions()}

        def answer(code: MoveItErrorCodes, message: str, fraction: float = 0.0,
                   points: tuple[TimedPoint, ...] = (), reached: int = 0) -> CartesianResult:
            path = PlanResult(int(code), message, self.joint_names, points, dict(state),
                              time.perf_counter() - started, "")
            return CartesianResult(int(code), message, fraction, path, reached)

        if request.group != self.group:
            return answer(MoveItErrorCodes.INVALID_GROUP_NAME,
                          f"no planning group {request.group!r}; this move_group has "
                          f"{self.group!r}")
        kin = self._kinematics.fork()
        link = request.link or kin.tip_link
        if link not in kin.links:
            return answer(MoveItErrorCodes.INVALID_LINK_NAME,
                          f"unknown link {link!r}; valid: {', '.join(kin.links)}")
        unknown = sorted(set(request.start) - set(state))
        if unknown:
            return answer(MoveItErrorCodes.FAILURE,
                          f"start state names joints the arm does not have: "
                          f"{', '.join(unknown)}; valid: {', '.join(state)}")
        state.update({k: float(v) for k, v in request.start.items()})
        q0 = np.array([state[j] for j in self.joint_names], dtype=float)
        if not np.all(np.isfinite(q0)):
            return answer(MoveItErrorCodes.FAILURE, "the start state has a non-finite value")
        targets = self._targets(request, link, q0, kin)
        if targets is None:
            return answer(MoveItErrorCodes.FRAME_TRANSFORM_FAILURE,
                          f"cannot transform waypoints from frame {request.frame_id!r}; known: "
                          f"'{self.scene.frame}', the link {link!r} (relative waypoints) and "
                          f"the arm's links")
        max_step = float(request.max_step_m)
        if not max_step >= MAX_STEP_EPSILON:  # also refuses NaN
            return answer(MoveItErrorCodes.FAILURE,
                          f"max_step must be > 0 (m between consecutive configurations), "
                          f"found {request.max_step_m!r}")
        if not targets:
            return answer(MoveItErrorCodes.SUCCESS, "no waypoints")
        bad = next((i for i, t in enumerate(targets) if not np.all(np.isfinite(t))), None)
        if bad is not None:
            return answer(MoveItErrorCodes.FAILURE, f"waypoint {bad} has a non-finite value")
        try:
            constraints = ConstraintSet(
                request.path_constraints, kin.fork(), self.scene.bounds, frame=self.scene.frame,
                continuous_joints=self._continuous)
        except ConstraintError as error:
            return answer(MoveItErrorCodes.FAILURE, f"path constraints: {error}")
        checker = self.scene.validity_checker()
        checker.set_joint_positions(state)
        avoid = bool(request.avoid_collisions)

        def acceptable(q: Sequence[float]) -> bool:
            return (not avoid or checker.check(q).valid) and (
                constraints.empty or constraints.satisfied(q))

        rng = np.random.default_rng(0)  # the same request follows the same path

        def solve(pose: Matrix, seed: Matrix) -> Matrix | None:
            for retry in range(SEED_RETRIES + 1):
                start = seed if retry == 0 else seed + rng.uniform(
                    -SEED_JITTER_RAD, SEED_JITTER_RAD, seed.shape)
                found = kin.solve_ik(pose, link=link, seed=start.tolist(),
                                     timeout_s=STEP_IK_TIMEOUT_S, validity=acceptable,
                                     max_attempts=1)
                if found.found:
                    return np.array(found.positions)
            return None

        def motion_valid(qa: Matrix, qb: Matrix) -> bool:
            return not avoid or checker.check_path([qa.tolist(), qb.tolist()],
                                                    VALIDATION_RESOLUTION).valid

        follow = _Follower(kin, link, max_step, solve, motion_valid)
        states: list[Matrix] = [q0]
        reached = 0
        fraction = 0.0
        for index, target in enumerate(targets):
            start_pose = kin.link_pose(states[-1].tolist(), link)
            goal = start_pose @ target if request.frame_id == link else target
            segment, part = follow.segment(states[-1], start_pose, goal)
            states.extend(segment)
            if part >= 1.0:
                reached = index + 1
                fraction = reached / len(targets)
                continue
            fraction = (reached + part) / len(targets)
            break
        return self._timed(states, request, state, fraction, reached, answer)

    def _targets(
        self, request: CartesianRequest, link: str, q0: Matrix, kin: GroupKinematics
    ) -> tuple[Matrix, ...] | None:
        """Return the waypoints in the planning frame (relative ones as given), None if unknown."""
        frame = request.frame_id
        given = tuple(np.asarray(w, dtype=float) for w in request.waypoints)
        if frame in ("", self.scene.frame, link):
            return given
        if frame in kin.links:
            t_frame = kin.link_pose(q0.tolist(), frame)
            return tuple(t_frame @ w for w in given)
        return None

    def _timed(
        self,
        states: list[Matrix],
        request: CartesianRequest,
        state: Mapping[str, float],
        fraction: float,
        reached: int,
        answer: Callable[..., CartesianResult],
    ) -> CartesianResult:
        """Time the joint path with TOTG; where collisions matter, validate it as plans are."""
        waypoints = [tuple(float(v) for v in q) for q in states]
        if request.avoid_collisions and len(states) > 1:
            # The planning pipeline's own timing and ValidateSolution (dense, with tighter
            # corner blends where a blend cuts into an obstacle).
            timed = self._planner.time_path(
                state, waypoints,
                max_velocity_scaling_factor=request.max_velocity_scaling_factor,
                max_acceleration_scaling_factor=request.max_acceleration_scaling_factor,
                path_constraints=request.path_constraints)
            code = MoveItErrorCodes(timed.error_code)
            return answer(code, timed.message, fraction, timed.points, reached)
        result = self._timing.compute(waypoints, request.max_velocity_scaling_factor,
                                      request.max_acceleration_scaling_factor)
        if result.status is not TimingStatus.SUCCESS:
            return answer(MoveItErrorCodes.FAILURE,
                          f"time parameterisation failed: {result.message}", fraction)
        return answer(MoveItErrorCodes.SUCCESS, "", fraction, result.points, reached)


class _Follower:
    """Steps one link along straight segments, with IK per step and the checks between steps."""

    def __init__(self, kin: GroupKinematics, link: str, max_step: float, solve: _Solve,
                 motion_valid: Callable[[Matrix, Matrix], bool]) -> None:
        self.kin = kin
        self.link = link
        self.max_step = max_step
        self.max_rotation = ROTATION_STEP_PER_TRANSLATION_STEP * max_step
        self.solve = solve
        self.motion_valid = motion_valid

    def segment(self, q_start: Matrix, start: Matrix, goal: Matrix) -> tuple[list[Matrix], float]:
        """Return the states from `start` (excluded) towards `goal`, and the share of it done."""
        line = _Line(start, goal)
        steps = max(math.floor(line.distance / self.max_step),
                    math.floor(line.angle / self.max_rotation)) + 1
        states: list[Matrix] = []
        q, s_prev = q_start, 0.0
        for i in range(1, steps + 1):
            s = i / steps
            q_next = self.solve(line.at(s), q)
            if q_next is None:
                return states, s_prev
            refined = self._refine(line, q, s_prev, q_next, s)
            if refined is None:
                return states, s_prev
            states.extend(refined)
            q, s_prev = q_next, s
        return states, 1.0

    def _refine(self, line: _Line, qa: Matrix, sa: float, qb: Matrix,
                sb: float) -> list[Matrix] | None:
        """Return the states from qa (excluded) to qb that follow the line, None if none do."""
        if not self._plausible(line, qa, sa, qb, sb):
            return None
        sm = (sa + sb) / 2.0
        target = line.at(sm)
        middle = self.kin.link_pose(((qa + qb) / 2.0).tolist(), self.link)
        if _close(middle, target):
            return [qb] if self.motion_valid(qa, qb) else None
        if sb - sa <= MAX_RESOLUTION:
            return None
        qm = self.solve(target, qa)
        if qm is None:
            return None
        first = self._refine(line, qa, sa, qm, sm)
        if first is None:
            return None
        second = self._refine(line, qm, sm, qb, sb)
        return None if second is None else first + second

    def _plausible(self, line: _Line, qa: Matrix, sa: float, qb: Matrix, sb: float) -> bool:
        """Return False for a joint change far larger than the step implies, off the line."""
        share = sb - sa
        allowed = (JUMP_FLOOR_RAD + share * line.distance / JUMP_LEVER_M
                   + JUMP_ROTATION_GAIN * share * line.angle)
        change = float(np.max(np.abs(qb - qa)))
        if change <= allowed:
            return True
        # The link may stray by about the step itself while the wrist turns (joint-space
        # interpolation tilts it a little early); a swap of branches swings it by decimetres.
        a, b = line.at(sa), line.at(sb)
        reach = PRECISION_M + share * line.distance
        turn = PRECISION_RAD + share * (line.angle + line.distance / JUMP_LEVER_M)
        samples = math.ceil(change / JUMP_SAMPLE_RAD)
        for k in range(1, samples):
            t = self.kin.link_pose((qa + (qb - qa) * (k / samples)).tolist(), self.link)
            if _distance_to_segment(t[:3, 3], a[:3, 3], b[:3, 3]) > reach:
                return False
            if _rotation_angle(a[:3, :3], t[:3, :3]) > turn:
                return False
        return True


class _Line:
    """Poses from `start` to `goal`: position linear, orientation by slerp, at s in [0, 1]."""

    def __init__(self, start: Matrix, goal: Matrix) -> None:
        self.p0 = start[:3, 3].copy()
        self.p1 = goal[:3, 3].copy()
        self.q0 = quat_from_matrix(start[:3, :3])
        q1 = quat_from_matrix(goal[:3, :3])
        if float(np.dot(self.q0, q1)) < 0.0:
            q1 = -q1  # the shorter way round
        self.q1 = q1
        self.distance = float(np.linalg.norm(self.p1 - self.p0))
        self.angle = _angle(self.q0, self.q1)

    def at(self, s: float) -> Matrix:
        t = np.eye(4)
        t[:3, 3] = (1.0 - s) * self.p0 + s * self.p1
        t[:3, :3] = quat_to_matrix(_slerp(self.q0, self.q1, s))
        return t


def _angle(a: Matrix, b: Matrix) -> float:
    """Return the rotation angle (rad) between unit quaternions a and b."""
    return 2.0 * math.acos(min(1.0, abs(float(np.dot(a, b)))))


def _slerp(a: Matrix, b: Matrix, s: float) -> Matrix:
    dot = min(1.0, float(np.dot(a, b)))
    theta = math.acos(dot)
    if theta < 1e-9:
        q = a + s * (b - a)
    else:
        q = (math.sin((1.0 - s) * theta) * a + math.sin(s * theta) * b) / math.sin(theta)
    return np.asarray(q / np.linalg.norm(q), dtype=float)


def _rotation_angle(a: Matrix, b: Matrix) -> float:
    """Return the angle (rad) of the rotation from frame a to frame b."""
    cos = (float(np.trace(a.T @ b)) - 1.0) / 2.0
    return math.acos(max(-1.0, min(1.0, cos)))


def _distance_to_segment(p: Matrix, a: Matrix, b: Matrix) -> float:
    ab = b - a
    length2 = float(np.dot(ab, ab))
    s = 0.0 if length2 == 0.0 else min(1.0, max(0.0, float(np.dot(p - a, ab)) / length2))
    return float(np.linalg.norm(p - (a + s * ab)))


def _close(pose: Matrix, target: Matrix) -> bool:
    """Return True when `pose` lies within the precision of `target`."""
    if float(np.linalg.norm(pose[:3, 3] - target[:3, 3])) > PRECISION_M:
        return False
    return _rotation_angle(pose[:3, :3], target[:3, :3]) <= PRECISION_RAD
