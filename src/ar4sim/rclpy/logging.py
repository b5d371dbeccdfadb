"""rclpy's logging: severities, named loggers and their levels, on the graph's NodeLogger."""

from __future__ import annotations

import logging as _logging
from enum import IntEnum
from typing import Any

from ar4sim.graph.logger import NodeLogger


class LoggingSeverity(IntEnum):
    """Log severities (rcutils' values, which equal Python's logging levels)."""

    UNSET = 0
    DEBUG = 10
    INFO = 20
    WARN = 30
    ERROR = 40
    FATAL = 50


def _python_logger(name: str) -> _logging.Logger:
    # The same logger a node's NodeLogger writes to, so levels set here apply to nodes too.
    return _logging.getLogger(f"ar4sim.{name}" if name else "ar4sim")


class RcutilsLogger(NodeLogger):
    """A named logger with rclpy's methods (`once=`, `throttle_duration_sec=`, `skip_first=`)."""

    def __init__(self, name: str = "") -> None:
        super().__init__(name)

    def get_child(self, name: str) -> RcutilsLogger:
        """Return the logger `<this name>.<name>`."""
        if not name:
            raise ValueError("Child logger name must not be empty.")
        return RcutilsLogger(f"{self.name}.{name}" if self.name else name)

    def set_level(self, level: Any) -> None:
        """Set the severity threshold (a LoggingSeverity, an int, or its name)."""
        set_logger_level(self.name, level)

    def get_effective_level(self) -> LoggingSeverity:
        """Return the threshold in effect (inherited from parents when unset)."""
        return get_logger_effective_level(self.name)

    def is_enabled_for(self, severity: Any) -> bool:
        """Return whether a message of `severity` would be logged."""
        return int(LoggingSeverity(severity)) >= int(self.get_effective_level())

    def log(self, message: str, severity: Any, **kwargs: Any) -> bool:
        """Log `message` at `severity`; return whether it was emitted."""
        level = int(LoggingSeverity(severity))
        return self._emit(_logging.CRITICAL if level >= 50 else level, str(message), **kwargs)


def get_logger(name: str) -> RcutilsLogger:
    """Return the logger called `name`."""
    if not name:
        raise ValueError("Logger name must not be empty.")
    return RcutilsLogger(name)


def get_logging_severity_from_string(log_severity: str) -> LoggingSeverity:
    """Return the severity called `log_severity` (any case; 'warning' is WARN)."""
    key = log_severity.upper()
    key = "WARN" if key == "WARNING" else key
    try:
        return LoggingSeverity[key]
    except KeyError:
        valid = ", ".join(m.name for m in LoggingSeverity)
        raise RuntimeError(f"unknown log severity {log_severity!r}; valid: {valid}") from None


def set_logger_level(name: str, level: Any, detailed_error: bool = False) -> None:
    """Set the threshold of logger `name`."""
    if isinstance(level, str):
        level = get_logging_severity_from_string(level)
    _python_logger(name).setLevel(int(LoggingSeverity(level)))


def get_logger_level(name: str) -> LoggingSeverity:
    """Return the threshold set on logger `name` (UNSET when none)."""
    return LoggingSeverity(_python_logger(name).level)


def get_logger_effective_level(name: str) -> LoggingSeverity:
    """Return the threshold in effect for logger `name`."""
    level = _python_logger(name).getEffectiveLevel()
    return LoggingSeverity(min(50, (level // 10) * 10))


def initialize() -> None:
    """Do nothing: logging is ready at import."""


def shutdown() -> None:
    """Do nothing: there is no logging system to stop."""


def clear_config() -> None:
    """Reset every logger's level set through this module."""
    _python_logger("").setLevel(_logging.NOTSET)
