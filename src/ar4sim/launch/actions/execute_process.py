"""`<executable cmd=>`: run a command as a process, watch it, stop it on shutdown.

The same life applies to a launch_ros Node, which subclasses this and runs either an OS process
or, for a registered executable, an embedded node: started → output → exited, each an event;
on shutdown SIGINT, then SIGTERM after `sigterm_timeout`, then SIGKILL after `sigkill_timeout`;
`respawn` starts it again after `respawn_delay` unless the launch is shutting down.
"""

from __future__ import annotations

import asyncio
import os
import shlex
import signal
from collections.abc import Iterable, Sequence
from typing import TYPE_CHECKING, Any

from ar4sim.launch.action import Action
from ar4sim.launch.errors import LaunchError
from ar4sim.launch.frontend.expose import expose_action
from ar4sim.launch.utilities.normalize_to_list_of_substitutions import (
    describe_substitutions,
    normalize_to_list_of_substitutions,
)
from ar4sim.launch.utilities.perform_substitutions import perform_substitutions
from ar4sim.launch.utilities.split_arguments import split_arguments

if TYPE_CHECKING:
    from ar4sim.launch.event import Event
    from ar4sim.launch.execution.runner import Runner
    from ar4sim.launch.frontend.entity import Entity
    from ar4sim.launch.frontend.parser import Parser
    from ar4sim.launch.launch_context import LaunchContext
    from ar4sim.launch.launch_description_entity import LaunchDescriptionEntity
    from ar4sim.launch.some_substitutions_type import SomeSubstitutionsType

OUTPUTS = {"screen": (True, False), "log": (False, True), "both": (True, True)}
"""output= → (to the screen, to launch.log), for stdout and stderr alike."""


