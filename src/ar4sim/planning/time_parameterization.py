"""Time-optimal timing of a joint-space path, as MoveIt's AddTimeOptimalParameterization does it.

The waypoints become straight segments joined by circular blends that stay within
`path_tolerance` of each corner (the path shape of Kunz & Stilman's TOTG); toppra finds the
fastest rest-to-rest timing under the joint velocity and acceleration limits times the scaling
factors, and the result is sampled every `resample_dt` seconds, ending exactly at the duration.
"""

from __future__ import annotations

import enum
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import toppra
import toppra.algorithm
import toppra.constraint
from numpy.typing import NDArray

from ar4sim.description.urdf import UrdfModel
from ar4sim.planning.errors import PlanningError

Array = NDArray[np.float64]

# MoveIt replaces a scaling factor outside (0, 1] (0.0 included) by this, with a warning.
DEFAULT_SCALING_FACTOR = 1.0
# toppra's grid along the path. On a straight piece the limits bound the path acceleration by
# constants, so a coarse grid costs little time there; on a blend they change along the arc,
# and the arc's grid decides how fast it is taken. Measured on random OMPL-like paths, this
# split finds slightly shorter timings than an even grid of 400 steps, in a third of the time.
_MIN_POINTS_PER_SEGMENT = 2
_LINE_GRID_FRACTION = 1.0 / 60.0
_ARC_GRID_POINTS = 32
# Scaling-factor pairs whose toppra constraints are kept.
_CONSTRAINT_CACHE_SIZE = 16
# Relative slack allowed on a limit at a sample before the whole timing is stretched.
_LIMIT_SLACK = 1e-6
# Consecutive segments within this cosine of one another count as one straight line
# (about 1e-6 rad: the angle below which BlendedPath rounds no corner).
_STRAIGHT_COSINE = 1.0 - 5e-13


class TimeParameterizationConfigError(PlanningError):
    """Limits or settings that cannot time a path; the message says which and how to fix it."""


class TimingStatus(enum.Enum):
    """How a timing request ended."""

    SUCCESS = "success"
    INVALID_PATH = "invalid path"
    """A waypoint of the wrong length or with a non-finite value; see `message`."""
    FAILED = "failed"
    """toppra found no feasible timing."""


@dataclass(frozen=True)
class JointMotionLimit:
    """A joint's planning limits: `max_velocity` (rad/s or m/s) and `max_acceleration` (/s²)."""

    name: str
    max_velocity: float
    max_acceleration: float


@dataclass(frozen=True)
class TotgSettings:
    """TOTG's parameters (MoveIt's `totg.*` defaults): rad (or m), seconds, rad."""

    path_tolerance: float = 0.1
    resample_dt: float = 0.1
    min_angle_change: float = 0.001

    def __post_init__(self) -> None:
        for name in ("path_tolerance", "resample_dt", "min_angle_change"):
            value = getattr(self, name)
            if not (isinstance(value, int | float) and value > 0.0 and math.isfinite(value)):
                raise TimeParameterizationConfigError(
                    f"TOTG setting {name}: expected a finite number > 0, found {value!r}"
                )


@dataclass(frozen=True)
class TimedPoint:
    """One sample of a timed trajectory, values in the limits' joint order."""

    positions: tuple[float, ...]
    velocities: tuple[float, ...]
    accelerations: tuple[float, ...]
    time_from_start_s: float


@dataclass(frozen=True)
class TimingResult:
    """The timed samples (empty unless SUCCESS) and why it ended so."""

    status: TimingStatus
    points: tuple[TimedPoint, ...] = ()
    message: str = ""

    @property
    def duration_s(self) -> float:
        """Return the time of the last sample (0 for none)."""
        return self.points[-1].time_from_start_s if self.points else 0.0


def scaling_factor(requested: float) -> float:
    """Return `requested` if it lies in (0, 1], else MoveIt's replacement 1.0."""
    return requested if 0.0 < requested <= 1.0 else DEFAULT_SCALING_FACTOR


