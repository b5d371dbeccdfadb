"""Periodic work on the host's monotonic time for a whole process: one thread, one grid.

ros2_controllers watch each executing goal with a wall timer at `action_monitor_rate` (20 Hz):
feedback goes out and a cancel request is passed on at each tick. One thread per goal, each
waking on its own, costs a wake-up and a hand-over of the interpreter lock per goal and tick:
640 a second with 32 arms. Here a Context keeps one `WallTicks`; every periodic callback of the
process is placed on the multiples of its period (so callbacks of one period fall on the same
instants) and one thread runs whatever is due, in turn.

A callback must be short and must not block: the ones due after it wait for it. One that raises
is logged and keeps its place.
"""

from __future__ import annotations

import logging
import threading
import time
from collections.abc import Callable

from ar4sim.graph.errors import GraphError

_log = logging.getLogger("ar4sim.graph.wall_ticks")


class WallTick:
    """One callback of a `WallTicks`, every `period_s` seconds until `cancel`."""

    __slots__ = ("period_s", "callback", "name", "due_s", "calls", "_running", "_canceled",
                 "_ticks")

    def __init__(self, ticks: WallTicks, period_s: float, callback: Callable[[], object],
                 name: str) -> None:
        self.period_s = period_s
        self.callback = callback
        self.name = name
        self.due_s = 0.0
        self.calls = 0
        # Held while the callback runs: `cancel` waits on it, so nothing runs after it returns.
        self._running = threading.RLock()
        self._canceled = False
        self._ticks = ticks

    @property
    def canceled(self) -> bool:
        """Return whether `cancel` was called."""
        return self._canceled

    def cancel(self) -> None:
        """Stop calling back; once this returns, no call of this tick runs or will run."""
        self._canceled = True
        self._ticks._remove(self)
        with self._running:  # a call under way ends first (reentrant: cancel from the callback)
            pass

    def _run(self) -> None:
        with self._running:
            if self._canceled:
                return
            self.calls += 1
            try:
                self.callback()
            except Exception:  # noqa: BLE001 - one callback's bug must not stop the others
                _log.exception("wall tick '%s' raised; it keeps its place", self.name)


class WallTicks:
    """The periodic callbacks of one process on the host's monotonic time, run by one thread.

    The thread starts with the first callback and ends with `close`.
    """

    def __init__(self, thread_name: str = "wall-ticks") -> None:
        self._thread_name = thread_name
        self._cond = threading.Condition()
        self._ticks: list[WallTick] = []
        self._thread: threading.Thread | None = None
        self._closed = False

    def every(self, period_s: float, callback: Callable[[], object], name: str = "") -> WallTick:
        """Call `callback()` at each multiple of `period_s` of monotonic time from the next on."""
        if not period_s > 0:
            raise GraphError(f"a wall tick's period must be > 0 s, got {period_s!r} ({name!r})")
        tick = WallTick(self, float(period_s), callback, name or getattr(callback, "__name__", ""))
        tick.due_s = _next_multiple(time.monotonic(), tick.period_s)
        with self._cond:
            if self._closed:
                raise GraphError(f"wall tick '{tick.name}': the context is closed")
            self._ticks.append(tick)
            if self._thread is None:
                self._thread = threading.Thread(target=self._loop, name=self._thread_name,
                                                daemon=True)
                self._thread.start()
            self._cond.notify()
        return tick

    def __len__(self) -> int:
        with self._cond:
            return len(self._ticks)

    def _remove(self, tick: WallTick) -> None:
        with self._cond:
            if tick in self._ticks:
                self._ticks.remove(tick)

    def _loop(self) -> None:
        while True:
            with self._cond:
                while True:
                    if self._closed:
                        return
                    if not self._ticks:
                        self._cond.wait()
                        continue
                    now = time.monotonic()
                    wait_s = min(t.due_s for t in self._ticks) - now
                    if wait_s <= 0:
                        break
                    self._cond.wait(wait_s)
                due = [t for t in self._ticks if t.due_s <= now]
                for tick in due:
                    # The next multiple after now: late ticks skip, they do not burst.
                    tick.due_s = _next_multiple(now, tick.period_s)
            for tick in due:
                tick._run()

    def close(self) -> None:
        """Stop the thread (after the callback running, if any); no callback runs after."""
        with self._cond:
            self._closed = True
            self._ticks.clear()
            self._cond.notify_all()
            thread = self._thread
        if thread is not None and thread is not threading.current_thread():
            thread.join(timeout=5.0)


def _next_multiple(now_s: float, period_s: float) -> float:
    return (now_s // period_s + 1.0) * period_s
