"""Drive a controller manager from the wall clock when no simulated world owns time."""

from __future__ import annotations

import threading
import time

from ar4sim.control.controller_manager import ControllerManager


class WallClockDriver:
    """A thread that calls `manager.cycle` every period on the monotonic clock.

    Each cycle's time is ROS time on the system clock (seconds since the epoch), as
    ros2_control_node passes `now()`: the messages its controllers stamp (joint states,
    controller states) then line up with every other node's clock and with tf. The period is
    measured on the monotonic clock, so a change of the system clock does not distort it.
    """

    def __init__(self, manager: ControllerManager) -> None:
        self.manager = manager
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None

    def start(self) -> None:
        """Start the loop thread."""
        if self._thread is not None:
            return
        self._stop.clear()
        self._thread = threading.Thread(target=self._run, name="control-loop", daemon=True)
        self._thread.start()

    def stop(self) -> None:
        """Stop the loop and wait for it."""
        self._stop.set()
        if self._thread is not None:
            self._thread.join(timeout=2.0)
            self._thread = None

    def _run(self) -> None:
        period = self.manager.period_s
        start = time.monotonic()
        last = start
        tick = 0
        while not self._stop.is_set():
            now = time.monotonic()
            self.manager.cycle(time.time(), now - last if tick else period)
            last = now
            tick += 1
            self._stop.wait(max(0.0, start + tick * period - time.monotonic()))
