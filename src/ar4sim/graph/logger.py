"""A node's logger: rclpy's methods (`info`, `warn`, `once`, throttling) on `logging`."""

from __future__ import annotations

import logging
import sys
import threading
import time
from typing import Any

_LEVELS = {
    "debug": logging.DEBUG,
    "info": logging.INFO,
    "warn": logging.WARNING,
    "warning": logging.WARNING,
    "error": logging.ERROR,
    "fatal": logging.CRITICAL,
}


_ROS_LEVELS = {"WARNING": "WARN", "CRITICAL": "FATAL"}


class RosConsoleHandler(logging.Handler):
    """Formats records as rcutils' console output and writes them to the current stderr.

    `[INFO] [1702540000.123456789] [left.robot_state_publisher]: message`, written to whatever
    `sys.stderr` is at that moment, so that inside a launch a node's lines reach its own
    `[name-N]` output through the thread router.
    """

    def emit(self, record: logging.LogRecord) -> None:
        """Write one record."""
        try:
            level = _ROS_LEVELS.get(record.levelname, record.levelname)
            name = record.name.removeprefix("ar4sim.")
            stamp = f"{time.time():.9f}"
            message = record.getMessage()
            if record.exc_info:
                message += "\n" + logging.Formatter().formatException(record.exc_info)
            sys.stderr.write(f"[{level}] [{stamp}] [{name}]: {message}\n")
        except Exception:  # a log line must never take a node down
            self.handleError(record)


def add_console_handler(level: int = logging.INFO) -> RosConsoleHandler | None:
    """Print `ar4sim.*` records at `level` and above, ROS-style; return the handler added.

    Nothing is added (None) where the `ar4sim` logger already has a handler: the user's own
    configuration, or an outer caller's, wins.
    """
    logger = logging.getLogger("ar4sim")
    if logger.handlers:
        return None
    handler = RosConsoleHandler()
    logger.addHandler(handler)
    if logger.level == logging.NOTSET or logger.level > level:
        logger.setLevel(level)
    return handler


def logger_name(fq_node_name: str) -> str:
    """Return the logger name ROS gives a node: `/left/rsp` becomes `left.rsp`."""
    return fq_node_name.strip("/").replace("/", ".")


class NodeLogger:
    """Logs under `ar4sim.<name>`; the name as ROS prints it is `name`."""

    def __init__(self, name: str) -> None:
        self.name = name
        self._logger = logging.getLogger(f"ar4sim.{name}" if name else "ar4sim")
        self._lock = threading.Lock()
        self._once: set[tuple[str, str]] = set()
        self._last: dict[tuple[str, str], float] = {}
        self._skipped: set[tuple[str, str]] = set()

    def get_child(self, suffix: str) -> NodeLogger:
        """Return the logger `name.suffix`."""
        return NodeLogger(f"{self.name}.{suffix}" if self.name else suffix)

    def set_level(self, level: str | int) -> None:
        """Set the severity threshold ('debug' … 'fatal', or a logging level)."""
        self._logger.setLevel(_LEVELS[level.lower()] if isinstance(level, str) else level)

    def _emit(
        self,
        level: int,
        message: str,
        *,
        once: bool = False,
        throttle_duration_sec: float | None = None,
        skip_first: bool = False,
        exc_info: Any = None,
    ) -> bool:
        key = (str(level), message)
        if once or throttle_duration_sec is not None or skip_first:
            with self._lock:
                if once:
                    if key in self._once:
                        return False
                    self._once.add(key)
                if throttle_duration_sec is not None:
                    now = time.monotonic()
                    last = self._last.get(key)
                    if last is not None and now - last < throttle_duration_sec:
                        return False
                    self._last[key] = now
                    if last is None and skip_first:
                        return False
                elif skip_first and key not in self._skipped:
                    self._skipped.add(key)  # the first call of this statement is not logged
                    return False
        self._logger.log(level, message, exc_info=exc_info, stacklevel=3)
        return True

    def debug(self, message: str, **kwargs: Any) -> bool:
        """Log at DEBUG; return whether it was emitted."""
        return self._emit(logging.DEBUG, message, **kwargs)

    def info(self, message: str, **kwargs: Any) -> bool:
        """Log at INFO; return whether it was emitted."""
        return self._emit(logging.INFO, message, **kwargs)

    def warning(self, message: str, **kwargs: Any) -> bool:
        """Log at WARN; return whether it was emitted."""
        return self._emit(logging.WARNING, message, **kwargs)

    warn = warning

    def error(self, message: str, **kwargs: Any) -> bool:
        """Log at ERROR; return whether it was emitted."""
        return self._emit(logging.ERROR, message, **kwargs)

    def fatal(self, message: str, **kwargs: Any) -> bool:
        """Log at FATAL; return whether it was emitted."""
        return self._emit(logging.CRITICAL, message, **kwargs)
