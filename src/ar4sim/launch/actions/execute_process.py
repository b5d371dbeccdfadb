"""`<executable cmd=>`: run a command as a process, watch it, stop it on shutdown.

ExecuteProcess is ExecuteLocal with the Executable built from its own arguments (cmd, name, cwd,
env, additional_env, prefix). A launch_ros Node subclasses it and runs either an OS process or,
for a registered executable, an embedded node; the life of a run is ExecuteLocal's.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import TYPE_CHECKING, Any

from ar4sim.launch.actions.execute_local import OUTPUTS, ExecuteLocal
from ar4sim.launch.descriptions.executable import Executable
from ar4sim.launch.frontend.expose import expose_action
from ar4sim.launch.utilities.split_arguments import split_arguments

if TYPE_CHECKING:
    from ar4sim.launch.frontend.entity import Entity
    from ar4sim.launch.frontend.parser import Parser
    from ar4sim.launch.some_substitutions_type import SomeSubstitutionsType

__all__ = ["OUTPUTS", "ExecuteProcess"]


@expose_action("executable")
class ExecuteProcess(ExecuteLocal):
    """Run `cmd` (each element one argument) as a process named `<name>-<N>`."""

    def __init__(
        self,
        *,
        cmd: Iterable[SomeSubstitutionsType],
        name: SomeSubstitutionsType | None = None,
        cwd: SomeSubstitutionsType | None = None,
        env: Mapping[SomeSubstitutionsType, SomeSubstitutionsType] | None = None,
        additional_env: Mapping[SomeSubstitutionsType, SomeSubstitutionsType] | None = None,
        shell: bool = False,
        sigterm_timeout: SomeSubstitutionsType | float | None = None,
        sigkill_timeout: SomeSubstitutionsType | float | None = None,
        prefix: SomeSubstitutionsType | None = None,
        output: SomeSubstitutionsType | Mapping[str, Any] = "log",
        respawn: bool | SomeSubstitutionsType = False,
        respawn_delay: float | None = None,
        respawn_max_retries: int = -1,
        on_exit: Any = None,
        emulate_tty: bool = False,
        log_cmd: bool = False,
        **kwargs: Any,
    ) -> None:
        super().__init__(
            process_description=Executable(
                cmd=cmd, name=name, cwd=cwd, env=env, additional_env=additional_env, prefix=prefix
            ),
            shell=shell,
            sigterm_timeout=sigterm_timeout,
            sigkill_timeout=sigkill_timeout,
            emulate_tty=emulate_tty,
            output=output,
            log_cmd=log_cmd,
            on_exit=on_exit,
            respawn=respawn,
            respawn_delay=respawn_delay,
            respawn_max_retries=respawn_max_retries,
            **kwargs,
        )

    # -- front-end ---------------------------------------------------------------------------
    @classmethod
    def parse(cls, entity: Entity, parser: Parser) -> Any:
        """Return the class and keyword arguments of `<executable cmd= name= cwd= …>`.

        Typed loosely: a subclass (launch_ros Node) may return the action itself instead.
        """
        kwargs = cls.parse_process_attributes(entity, parser)
        name = parser.text(entity, "name", optional=True)
        if name is not None:
            kwargs["name"] = name
        kwargs["cmd"] = split_arguments(parser.required_text(entity, "cmd"))
        return cls, kwargs

    @classmethod
    def _parse_cmdline(cls, cmd: str, parser: Parser) -> list[list[Any]]:
        """Return markup command text as one list of substitutions per argument.

        Whitespace outside substitutions separates arguments; `a/$(var b)` stays one argument.
        """
        return split_arguments(parser.parse_substitution(cmd))

    @classmethod
    def parse_process_attributes(cls, entity: Entity, parser: Parser) -> dict[str, Any]:
        """Return the keyword arguments common to `<executable>` and `<node>`."""
        from ar4sim.launch.actions.shutdown_action import Shutdown

        kwargs: dict[str, Any] = {"condition": parser.parse_condition(entity)}
        for attr, key in (("cwd", "cwd"), ("launch-prefix", "prefix"), ("output", "output")):
            value = parser.text(entity, attr, optional=True)
            if value is not None:
                kwargs[key] = value
        for attr in ("shell", "emulate_tty"):
            flag = entity.get_attr(attr, data_type=bool, optional=True)
            if flag is not None:
                kwargs[attr] = flag
        respawn = parser.text(entity, "respawn", optional=True)
        if respawn is not None:
            kwargs["respawn"] = respawn
        retries = entity.get_attr("respawn_max_retries", data_type=int, optional=True)
        if retries is not None:
            kwargs["respawn_max_retries"] = retries
        for attr in ("respawn_delay", "sigterm_timeout", "sigkill_timeout"):
            seconds = entity.get_attr(attr, data_type=float, optional=True)
            if seconds is None:
                continue
            if seconds < 0.0:
                raise entity.error(f"{attr}='{seconds}' is negative; give seconds >= 0")
            # Timeouts stay substitutions (text), as ROS 2 keeps them; the delay is a number.
            kwargs[attr] = seconds if attr == "respawn_delay" else str(seconds)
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
        return self.process_description.cmd

    @property
    def name(self) -> list[Any] | None:
        """Return the process name's substitutions, None for the executable's base name."""
        return self.process_description.name

    @property
    def cwd(self) -> list[Any] | None:
        """Return the working directory's substitutions, None for the launch's own."""
        return self.process_description.cwd

    @property
    def env(self) -> list[tuple[list[Any], list[Any]]] | None:
        """Return the whole environment, None for the launch context's."""
        return self.process_description.env

    @property
    def additional_env(self) -> list[tuple[list[Any], list[Any]]] | None:
        """Return the variables added to the environment."""
        return self.process_description.additional_env