def motion_limits(
    urdf: UrdfModel,
    joint_names: Sequence[str],
    joint_limits: Mapping[str, object] | None = None,
    source: str = "joint_limits.yaml",
) -> tuple[JointMotionLimit, ...]:
    """Return the limits of `joint_names`: the URDF's velocity, overridden by joint_limits.yaml.

    `joint_limits` is the file's `joint_limits` mapping (joint → has_/max_ keys), as MoveIt
    reads it; acceleration limits come only from there. A joint left without a velocity or an
    acceleration limit cannot be timed, so it is refused here, naming the joint and the file.
    """
    overrides = joint_limits or {}
    limits = []
    for name in joint_names:
        joint = urdf.joints.get(name)
        if joint is None or not joint.moves:
            raise TimeParameterizationConfigError(
                f"{urdf.source}: joint {name!r} is not a moving joint of the URDF; moving joints "
                f"are {', '.join(j.name for j in urdf.moving_joints())}"
            )
        velocity = joint.limit.velocity if joint.limit and joint.limit.velocity > 0 else None
        acceleration = None
        entry = overrides.get(name, {})
        if not isinstance(entry, Mapping):
            raise TimeParameterizationConfigError(
                f"{source}: joint_limits.{name}: expected a mapping of has_*/max_* keys, "
                f"found {entry!r}"
            )
        try:
            if entry.get("has_velocity_limits", False):
                velocity = float(entry["max_velocity"])
            if entry.get("has_acceleration_limits", False):
                acceleration = float(entry["max_acceleration"])
        except (KeyError, TypeError, ValueError) as exc:
            raise TimeParameterizationConfigError(
                f"{source}: joint_limits.{name}: a has_*_limits: true needs a numeric max_* "
                f"({exc!r})"
            ) from exc
        for kind, value in (("velocity", velocity), ("acceleration", acceleration)):
            if value is None or not value > 0.0:
                raise TimeParameterizationConfigError(
                    f"joint {name!r} has no {kind} limit > 0 (found {value!r}); time-optimal "
                    f"timing needs one: set has_{kind}_limits: true and max_{kind} in {source}"
                )
        assert velocity is not None and acceleration is not None
        limits.append(JointMotionLimit(name, velocity, acceleration))
    return tuple(limits)


def _without_straight_through(points: list[Array]) -> list[Array]:
    """Return `points` without those the path passes straight through.

    OMPL interpolates its solutions into many short collinear segments; each would be a piece
    of the blended path with grid points of its own, for the same geometry.
    """
    kept = [points[0]]
    for i in range(1, len(points) - 1):
        a, b = points[i] - kept[-1], points[i + 1] - points[i]
        la, lb = float(np.linalg.norm(a)), float(np.linalg.norm(b))
        if float(a @ b) < la * lb * _STRAIGHT_COSINE:
            kept.append(points[i])
    if len(points) > 1:
        kept.append(points[-1])
    return kept


