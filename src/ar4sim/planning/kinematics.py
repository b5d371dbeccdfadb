"""Forward and inverse kinematics of one planning group, on a MuJoCo model of the robot.

Poses are 4×4 homogeneous transforms in the robot's model frame (the URDF root, `world`, which
MoveIt plans in), or in a shared world when a `placement` T_world_model is given. Joint values
follow `GroupKinematics.joint_names` (rad for revolute joints, m for prismatic ones).

IK is damped least squares on MuJoCo's body Jacobians, restarted from random configurations
within the joint limits until it converges, a deadline passes or an attempt budget is spent,
the way MoveIt's KDL plugin re-seeds until `kinematics_solver_timeout`. It returns a status and
never raises for a pose it cannot reach.
"""

from __future__ import annotations

import enum
import math
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import mujoco
import numpy as np
from numpy.typing import NDArray

from ar4sim.description.mjspec import robot_spec
from ar4sim.description.srdf import SemanticModel
from ar4sim.description.urdf import Joint, UrdfModel
from ar4sim.planning.errors import PlanningError
from ar4sim.sim.pose import Pose

Matrix = NDArray[np.float64]
Validity = Callable[[Sequence[float]], bool]
"""Says whether a candidate solution (group joint values) is acceptable, e.g. collision-free."""

# Largest joint step (rad or m) one iteration may take: keeps the linearisation honest far
# from the solution.
_MAX_STEP = 0.4
# An attempt that improved its error by less than this fraction over `_STALL_WINDOW`
# iterations is stuck in a local minimum or at a limit; a fresh random start does better.
_STALL_RATIO = 0.95
_STALL_WINDOW = 12


class KinematicsConfigError(PlanningError):
    """A kinematics configuration or group that cannot be used; the message says how to fix it."""


class IkStatus(enum.Enum):
    """How an IK query ended."""

    FOUND = "found"
    NO_SOLUTION = "no solution"
    """Provably out of reach, or every allowed attempt failed (or was rejected as invalid)."""
    TIMED_OUT = "timed out"
    INVALID_REQUEST = "invalid request"
    """The query named an unknown link or gave a seed of the wrong length; see `message`."""


@dataclass(frozen=True)
class IkSettings:
    """Solver settings of one group, as kinematics.yaml and KDL's own parameters give them.

    `timeout_s` is `kinematics_solver_timeout`; the tolerances play KDL's `epsilon` (m and rad);
    `max_iterations` bounds one attempt; `damping` is the damped-least-squares λ (m or rad).
    """

    timeout_s: float = 0.005
    position_tolerance_m: float = 1e-5
    orientation_tolerance_rad: float = 1e-5
    max_iterations: int = 500
    damping: float = 1e-3
    position_only: bool = False

    def __post_init__(self) -> None:
        checks = (
            ("timeout_s", self.timeout_s > 0.0, "a number of seconds > 0"),
            ("position_tolerance_m", self.position_tolerance_m > 0.0, "a length > 0"),
            ("orientation_tolerance_rad", self.orientation_tolerance_rad > 0.0, "an angle > 0"),
            ("max_iterations", self.max_iterations >= 1, "an integer ≥ 1"),
            ("damping", self.damping >= 0.0, "a number ≥ 0"),
        )
        for name, ok, valid in checks:
            if not ok:
                raise KinematicsConfigError(
                    f"IK setting {name}: expected {valid}, found {getattr(self, name)!r}"
                )

    @classmethod
    def from_parameters(
        cls, parameters: Mapping[str, object], group: str, source: str = "kinematics.yaml"
    ) -> IkSettings:
        """Return the settings of `group` from a kinematics.yaml mapping (group → keys).

        Reads `kinematics_solver_timeout` and KDL's `epsilon`, `max_solver_iterations` and
        `position_only_ik`; `kinematics_solver_attempts` and `…_search_resolution` are
        accepted and ignored, as MoveIt 2 ignores them.
        """
        entry = parameters.get(group)
        if not isinstance(entry, Mapping):
            groups = ", ".join(str(k) for k in parameters) or "none"
            raise KinematicsConfigError(
                f"{source}: no solver configured for group '{group}' (groups with one: {groups})"
            )
        known = {
            "kinematics_solver", "kinematics_solver_timeout", "kinematics_solver_attempts",
            "kinematics_solver_search_resolution", "epsilon", "max_solver_iterations",
            "position_only_ik", "orientation_vs_position",
        }
        unknown = sorted(str(k) for k in entry if k not in known)
        if unknown:
            raise KinematicsConfigError(
                f"{source}: group '{group}': unknown keys {', '.join(unknown)}; "
                f"valid are {', '.join(sorted(known))}"
            )
        try:
            epsilon = float(entry.get("epsilon", 1e-5))  # type: ignore[arg-type]
            return cls(
                timeout_s=float(entry.get("kinematics_solver_timeout", 0.005)),  # type: ignore[arg-type]
                position_tolerance_m=epsilon,
                orientation_tolerance_rad=epsilon,
                max_iterations=int(entry.get("max_solver_iterations", 500)),  # type: ignore[call-overload]
                position_only=bool(entry.get("position_only_ik", False))
                or float(entry.get("orientation_vs_position", 1.0)) == 0.0,  # type: ignore[arg-type]
            )
        except (TypeError, ValueError) as exc:
            raise KinematicsConfigError(f"{source}: group '{group}': {exc}") from exc


