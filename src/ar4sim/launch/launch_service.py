"""Run launch descriptions: visit entities, answer events, start and stop everything, report.

One run: `include_launch_description` queues an `IncludeLaunchDescription` event, which the
built-in `OnIncludeLaunchDescription` handler answers; descriptions are visited depth-first,
each `visit` returning what to visit next. Events (a process started, wrote a line, exited; a
shutdown) are answered by the registered handlers, whose answers are visited the same way. Once
nothing waits to start and no event is pending, the service says how many started; once, besides,
every setup task (a spawner, a spawn into the world) has ended, it prints one line beginning
`ready:`: from then on another terminal can use what the launch brought up (both arms'
controllers are active). With nothing left running it shuts down as idle; SIGINT or SIGTERM ask
for an orderly shutdown. `run()` returns the exit code: 0 for idle, a signal or `shutdown()`, 1
for an error or any other shutdown.

`emit_event`, `include_launch_description` and `shutdown` may be called from any thread, before a
run or during one; a service may be run again once a run has ended.
"""

from __future__ import annotations

import asyncio
import signal
import sys
import threading
import time
import traceback
from collections.abc import Coroutine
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


def _describe(entity: object) -> str:
    """Return `entity.describe()`, or its class name where it describes nothing."""
    try:
        return str(entity.describe())  # type: ignore[attr-defined]
    except Exception:
        return type(entity).__name__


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
        from ar4sim.launch.event_handlers.on_include_launch_description import (
            OnIncludeLaunchDescription,
        )

        self.__context = LaunchContext(argv=argv, noninteractive=noninteractive)
        self.__context.register_event_handler(OnIncludeLaunchDescription())
        self._debug = debug
        self._options = options
        self._screen = screen
        self._log_dir = log_dir
        self._registry = registry
        self._futures: list[asyncio.Future[Any]] = []
        # The loop of the run in progress, guarded so that other threads can hand it events.
        self.__loop_lock = threading.RLock()
        self.__loop: asyncio.AbstractEventLoop | None = None
        self.__loop_thread: int | None = None
        self.__task: asyncio.Task[Any] | None = None
        self.__owner_shutdowns: set[int] = set()
        self._reset_run_state()

    def _reset_run_state(self) -> None:
        self._shutdown: Shutdown | None = None
        self._failed = False
        self._started_announced = False
        self._ready_announced = False
        self._signals = 0
        self._started_at = time.monotonic()

    @property
    def context(self) -> LaunchContext:
        """Return the launch context every entity of this service sees."""
        return self.__context

    @property
    def event_loop(self) -> asyncio.AbstractEventLoop | None:
        """Return the loop of the run in progress, or None between runs."""
        return self.__loop

    @property
    def task(self) -> asyncio.Task[Any] | None:
        """Return the asyncio task of the latest run."""
        return self.__task

    # -- feeding the service -----------------------------------------------------------------
    def emit_event(self, event: Event) -> None:
        """Queue `event`, from any thread; before a run it waits for the run to start."""
        with self.__loop_lock:
            loop = self.__loop
            if loop is None:
                self.__context.emit_event_sync(event)
                return
        if _running_loop() is loop:
            self.__context.emit_event_sync(event)
        else:
            # The queue belongs to the loop's thread: hand the event over, which also wakes it.
            try:
                loop.call_soon_threadsafe(self.__context.emit_event_sync, event)
            except RuntimeError:  # the run ended meanwhile: the event waits for the next one
                self.__context.emit_event_sync(event)

    def include_launch_description(self, launch_description: LaunchDescriptionEntity) -> None:
        """Queue a description (or any entity) to be visited, from any thread."""
        from ar4sim.launch.events.include_launch_description import IncludeLaunchDescription

        self.emit_event(IncludeLaunchDescription(launch_description))  # type: ignore[arg-type]

    def shutdown(self, force_sync: bool = False) -> Coroutine[Any, Any, None] | None:
        """Ask a running service to shut down (from any thread); do nothing when none runs.

        Called from within the running loop without `force_sync`, it returns a coroutine that
        queues the shutdown when awaited, as ROS 2's does; otherwise it queues it at once.
        """
        with self.__loop_lock:
            loop = self.__loop
        if loop is None or self._shutdown is not None:
            return None
        event = Shutdown(reason="LaunchService.shutdown() called")
        # Asked for by whoever owns the service: an orderly end, not a failure.
        self.__owner_shutdowns.add(id(event))
        # The loop's own thread gets a coroutine, as in ROS 2, also between two
        # `run_until_complete` steps of a loop that is not running at this moment.
        in_loop_thread = _running_loop() is loop or (
            not loop.is_running() and threading.get_ident() == self.__loop_thread
        )
        if in_loop_thread and not force_sync:
            return self.__context.emit_event(event)
        self.emit_event(event)
        return None

    # -- running -----------------------------------------------------------------------------
    def run(self, *, shutdown_when_idle: bool = True) -> int:
        """Run until shutdown in a loop of its own; return the exit code.

        The loop is never made the thread's current one, so that a loop the caller set there
        (to run `run_async` in later, as ROS 2's tests do) is left as it was.
        """
        with asyncio.Runner(loop_factory=asyncio.new_event_loop) as runner:
            return runner.run(self.run_async(shutdown_when_idle=shutdown_when_idle))

    async def run_async(self, *, shutdown_when_idle: bool = True) -> int:
        """Run until shutdown inside the running event loop; return the exit code."""
        from ar4sim.launch.compat_aliases import ros_launch_aliases
        from ar4sim.launch.execution.node_logging import ros_console_logging
        from ar4sim.launch.execution.runtime import LaunchRuntime

        loop = asyncio.get_running_loop()
        with self.__loop_lock:
            if self.__loop is not None:
                raise RuntimeError("LaunchService cannot be run multiple times concurrently")
            self.__loop = loop
            self.__loop_thread = threading.get_ident()
            queue = self.__context._replace_event_queue()
        try:
            self.__task = asyncio.current_task()
            self._reset_run_state()
            self.__context._set_is_shutdown(False)
            self.__context._set_asyncio_loop(loop)
            if self._debug:
                loop.set_debug(True)
            runtime = LaunchRuntime(
                options=self._options,
                screen=self._screen,
                log_dir=self._log_dir,
                registry=self._registry,
            )
            self.__context.runtime = runtime
            runtime.logger.info(f"All log files can be found below {runtime.log_dir}")
            installed = self._install_signal_handlers(loop)
            saved_streams = sys.stdout, sys.stderr
            sys.stdout, sys.stderr = runtime.stdout_router, runtime.stderr_router  # type: ignore[assignment]
            try:
                with ros_launch_aliases(), ros_console_logging():
                    await self._loop(queue, shutdown_when_idle)
            finally:
                sys.stdout, sys.stderr = saved_streams
                for signum in installed:
                    loop.remove_signal_handler(signum)
                self._report(runtime)
                runtime.close()
        finally:
            # Whatever happened, the next run (or an emit from another thread) finds no loop.
            with self.__loop_lock:
                self.__loop = None
                self.__context._set_asyncio_loop(None)
        # As ROS 2's: a launch ends with 1 only where something raised (a bad entity, a
        # failing handler or future); a Shutdown, whatever its reason, ends it with 0.
        return 1 if self._failed else 0

    # -- the loop ----------------------------------------------------------------------------
    async def _loop(self, queue: asyncio.Queue[Event], shutdown_when_idle: bool) -> None:
        getter: asyncio.Task[Event] = asyncio.create_task(queue.get())
        try:
            while True:
                if getter.done():
                    self._process_event(getter.result())
                    getter = asyncio.create_task(queue.get())
                    continue
                self._prune_futures()
                if queue.empty():
                    self._maybe_announce_ready()
                    if not self._futures:
                        if self._shutdown is not None:
                            return
                        if shutdown_when_idle:
                            self.__context.emit_event_sync(Shutdown(reason="idle", idle=True))
                            continue
                waitables: list[asyncio.Future[Any]] = [getter, *self._futures]
                await asyncio.wait(waitables, return_when=asyncio.FIRST_COMPLETED)
        finally:
            getter.cancel()

    def _prune_futures(self) -> None:
        """Drop the futures that are done; one that ended in an exception fails the launch."""
        self._futures.extend(self.__context._completion_futures)
        self.__context._completion_futures.clear()
        pending: list[asyncio.Future[Any]] = []
        for future in self._futures:
            if not future.done():
                if future not in pending:
                    pending.append(future)
            elif not future.cancelled():
                exc = future.exception()
                if isinstance(exc, Exception):
                    self._fail(exc, "an asynchronous task of the launch")
        self._futures = pending

    def _process_event(self, event: Event) -> None:
        from ar4sim.launch.event_handlers.responses import as_entities

        if isinstance(event, Shutdown):
            self._begin_shutdown(event)
        # A handler registered while this event is answered does not answer it.
        for handler in tuple(self.__context._event_handlers):
            try:
                matched = handler.matches(event)
            except Exception as exc:
                self._fail(exc, f"the matcher of an event handler ({_describe(handler)})")
                continue
            if not matched:
                continue
            # What a handler puts in the locals (the event) is seen only by its answer.
            self.__context._push_locals()
            try:
                try:
                    # A handler may give back None, one entity or several.
                    entities = as_entities(handler.handle(event, self.__context))
                except Exception as exc:
                    self._fail(exc, f"an event handler ({_describe(handler)})")
                    continue
                for entity in entities:
                    self._visit_guarded(entity)
            finally:
                self.__context._pop_locals()

    def _begin_shutdown(self, event: Shutdown) -> None:
        """Do, once, what the first shutdown does; a later one only reaches the handlers."""
        if self._shutdown is not None:
            return
        self._shutdown = event
        self.__context._set_is_shutdown(True)
        runtime = self.__context.runtime
        if runtime is not None:
            failed = event.is_failure and id(event) not in self.__owner_shutdowns
            if not event.idle:
                level = "ERROR" if failed else "INFO"
                runtime.log(level, "launch", f"shutting down: {event.reason}")
            runtime.run_shutdown_callbacks()

    # -- visiting ----------------------------------------------------------------------------
    def _visit_guarded(self, entity: LaunchDescriptionEntity) -> None:
        try:
            self._visit(entity)
        except _VisitFailed:
            pass

    def _visit(self, entity: LaunchDescriptionEntity) -> None:
        """Visit `entity` and what it returns, depth-first; the first error stops the visit."""
        try:
            next_entities = entity.visit(self.__context)
        except Exception as exc:
            where = _describe(entity)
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

        runtime = self.__context.runtime
        self._failed = True
        message = str(exc) if isinstance(exc, LaunchError) else f"{type(exc).__name__}: {exc}"
        if runtime is not None:
            runtime.log("ERROR", "launch", f"{message}\n(while visiting {where})")
            if self._debug:
                runtime.log("ERROR", "launch", "".join(traceback.format_exception(exc)).rstrip())
            elif not isinstance(exc, LaunchError):
                runtime.log("ERROR", "launch", format_user_traceback(exc))
        if self._shutdown is None:
            self.__context.emit_event_sync(Shutdown(reason=f"error: {message}"))

    # -- ready, signals, report --------------------------------------------------------------
    def _maybe_announce_ready(self) -> None:
        runtime = self.__context.runtime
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
        runtime = self.__context.runtime
        if self._signals == 1:
            if runtime is not None:
                runtime.stop_signal = signum  # processes stop on SIGINT from the launch (C1)
            self.__context.emit_event_sync(
                Shutdown(reason=f"user asked to stop ({name})", due_to_sigint=True)
            )
        elif runtime is not None:
            runtime.log("WARNING", "launch", f"{name} again: already shutting down")

    def _report(self, runtime: object) -> None:
        from ar4sim.launch.execution.runtime import LaunchRuntime

        assert isinstance(runtime, LaunchRuntime)
        first = self._shutdown
        if first is not None and first.is_failure and id(first) not in self.__owner_shutdowns:
            runtime.log("ERROR", "launch", f"launch ended: {first.reason}")
        elif self._failed:
            runtime.log("ERROR", "launch", "launch ended after an error")


def _running_loop() -> asyncio.AbstractEventLoop | None:
    try:
        return asyncio.get_running_loop()
    except RuntimeError:
        return None