class BlendedPath(toppra.interpolator.AbstractGeometricPath):  # type: ignore[misc]
    """Straight segments through the waypoints, corners rounded by circular arcs.

    Parametrised by arc length s (rad or m); each arc keeps within `tolerance` of its corner
    and uses at most half of either neighbouring segment.
    """

    def __init__(self, waypoints: Array, tolerance: float) -> None:
        # A piece is ("line", start, direction, length) or ("arc", centre, x, y, radius, angle).
        pieces: list[tuple[str, tuple[Array, ...], float, float]] = []
        n = len(waypoints)
        blend_dist = np.zeros(n)
        arcs: dict[int, tuple[tuple[Array, ...], float, float]] = {}
        for i in range(1, n - 1):
            a, b = waypoints[i] - waypoints[i - 1], waypoints[i + 1] - waypoints[i]
            la, lb = float(np.linalg.norm(a)), float(np.linalg.norm(b))
            u1, u2 = a / la, b / lb
            angle = math.acos(max(-1.0, min(1.0, float(u1 @ u2))))
            if angle < 1e-6:  # collinear within rounding: no corner to round
                continue
            half = angle / 2.0
            # 1 − cos(half) written as 2·sin²(half/2), which keeps its digits for small angles.
            deviation_per_d = 2.0 * math.sin(half / 2.0) ** 2 / math.sin(half)
            d = min(la / 2.0, lb / 2.0, tolerance / deviation_per_d)
            radius = d / math.tan(half)
            bisector = (u2 - u1) / np.linalg.norm(u2 - u1)
            centre = waypoints[i] + bisector * (radius / math.cos(half))
            start = waypoints[i] - d * u1
            x = (start - centre) / np.linalg.norm(start - centre)
            blend_dist[i] = d
            arcs[i] = ((centre, x, u1), radius, angle)
        for i in range(n - 1):
            a, b = waypoints[i], waypoints[i + 1]
            length = float(np.linalg.norm(b - a))
            u = (b - a) / length
            line_length = length - blend_dist[i] - blend_dist[i + 1]
            if line_length > 1e-12:
                pieces.append(("line", (a + blend_dist[i] * u, u), line_length, 0.0))
            if i + 1 in arcs:
                frame, radius, angle = arcs[i + 1]
                pieces.append(("arc", frame, radius * angle, radius))
        self._pieces = pieces
        self._starts = np.concatenate(([0.0], np.cumsum([p[2] for p in pieces])))
        self._dof = waypoints.shape[1]

    @property
    def dof(self) -> int:
        """Return the number of joints."""
        return self._dof

    @property
    def path_interval(self) -> Array:
        """Return [0, total length]."""
        return np.array([0.0, self._starts[-1]])

    @property
    def piece_is_arc(self) -> tuple[bool, ...]:
        """Return, per piece, whether it is a blend (an arc) rather than a straight line."""
        return tuple(p[0] == "arc" for p in self._pieces)

    @property
    def piece_starts(self) -> Array:
        """Return the arc length at which each piece starts, and the total length last."""
        return self._starts

    def __call__(self, path_positions: float | Array, order: int = 0) -> Array:
        """Return positions (order 0) or their first or second s-derivatives."""
        scalar = np.isscalar(path_positions)
        ss = np.atleast_1d(np.asarray(path_positions, dtype=float))
        out = np.zeros((len(ss), self._dof))
        index = np.clip(np.searchsorted(self._starts, ss, side="right") - 1, 0,
                        len(self._pieces) - 1)
        for i in np.unique(index):
            at = index == i
            kind, frame, length, radius = self._pieces[i]
            sigma = np.clip(ss[at] - self._starts[i], 0.0, length)[:, None]
            if kind == "line":
                start, u = frame
                out[at] = (start + sigma * u, u, 0.0 * u)[order]
            else:
                centre, x, y = frame
                c, sn = np.cos(sigma / radius), np.sin(sigma / radius)
                if order == 0:
                    out[at] = centre + radius * (c * x + sn * y)
                elif order == 1:
                    out[at] = -sn * x + c * y
                else:
                    out[at] = -(c * x + sn * y) / radius
        return out[0] if scalar else out