@dataclass(frozen=True)
class IkResult:
    """The outcome of one IK query.

    `positions` are the group joint values found (the best configuration tried when not found,
    empty for an invalid request); errors are the remaining distance (m) and angle (rad).
    """

    status: IkStatus
    positions: tuple[float, ...] = ()
    position_error_m: float = math.inf
    orientation_error_rad: float = math.inf
    attempts: int = 0
    iterations: int = 0
    elapsed_s: float = 0.0
    message: str = ""

    @property
    def found(self) -> bool:
        """Return True when a solution within tolerance (and valid) was found."""
        return self.status is IkStatus.FOUND


def pose_matrix(pose: Pose) -> Matrix:
    """Return the 4×4 transform of a Pose."""
    t = np.eye(4)
    t[:3, :3] = pose.rotation()
    t[:3, 3] = pose.position
    return t


def group_chain(urdf: UrdfModel, srdf: SemanticModel, group: str) -> tuple[str, str, list[Joint]]:
    """Return (base link, tip link, chain joints base→tip) of a serial planning group.

    A group given as an SRDF `<chain>` uses it; a group given by joints must list joints of one
    path from the root, and its tip is the child of the deepest one (MoveIt's rule: the last
    link of the chain).
    """
    if group not in srdf.groups:
        raise KinematicsConfigError(
            f"{srdf.source}: no planning group '{group}'; groups are {', '.join(srdf.groups)}"
        )
    g = srdf.groups[group]
    if g.chains:
        base, tip = g.chains[0]
        return base, tip, urdf.chain(tip, base)
    named = [urdf.joints[j] for j in g.joints if j in urdf.joints]
    missing = [j for j in g.joints if j not in urdf.joints]
    if missing or not any(j.moves for j in named):
        raise KinematicsConfigError(
            f"{srdf.source}: group '{group}' is not a serial chain of the URDF's joints "
            f"(unknown joints: {', '.join(missing) or 'none'}; it needs moving joints listed in "
            "<joint> or a <chain>); only such groups have kinematics"
        )
    deepest = max(named, key=lambda j: len(urdf.chain(j.child)))
    path = urdf.chain(deepest.child)
    on_path = {j.name for j in path}
    off = [j.name for j in named if j.name not in on_path]
    if off:
        raise KinematicsConfigError(
            f"{srdf.source}: group '{group}': joints {', '.join(off)} are not on the path to "
            f"'{deepest.child}'; a group with kinematics must be one serial chain"
        )
    first = next(i for i, j in enumerate(path) if j.name in {n.name for n in named})
    return path[first].parent, deepest.child, path[first:]


