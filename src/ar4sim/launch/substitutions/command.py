"""`$(command 'line')`: the standard output of a command, e.g. xacro producing a URDF."""

from __future__ import annotations

import os
import shlex
import shutil
import subprocess
import sys
from collections.abc import Sequence
from typing import TYPE_CHECKING

from ar4sim.launch.errors import SubstitutionFailure
from ar4sim.launch.frontend.expose import expose_substitution
from ar4sim.launch.substitution import Substitution
from ar4sim.launch.utilities.normalize_to_list_of_substitutions import (
    describe_substitutions,
    normalize_to_list_of_substitutions,
)
from ar4sim.launch.utilities.perform_substitutions import perform_substitutions

if TYPE_CHECKING:
    from ar4sim.launch.launch_context import LaunchContext
    from ar4sim.launch.some_substitutions_type import SomeSubstitutionsType

ON_STDERR = ("fail", "ignore", "warn", "capture")
"""What to do when the command writes to stderr but exits 0 (the ROS 2 choices)."""

TIMEOUT_S = 120.0
"""A command that runs longer than this is stopped, so a launch never hangs on one."""


@expose_substitution("command")
class Command(Substitution):
    """Run the evaluated command line (split like a POSIX shell) and return its stdout."""

    def __init__(
        self, command: SomeSubstitutionsType, *, on_stderr: SomeSubstitutionsType = "fail"
    ) -> None:
        super().__init__()
        self.__command = normalize_to_list_of_substitutions(command)
        self.__on_stderr = normalize_to_list_of_substitutions(on_stderr)

    @classmethod
    def parse(cls, data: Sequence[Sequence[Substitution]]) -> Command:
        """Build from `$(command 'line' [on_stderr])`."""
        if len(data) not in (1, 2):
            raise ValueError("$(command) takes a command line and an optional on_stderr")
        return cls(list(data[0]), on_stderr=list(data[1]) if len(data) == 2 else "fail")

    @property
    def command(self) -> list[Substitution]:
        """Return the command line, as substitutions."""
        return self.__command

    @property
    def on_stderr(self) -> list[Substitution]:
        """Return what to do on stderr output ('fail', 'ignore', 'warn', 'capture')."""
        return self.__on_stderr

    def describe(self) -> str:
        """Return `Command(...)` without running anything."""
        return f"Command({describe_substitutions(self.__command)})"

    def perform(self, context: LaunchContext) -> str:
        """Run the command; raise SubstitutionFailure showing the line and its stderr on failure."""
        line = perform_substitutions(context, self.__command)
        on_stderr = perform_substitutions(context, self.__on_stderr)
        if on_stderr not in ON_STDERR:
            raise SubstitutionFailure(
                f"Command on_stderr '{on_stderr}' is not valid; valid: {', '.join(ON_STDERR)}"
            )
        try:
            argv = shlex.split(line)
        except ValueError as exc:
            raise SubstitutionFailure(f"cannot split command line {line!r}: {exc}") from exc
        if not argv:
            raise SubstitutionFailure("Command substitution got an empty command line")
        argv[0] = _resolve_program(argv[0], context.environment.get("PATH", ""))
        try:
            done = subprocess.run(
                argv,
                capture_output=True,
                text=True,
                env=context.environment,
                timeout=TIMEOUT_S,
                check=False,
            )
        except FileNotFoundError as exc:
            raise SubstitutionFailure(
                f"file not found: command not found: {argv[0]!r} (command line: {line})"
            ) from exc
        except subprocess.TimeoutExpired as exc:
            raise SubstitutionFailure(
                f"command ran longer than {TIMEOUT_S:g} s and was stopped: {line}"
            ) from exc
        # The first words of these messages are those of ROS 2, which launch files may match.
        if done.returncode != 0:
            raise SubstitutionFailure(
                f"executed command failed. Command: {line} (exit code {done.returncode})\n"
                f"Captured stderr output: {done.stderr.rstrip() or '(empty)'}"
            )
        if done.stderr:
            if on_stderr == "fail":
                raise SubstitutionFailure(
                    f"executed command showed stderr output. Command: {line}\n"
                    f"Captured stderr output:\n{done.stderr.rstrip()}\n"
                    "(it wrote to stderr; pass on_stderr='ignore', 'warn' or 'capture' "
                    "to accept that)"
                )
            if on_stderr == "warn" and context.runtime is not None:
                context.runtime.logger.warning(
                    f"executed command showed stderr output. Command: {line}\n"
                    f"Captured stderr output:\n{done.stderr}"
                )
            if on_stderr == "capture":
                return done.stdout + done.stderr
        return done.stdout


def _resolve_program(program: str, path: str) -> str:
    """Return `program` found on `path`, else beside the running interpreter, else as given.

    A virtual environment that is not activated has its console scripts (xacro) beside its
    Python but not on PATH; a launch file that runs `xacro` by name should still find it.
    """
    if os.sep in program:
        return program
    found = shutil.which(program, path=path) or shutil.which(
        program, path=os.path.dirname(sys.executable)
    )
    return found or program
