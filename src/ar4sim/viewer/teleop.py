"""The teleop panel's logic below its GUI: jogs held, the twist they make, the stream's pace.

A jog is held while its button (or key) keeps reporting it: the page repeats a held button
`HOLD_HZ` times a second, and a jog not heard of for `HOLD_TIMEOUT_S` is released. The stream
sends the twist of the jogs held at most every `STREAM_PERIOD_S`, and one zero twist when the
last is released, so that servo stops at once rather than after its command timeout.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass

from ar4sim.servo.status import ServoStatus
from ar4sim.viewer.errors import ViewerError

#: How often the page repeats a held button (Hz).
HOLD_HZ = 20.0
#: A jog not repeated for this long is released (s): a few repeats may be late, not more.
HOLD_TIMEOUT_S = 0.3
#: The twist stream's period (s): servo acts on a command for 0.5 s; the pad sends at 20 Hz.
STREAM_PERIOD_S = 0.05
#: servo's caps in speed_units (scale.linear, scale.rotational of its config): m/s, rad/s.
MAX_LINEAR_M_S = 0.4
MAX_ANGULAR_RAD_S = 0.8
DEFAULT_LINEAR_M_S = 0.04
DEFAULT_ANGULAR_RAD_S = 0.3
#: The frame the twists are given in (servo rotates them into its planning frame).
TWIST_FRAME = "base_link"

Vector = tuple[float, float, float]


@dataclass(frozen=True)
class Jog:
    """One jog control: name, twist component (0-2 linear, 3-5 angular), sign, key.

    The key is a KeyboardEvent.code (`KeyW`).
    """

    name: str
    component: int
    sign: float
    key: str

    @property
    def angular(self) -> bool:
        """Return whether the jog turns (rad/s) rather than moves (m/s)."""
        return self.component >= 3


JOGS = (
    Jog("+x", 0, 1.0, "KeyW"), Jog("-x", 0, -1.0, "KeyS"),
    Jog("+y", 1, 1.0, "KeyA"), Jog("-y", 1, -1.0, "KeyD"),
    Jog("+z", 2, 1.0, "KeyQ"), Jog("-z", 2, -1.0, "KeyE"),
    Jog("+roll", 3, 1.0, "KeyU"), Jog("-roll", 3, -1.0, "KeyO"),
    Jog("+pitch", 4, 1.0, "KeyI"), Jog("-pitch", 4, -1.0, "KeyK"),
    Jog("+yaw", 5, 1.0, "KeyJ"), Jog("-yaw", 5, -1.0, "KeyL"),
)
JOG_NAMES = tuple(j.name for j in JOGS)
_BY_NAME = {j.name: j for j in JOGS}


def jog(name: str) -> Jog:
    """Return the jog called `name`; raise ViewerError listing the valid names."""
    found = _BY_NAME.get(name)
    if found is None:
        raise ViewerError(f"no jog '{name}'; valid: {', '.join(JOG_NAMES)}")
    return found


@dataclass(frozen=True)
class Twist:
    """A twist in TWIST_FRAME: linear (m/s) and angular (rad/s) velocity."""

    linear: Vector = (0.0, 0.0, 0.0)
    angular: Vector = (0.0, 0.0, 0.0)

    @property
    def zero(self) -> bool:
        """Return whether nothing moves."""
        return not any(self.linear) and not any(self.angular)


def check_speeds(linear_m_s: float, angular_rad_s: float) -> None:
    """Raise ViewerError unless both speeds are within servo's caps (and above zero)."""
    if not 0.0 < linear_m_s <= MAX_LINEAR_M_S:
        raise ViewerError(f"linear speed {linear_m_s!r} m/s is not in (0, {MAX_LINEAR_M_S}]")
    if not 0.0 < angular_rad_s <= MAX_ANGULAR_RAD_S:
        raise ViewerError(
            f"angular speed {angular_rad_s!r} rad/s is not in (0, {MAX_ANGULAR_RAD_S}]")


def twist_of(held: Iterable[str], linear_m_s: float, angular_rad_s: float) -> Twist:
    """Return the twist of the jogs `held` at the given speeds.

    Opposite jogs cancel; several directions at once share the speed (the vector is scaled to
    it), so two keys never move faster than one.
    """
    check_speeds(linear_m_s, angular_rad_s)
    axes = [0.0] * 6
    for name in set(held):
        j = jog(name)
        axes[j.component] += j.sign
    return Twist(_scaled(axes[:3], linear_m_s), _scaled(axes[3:], angular_rad_s))


def _scaled(direction: list[float], speed: float) -> Vector:
    norm = math.sqrt(sum(v * v for v in direction))
    if norm == 0.0:
        return (0.0, 0.0, 0.0)
    x, y, z = (speed * v / norm for v in direction)
    return (x, y, z)


