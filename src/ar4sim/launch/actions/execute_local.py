"""`ExecuteLocal`: run an `Executable` on this machine, watch it, stop it on shutdown.

Each run goes started → output → exited, each an event. On shutdown (or a `ShutdownProcess`
event that matches it) the process gets SIGINT, then SIGTERM after `sigterm_timeout`, then
SIGKILL after `sigkill_timeout`; a `SignalProcess` event sends it one signal and a
`ProcessStdin` event writes to its stdin. `respawn` starts it again after `respawn_delay`
unless the launch is shutting down. ar4sim runs each process in a session of its own, so a
Ctrl-C in the terminal reaches only the launch, which then passes SIGINT on itself; a Shutdown
event that merely says it is due to SIGINT, in an interactive launch, is taken as ROS 2 takes
it: the terminal is assumed to have sent SIGINT already, and SIGTERM follows the timeout.
"""

from __future__ import annotations

import asyncio
import os
import shlex
import signal
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, TextIO

from ar4sim.launch.action import Action
from ar4sim.launch.errors import LaunchError
from ar4sim.launch.event_handler import BaseEventHandler
from ar4sim.launch.events.process_events import ProcessTargetedEvent
from ar4sim.launch.launch_description_entity import LaunchDescriptionEntity
from ar4sim.launch.utilities.normalize_to_list_of_substitutions import (
    describe_substitutions,
    normalize_to_list_of_substitutions,
)
from ar4sim.launch.utilities.perform_substitutions import perform_substitutions
from ar4sim.launch.utilities.truth import parse_truth

if TYPE_CHECKING:
    from ar4sim.launch.descriptions.executable import Executable
    from ar4sim.launch.event import Event
    from ar4sim.launch.events.process_events import ProcessIO
    from ar4sim.launch.execution.runner import Runner
    from ar4sim.launch.execution.runtime import LaunchRuntime
    from ar4sim.launch.launch_context import LaunchContext
    from ar4sim.launch.some_substitutions_type import SomeSubstitutionsType

STREAMS = ("stdout", "stderr", "both")
DESTINATIONS = ("screen", "log", "own_log")
OUTPUTS: dict[str, dict[str, set[str]]] = {
    "screen": {"both": {"screen"}},
    "log": {"both": {"log"}},
    "both": {"both": {"screen", "log"}},
    "own_log": {"stdout": {"own_log"}, "stderr": {"own_log"}, "both": {"own_log"}},
    "full": {
        "stdout": {"screen", "log", "own_log"},
        "stderr": {"screen", "log", "own_log"},
        "both": {"own_log"},
    },
}
"""output= alias → where each stream goes: the screen, launch.log, or the process's own logs
(`<name>-stdout.log`, `<name>-stderr.log`, and `<name>.log` for 'both'). ar4sim's 'log' keeps
stderr off the screen too: its nodes log to stderr, and a quiet launch stays quiet."""


DEFAULT_OUTPUT_FORMAT = "[{this.process_description.final_name}] {line}"
"""How each output line is written: `this` is the action, `line` the line without newline."""


