"""Run launch descriptions: visit entities, answer events, start and stop everything, report.

One run: the included descriptions are visited depth-first, each `visit` returning what to
visit next. Events (a process started, wrote a line, exited; a shutdown) are answered by the
registered handlers, whose answers are visited the same way. Once nothing waits to start and no
event is pending, the service says how many started; once, besides, every setup task (a spawner, a
spawn into the world) has ended, it prints one line beginning `ready:`: from then on another
terminal can use what the launch brought up (both arms' controllers are active). With nothing
left running it shuts down as idle; SIGINT or SIGTERM ask for an orderly shutdown. `run()`
returns the exit code: 0 for idle or a signal, 1 for an error or any other shutdown.
"""

from __future__ import annotations

import asyncio
import signal
import sys
import time
import traceback
from pathlib import Path
from typing import TYPE_CHECKING, Any, TextIO

from ar4sim.launch.errors import LaunchError
from ar4sim.launch.events.shutdown import Shutdown
from ar4sim.launch.launch_context import LaunchContext

if TYPE_CHECKING:
    from ar4sim.launch.event import Event
    from ar4sim.launch.execution.runtime import RunOptions
    from ar4sim.launch.launch_description_entity import LaunchDescriptionEntity
    from ar4sim.nodes.registry import ExecutableRegistry


class _VisitFailed(Exception):
    """Unwinds a visit after its error has been reported."""