def status_name(code: int) -> str:
    """Return the name of a moveit_msgs/ServoStatus code (or say it is unknown)."""
    try:
        return ServoStatus(code).name
    except ValueError:
        return f"unknown status code {code}"


class HeldJogs:
    """Which jogs are held now, from the repeats of each page (source) that holds them.

    `stop_all` releases every jog and ignores the repeats that still come for them until each
    pauses for HOLD_TIMEOUT_S: a button the page still reports held must be let go first.
    """

    def __init__(self, timeout_s: float = HOLD_TIMEOUT_S) -> None:
        if not timeout_s > 0.0:
            raise ViewerError(f"hold timeout {timeout_s!r} s is not > 0")
        self.timeout_s = timeout_s
        self._last: dict[tuple[str, object], float] = {}
        self._ignored: dict[tuple[str, object], float] = {}

    def hold(self, name: str, source: object, now_s: float) -> bool:
        """Note that `source` holds jog `name` at `now_s`; return whether it counts."""
        jog(name)
        key = (name, source)
        ignored_at = self._ignored.get(key)
        if ignored_at is not None:
            if now_s - ignored_at < self.timeout_s:
                self._ignored[key] = now_s  # still the stopped press: keep ignoring it
                return False
            del self._ignored[key]
        self._last[key] = now_s
        return True

    def release(self, name: str, source: object) -> None:
        """Let go of jog `name` held by `source` (a key released, a button up)."""
        self._last.pop((name, source), None)

    def drop_source(self, source: object) -> None:
        """Forget everything `source` held (its page closed)."""
        for table in (self._last, self._ignored):
            for key in [k for k in table if k[1] == source]:
                del table[key]

    def stop_all(self, now_s: float) -> None:
        """Release every jog; ignore their repeats until each has paused."""
        for key in self._last:
            self._ignored[key] = now_s
        self._last.clear()

    def held(self, now_s: float) -> frozenset[str]:
        """Return the names of the jogs held at `now_s` (expired ones are released)."""
        for key in [k for k, t in self._last.items() if now_s - t > self.timeout_s]:
            del self._last[key]
        return frozenset(name for name, _source in self._last)


class JogStream:
    """The pace of the twist stream: what to send at each tick, given the jogs held.

    Twists fall due every `period_s` on the caller's clock; a tick up to a quarter period early
    counts (a timer's ticks jitter about their period), and the due times advance by whole
    periods, so a faster caller still sends `1 / period_s` twists a second.
    """

    def __init__(self, period_s: float = STREAM_PERIOD_S) -> None:
        if not 0.0 < period_s <= 0.1:
            raise ViewerError(f"stream period {period_s!r} s is not in (0, 0.1]: servo needs a "
                              "command at least 10 times a second")
        self.period_s = period_s
        self._due_s = -math.inf
        self._last_s = -math.inf
        self._moving = False

    @property
    def moving(self) -> bool:
        """Return whether the last twist sent moved the arm."""
        return self._moving

    def step(self, held: Iterable[str], linear_m_s: float, angular_rad_s: float,
             now_s: float) -> Twist | None:
        """Return the twist to send at `now_s` (s), or None: nothing is due."""
        twist = twist_of(held, linear_m_s, angular_rad_s)
        if now_s < self._last_s:
            self._due_s = now_s  # the clock went back (a world reset): due at once
        if twist.zero:
            if not self._moving:
                return None
            self._moving = False  # one zero twist: servo halts now, not after its timeout
            self._last_s = now_s
            return twist
        if self._moving and now_s < self._due_s - 0.25 * self.period_s:
            return None
        # Behind by more than a period (a slow tick): start the schedule again from now.
        base = self._due_s if self._moving and now_s - self._due_s < self.period_s else now_s
        self._due_s = base + self.period_s
        self._moving = True
        self._last_s = now_s
        return twist

    def reset(self) -> None:
        """Forget the motion: the next step sends no zero twist (servo is paused or gone)."""
        self._moving = False


class KeyboardSeat:
    """Who the page's jog keys drive on one viewer: one arm's panel at most."""

    def __init__(self) -> None:
        self.owner: object | None = None

    def take(self, owner: object) -> object | None:
        """Give the keys to `owner`; return whoever had them (None if nobody or itself)."""
        previous, self.owner = self.owner, owner
        return previous if previous is not owner else None

    def leave(self, owner: object) -> None:
        """Take the keys from `owner` if it has them."""
        if self.owner is owner:
            self.owner = None


def live_namespace(live_arm: str) -> str:
    """Return the namespace of the arm `/joystick_servo/live_arm` names ('' for the root)."""
    name = live_arm.strip().strip("/")
    return f"/{name}" if name else ""