class ExecuteLocal(Action):
    """Run `process_description` as a process named `<name>-<N>` (see the module docstring)."""

    def __init__(
        self,
        *,
        process_description: Executable,
        shell: bool = False,
        sigterm_timeout: SomeSubstitutionsType | float | None = None,
        sigkill_timeout: SomeSubstitutionsType | float | None = None,
        emulate_tty: bool = False,
        output: SomeSubstitutionsType | Mapping[str, Any] = "log",
        output_format: str = DEFAULT_OUTPUT_FORMAT,
        cached_output: bool = False,
        log_cmd: bool = False,
        on_exit: Any = None,
        respawn: bool | SomeSubstitutionsType = False,
        respawn_delay: float | None = None,
        respawn_max_retries: int = -1,
        **kwargs: Any,
    ) -> None:
        from ar4sim.launch.descriptions.executable import Executable

        super().__init__(**kwargs)
        if not isinstance(process_description, Executable):
            raise TypeError(
                "ExecuteLocal's process_description must be a launch.descriptions.Executable, "
                f"got {type(process_description).__name__}"
            )
        self.__description = process_description
        self.__shell = shell
        self.__sigterm_timeout = _opt_subs(sigterm_timeout)
        self.__sigkill_timeout = _opt_subs(sigkill_timeout)
        self.__emulate_tty = emulate_tty
        # OVERRIDE_LAUNCH_PROCESS_OUTPUT wins over the launch file, as in ROS 2.
        output = os.environ.get("OVERRIDE_LAUNCH_PROCESS_OUTPUT") or output
        self.__output: dict[str, set[str]] | list[Any]
        if isinstance(output, Mapping):
            self.__output = _check_output_mapping(output)
        else:
            self.__output = normalize_to_list_of_substitutions(output)
        self.__output_format = output_format
        self.__cached_output = cached_output
        self.__log_cmd = log_cmd
        self.__on_exit = on_exit
        self.__respawn = normalize_to_list_of_substitutions(
            ("true" if respawn else "false") if isinstance(respawn, bool) else respawn
        )
        self.__respawn_delay = respawn_delay
        self.__respawn_max_retries = respawn_max_retries
        self.__future: asyncio.Future[None] | None = None
        self.__runner: Runner | None = None
        self.__stopping = False
        self.__timeouts = (5.0, 5.0)
        self.__stdout_cache: list[str] = []
        self.__stderr_cache: list[str] = []
        self.__own_logs: dict[str, TextIO] = {}
        self.__return_code: int | None = None
        self._emulate_tty_now = emulate_tty
        self.__runtime: LaunchRuntime | None = None
        self.process_name: str | None = None
        """`<name>-<N>`, known once the action has been visited."""
        self.process_details: dict[str, Any] | None = None
        """name, cmd, cwd, env and (once started) pid of the current run; None before."""

    # -- description -------------------------------------------------------------------------
    @property
    def process_description(self) -> Executable:
        """Return what is run."""
        return self.__description

    @property
    def shell(self) -> bool:
        """Return whether the command runs through the shell."""
        return self.__shell

    @property
    def emulate_tty(self) -> bool:
        """Return whether the process's stdout and stderr are terminals (as given)."""
        return self.__emulate_tty

    @property
    def sigterm_timeout(self) -> list[Any] | None:
        """Return the seconds between SIGINT and SIGTERM (None: the launch's default)."""
        return self.__sigterm_timeout

    @property
    def sigkill_timeout(self) -> list[Any] | None:
        """Return the seconds between SIGTERM and SIGKILL (None: the launch's default)."""
        return self.__sigkill_timeout

    @property
    def output(self) -> dict[str, set[str]] | list[Any]:
        """Return the output setting as given (substitutions, or a stream → places mapping)."""
        return self.__output

    @property
    def return_code(self) -> int | None:
        """Return the exit code of the last run, None while none has ended."""
        return self.__return_code

    def describe(self) -> str:
        """Return `<Class>(cmd=[…])`."""
        cmd = ", ".join(describe_substitutions(arg) for arg in self.__description.cmd)
        return f"{type(self).__name__}(cmd=[{cmd}])"

    def get_sub_entities(self) -> list[LaunchDescriptionEntity]:
        """Return the fixed on_exit entities (a function shows none)."""
        from ar4sim.launch.event_handlers.responses import describe_response

        if callable(self.__on_exit):
            return []
        return describe_response(self.__on_exit)

    def describe_conditional_sub_entities(
        self,
    ) -> list[tuple[str, Sequence[LaunchDescriptionEntity]]]:
        """Return the on_exit entities."""
        entities = self.get_sub_entities()
        return [("on exit", entities)] if entities else []

    def get_asyncio_future(self) -> asyncio.Future[None] | None:
        """Return a future that completes once the process has ended for good."""
        return self.__future

    def get_stdout(self) -> str:
        """Return everything the process wrote to stdout (needs cached_output=True)."""
        if not self.__cached_output:
            raise RuntimeError(
                f"{self.describe()}: get_stdout() needs cached_output=True at construction"
            )
        return "".join(self.__stdout_cache)

    def get_stderr(self) -> str:
        """Return everything the process wrote to stderr (needs cached_output=True)."""
        if not self.__cached_output:
            raise RuntimeError(
                f"{self.describe()}: get_stderr() needs cached_output=True at construction"
            )
        return "".join(self.__stderr_cache)

    # -- hooks a subclass (launch_ros Node) overrides ----------------------------------------
    def perform_command(self, context: LaunchContext) -> list[str]:
        """Return the evaluated command line without the prefix."""
        return self.__description.perform_cmd(context)

    def default_process_name(self, cmd: list[str]) -> str:
        """Return the base of the process name when none was given: the executable's name."""
        return os.path.basename(cmd[0]) if cmd else "process"

    def make_runner(
        self, context: LaunchContext, cmd: list[str], cwd: str | None, env: dict[str, str]
    ) -> Runner:
        """Return what runs this action: an OS process (Node may run an embedded node)."""
        from ar4sim.launch.execution.os_process import OsProcess

        return OsProcess(
            cmd, cwd=cwd, env=env, shell=self.__shell, emulate_tty=self._emulate_tty_now
        )

    def is_setup_task(self) -> bool:
        """Return whether this run ends once its work is done, and the launch is ready after it.

        A plain process cannot say; a node of a registered task (the spawner, `create`) can.
        """
        return False

    # -- running -----------------------------------------------------------------------------
    def execute(self, context: LaunchContext) -> list[LaunchDescriptionEntity] | None:
        """Evaluate everything, register the handlers this run needs, start the process."""
        from ar4sim.launch.event_handlers.on_process_exit import OnProcessExit
        from ar4sim.launch.event_handlers.on_process_io import OnProcessIO
        from ar4sim.launch.event_handlers.on_shutdown import OnShutdown
        from ar4sim.launch.events.process_events import ShutdownProcess, SignalProcess

        description = self.__description
        description.prepare(context, self)
        assert description.final_cmd is not None and description.final_env is not None
        cmd, cwd, env = description.final_cmd, description.final_cwd, description.final_env
        self.process_name = description.final_name
        self.process_details = {"name": self.process_name, "cmd": cmd, "cwd": cwd, "env": env}
        routes = self._resolve_output(context)
        self.__runtime = context.runtime
        self._emulate_tty_now = self._resolve_emulate_tty(context)
        respawn = parse_truth(perform_substitutions(context, self.__respawn), "respawn")
        runtime = context.runtime
        defaults = (
            (runtime.options.sigterm_timeout_s, runtime.options.sigkill_timeout_s)
            if runtime is not None
            else (5.0, 5.0)
        )
        # Unset timeouts come from the launch configurations of the same name, as in ROS 2,
        # and else from the launch's options.
        self.__timeouts = (
            _seconds(context, self.__sigterm_timeout, defaults[0], "sigterm_timeout"),
            _seconds(context, self.__sigkill_timeout, defaults[1], "sigkill_timeout"),
        )
        loop = _loop_of(context)
        if loop is None:
            raise LaunchError(
                f"{self.describe()} can only run inside a LaunchService (no event loop is set "
                "on the context, and none is running)"
            )
        context.register_event_handler(OnShutdown(on_shutdown=self._on_shutdown))
        context.register_event_handler(
            _TargetedHandler(self, ShutdownProcess, self._on_shutdown_process)
        )
        context.register_event_handler(
            _TargetedHandler(self, SignalProcess, self._on_signal_process)
        )
        context.register_event_handler(OnProcessIO(target_action=self, on_stdin=self._on_stdin))
        if self.__on_exit is not None:
            context.register_event_handler(
                OnProcessExit(target_action=self, on_exit=self.__on_exit)
            )
        self.__future = loop.create_future()
        if runtime is not None:
            runtime.expect_start()
            if self.is_setup_task():
                runtime.expect_task()
        loop.create_task(self._run(context, (cmd, cwd, env), routes, respawn))
        return None

    def _resolve_output(self, context: LaunchContext) -> dict[str, set[str]]:
        if isinstance(self.__output, dict):
            return _expand_routes(self.__output)
        text = perform_substitutions(context, self.__output)
        if text not in OUTPUTS:
            raise LaunchError(
                f"output='{text}' is not valid for {self.describe()}; valid: "
                f"{', '.join(OUTPUTS)}, or a mapping of {', '.join(STREAMS)} to "
                f"{', '.join(DESTINATIONS)}"
            )
        return _expand_routes(OUTPUTS[text])

    def _resolve_emulate_tty(self, context: LaunchContext) -> bool:
        # The 'emulate_tty' launch configuration, when set, overrides the constructor's value.
        configured = context.launch_configurations.get("emulate_tty")
        if configured is None:
            return self.__emulate_tty
        return parse_truth(str(configured), "the 'emulate_tty' launch configuration")

    def _event_fields(self) -> dict[str, Any]:
        details = self.process_details or {}
        return {
            "action": self,
            "name": self.process_name or "",
            "cmd": details.get("cmd", []),
            "cwd": details.get("cwd"),
            "env": details.get("env"),
            "pid": details.get("pid", 0),
        }

    def _own_log(self, runtime: Any, suffix: str) -> TextIO:
        handle = self.__own_logs.get(suffix)
        if handle is None:
            path = Path(runtime.log_dir) / f"{self.process_name}{suffix}.log"
            handle = open(path, "a", encoding="utf-8")  # noqa: SIM115 - closed when the run ends
            self.__own_logs[suffix] = handle
        return handle

    def _write_line(self, runtime: Any, fd: int, line: str, routes: dict[str, set[str]]) -> None:
        stream = "stdout" if fd == 1 else "stderr"
        places = routes[stream]
        to_screen, to_log = "screen" in places, "log" in places
        if to_screen or to_log:
            name = self.process_name or ""
            if self.__output_format == DEFAULT_OUTPUT_FORMAT:
                # The logger adds the `[name]` prefix itself, coloured on a terminal.
                colour = runtime.colour_for(self.__description.final_number)
                runtime.logger.write_output(
                    name, line, screen=to_screen, log=to_log, colour_code=colour
                )
            else:
                text = self.__output_format.format(this=self, line=line)
                runtime.logger.write_line(text, screen=to_screen, log=to_log)
        if "own_log" in places:
            handle = self._own_log(runtime, f"-{stream}")
            handle.write(line + "\n")
            handle.flush()
        if "own_log" in routes["both"]:
            handle = self._own_log(runtime, "")
            handle.write(line + "\n")
            handle.flush()

    async def _run(
        self,
        context: LaunchContext,
        runner_args: tuple[list[str], str | None, dict[str, str]],
        routes: dict[str, set[str]],
        respawn: bool,
    ) -> None:
        from ar4sim.launch.events.process_events import ProcessExited, ProcessIO, ProcessStarted

        runtime = context.runtime
        assert self.__future is not None
        name = self.process_name or ""
        if runtime is None:
            from ar4sim.launch import logging as launch_logging

            launch_logging.get_logger("launch").error(
                f"{name}: not started, processes run only inside a LaunchService"
            )
            self.__future.set_result(None)
            return
        cmd, cwd, env = runner_args

        def on_output(fd: int, line: str) -> None:
            self._write_line(runtime, fd, line, routes)
            if self.__cached_output:
                (self.__stdout_cache if fd == 1 else self.__stderr_cache).append(line + "\n")
            context.emit_event_sync(
                ProcessIO(text=(line + "\n").encode(), fd=fd, **self._event_fields())
            )

        first = True
        retries = 0
        task = self.is_setup_task()
        try:
            while True:
                try:
                    runner = self.make_runner(context, cmd, cwd, env)
                    self.__runner = runner
                    runtime.track(runner)
                    await runner.start(on_output)
                except Exception as exc:
                    runtime.log("ERROR", name, f"failed to start: {exc}")
                    if first:
                        runtime.mark_started(ok=False)
                        if task:
                            runtime.mark_task_done(name, ok=False)
                    self.__return_code = 1
                    context.emit_event_sync(ProcessExited(returncode=1, **self._event_fields()))
                    return
                self.process_details = {
                    "name": name,
                    "cmd": cmd,
                    "cwd": cwd,
                    "env": env,
                    "pid": runner.pid,
                }
                if first:
                    runtime.mark_started()
                    first = False
                runtime.log("INFO", name, f"process started with pid [{runner.pid}]")
                # The full command line always goes to launch.log; to the screen when asked.
                runtime.log("INFO" if self.__log_cmd else "DEBUG", name, f"cmd: {shlex.join(cmd)}")
                context.emit_event_sync(ProcessStarted(**self._event_fields()))
                code = await runner.wait()
                self.__return_code = code
                if code == 0:
                    runtime.log("INFO", name, f"process has finished cleanly [pid {runner.pid}]")
                else:
                    runtime.log(
                        "ERROR",
                        name,
                        f"process has died [pid {runner.pid}, exit code {code}, "
                        f"cmd '{shlex.join(cmd)}'].",
                    )
                if task and retries == 0:
                    # Before the exit event, so that `ready` is judged with this task ended
                    # and with whatever the event's handlers start in its place.
                    runtime.mark_task_done(name, ok=code == 0)
                context.emit_event_sync(ProcessExited(returncode=code, **self._event_fields()))
                if not respawn or self.__stopping or context.is_shutdown:
                    return
                if 0 <= self.__respawn_max_retries <= retries:
                    return
                retries += 1
                await asyncio.sleep(self.__respawn_delay or 0.0)
                if self.__stopping or context.is_shutdown:
                    return
                runtime.log("INFO", name, "respawning")
        finally:
            for handle in self.__own_logs.values():
                handle.close()
            self.__own_logs.clear()
            if not self.__future.done():
                self.__future.set_result(None)

    # -- stopping ----------------------------------------------------------------------------
    def _on_shutdown(self, event: Event, context: LaunchContext) -> None:
        # ROS 2 takes a Shutdown due to SIGINT in an interactive launch as one whose Ctrl-C the
        # terminal has already given every process, and sends only SIGTERM later. Here a real
        # Ctrl-C reached the launch alone (see LaunchRuntime.stop_signal), so SIGINT is sent
        # then; only a Shutdown event that merely says so is taken as ROS 2 takes it.
        runtime = context.runtime
        send_sigint = (
            not getattr(event, "due_to_sigint", False)
            or context.noninteractive
            or runtime is None
            or runtime.stop_signal is not None
        )
        self._begin_stop(context, send_sigint=send_sigint)

    def _on_shutdown_process(self, event: Event, context: LaunchContext) -> None:
        self._begin_stop(context, send_sigint=True)

    def _begin_stop(self, context: LaunchContext, *, send_sigint: bool) -> None:
        self.__stopping = True
        if self.__future is not None and not self.__future.done():
            asyncio.get_running_loop().create_task(
                self._stop(context, self.__timeouts, send_sigint=send_sigint)
            )

    def _on_stdin(self, event: ProcessIO) -> None:
        # A ProcessStdin event for this action: its text goes to the process's stdin.
        write = getattr(self.__runner, "write_stdin", None)
        if callable(write) and write(event.text):
            return
        if self.__runtime is not None:
            self.__runtime.log(
                "WARNING", self.process_name or "", "stdin text dropped: the process is not running"
            )

    def _on_signal_process(self, event: Event, context: LaunchContext) -> None:
        from ar4sim.launch.events.process_events import SignalProcess

        assert isinstance(event, SignalProcess)
        runner = self.__runner
        name = self.process_name or ""
        signum = signal.SIGKILL if event.signal == "SIGKILL" else event.signal
        if not isinstance(signum, signal.Signals):
            raise LaunchError(
                f"SignalProcess for {name}: '{event.signal}' is not a signal; give a "
                "signal.Signals or the text 'SIGKILL'"
            )
        if runner is None or self.__future is None or self.__future.done():
            if context.runtime is not None:
                context.runtime.log("INFO", name, f"not sending {signum.name}: not running")
            return
        if context.runtime is not None:
            context.runtime.log("INFO", name, f"sending signal '{signum.name}'")
        runner.send_signal(signum)

    async def _stop(
        self, context: LaunchContext, timeouts: tuple[float, float], *, send_sigint: bool
    ) -> None:
        runtime = context.runtime
        assert runtime is not None and self.__future is not None
        name = self.process_name or ""
        sigterm_after, sigkill_after = timeouts
        steps: list[tuple[signal.Signals, float]] = [
            (signal.SIGTERM, sigkill_after),
            (signal.SIGKILL, 0.0),
        ]
        if send_sigint:
            steps.insert(0, (signal.SIGINT, sigterm_after))
        else:
            try:
                await asyncio.wait_for(asyncio.shield(self.__future), timeout=sigterm_after)
                return
            except TimeoutError:
                pass
        for signum, wait_s in steps:
            runner = self.__runner
            if runner is None or self.__future.done():
                return
            runtime.log("INFO", name, f"sending signal '{signal.Signals(signum).name}'")
            if not runner.send_signal(signum):
                if signum == signal.SIGKILL and getattr(runner, "abandoned", False):
                    runtime.log("WARNING", name, "did not stop; its thread is left behind")
                return
            try:
                timeout = None if signum == signal.SIGKILL else wait_s
                await asyncio.wait_for(asyncio.shield(self.__future), timeout=timeout)
                return
            except TimeoutError:
                continue


