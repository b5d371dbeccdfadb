"""Show node log records (Python `logging` under `ar4sim.`) the way ROS 2 prints them.

`[INFO] [1702540000.123456789] [left.robot_state_publisher]: message`, written to whatever
`sys.stderr` is at that moment, so that inside a launch a node's lines reach its own
`[name-N]` output through the thread router. Nothing is installed where the user already
configured handlers for the `ar4sim` logger.
"""

from __future__ import annotations

import logging
import sys
import time
from collections.abc import Iterator
from contextlib import contextmanager

_ROS_LEVELS = {"WARNING": "WARN", "CRITICAL": "FATAL"}


class RosConsoleHandler(logging.Handler):
    """Formats records as rcutils' console output and writes them to the current stderr."""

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


@contextmanager
def ros_console_logging(level: int = logging.INFO) -> Iterator[None]:
    """Print `ar4sim.*` records at `level` and above, ROS-style, inside the block."""
    logger = logging.getLogger("ar4sim")
    if logger.handlers:
        yield
        return
    handler = RosConsoleHandler()
    previous = logger.level
    logger.addHandler(handler)
    if logger.level == logging.NOTSET or logger.level > level:
        logger.setLevel(level)
    try:
        yield
    finally:
        logger.removeHandler(handler)
        logger.setLevel(previous)