class TimeOptimalParameterization:
    """Times joint paths for one set of joints under fixed limits and TOTG settings."""

    def __init__(
        self, limits: Sequence[JointMotionLimit], settings: TotgSettings | None = None
    ) -> None:
        if not limits:
            raise TimeParameterizationConfigError("no joints to time: give at least one limit")
        self.limits = tuple(limits)
        self.settings = settings or TotgSettings()
        self.joint_names = tuple(limit.name for limit in self.limits)
        self._vmax = np.array([limit.max_velocity for limit in self.limits])
        self._amax = np.array([limit.max_acceleration for limit in self.limits])
        self._constraint_cache: dict[tuple[bytes, bytes], list[object]] = {}

    def compute(
        self,
        waypoints: Sequence[Sequence[float]],
        max_velocity_scaling_factor: float = 1.0,
        max_acceleration_scaling_factor: float = 1.0,
    ) -> TimingResult:
        """Return the path timed rest to rest and sampled every `resample_dt` s.

        Scaling factors outside (0, 1], 0 included, count as 1.0, as in MoveIt. Consecutive
        waypoints closer than `min_angle_change` in every joint are merged; a path of one
        distinct waypoint becomes one point at t = 0. Never raises for the path's content.
        """
        dof = len(self.limits)
        rows = [tuple(p) for p in waypoints]
        bad = next((i for i, p in enumerate(rows) if len(p) != dof), None)
        if bad is not None:
            return TimingResult(TimingStatus.INVALID_PATH, message=(
                f"waypoint {bad} has {len(rows[bad])} values; expected {dof} "
                f"({', '.join(self.joint_names)})"))
        path = np.array(rows, dtype=float).reshape(-1, dof)
        if len(path) == 0 or not np.all(np.isfinite(path)):
            return TimingResult(TimingStatus.INVALID_PATH,
                                message="the path is empty or holds a non-finite value")
        kept = [path[0]]
        last_kept = 0
        for index in range(1, len(path)):
            if np.max(np.abs(path[index] - kept[-1])) >= self.settings.min_angle_change:
                kept.append(path[index])
                last_kept = index
        if len(kept) > 1 and last_kept != len(path) - 1:
            # The path ends where it was asked to, not at the last point far enough from the one
            # before: the end takes the place of that point (a short move, a gripper's, would
            # otherwise stop a millimetre short).
            kept[-1] = path[-1]
        kept = _without_straight_through(kept)
        if len(kept) == 1:
            zero = (0.0,) * dof
            return TimingResult(TimingStatus.SUCCESS, (
                TimedPoint(tuple(float(v) for v in kept[0]), zero, zero, 0.0),))
        vmax = self._vmax * scaling_factor(max_velocity_scaling_factor)
        amax = self._amax * scaling_factor(max_acceleration_scaling_factor)
        geometric = BlendedPath(np.array(kept), self.settings.path_tolerance)
        gridpoints = self._grid(geometric)
        solver = toppra.algorithm.TOPPRA(
            self._constraints(vmax, amax),
            geometric,
            gridpoints=gridpoints,
        )
        solver.compute_parameterization(0.0, 0.0)
        data = solver.problem_data
        if data.return_code != toppra.algorithm.ParameterizationReturnCode.Ok:
            return TimingResult(TimingStatus.FAILED, message=(
                f"toppra found no feasible timing ({data.return_code})"))
        timing = _PathTiming(geometric, gridpoints, np.asarray(data.sd_vec, dtype=float))
        return TimingResult(TimingStatus.SUCCESS, self._sample(timing, vmax, amax))

    def _constraints(self, vmax: Array, amax: Array) -> list[object]:
        """Return toppra's limit constraints, built once per pair of scaling factors.

        They hold only the limits, and building one formats its arrays into messages: a
        few milliseconds a plan otherwise.
        """
        key = (vmax.tobytes(), amax.tobytes())
        constraints = self._constraint_cache.get(key)
        if constraints is None:
            constraints = [
                toppra.constraint.JointVelocityConstraint(np.column_stack((-vmax, vmax))),
                toppra.constraint.JointAccelerationConstraint(np.column_stack((-amax, amax))),
            ]
            if len(self._constraint_cache) >= _CONSTRAINT_CACHE_SIZE:
                self._constraint_cache.clear()
            self._constraint_cache[key] = constraints
        return constraints

    def _grid(self, path: BlendedPath) -> Array:
        """Return toppra's grid: every piece boundary, even steps on lines, more on arcs."""
        starts = path.piece_starts
        step = starts[-1] * _LINE_GRID_FRACTION
        grid = [np.array([0.0])]
        for is_arc, a, b in zip(path.piece_is_arc, starts[:-1], starts[1:], strict=True):
            count = (_ARC_GRID_POINTS if is_arc
                     else max(_MIN_POINTS_PER_SEGMENT, math.ceil((b - a) / step)))
            grid.append(np.linspace(a, b, count + 1)[1:])
        return np.concatenate(grid)

    def _sample(self, timing: _PathTiming, vmax: Array, amax: Array) -> tuple[TimedPoint, ...]:
        """Sample every resample_dt, slowing the whole timing if it exceeds a limit anywhere.

        toppra bounds the limits at its grid points; between them the timing can exceed them
        slightly. Stretching time by k divides velocities by k and accelerations by k², so the
        first stretch comes from the largest excess over the whole path, not from the samples
        alone (a stretched timing's samples fall elsewhere and could find a larger one); the
        samples are then checked themselves, as they are what the caller gets.
        """
        dt = self.settings.resample_dt
        stretch = max(1.0, timing.largest_excess(vmax, amax) * (1.0 + 1e-4))
        for _ in range(5):
            total = timing.duration * stretch
            count = max(1, math.ceil(total / dt - 1e-9))
            times = np.minimum(np.arange(count + 1) * dt, total)
            q, qd, qdd = timing.evaluate(times / stretch)
            qd, qdd = qd / stretch, qdd / stretch**2
            qd[0] = qd[-1] = 0.0  # rest to rest, exactly
            excess = _stretch_needed(qd, qdd, vmax, amax)
            if excess <= 1.0 + _LIMIT_SLACK:
                break
            stretch *= excess * (1.0 + 1e-4)
        return tuple(
            TimedPoint(tuple(map(float, q[i])), tuple(map(float, qd[i])),
                       tuple(map(float, qdd[i])), float(times[i]))
            for i in range(len(times))
        )