class _TargetedHandler(BaseEventHandler):
    """Answers `event_cls` events (ShutdownProcess, SignalProcess) that match `action`."""

    def __init__(
        self,
        action: ExecuteLocal,
        event_cls: type[ProcessTargetedEvent],
        callback: Callable[[Event, LaunchContext], None],
    ) -> None:
        super().__init__(
            matcher=lambda e: isinstance(e, event_cls) and bool(e.process_matcher(action))
        )
        self.__callback = callback
        self.__label = f"{event_cls.__name__} for {action.process_name}"

    def describe(self) -> str:
        """Return `<Event> for <name-N>`."""
        return self.__label

    def handle(self, event: Event, context: LaunchContext) -> None:
        """Act on the process."""
        super().handle(event, context)
        self.__callback(event, context)


def _loop_of(context: LaunchContext) -> asyncio.AbstractEventLoop | None:
    """Return the context's event loop, else the running one, else None."""
    try:
        loop = context.asyncio_loop
    except RuntimeError:  # a context that only knows the running loop, and none runs
        loop = None
    if loop is not None:
        return loop
    try:
        return asyncio.get_running_loop()
    except RuntimeError:
        return None


def _check_output_mapping(output: Mapping[str, Any]) -> dict[str, set[str]]:
    routes: dict[str, set[str]] = {}
    for stream, places in output.items():
        if stream not in STREAMS:
            raise ValueError(
                f"output mapping key '{stream}' is not a stream; valid: {', '.join(STREAMS)}"
            )
        chosen = {places} if isinstance(places, str) else set(places)
        wrong = sorted(str(p) for p in chosen if p not in DESTINATIONS)
        if wrong:
            raise ValueError(
                f"output for '{stream}' names {', '.join(wrong)}; valid places: "
                f"{', '.join(DESTINATIONS)}"
            )
        routes[stream] = chosen
    return routes


def _expand_routes(routes: Mapping[str, set[str]]) -> dict[str, set[str]]:
    """Return stdout/stderr/both → places, with 'both' applied to each stream as well."""
    both = set(routes.get("both", set()))
    return {
        "stdout": set(routes.get("stdout", set())) | (both - {"own_log"}),
        "stderr": set(routes.get("stderr", set())) | (both - {"own_log"}),
        "both": both,
    }


def _opt_subs(value: SomeSubstitutionsType | float | None) -> list[Any] | None:
    if value is None:
        return None
    if isinstance(value, int | float):
        value = str(value)
    return normalize_to_list_of_substitutions(value)


def _seconds(context: LaunchContext, subs: list[Any] | None, default: float, what: str) -> float:
    if subs is None:
        configured = context.launch_configurations.get(what)
        if configured is None:
            return default
        text = str(configured)
    else:
        text = perform_substitutions(context, subs)
    try:
        return float(text)
    except ValueError:
        raise LaunchError(f"{what} must be seconds (a number), got '{text}'") from None