class LaunchService:
    """Visits descriptions and runs what they start until shutdown (see the module docstring)."""

    def __init__(
        self,
        *,
        argv: list[str] | None = None,
        noninteractive: bool = False,
        debug: bool = False,
        options: RunOptions | None = None,
        screen: TextIO | None = None,
        log_dir: Path | None = None,
        registry: ExecutableRegistry | None = None,
    ) -> None:
        self.context = LaunchContext(argv=argv, noninteractive=noninteractive)
        self._debug = debug
        self._options = options
        self._screen = screen
        self._log_dir = log_dir
        self._registry = registry
        self._entities: list[LaunchDescriptionEntity] = []
        self._futures: list[asyncio.Future[None]] = []
        self._shutdown: Shutdown | None = None
        self._failed = False
        self._started_announced = False
        self._ready_announced = False
        self._signals = 0
        self._started_at = time.monotonic()

    def include_launch_description(self, launch_description: LaunchDescriptionEntity) -> None:
        """Queue a description (or any entity) to be visited when the run starts."""
        self._entities.append(launch_description)

    def run(self, *, shutdown_when_idle: bool = True) -> int:
        """Run until shutdown; return the exit code."""
        return asyncio.run(self.run_async(shutdown_when_idle=shutdown_when_idle))

    async def run_async(self, *, shutdown_when_idle: bool = True) -> int:
        """Run until shutdown inside the running event loop; return the exit code."""
        from ar4sim.launch.compat_aliases import ros_launch_aliases
        from ar4sim.launch.execution.node_logging import ros_console_logging
        from ar4sim.launch.execution.runtime import LaunchRuntime

        self._started_at = time.monotonic()
        runtime = LaunchRuntime(
            options=self._options,
            screen=self._screen,
            log_dir=self._log_dir,
            registry=self._registry,
        )
        self.context.runtime = runtime
        runtime.logger.info(f"All log files can be found below {runtime.log_dir}")
        queue: asyncio.Queue[Event] = asyncio.Queue()
        self.context._attach_queue(queue)
        loop = asyncio.get_running_loop()
        installed = self._install_signal_handlers(loop)
        saved_streams = sys.stdout, sys.stderr
        sys.stdout, sys.stderr = runtime.stdout_router, runtime.stderr_router  # type: ignore[assignment]
        try:
            with ros_launch_aliases(), ros_console_logging():
                for entity in self._entities:
                    self._visit_guarded(entity)
                await self._loop(queue, shutdown_when_idle)
        finally:
            sys.stdout, sys.stderr = saved_streams
            for signum in installed:
                loop.remove_signal_handler(signum)
            self._report(runtime)
            runtime.close()
        return (
            1 if self._failed or (self._shutdown is not None and self._shutdown.is_failure) else 0
        )

    # -- the loop ----------------------------------------------------------------------------
    async def _loop(self, queue: asyncio.Queue[Event], shutdown_when_idle: bool) -> None:
        getter: asyncio.Task[Event] = asyncio.create_task(queue.get())
        try:
            while True:
                if getter.done():
                    self._process_event(getter.result())
                    getter = asyncio.create_task(queue.get())
                    continue
                self._futures = [f for f in self._futures if not f.done()]
                if queue.empty():
                    self._maybe_announce_ready()
                    if not self._futures:
                        if self._shutdown is not None:
                            return
                        if shutdown_when_idle:
                            self.context.emit_event_sync(Shutdown(reason="idle", idle=True))
                            continue
                waitables: list[asyncio.Future[Any]] = [getter, *self._futures]
                await asyncio.wait(waitables, return_when=asyncio.FIRST_COMPLETED)
        finally:
            getter.cancel()

    def _process_event(self, event: Event) -> None:
        if isinstance(event, Shutdown):
            if self._shutdown is not None:
                return
            self._shutdown = event
            self.context.is_shutdown = True
            runtime = self.context.runtime
            if runtime is not None:
                level = "ERROR" if event.is_failure else "INFO"
                if not event.idle:
                    runtime.log(level, "launch", f"shutting down: {event.reason}")
                runtime.run_shutdown_callbacks()
        for handler in self.context.event_handlers:
            if handler.matches(event):
                try:
                    entities = handler.handle(event, self.context)
                except Exception as exc:
                    self._fail(exc, f"an event handler ({handler.describe()})")
                    continue
                for entity in entities or []:
                    self._visit_guarded(entity)

    # -- visiting ----------------------------------------------------------------------------
    def _visit_guarded(self, entity: LaunchDescriptionEntity) -> None:
        try:
            self._visit(entity)
        except _VisitFailed:
            pass

    def _visit(self, entity: LaunchDescriptionEntity) -> None:
        """Visit `entity` and what it returns, depth-first; the first error stops the visit."""
        try:
            next_entities = entity.visit(self.context)
        except Exception as exc:
            where = entity.describe()
            location = getattr(entity, "source_location", None)
            self._fail(exc, f"{where} at {location}" if location else where)
            raise _VisitFailed from exc
        future = entity.get_asyncio_future()
        if future is not None:
            self._futures.append(future)
        for sub in next_entities or []:
            self._visit(sub)

    def _fail(self, exc: Exception, where: str) -> None:
        from ar4sim.launch.utilities.user_traceback import format_user_traceback

        runtime = self.context.runtime
        self._failed = True
        message = str(exc) if isinstance(exc, LaunchError) else f"{type(exc).__name__}: {exc}"
        if runtime is not None:
            runtime.log("ERROR", "launch", f"{message}\n(while visiting {where})")
            if self._debug:
                runtime.log("ERROR", "launch", "".join(traceback.format_exception(exc)).rstrip())
            elif not isinstance(exc, LaunchError):
                runtime.log("ERROR", "launch", format_user_traceback(exc))
        if self._shutdown is None:
            self.context.emit_event_sync(Shutdown(reason=f"error: {message}"))

    # -- ready, signals, report --------------------------------------------------------------
    def _maybe_announce_ready(self) -> None:
        runtime = self.context.runtime
        if self._ready_announced or runtime is None or self._shutdown is not None:
            return
        if runtime.unstarted > 0:
            return
        elapsed = time.monotonic() - self._started_at
        failed = runtime.failed_to_start
        note = f" ({failed} failed to start)" if failed else ""
        if not self._started_announced:
            self._started_announced = True
            waiting = runtime.tasks_running
            plural = "s" if waiting != 1 else ""
            tail = f"; waiting for {waiting} setup task{plural}" if waiting else ""
            runtime.logger.info(f"{runtime.started} started in {elapsed:.2f} s{note}{tail}")
        if runtime.tasks_running > 0:
            return
        self._ready_announced = True
        tasks = runtime.tasks
        summary = f"{runtime.started} started"
        if tasks:
            summary += f", {tasks} setup task{'s' if tasks != 1 else ''} done"
        failed_tasks = runtime.tasks_failed
        if failed_tasks:
            note += f" ({len(failed_tasks)} failed: {', '.join(failed_tasks)})"
        runtime.logger.info(f"ready: {summary} in {elapsed:.2f} s{note}")

    def _install_signal_handlers(self, loop: asyncio.AbstractEventLoop) -> list[int]:
        installed: list[int] = []
        for signum in (signal.SIGINT, signal.SIGTERM):
            try:
                loop.add_signal_handler(signum, self._on_signal, signum)
                installed.append(signum)
            except (RuntimeError, ValueError):
                pass  # not the main thread: whoever runs us handles signals
        return installed

    def _on_signal(self, signum: int) -> None:
        self._signals += 1
        name = signal.Signals(signum).name
        runtime = self.context.runtime
        if self._signals == 1:
            self.context.emit_event_sync(
                Shutdown(reason=f"user asked to stop ({name})", due_to_sigint=True)
            )
        elif runtime is not None:
            runtime.log("WARNING", "launch", f"{name} again: already shutting down")

    def shutdown(self, reason: str = "LaunchService.shutdown() called") -> None:
        """Ask the running service to shut down (from the loop's thread)."""
        self.context.emit_event_sync(Shutdown(reason=reason, due_to_sigint=True))

    def _report(self, runtime: object) -> None:
        from ar4sim.launch.execution.runtime import LaunchRuntime

        assert isinstance(runtime, LaunchRuntime)
        if self._shutdown is not None and self._shutdown.is_failure:
            runtime.log("ERROR", "launch", f"launch ended: {self._shutdown.reason}")
        elif self._failed:
            runtime.log("ERROR", "launch", "launch ended after an error")