def _stretch_needed(qd: Array, qdd: Array, vmax: Array, amax: Array) -> float:
    """Return by how much time must stretch for `qd` and `qdd` to keep within the limits.

    Stretching by k divides velocities by k and accelerations by k², so velocity counts
    linearly and acceleration by its square root; 1 or less means within.
    """
    return max(float(np.max(np.abs(qd) / vmax)), math.sqrt(float(np.max(np.abs(qdd) / amax))))


class _PathTiming:
    """toppra's answer as a timing: the path speed ṡ at each grid point, constant s̈ between.

    This is toppra's ParametrizeConstAccel, evaluated with arrays rather than a loop per
    sample, and with a bound on the limits between grid points.
    """

    # Points per grid interval (ends included) at which the limits are checked.
    _CHECKS_PER_INTERVAL = 5

    def __init__(self, path: BlendedPath, gridpoints: Array, path_speeds: Array) -> None:
        self._path = path
        self._s = gridpoints
        self._v = np.maximum(path_speeds, 0.0)
        self._x = self._v**2
        ds = np.diff(gridpoints)
        self._u = 0.5 * np.diff(self._x) / ds  # s̈, constant over each interval
        self._t = np.concatenate(([0.0], np.cumsum(2.0 * ds / (self._v[:-1] + self._v[1:]))))

    @property
    def duration(self) -> float:
        """Return the time at the path's end."""
        return float(self._t[-1])

    def evaluate(self, times: Array) -> tuple[Array, Array, Array]:
        """Return positions, velocities and accelerations at `times` (seconds)."""
        index = np.clip(np.searchsorted(self._t, times, side="right") - 1, 0, len(self._u) - 1)
        dt = times - self._t[index]
        u = self._u[index]
        v = self._v[index] + dt * u
        s = self._s[index] + dt * self._v[index] + 0.5 * dt**2 * u
        return self._derivatives(s, v * v, u, v)

    def largest_excess(self, vmax: Array, amax: Array) -> float:
        """Return the stretch of time that brings the whole timing within the limits.

        Within a grid interval ṡ² is linear in s, so the check points are spread in s rather
        than in time.
        """
        fractions = np.linspace(0.0, 1.0, self._CHECKS_PER_INTERVAL)[:, None]
        s = (self._s[:-1] + fractions * np.diff(self._s)).ravel()
        x = (self._x[:-1] + fractions * np.diff(self._x)).ravel()
        u = np.broadcast_to(self._u, (len(fractions), len(self._u))).ravel()
        _, qd, qdd = self._derivatives(s, x, u, np.sqrt(np.maximum(x, 0.0)))
        return _stretch_needed(qd, qdd, vmax, amax)

    def _derivatives(self, s: Array, x: Array, u: Array, v: Array) -> tuple[Array, Array, Array]:
        """Return q, q̇ = p′ṡ and q̈ = p″ṡ² + p′s̈ at path positions s."""
        first = self._path(s, 1)
        return (self._path(s, 0), first * v[:, None],
                self._path(s, 2) * x[:, None] + first * u[:, None])
