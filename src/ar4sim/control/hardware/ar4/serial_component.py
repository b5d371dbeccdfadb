"""What the arm's and the gripper's serial components share: logging, parameters, late replies.

Both boards answer one request at a time over a serial line; both components log through a
(level, message) function named after the plugin and the component, read their `<param>`s the
same way, and tell a late reply (kept going, counted) from a line gone quiet (an error).
"""

from __future__ import annotations

import logging
import math
import threading
import time
from typing import Any

from ar4sim.control.hardware.component import HardwareComponent
from ar4sim.control.hardware.info import HardwareInfo
from ar4sim.control.return_type import CallbackReturn

_LEVELS = {"debug": logging.DEBUG, "info": logging.INFO, "warn": logging.WARNING,
           "warning": logging.WARNING, "error": logging.ERROR, "fatal": logging.CRITICAL}


class ParameterProblem(ValueError):
    """A hardware parameter with a value the driver cannot use."""


def make_log(logger: logging.Logger) -> Any:
    """Return a (level, message) logging function over `logger`."""

    def log(level: str, message: str) -> None:
        logger.log(_LEVELS.get(level.lower(), logging.INFO), message)

    return log


def bool_param(params: dict[str, str], name: str, default: str) -> bool:
    """Read a True/False parameter (xacro renders YAML booleans as True/False)."""
    raw = params.get(name, default).strip()
    if raw in ("True", "true"):
        return True
    if raw in ("False", "false"):
        return False
    raise ParameterProblem(f"hardware parameter '{name}' = {raw!r}; valid: True, False")


def float_param(params: dict[str, str], name: str, default: float, low: float) -> float:
    """Read a number ≥ `low`; `default` where the parameter is absent or empty."""
    raw = params.get(name)
    if raw is None or raw.strip() == "":
        return default
    try:
        value = float(raw)
    except ValueError:
        raise ParameterProblem(f"hardware parameter '{name}' = {raw!r} is not a number") from None
    if not math.isfinite(value) or value < low:
        raise ParameterProblem(f"hardware parameter '{name}' = {raw!r}; valid: a number ≥ {low}")
    return value


def int_param(params: dict[str, str], name: str, default: int, low: int) -> int:
    """Read an integer ≥ `low`; `default` where the parameter is absent or empty."""
    raw = params.get(name)
    if raw is None or raw.strip() == "":
        return default
    try:
        value = int(raw)
    except ValueError:
        raise ParameterProblem(f"hardware parameter '{name}' = {raw!r} is not an integer") from None
    if value < low:
        raise ParameterProblem(f"hardware parameter '{name}' = {value}; valid: an integer ≥ {low}")
    return value


class SerialComponent(HardwareComponent):
    """A hardware component on one serial board: its logger, I/O lock, errors and reply times."""

    def __init__(self) -> None:
        super().__init__()
        self.logger = logging.getLogger(f"ar4sim.{type(self).__name__}")
        self.log = make_log(self.logger)
        # the loop thread reads/writes while a service thread may (re)activate: one at a time
        self._io = threading.RLock()
        self.last_error = ""
        self._missed = 0
        self._last_reply = 0.0

    def on_init(self, info: HardwareInfo) -> CallbackReturn:
        """Store the description and name the logger after the component too."""
        result = super().on_init(info)
        self.logger = logging.getLogger(f"ar4sim.{type(self).__name__}.{info.name}")
        self.log = make_log(self.logger)
        return result

    def _fail(self, message: str) -> CallbackReturn:
        self.last_error = message
        self.log("error", message)
        return CallbackReturn.ERROR

    def _replied(self) -> None:
        """Note a reply in time: the count of late ones starts again."""
        self._missed = 0
        self._last_reply = time.monotonic()

    def _late_for(self) -> float:
        """Count one more late reply; return how long (s) the line has been quiet."""
        self._missed += 1
        return time.monotonic() - self._last_reply
