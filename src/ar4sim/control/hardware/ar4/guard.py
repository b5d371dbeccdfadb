"""The guard between the controllers and the Teensy: what the firmware itself never checks.

The firmware enforces no joint limit outside calibration, runs the last velocity until it is
replaced, has no calibrated flag and latches its e-stop only in replies (spec/ar4-driver.md §5).
Once per cycle the arm component hands the guard the measured joints and the controllers'
commands; the guard returns what to send: an `MV` (deg/s) or `MT` (rad) payload, or `MV` zeros
when it holds the arm. It never raises and never blocks in that cycle, and it logs each
condition once per episode (an episode ends after EPISODE_QUIET_S without it), not per cycle.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from ar4sim.control.errors import ParameterError

if TYPE_CHECKING:
    from ar4sim.control.hardware.ar4.twin import CollisionTwin

GUARD_ON = "on"
GUARD_OFF = "off-i-accept-the-risk"
"""The only value of `guard` that switches the guard off: a sentence, so it is never a typo."""
NOT_CALIBRATED = "no"
ASSUME_CALIBRATED = "yes-calibrated-since-power-on"
"""The value of `assume_calibrated` that asserts the Teensy stayed powered since a calibration."""

NOMINAL_PERIOD_S = 1.0 / 60.0
"""The controller manager's update rate upstream; used before two cycles have been seen."""
EPISODE_QUIET_S = 1.0
"""A clipping condition counts as over only after this long without it, so a trajectory that
grazes a limit every other cycle logs one episode, not thirty."""
_MOVE_EPSILON_RAD = 1e-3
"""A position target closer than this to the measured pose asks for no motion (one motor step
is at most 0.0008 rad)."""
_TWIN_RECHECK_RAD = 1e-3
"""The twin is asked again only when the checked segment moved by more than this."""

Log = Callable[[str, str], None]
"""`log(level, message)`; level is one of debug, info, warn, error."""


class GuardConfigError(ParameterError):
    """A guard parameter with a value that is not valid; the message says what is."""


@dataclass(frozen=True)
class _Number:
    """One numeric hardware parameter of the guard: default, valid range, meaning."""

    default: float
    low: float
    high: float
    low_open: bool
    description: str

    def parse(self, name: str, text: str) -> float:
        """Return `text` as a number inside the range, or raise GuardConfigError."""
        low = f"({self.low}" if self.low_open else f"[{self.low}"
        valid = f"{name} must be a number in {low}, {self.high}] ({self.description})"
        try:
            value = float(text)
        except (TypeError, ValueError):
            raise GuardConfigError(f"{valid}; got {text!r}") from None
        too_low = value <= self.low if self.low_open else value < self.low
        if not math.isfinite(value) or too_low or value > self.high:
            raise GuardConfigError(f"{valid}; got {text!r}")
        return value


_NUMBERS: dict[str, _Number] = {
    "guard_margin_rad": _Number(
        0.0175, 0.0, 0.2, False, "rad kept clear of each URDF joint limit; default 1 degree"),
    "guard_watchdog_s": _Number(
        0.2, 0.0, 5.0, True, "s without a command before the arm is stopped"),
    "guard_horizon_s": _Number(
        0.15, 0.0, 1.0, True, "s ahead that the self-collision twin looks"),
    "guard_latency_s": _Number(
        0.025, 0.0, 0.5, False, "s of reply latency added to a cycle when looking for limits"),
    "guard_max_acceleration": _Number(
        0.5236, 0.0, 20.0, True,
        "rad/s^2 by which a joint may speed up; the firmware's 30 deg/s^2"),
    "guard_tracking_tolerance_rad": _Number(
        0.2, 0.0, math.pi, True,
        "rad between the controller's position and the measured one before velocity mode stops"),
}
_WORDS: dict[str, tuple[str, ...]] = {
    "guard": (GUARD_ON, GUARD_OFF),
    "assume_calibrated": (NOT_CALIBRATED, ASSUME_CALIBRATED),
}


