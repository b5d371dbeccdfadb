"""What a running launch shares between its actions: logging, numbering, the graph, start-up.

The LaunchService creates one LaunchRuntime per run and hangs it on the LaunchContext; actions
reach it as `context.runtime`. It keeps the log folder and launch.log, numbers processes
(`spawner-3`), owns the graph Context the embedded nodes share (created on first use, closed at
the end) and the scratch folder its temporary files go to (removed at the end). It counts the
runs that have not yet started and the setup tasks (a spawner, a spawn into the world) that have
not yet ended, so that the service can print `ready` when a second terminal can use what the
launch brought up.
"""

from __future__ import annotations

import signal
import sys
import threading
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, TextIO

from ar4sim.launch.execution.launch_logger import LaunchLogger
from ar4sim.launch.execution.log_dir import create_run_log_dir
from ar4sim.launch.execution.scratch_dir import ScratchDir
from ar4sim.launch.execution.thread_output import ThreadRoutedStream

if TYPE_CHECKING:
    from ar4sim.graph import Context
    from ar4sim.launch.execution.runner import Runner
    from ar4sim.nodes.registry import ExecutableRegistry

_COLOURS = ("\033[36m", "\033[35m", "\033[34m", "\033[32m", "\033[33m", "\033[96m", "\033[95m")


@dataclass(frozen=True)
class RunOptions:
    """How a launch runs its nodes."""

    processes: bool = False
    """Run registered executables as OS processes (`python -m ar4sim run …`), not embedded."""
    sigterm_timeout_s: float = 5.0
    """After SIGINT, how long a process gets before SIGTERM."""
    sigkill_timeout_s: float = 5.0
    """After SIGTERM, how long a process gets before SIGKILL."""


class LaunchRuntime:
    """The shared machinery of one run of a launch (see the module docstring)."""

    def __init__(
        self,
        *,
        options: RunOptions | None = None,
        screen: TextIO | None = None,
        log_dir: Path | None = None,
        registry: ExecutableRegistry | None = None,
    ) -> None:
        self.options = options or RunOptions()
        self.screen = screen or sys.stdout
        self.log_dir = log_dir or create_run_log_dir()
        self.log_dir.mkdir(parents=True, exist_ok=True)
        log_file = open(self.log_dir / "launch.log", "a", encoding="utf-8")  # noqa: SIM115
        self.colour = bool(getattr(self.screen, "isatty", lambda: False)())
        self.logger = LaunchLogger(self.screen, log_file, colour=self.colour)
        """Owns launch.log from here on; `close()` closes it."""
        self._registry = registry
        self._lock = threading.Lock()
        self._counter = 0
        self._unstarted = 0
        self._started = 0
        self._failed = 0
        self._tasks = 0
        self._tasks_running = 0
        self._tasks_failed: list[str] = []
        self._graph: Context | None = None
        self._shutdown_callbacks: list[Callable[[], None]] = []
        self._runners: list[Runner] = []
        self.scratch = ScratchDir()
        """Where this run's temporary files go (`tempfile`'s default while it runs)."""
        self.stop_signal: int | None = None
        """The signal (SIGINT, SIGTERM) the launch itself got, if any. ar4sim runs each process
        in a session of its own, so a Ctrl-C in the terminal reaches the launch only, and the
        launch must pass SIGINT on; ROS 2's children get the terminal's SIGINT directly."""
        self.stdout_router = ThreadRoutedStream(sys.stdout)
        self.stderr_router = ThreadRoutedStream(sys.stderr)

    # -- logging -----------------------------------------------------------------------------
    def log(self, level: str, name: str, message: str) -> None:
        """Write a launch log line."""
        self.logger.log(level, name, message)

    def colour_for(self, number: int) -> str:
        """Return the prefix colour of process number `number` (empty off a terminal)."""
        return _COLOURS[number % len(_COLOURS)] if self.colour else ""

    # -- executables -------------------------------------------------------------------------
    @property
    def registry(self) -> ExecutableRegistry:
        """Return the executable registry (ar4sim's catalog unless one was given)."""
        if self._registry is None:
            from ar4sim.nodes.catalog import default_registry

            self._registry = default_registry()
        return self._registry

    def next_process_number(self) -> int:
        """Return the next process number of this launch (1, 2, …), as ros2 launch counts."""
        with self._lock:
            self._counter += 1
            return self._counter

    # -- start-up tracking -------------------------------------------------------------------
    def expect_start(self) -> None:
        """Note that a process or node is about to start."""
        with self._lock:
            self._unstarted += 1

    def mark_started(self, ok: bool = True) -> None:
        """Note that an expected start happened (or failed, with `ok` False)."""
        with self._lock:
            self._unstarted -= 1
            if ok:
                self._started += 1
            else:
                self._failed += 1

    @property
    def unstarted(self) -> int:
        """Return how many expected starts have not happened yet."""
        return self._unstarted

    @property
    def failed_to_start(self) -> int:
        """Return how many processes and nodes could not be started."""
        return self._failed

    @property
    def started(self) -> int:
        """Return how many processes and nodes have started."""
        return self._started

    def expect_task(self) -> None:
        """Note that a setup task (a run that ends once its work is done) is about to start."""
        with self._lock:
            self._tasks += 1
            self._tasks_running += 1

    def mark_task_done(self, name: str, ok: bool) -> None:
        """Note that setup task `name` has ended (its first run), successfully or not."""
        with self._lock:
            self._tasks_running -= 1
            if not ok:
                self._tasks_failed.append(name)

    @property
    def tasks(self) -> int:
        """Return how many setup tasks this launch has started."""
        return self._tasks

    @property
    def tasks_running(self) -> int:
        """Return how many setup tasks have not ended yet."""
        return self._tasks_running

    @property
    def tasks_failed(self) -> list[str]:
        """Return the process names of the setup tasks that ended with an error."""
        return list(self._tasks_failed)

    def track(self, runner: Runner) -> None:
        """Remember `runner`, so that `close()` can make sure nothing outlives the launch."""
        with self._lock:
            self._runners.append(runner)

    # -- the graph ---------------------------------------------------------------------------
    def graph(self) -> Context:
        """Return the graph Context of this launch's process, opening it on first use."""
        with self._lock:
            if self._graph is None:
                from ar4sim.launch.execution.graph_seam import open_graph_context

                self._graph = open_graph_context()
            return self._graph

    # -- shutdown ----------------------------------------------------------------------------
    def on_shutdown(self, callback: Callable[[], None]) -> None:
        """Call `callback` when the launch starts shutting down."""
        self._shutdown_callbacks.append(callback)

    def run_shutdown_callbacks(self) -> None:
        """Call every shutdown callback once."""
        callbacks, self._shutdown_callbacks = self._shutdown_callbacks, []
        for callback in callbacks:
            callback()

    def close(self) -> None:
        """Kill whatever still runs (after an orderly stop, nothing), close graph and log."""
        for runner in self._runners:
            if runner.send_signal(signal.SIGKILL):
                self.logger.warning(f"killed process {runner.pid}, still running at the end")
        graph, self._graph = self._graph, None
        if graph is not None:
            try:
                graph.close()
            except Exception as exc:  # the launch is ending either way; say why and go on
                self.logger.warning(f"closing the node graph failed: {exc}")
        self.scratch.close()
        self.logger.close()