@expose_action("executable")
class ExecuteProcess(Action):
    """Run `cmd` (each element one argument) as a process named `<name>-<N>`."""

    def __init__(
        self,
        *,
        cmd: Iterable[SomeSubstitutionsType],
        name: SomeSubstitutionsType | None = None,
        cwd: SomeSubstitutionsType | None = None,
        env: dict[SomeSubstitutionsType, SomeSubstitutionsType] | None = None,
        additional_env: dict[SomeSubstitutionsType, SomeSubstitutionsType] | None = None,
        shell: bool = False,
        sigterm_timeout: SomeSubstitutionsType | float | None = None,
        sigkill_timeout: SomeSubstitutionsType | float | None = None,
        prefix: SomeSubstitutionsType | None = None,
        output: SomeSubstitutionsType = "log",
        respawn: bool | SomeSubstitutionsType = False,
        respawn_delay: float | None = None,
        respawn_max_retries: int = -1,
        on_exit: Iterable[LaunchDescriptionEntity] | LaunchDescriptionEntity | None = None,
        emulate_tty: bool = False,
        log_cmd: bool = False,
        **kwargs: Any,
    ) -> None:
        super().__init__(**kwargs)
        self.__cmd = [normalize_to_list_of_substitutions(arg) for arg in cmd]
        self.__name = None if name is None else normalize_to_list_of_substitutions(name)
        self.__cwd = None if cwd is None else normalize_to_list_of_substitutions(cwd)
        self.__env = _subst_dict(env)
        self.__additional_env = _subst_dict(additional_env)
        self.__shell = shell
        self.__sigterm_timeout = _opt_subs(sigterm_timeout)
        self.__sigkill_timeout = _opt_subs(sigkill_timeout)
        self.__prefix = None if prefix is None else normalize_to_list_of_substitutions(prefix)
        self.__output = normalize_to_list_of_substitutions(output)
        self.__respawn = normalize_to_list_of_substitutions(
            ("true" if respawn else "false") if isinstance(respawn, bool) else respawn
        )
        self.__respawn_delay = respawn_delay
        self.__respawn_max_retries = respawn_max_retries
        self.__on_exit = on_exit
        self.__log_cmd = log_cmd
        self.__future: asyncio.Future[None] | None = None
        self.__runner: Runner | None = None
        self.__stopping = False
        self.process_name: str | None = None
        """`<name>-<N>`, known once the action has been visited."""
        self.process_details: dict[str, Any] = {}
        """cmd, cwd, env and pid of the current run."""

    # -- front-end ---------------------------------------------------------------------------
    @classmethod
    def parse(cls, entity: Entity, parser: Parser) -> ExecuteProcess:
        """Build from `<executable cmd= name= cwd= shell= output= respawn= on_exit=>`."""
        kwargs = cls.parse_process_attributes(entity, parser)
        name = parser.text(entity, "name", optional=True)
        if name is not None:
            kwargs["name"] = name
        return cls(cmd=split_arguments(parser.required_text(entity, "cmd")), **kwargs)

    @classmethod
    def parse_process_attributes(cls, entity: Entity, parser: Parser) -> dict[str, Any]:
        """Return the keyword arguments common to `<executable>` and `<node>`."""
        from ar4sim.launch.actions.shutdown_action import Shutdown

        kwargs: dict[str, Any] = {"condition": parser.parse_condition(entity)}
        for attr, key in (("cwd", "cwd"), ("launch-prefix", "prefix"), ("output", "output")):
            value = parser.text(entity, attr, optional=True)
            if value is not None:
                kwargs[key] = value
        shell = entity.get_attr("shell", data_type=bool, optional=True)
        if shell is not None:
            kwargs["shell"] = shell
        respawn = parser.text(entity, "respawn", optional=True)
        if respawn is not None:
            kwargs["respawn"] = respawn
        delay = entity.get_attr("respawn_delay", data_type=float, optional=True)
        if delay is not None:
            kwargs["respawn_delay"] = delay
        for attr in ("sigterm_timeout", "sigkill_timeout"):
            value = parser.text(entity, attr, optional=True)
            if value is not None:
                kwargs[attr] = value
        on_exit = entity.get_attr("on_exit", optional=True)
        if on_exit is not None:
            if on_exit != "shutdown":
                raise entity.error(f"on_exit='{on_exit}' is not valid; valid: shutdown")
            kwargs["on_exit"] = [Shutdown()]
        env: dict[SomeSubstitutionsType, SomeSubstitutionsType] = {}
        for item in entity.get_children("env"):
            env[tuple(parser.required_text(item, "name"))] = parser.required_text(item, "value")
            item.assert_entity_completely_parsed()
        if env:
            kwargs["additional_env"] = env
        return kwargs

    # -- description -------------------------------------------------------------------------
    @property
    def cmd(self) -> list[list[Any]]:
        """Return the command, one list of substitutions per argument."""
        return self.__cmd

    def describe(self) -> str:
        """Return `ExecuteProcess(cmd=[…])`."""
        cmd = ", ".join(describe_substitutions(arg) for arg in self.__cmd)
        return f"ExecuteProcess(cmd=[{cmd}])"

    def describe_conditional_sub_entities(
        self,
    ) -> list[tuple[str, Sequence[LaunchDescriptionEntity]]]:
        """Return the on_exit entities."""
        from ar4sim.launch.event_handlers.responses import describe_response

        entities = describe_response(self.__on_exit)  # type: ignore[arg-type]
        return [("on exit", entities)] if entities else []

    def get_asyncio_future(self) -> asyncio.Future[None] | None:
        """Return a future that completes once the process has ended for good."""
        return self.__future

    # -- running -----------------------------------------------------------------------------
    def perform_command(self, context: LaunchContext) -> list[str]:
        """Return the evaluated command line (a subclass adds its own arguments)."""
        cmd = [perform_substitutions(context, arg) for arg in self.__cmd]
        if self.__prefix is not None:
            cmd = shlex.split(perform_substitutions(context, self.__prefix)) + cmd
        return cmd

    def default_process_name(self, cmd: list[str]) -> str:
        """Return the base of the process name when none was given: the executable's name."""
        return os.path.basename(cmd[0]) if cmd else "process"

    def make_runner(
        self, context: LaunchContext, cmd: list[str], cwd: str | None, env: dict[str, str]
    ) -> Runner:
        """Return what runs this action: an OS process (Node may run an embedded node)."""
        from ar4sim.launch.execution.os_process import OsProcess

        return OsProcess(cmd, cwd=cwd, env=env, shell=self.__shell)

    def execute(self, context: LaunchContext) -> list[LaunchDescriptionEntity] | None:
        """Evaluate everything, register the exit and shutdown handlers, start the process."""
        from ar4sim.launch.event_handlers.on_process_exit import OnProcessExit
        from ar4sim.launch.event_handlers.on_shutdown import OnShutdown

        runtime = context.runtime
        if runtime is None:
            raise LaunchError("processes can only be started by a LaunchService")
        cmd = self.perform_command(context)
        output = perform_substitutions(context, self.__output)
        if output not in OUTPUTS:
            raise LaunchError(
                f"output='{output}' is not valid for {self.describe()}; valid: {', '.join(OUTPUTS)}"
            )
        cwd = None if self.__cwd is None else perform_substitutions(context, self.__cwd)
        env = self._perform_env(context)
        base = (
            perform_substitutions(context, self.__name)
            if self.__name is not None
            else self.default_process_name(cmd)
        )
        number = runtime.next_process_number()
        self.process_name = f"{base}-{number}"
        respawn = perform_substitutions(context, self.__respawn).lower() in ("true", "1")
        timeouts = (
            _seconds(context, self.__sigterm_timeout, runtime.options.sigterm_timeout_s),
            _seconds(context, self.__sigkill_timeout, runtime.options.sigkill_timeout_s),
        )
        context.register_event_handler(OnShutdown(on_shutdown=self._on_shutdown(timeouts)))
        if self.__on_exit is not None:
            context.register_event_handler(
                OnProcessExit(target_action=self, on_exit=self.__on_exit)
            )
        runner_args = (cmd, cwd, env)
        self.__future = asyncio.get_running_loop().create_future()
        runtime.expect_start()
        if self.is_setup_task():
            runtime.expect_task()
        asyncio.get_running_loop().create_task(
            self._run(context, runner_args, output, respawn, number)
        )
        return None

    def is_setup_task(self) -> bool:
        """Return whether this run ends once its work is done, and the launch is ready after it.

        A plain process cannot say; a node of a registered task (the spawner, `create`) can.
        """
        return False

    def _perform_env(self, context: LaunchContext) -> dict[str, str]:
        if self.__env is not None:
            env = {
                perform_substitutions(context, k): perform_substitutions(context, v)
                for k, v in self.__env
            }
        else:
            env = dict(context.environment)
        for k, v in self.__additional_env or []:
            env[perform_substitutions(context, k)] = perform_substitutions(context, v)
        return env

    def _event_fields(self) -> dict[str, Any]:
        return {
            "action": self,
            "name": self.process_name or "",
            "cmd": self.process_details.get("cmd", []),
            "cwd": self.process_details.get("cwd"),
            "env": self.process_details.get("env"),
            "pid": self.process_details.get("pid", 0),
        }

    async def _run(
        self,
        context: LaunchContext,
        runner_args: tuple[list[str], str | None, dict[str, str]],
        output: str,
        respawn: bool,
        number: int,
    ) -> None:
        from ar4sim.launch.events.process_events import ProcessExited, ProcessIO, ProcessStarted

        runtime = context.runtime
        assert runtime is not None and self.__future is not None
        name = self.process_name or ""
        to_screen, to_log = OUTPUTS[output]
        colour = runtime.colour_for(number)
        cmd, cwd, env = runner_args

        def on_output(fd: int, line: str) -> None:
            runtime.logger.write_output(
                name, line, screen=to_screen, log=to_log, colour_code=colour
            )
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
                    context.emit_event_sync(ProcessExited(returncode=1, **self._event_fields()))
                    return
                self.process_details = {"cmd": cmd, "cwd": cwd, "env": env, "pid": runner.pid}
                if first:
                    runtime.mark_started()
                    first = False
                runtime.log("INFO", name, f"process started with pid [{runner.pid}]")
                # The full command line always goes to launch.log; to the screen when asked.
                runtime.log("INFO" if self.__log_cmd else "DEBUG", name, f"cmd: {shlex.join(cmd)}")
                context.emit_event_sync(ProcessStarted(**self._event_fields()))
                code = await runner.wait()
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
            if not self.__future.done():
                self.__future.set_result(None)

    def _on_shutdown(self, timeouts: tuple[float, float]) -> Any:
        def handler(event: Event, context: LaunchContext) -> None:
            self.__stopping = True
            if self.__future is not None and not self.__future.done():
                asyncio.get_running_loop().create_task(self._stop(context, timeouts))

        return handler

    async def _stop(self, context: LaunchContext, timeouts: tuple[float, float]) -> None:
        runtime = context.runtime
        assert runtime is not None and self.__future is not None
        name = self.process_name or ""
        sigterm_after, sigkill_after = timeouts
        for signum, wait_s in (
            (signal.SIGINT, sigterm_after),
            (signal.SIGTERM, sigkill_after),
            (signal.SIGKILL, 0.0),
        ):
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


def _subst_dict(
    values: dict[SomeSubstitutionsType, SomeSubstitutionsType] | None,
) -> list[tuple[list[Any], list[Any]]] | None:
    if values is None:
        return None
    return [
        (normalize_to_list_of_substitutions(k), normalize_to_list_of_substitutions(v))
        for k, v in values.items()
    ]


def _opt_subs(value: SomeSubstitutionsType | float | None) -> list[Any] | None:
    if value is None:
        return None
    if isinstance(value, int | float):
        value = str(value)
    return normalize_to_list_of_substitutions(value)


def _seconds(context: LaunchContext, subs: list[Any] | None, default: float) -> float:
    if subs is None:
        return default
    text = perform_substitutions(context, subs)
    try:
        return float(text)
    except ValueError:
        raise LaunchError(f"a timeout must be seconds, got '{text}'") from None
