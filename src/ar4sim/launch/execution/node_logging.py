"""Show node log records (Python `logging` under `ar4sim.`) the way ROS 2 prints them.

Inside the block, records go to the graph's `RosConsoleHandler`. Nothing is installed where the
user already configured handlers for the `ar4sim` logger.
"""

from __future__ import annotations

import logging
from collections.abc import Iterator
from contextlib import contextmanager

from ar4sim.graph.logger import add_console_handler


@contextmanager
def ros_console_logging(level: int = logging.INFO) -> Iterator[None]:
    """Print `ar4sim.*` records at `level` and above, ROS-style, inside the block."""
    logger = logging.getLogger("ar4sim")
    previous = logger.level
    handler = add_console_handler(level)
    if handler is None:
        yield
        return
    try:
        yield
    finally:
        logger.removeHandler(handler)
        logger.setLevel(previous)