@dataclass(frozen=True)
class GuardConfig:
    """The guard's settings, checked when built; `from_parameters` reads the hardware params."""

    enabled: bool = True
    margin_rad: float = _NUMBERS["guard_margin_rad"].default
    watchdog_s: float = _NUMBERS["guard_watchdog_s"].default
    horizon_s: float = _NUMBERS["guard_horizon_s"].default
    latency_s: float = _NUMBERS["guard_latency_s"].default
    max_acceleration: float = _NUMBERS["guard_max_acceleration"].default
    tracking_tolerance_rad: float = _NUMBERS["guard_tracking_tolerance_rad"].default
    assume_calibrated: bool = False

    def __post_init__(self) -> None:
        for name, spec in _NUMBERS.items():
            attribute = name.removeprefix("guard_")
            spec.parse(name, repr(getattr(self, attribute)))

    @classmethod
    def from_parameters(cls, parameters: Mapping[str, str]) -> GuardConfig:
        """Return the config from `<hardware>` params (strings); raise GuardConfigError.

        Reads `guard` (`on`, or `off-i-accept-the-risk`), `assume_calibrated` (`no`, or
        `yes-calibrated-since-power-on`) and the numbers `guard_*`; other params are the
        driver's. An unknown `guard_*` name is refused, so a misspelt margin is not ignored.
        """
        known = set(_NUMBERS) | set(_WORDS)
        unknown = sorted(k for k in parameters if k.startswith("guard") and k not in known)
        if unknown:
            raise GuardConfigError(
                f"unknown guard parameter {', '.join(unknown)}; valid: {', '.join(sorted(known))}")
        words = {}
        for name, valid in _WORDS.items():
            text = str(parameters.get(name, valid[0])).strip()
            if text not in valid:
                raise GuardConfigError(
                    f"{name} {text!r} is not valid: write {valid[0]!r} (the default) or exactly "
                    f"{valid[1]!r}; only that sentence turns the safety behaviour off")
            words[name] = text == valid[1]
        numbers = {
            name.removeprefix("guard_"): spec.parse(name, str(parameters[name]).strip())
            for name, spec in _NUMBERS.items() if name in parameters
        }
        return cls(
            enabled=not words["guard"],
            assume_calibrated=words["assume_calibrated"],
            margin_rad=numbers.get("margin_rad", cls.margin_rad),
            watchdog_s=numbers.get("watchdog_s", cls.watchdog_s),
            horizon_s=numbers.get("horizon_s", cls.horizon_s),
            latency_s=numbers.get("latency_s", cls.latency_s),
            max_acceleration=numbers.get("max_acceleration", cls.max_acceleration),
            tracking_tolerance_rad=numbers.get(
                "tracking_tolerance_rad", cls.tracking_tolerance_rad),
        )


@dataclass
class GuardDecision:
    """What to send this cycle.

    `velocity_deg` is an `MV` payload (deg/s, six joints; the firmware frame differs from the
    URDF only by offsets, so velocities need none); `position_rad` an `MT` target in URDF radians
    (the caller subtracts the offsets). Exactly one is set. `stop` means the guard holds the arm
    (`velocity_deg` is all zeros, also in position mode: an `MV` zero halts the steppers at once,
    an `MT` to here would decelerate for up to two seconds). `refused` means a command asked for
    motion the guard did not allow; `clipped` that some value was reduced. `reasons` say why.
    """

    velocity_deg: list[float] | None = None
    position_rad: list[float] | None = None
    stop: bool = False
    refused: bool = False
    clipped: bool = False
    reasons: list[str] = field(default_factory=list)


def _deg(values: Sequence[float]) -> list[float]:
    return [v * 180.0 / math.pi for v in values]


