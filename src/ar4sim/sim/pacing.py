"""Real-time-factor pacing: how long the stepping thread sleeps so sim time runs at rtf × wall time.

A factor of 0 means as fast as possible. When the loop falls far behind (a slow machine, a
debugger) the pacer starts over from now instead of racing to catch up.
"""

from __future__ import annotations

import math
import os
import time
from collections.abc import Callable, Mapping

from ar4sim.sim.errors import SimError

RTF_VARIABLE = "AR4SIM_RTF"
# Sleeping for less than this costs more than it saves; the debt is carried to the next step.
_MIN_SLEEP_S = 0.0005
# Behind by more than this, pacing restarts rather than running flat out to catch up.
_MAX_LAG_S = 0.25


def real_time_factor_from_env(environ: Mapping[str, str] | None = None) -> float | None:
    """Return the factor AR4SIM_RTF sets (≥ 0), None where it is unset; raise SimError if bad."""
    env = os.environ if environ is None else environ
    text = env.get(RTF_VARIABLE, "").strip()
    if not text:
        return None
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not math.isfinite(value) or value < 0:
        raise SimError(
            f"{RTF_VARIABLE}='{text}' is not a real-time factor; use a number >= 0 "
            "(1 = real time, 0 = as fast as possible)"
        )
    return value


class Pacer:
    """Keeps simulated time at `real_time_factor` × wall-clock time."""

    def __init__(
        self,
        real_time_factor: float,
        clock: Callable[[], float] = time.monotonic,
        sleep: Callable[[float], None] = time.sleep,
    ) -> None:
        self._clock = clock
        self._sleep = sleep
        self._rtf = 0.0
        self._anchor_wall_s = 0.0
        self._anchor_sim_s = 0.0
        self._anchored = False
        self.real_time_factor = real_time_factor

    @property
    def real_time_factor(self) -> float:
        """Return the factor paced to (0 = unpaced)."""
        return self._rtf

    @real_time_factor.setter
    def real_time_factor(self, value: float) -> None:
        if not math.isfinite(value) or value < 0:
            raise SimError(f"real-time factor {value} is invalid; use a number >= 0")
        self._rtf = float(value)
        self._anchored = False

    def restart(self) -> None:
        """Forget the anchor (after a pause, a reset or a change of factor)."""
        self._anchored = False

    def wait(self, sim_time_s: float) -> float:
        """Sleep until `sim_time_s` is due; return the seconds slept."""
        if self._rtf == 0.0:
            return 0.0
        now = self._clock()
        if not self._anchored:
            self._anchor_wall_s, self._anchor_sim_s, self._anchored = now, sim_time_s, True
            return 0.0
        due = self._anchor_wall_s + (sim_time_s - self._anchor_sim_s) / self._rtf
        ahead = due - now
        if ahead < -_MAX_LAG_S:
            self._anchor_wall_s, self._anchor_sim_s = now, sim_time_s
            return 0.0
        if ahead < _MIN_SLEEP_S:
            return 0.0
        self._sleep(ahead)
        return ahead