class GroupKinematics:
    """FK and IK of one serial planning group.

    The MuJoCo model is fixed after construction; the solver's MjData and random generator are
    its own mutable state, so one instance serves one thread: `fork()` gives another thread an
    instance that shares the model.
    """

    def __init__(
        self,
        urdf: UrdfModel,
        srdf: SemanticModel,
        group: str,
        settings: IkSettings | None = None,
        *,
        random_seed: int | None = None,
        _model: mujoco.MjModel | None = None,
    ) -> None:
        self.group = group
        self.settings = settings or IkSettings()
        self.base_link, self.tip_link, chain = group_chain(urdf, srdf, group)
        active = [j for j in chain if j.moves and j.mimic is None]
        self.joint_names: tuple[str, ...] = tuple(j.name for j in active)
        self.model_frame = urdf.root
        self._urdf = urdf
        self._srdf = srdf
        self._model = _model if _model is not None else robot_spec(urdf).compile()
        self._data = mujoco.MjData(self._model)
        self._rng = np.random.default_rng(random_seed)
        m = self._model
        jids = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, n) for n in self.joint_names]
        self._qadr = np.array([m.jnt_qposadr[j] for j in jids])
        self._dofs = np.array([m.jnt_dofadr[j] for j in jids])
        limits = [(j.limit.lower, j.limit.upper) if j.limit and j.type != "continuous"
                  else (-math.pi, math.pi) for j in active]
        self.lower = np.array([lo for lo, _ in limits])
        self.upper = np.array([hi for _, hi in limits])
        self._bodies = {
            mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_BODY, b): b for b in range(1, m.nbody)
        }
        # The first moving joint's origin (its child body's origin) never moves, and nothing
        # downstream gets farther from it than the sum of the joint offsets after it: a pose
        # beyond that is rejected at once instead of searched until the deadline.
        first = active[0]
        self._pivot = self._pose_of(np.zeros(len(active)), first.child)[:3, 3].copy()
        self._reach_m = {
            link: sum(math.dist((0.0, 0.0, 0.0), j.origin.xyz) for j in after(path, first))
            for link in self._bodies
            if first in (path := urdf.chain(link))
        }
        self._jacp = np.zeros((3, m.nv))
        self._jacr = np.zeros((3, m.nv))

    def fork(self, random_seed: int | None = None) -> GroupKinematics:
        """Return a solver for another thread, sharing this one's compiled model."""
        return GroupKinematics(
            self._urdf, self._srdf, self.group, self.settings,
            random_seed=random_seed, _model=self._model,
        )

    @property
    def links(self) -> tuple[str, ...]:
        """Return the links whose pose FK can give."""
        return tuple(self._bodies)

    def within_limits(self, positions: Sequence[float]) -> bool:
        """Return True if every joint value lies within its limits."""
        q = np.asarray(positions, dtype=float)
        return bool(np.all(q >= self.lower) and np.all(q <= self.upper))

    def random_positions(self) -> tuple[float, ...]:
        """Return joint values drawn uniformly within the limits."""
        return tuple(float(v) for v in self._rng.uniform(self.lower, self.upper))

    def link_pose(
        self, positions: Sequence[float], link: str | None = None, placement: Pose | None = None
    ) -> Matrix:
        """Return T_model_link of `link` (default: the tip) at group joint values `positions`.

        With `placement` (the model frame's pose in a shared world) return T_world_link.
        Joints outside the group are at 0. Raises KinematicsConfigError for an unknown link or
        a wrong number of values.
        """
        name = self.tip_link if link is None else link
        problem = self._check(positions, name)
        if problem:
            raise KinematicsConfigError(problem)
        t = self._pose_of(np.asarray(positions, dtype=float), name)
        return t if placement is None else pose_matrix(placement) @ t

    def link_poses(self, positions: Sequence[float]) -> dict[str, Matrix]:
        """Return T_model_link of every link at group joint values `positions`."""
        problem = self._check(positions, self.tip_link)
        if problem:
            raise KinematicsConfigError(problem)
        self._set(np.asarray(positions, dtype=float))
        return {name: self._frame(b) for name, b in self._bodies.items()}

    def jacobian(self, positions: Sequence[float] | Matrix, link: str | None = None) -> Matrix:
        """Return the 6×n Jacobian of `link`'s origin (default: the tip) at `positions`.

        Rows are [linear (m per unit joint); angular (rad per unit joint)] in the model frame,
        columns follow `joint_names`: MoveIt's getJacobian convention, with MuJoCo's Jacobians.
        Raises KinematicsConfigError for an unknown link or a wrong number of values.
        """
        name = self.tip_link if link is None else link
        problem = self._check(positions, name)
        if problem:
            raise KinematicsConfigError(problem)
        self._set(np.asarray(positions, dtype=float))
        mujoco.mj_jacBody(self._model, self._data, self._jacp, self._jacr, self._bodies[name])
        return np.vstack((self._jacp[:, self._dofs], self._jacr[:, self._dofs]))

    def solve_ik(
        self,
        target: Matrix | Pose,
        *,
        link: str | None = None,
        seed: Sequence[float] | None = None,
        timeout_s: float | None = None,
        position_only: bool | None = None,
        validity: Validity | None = None,
        placement: Pose | None = None,
        position_tolerance_m: float | None = None,
        orientation_tolerance_rad: float | None = None,
        max_attempts: int | None = None,
    ) -> IkResult:
        """Find group joint values that put `link` (default: the tip) at `target`.

        `target` is T_model_link, or T_world_link when `placement` is given. The first attempt
        starts at `seed` (default: the middle of the limits), later ones at random values
        within the limits, until a solution passes `validity`, `timeout_s` (default: the
        settings') passes (TIMED_OUT) or `max_attempts` are spent (NO_SOLUTION). Never raises
        for the request's content; `validity` exceptions propagate (a caller's bug).
        """
        started = time.perf_counter()
        s = self.settings
        name = self.tip_link if link is None else link
        start = np.asarray(seed if seed is not None else (self.lower + self.upper) / 2, float)
        problem = self._check(start, name)
        if problem:
            return IkResult(IkStatus.INVALID_REQUEST, message=problem)
        t_target = pose_matrix(target) if isinstance(target, Pose) else np.asarray(target, float)
        if placement is not None:
            t_target = np.linalg.inv(pose_matrix(placement)) @ t_target
        pos_only = s.position_only if position_only is None else position_only
        pos_tol = position_tolerance_m or s.position_tolerance_m
        ori_tol = orientation_tolerance_rad or s.orientation_tolerance_rad
        deadline = started + (s.timeout_s if timeout_s is None else timeout_s)
        if math.dist(t_target[:3, 3], self._pivot) > self._reach_m.get(name, math.inf) + pos_tol:
            return IkResult(IkStatus.NO_SOLUTION, tuple(float(v) for v in start),
                            elapsed_s=time.perf_counter() - started, message="beyond reach")
        body = self._bodies[name]
        q_target = np.zeros(4)
        mujoco.mju_mat2Quat(q_target, np.ascontiguousarray(t_target[:3, :3]).ravel())
        best = (math.inf, math.inf, start.copy())
        attempts = iterations = 0
        q = np.clip(start, self.lower, self.upper)
        while True:
            attempts += 1
            q, e_pos, e_ori, used, timed_out = self._descend(
                q, body, t_target[:3, 3], q_target, pos_only, pos_tol, ori_tol, deadline
            )
            iterations += used
            if e_pos + e_ori < best[0] + best[1]:
                best = (e_pos, e_ori, q.copy())
            converged = e_pos <= pos_tol and (pos_only or e_ori <= ori_tol)
            if converged and (validity is None or validity(tuple(float(v) for v in q))):
                return self._result(IkStatus.FOUND, q, e_pos, e_ori, attempts, iterations,
                                    started)
            if timed_out or time.perf_counter() >= deadline:
                status = IkStatus.TIMED_OUT
                break
            if max_attempts is not None and attempts >= max_attempts:
                status = IkStatus.NO_SOLUTION
                break
            q = self._rng.uniform(self.lower, self.upper)
        return self._result(status, best[2], best[0], best[1], attempts, iterations, started)

    def _descend(
        self,
        q: Matrix,
        body: int,
        p_target: Matrix,
        quat_target: Matrix,
        position_only: bool,
        pos_tol: float,
        ori_tol: float,
        deadline: float,
    ) -> tuple[Matrix, float, float, int, bool]:
        """Run one damped-least-squares attempt from `q`; return where it ended and why."""
        m, d = self._model, self._data
        # Views fetched once: MjData attribute access builds a new array wrapper every time.
        qpos, xpos, xmat = d.qpos, d.xpos[body], d.xmat[body]
        jacp, jacr, dofs = self._jacp, self._jacr, self._dofs
        jac = np.zeros((3 if position_only else 6, len(dofs)))
        e = np.zeros(jac.shape[0])
        lam2 = self.settings.damping ** 2 * np.eye(jac.shape[0])
        quat, quat_err, rot_err = np.zeros(4), np.zeros(4), np.zeros(3)
        history: list[float] = []
        e_pos = e_ori = math.inf
        clock = time.perf_counter
        for it in range(self.settings.max_iterations):
            qpos[self._qadr] = q
            mujoco.mj_kinematics(m, d)
            mujoco.mj_comPos(m, d)  # mj_jacBody reads the dof frames computed here
            e[:3] = p_target - xpos
            e_pos = math.sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2])
            if not position_only:
                mujoco.mju_mat2Quat(quat, xmat)
                mujoco.mju_negQuat(quat_err, quat)
                mujoco.mju_mulQuat(quat_err, quat_target, quat_err)
                mujoco.mju_quat2Vel(rot_err, quat_err, 1.0)  # model-frame rotation vector
                e[3:] = rot_err
                e_ori = math.sqrt(rot_err[0] ** 2 + rot_err[1] ** 2 + rot_err[2] ** 2)
            if e_pos <= pos_tol and (position_only or e_ori <= ori_tol):
                return q, e_pos, e_ori, it, False
            err = e_pos + (0.0 if position_only else e_ori)
            history.append(err)
            if len(history) > _STALL_WINDOW and err > _STALL_RATIO * history[-_STALL_WINDOW - 1]:
                return q, e_pos, e_ori, it, False
            if clock() >= deadline:
                return q, e_pos, e_ori, it, True
            mujoco.mj_jacBody(m, d, jacp, jacr, body)
            jac[:3] = jacp[:, dofs]
            if not position_only:
                jac[3:] = jacr[:, dofs]
            dq = jac.T @ np.linalg.solve(jac @ jac.T + lam2, e)
            step = float(np.abs(dq).max())
            if step > _MAX_STEP:
                dq *= _MAX_STEP / step
            q = np.minimum(np.maximum(q + dq, self.lower), self.upper)
        return q, e_pos, e_ori, self.settings.max_iterations, False

    def _result(
        self, status: IkStatus, q: Matrix, e_pos: float, e_ori: float, attempts: int,
        iterations: int, started: float,
    ) -> IkResult:
        return IkResult(status, tuple(float(v) for v in q), e_pos, e_ori, attempts, iterations,
                        time.perf_counter() - started)

    def _check(self, positions: Sequence[float] | Matrix, link: str) -> str:
        """Return what is wrong with a query's joint values or link, "" when nothing."""
        if link not in self._bodies:
            return f"unknown link {link!r}; known links are {', '.join(self._bodies)}"
        if len(positions) != len(self.joint_names):
            return (f"expected {len(self.joint_names)} joint values "
                    f"({', '.join(self.joint_names)}), found {len(positions)}")
        return ""

    def _set(self, q: Matrix) -> None:
        self._data.qpos[self._qadr] = q
        mujoco.mj_kinematics(self._model, self._data)
        # mj_jacBody reads the dof frames that mj_comPos computes.
        mujoco.mj_comPos(self._model, self._data)

    def _frame(self, body: int) -> Matrix:
        t = np.eye(4)
        t[:3, :3] = self._data.xmat[body].reshape(3, 3)
        t[:3, 3] = self._data.xpos[body]
        return t

    def _pose_of(self, q: Matrix, link: str) -> Matrix:
        if link not in self._bodies:  # the empty root: MuJoCo's world itself
            return np.eye(4)
        self._set(q)
        return self._frame(self._bodies[link])


def after(path: list[Joint], joint: Joint) -> list[Joint]:
    """Return the joints of `path` that come after `joint`."""
    return path[path.index(joint) + 1:]