class Guard:
    """The checks of spec §5 that belong to the hardware side, for one arm of `joints`."""

    def __init__(
        self,
        config: GuardConfig,
        joints: Sequence[str],
        position_limits: Mapping[str, tuple[float, float]],
        velocity_limits: Mapping[str, float],
        twin: CollisionTwin | None,
        log: Log,
    ) -> None:
        self.config = config
        self.joints = tuple(joints)
        self._log = log
        lows, highs, speeds = [], [], []
        for name in self.joints:
            if name not in position_limits or name not in velocity_limits:
                raise GuardConfigError(
                    f"guard: joint '{name}' has no position or velocity limit; the URDF must give"
                    f" <limit lower= upper= velocity=> for each of {', '.join(self.joints)}")
            low, high = (float(v) for v in position_limits[name])
            speed = float(velocity_limits[name])
            finite = math.isfinite(low) and math.isfinite(high)
            if not (finite and high - low > 2 * config.margin_rad):
                raise GuardConfigError(
                    f"guard: joint '{name}' limits [{low}, {high}] rad leave nothing inside a "
                    f"margin of {config.margin_rad} rad; valid: finite limits more than twice "
                    "guard_margin_rad apart")
            if not (math.isfinite(speed) and speed > 0):
                raise GuardConfigError(
                    f"guard: joint '{name}' velocity limit {speed} rad/s must be finite and > 0")
            lows.append(low + config.margin_rad)
            highs.append(high - config.margin_rad)
            speeds.append(speed)
        if twin is not None and tuple(twin.joints) != self.joints:
            raise GuardConfigError(
                f"guard: the collision twin's joints {list(twin.joints)} are not the arm's "
                f"{list(self.joints)}")
        self._low, self._high, self._speed = lows, highs, speeds
        # Episode keys per joint, made once: the cycle asks for them 18 times.
        self._keys = [{kind: f"{kind}:{name}" for kind in ("speed", "accel", "limit")}
                      for name in self.joints]
        self._twin = twin if config.enabled else None
        self._calibrated = config.assume_calibrated
        self._estop = False
        self._last_now: float | None = None
        self._last_command_s: float | None = None
        self._commanded_velocity = [0.0] * len(self.joints)
        self._target: list[float] | None = None
        self._sent_velocity = [0.0] * len(self.joints)
        self._episodes: dict[str, float] = {}
        self._twin_key: tuple[tuple[float, ...], tuple[float, ...]] | None = None
        self._twin_reason: str | None = None
        if not config.enabled:
            log("warn", "guard is OFF (guard: off-i-accept-the-risk): joint limits, speed, "
                        "self-collision, watchdog and calibration are not checked")
        if config.assume_calibrated:
            log("warn", "calibration asserted by the operator (assume_calibrated): the guard "
                        "trusts that the Teensy stayed powered since its last calibration")

    # -- state the arm component reports -------------------------------------------------------

    @property
    def calibrated(self) -> bool:
        """Return whether motion may be allowed: calibrated this session or asserted."""
        return self._calibrated

    def mark_calibrated(self, reason: str) -> None:
        """Allow motion from now on; `reason` says how (e.g. "JC succeeded")."""
        if not self._calibrated:
            self._log("info", f"guard: arm calibrated ({reason}); motion allowed")
        self._calibrated = True

    @property
    def estop_latched(self) -> bool:
        """Return whether an `ES1` was seen and no operator reset followed."""
        return self._estop

    def on_estop(self) -> None:
        """Latch the e-stop (an `ES1` reply): no motion until `reset_after_operator`."""
        if not self._estop:
            self._log("error", "guard: hardware e-stop pressed (ES1); the arm is held until an "
                               "operator resets it (RE, by re-activating the hardware component)")
        self._estop = True
        self._forget_commands()

    def reset_after_operator(self) -> None:
        """Clear the e-stop latch after an operator's explicit reset (`RE` answered `ES0`)."""
        if self._estop:
            self._log("info", "guard: e-stop reset by the operator; waiting for a new command")
        self._estop = False
        self._forget_commands()

    def overdue(self, now_s: float) -> bool:
        """Return whether no cycle has asked the guard for longer than `watchdog_s`.

        The guard acts only when called; a loop that stalls leaves the last MV running (the
        firmware has no watchdog). A supervisor outside the cycle can ask this and send MV zeros.
        """
        return self._last_now is not None and now_s - self._last_now > self.config.watchdog_s

    def halt(self, reason: str) -> GuardDecision:
        """Return MV zeros for deactivate, error or shutdown, and forget the last commands."""
        self._log("info", f"guard: arm stopped ({reason})")
        self._forget_commands()
        return self._hold([f"stopped: {reason}"], refused=False)

    # -- the cycle ------------------------------------------------------------------------------

    def check(
        self,
        now_s: float,
        measured_rad: Sequence[float],
        position_cmd: Sequence[float] | None,
        velocity_cmd: Sequence[float] | None,
        velocity_mode: bool,
    ) -> GuardDecision:
        """Return what to send this cycle; NaN command entries mean "no command this cycle"."""
        n = len(self.joints)
        dt = NOMINAL_PERIOD_S
        if self._last_now is not None and 0.0 < now_s - self._last_now < 1.0:
            dt = now_s - self._last_now
        self._last_now = now_s
        if len(measured_rad) != n or not all(math.isfinite(q) for q in measured_rad):
            self._forget_commands()
            return self._refuse(now_s, "measurement",
                                f"no valid measurement ({list(measured_rad)}); arm held")
        self._end(now_s, "measurement")
        q = list(measured_rad)
        command = velocity_cmd if velocity_mode else position_cmd
        fresh = self._take(command, q, velocity_mode, now_s)
        if self._estop:
            # Kept even with the guard off: the firmware latched, and resuming on the button's
            # release is exactly what upstream's auto-reset got wrong (spec §5 row 4).
            return self._hold(["e-stop latched"], refused=fresh)
        if not self.config.enabled:
            return self._unguarded(q, velocity_mode)
        if self._last_command_s is None:
            # Nothing commanded yet (or since a stop): hold with MV zeros (spec §5 row 6).
            return self._hold(["no command yet"], refused=False)
        if now_s - self._last_command_s > self.config.watchdog_s:
            self._start(now_s, "watchdog", "warn",
                        f"guard watchdog: no command for more than {self.config.watchdog_s} s; "
                        "arm stopped (MV zeros)")
            self._forget_commands()
            return self._hold(["watchdog: commands stale"], refused=False)
        self._end(now_s, "watchdog", "guard watchdog: commands resumed")
        if not self._calibrated and self._asks_motion(q, velocity_mode):
            self._start(now_s, "calibration", "error",
                        "guard: motion refused, the arm is not calibrated in this session; launch "
                        f"with calibrate:=True, or set assume_calibrated to {ASSUME_CALIBRATED!r}"
                        " if the Teensy stayed powered since it was calibrated")
            return self._hold(["not calibrated"], refused=True)
        if velocity_mode:
            return self._velocity(now_s, dt, q, position_cmd)
        return self._position(now_s, q)

    def _asks_motion(self, q: list[float], velocity_mode: bool) -> bool:
        """Return whether the remembered command would move the arm at all."""
        if velocity_mode:
            return any(v != 0.0 for v in self._commanded_velocity)
        target = self._target if self._target is not None else q
        return any(abs(t - m) > _MOVE_EPSILON_RAD for t, m in zip(target, q, strict=True))

    def _take(
        self, command: Sequence[float] | None, q: list[float], velocity_mode: bool, now_s: float
    ) -> bool:
        """Fold this cycle's finite command entries into the remembered command."""
        if command is None or len(command) != len(self.joints):
            return False
        fresh = False
        if self._target is None:
            self._target = list(q)
        for i, value in enumerate(command):
            if math.isnan(value):
                continue
            if not math.isfinite(value):
                self._start(now_s, "non-finite", "warn",
                            f"guard: ignored a non-finite command {value} for {self.joints[i]}")
                continue
            fresh = True
            if velocity_mode:
                self._commanded_velocity[i] = value
            else:
                self._target[i] = value
        if fresh:
            self._last_command_s = now_s
        return fresh

    def _velocity(
        self, now_s: float, dt: float, q: list[float], position_cmd: Sequence[float] | None
    ) -> GuardDecision:
        reasons: list[str] = []
        clipped = refused = False
        lookahead = max(dt, NOMINAL_PERIOD_S) + self.config.latency_s
        step = self.config.max_acceleration * dt
        v = list(self._commanded_velocity)
        for i, name in enumerate(self.joints):
            limit = self._speed[i]
            if abs(v[i]) > limit:
                self._start(now_s, self._keys[i]["speed"], "warn",
                            f"guard: {name} velocity {v[i]:.4f} rad/s clipped to its limit "
                            f"{limit} rad/s")
                v[i] = math.copysign(limit, v[i])
                clipped = True
                reasons.append(f"{name}: velocity clipped to {limit} rad/s")
            else:
                self._end(now_s, self._keys[i]["speed"])
            limited = self._rate_limit(self._sent_velocity[i], v[i], step)
            if limited != v[i]:
                self._start(now_s, self._keys[i]["accel"], "info",
                            f"guard: {name} speed-up limited to "
                            f"{self.config.max_acceleration} rad/s^2")
                v[i] = limited
                clipped = True
                reasons.append(f"{name}: acceleration limited")
            else:
                self._end(now_s, self._keys[i]["accel"])
            ahead = q[i] + v[i] * lookahead
            outward = (v[i] > 0 and ahead > self._high[i]) or (v[i] < 0 and ahead < self._low[i])
            if outward:
                edge = self._high[i] if v[i] > 0 else self._low[i]
                self._start(now_s, self._keys[i]["limit"], "warn",
                            f"guard: {name} stopped at {q[i]:.4f} rad: moving at {v[i]:.4f} rad/s "
                            f"it would pass {edge:.4f} rad (URDF limit minus "
                            f"{self.config.margin_rad} rad margin) within {lookahead:.3f} s")
                v[i] = 0.0
                refused = True
                reasons.append(f"{name}: joint limit")
            else:
                self._end(now_s, self._keys[i]["limit"])
        if position_cmd is not None and len(position_cmd) == len(q):
            worst = max(((abs(p - m), j) for j, (p, m) in enumerate(zip(position_cmd, q,
                                                                        strict=True))
                         if math.isfinite(p)), default=(0.0, -1))
            if worst[0] > self.config.tracking_tolerance_rad:
                name = self.joints[worst[1]]
                return self._refuse(
                    now_s, "tracking",
                    f"guard: {name} is {worst[0]:.3f} rad from the controller's position "
                    f"(tolerance {self.config.tracking_tolerance_rad} rad): the open-loop arm "
                    "lost track; arm held")
            self._end(now_s, "tracking")
        predicted = [qi + vi * self.config.horizon_s for qi, vi in zip(q, v, strict=True)]
        collision = self._collides(now_s, q, predicted)
        if collision is not None:
            return collision
        self._sent_velocity = v
        return GuardDecision(velocity_deg=_deg(v), stop=False, refused=refused,
                             clipped=clipped, reasons=reasons)

    @staticmethod
    def _rate_limit(previous: float, wanted: float, step: float) -> float:
        """Return `wanted` with speed-ups (and reversals) limited to `step` per cycle.

        Slowing down toward zero passes at once: the firmware stops a joint at once on a lower
        speed, and limiting it would only lengthen every stop.
        """
        if previous * wanted >= 0 and abs(wanted) <= abs(previous):
            return wanted
        base = previous if previous * wanted > 0 else 0.0
        return base + max(-step, min(step, wanted - base))

    def _position(self, now_s: float, q: list[float]) -> GuardDecision:
        target = list(self._target if self._target is not None else q)
        reasons: list[str] = []
        clipped = False
        for i, name in enumerate(self.joints):
            # A joint already outside the band (a power-up pose, a margin raised) may stay
            # where it is: holding it must not turn into a move the controller never asked for.
            low, high = min(self._low[i], q[i]), max(self._high[i], q[i])
            inside = min(high, max(low, target[i]))
            if inside != target[i]:
                self._start(now_s, self._keys[i]["limit"], "warn",
                            f"guard: {name} target {target[i]:.4f} rad clamped to {inside:.4f} rad"
                            f" (URDF limit minus {self.config.margin_rad} rad margin)")
                target[i] = inside
                clipped = True
                reasons.append(f"{name}: target clamped to the joint limit")
            else:
                self._end(now_s, self._keys[i]["limit"])
        collision = self._collides(now_s, q, target)
        if collision is not None:
            return collision
        self._sent_velocity = [0.0] * len(q)
        return GuardDecision(position_rad=target, clipped=clipped, reasons=reasons)

    def _collides(
        self, now_s: float, q: list[float], predicted: list[float]
    ) -> GuardDecision | None:
        """Return a hold decision when the segment from `q` to `predicted` hits the arm itself."""
        if self._twin is None:
            return None
        key = self._twin_key
        if key is None or any(
            abs(a - b) > _TWIN_RECHECK_RAD
            for a, b in zip((*q, *predicted), (*key[0], *key[1]), strict=True)
        ):
            self._twin_key = (tuple(q), tuple(predicted))
            self._twin_reason = self._twin_verdict(q, predicted)
        if self._twin_reason is None:
            self._end(now_s, "collision", "guard: self-collision cleared; motion allowed")
            return None
        self._start(now_s, "collision", "error", self._twin_reason)
        return self._hold([self._twin_reason], refused=True)

    def _twin_verdict(self, q: list[float], predicted: list[float]) -> str | None:
        assert self._twin is not None
        hit = self._twin.first_hit(q, predicted)
        if hit is None:
            return None
        here = self._twin.contacts(q)
        # Already overlapping (a start pose the shapes call colliding): only a move that
        # lessens the overlap is let through, so the arm can always be brought out.
        if here and hit.depth_m < here[0].depth_m:
            return None
        pairs = ", ".join(c.describe() for c in hit.contacts)
        return (f"guard: motion refused, the arm would hit itself within "
                f"{self.config.horizon_s} s: {pairs} at "
                f"[{', '.join(f'{v:.3f}' for v in hit.positions)}] rad; arm held")

    def _unguarded(self, q: list[float], velocity_mode: bool) -> GuardDecision:
        """Return the commands as they are (the guard is off), only never a NaN."""
        if velocity_mode:
            return GuardDecision(velocity_deg=_deg(self._commanded_velocity))
        return GuardDecision(position_rad=list(self._target if self._target is not None else q))

    # -- helpers --------------------------------------------------------------------------------

    def _hold(self, reasons: list[str], refused: bool) -> GuardDecision:
        self._sent_velocity = [0.0] * len(self.joints)
        return GuardDecision(velocity_deg=[0.0] * len(self.joints), stop=True, refused=refused,
                             reasons=reasons)

    def _refuse(self, now_s: float, key: str, message: str) -> GuardDecision:
        self._start(now_s, key, "error", message)
        return self._hold([message], refused=True)

    def _forget_commands(self) -> None:
        """Drop the remembered commands: the next motion needs a new command from a controller."""
        self._last_command_s = None
        self._commanded_velocity = [0.0] * len(self.joints)
        self._target = None
        self._sent_velocity = [0.0] * len(self.joints)

    def _start(self, now_s: float, key: str, level: str, message: str) -> None:
        """Log `message` if condition `key` was not already going on; mark it seen at `now_s`."""
        if key not in self._episodes:
            self._log(level, message)
        self._episodes[key] = now_s

    def _end(self, now_s: float, key: str, message: str | None = None) -> None:
        """End condition `key` once it has been absent for EPISODE_QUIET_S (log `message`)."""
        if not self._episodes:
            return
        seen = self._episodes.get(key)
        if seen is not None and now_s - seen >= EPISODE_QUIET_S:
            del self._episodes[key]
            if message:
                self._log("info", message)
