"""`Executable`: what to run (command, name, directory, environment), before substitution.

`prepare` evaluates it in a context: the final command (with the `launch-prefix` configuration
put in front when no prefix of its own was given and `launch-prefix-filter`, a regular
expression, matches the executable's base name), the process name `<name>-<N>`, the directory
and the environment (the context's, or `env` alone, plus `additional_env`).
"""

from __future__ import annotations

import itertools
import os
import re
import shlex
import threading
from collections.abc import Iterable, Mapping
from typing import TYPE_CHECKING, Any

from ar4sim.launch.utilities.normalize_to_list_of_substitutions import (
    normalize_to_list_of_substitutions,
)
from ar4sim.launch.utilities.perform_substitutions import perform_substitutions

if TYPE_CHECKING:
    from ar4sim.launch.launch_context import LaunchContext
    from ar4sim.launch.some_substitutions_type import SomeSubstitutionsType

Subs = list[Any]
"""A list of substitutions, as normalize_to_list_of_substitutions returns it."""

# Outside a LaunchService there is no per-launch numbering; number across the process instead.
_fallback_numbers = itertools.count(1)
_fallback_lock = threading.Lock()


class Executable:
    """A command to run, each element one argument (see the module docstring)."""

    def __init__(
        self,
        *,
        cmd: Iterable[SomeSubstitutionsType],
        prefix: SomeSubstitutionsType | None = None,
        name: SomeSubstitutionsType | None = None,
        cwd: SomeSubstitutionsType | None = None,
        env: Mapping[SomeSubstitutionsType, SomeSubstitutionsType] | None = None,
        additional_env: Mapping[SomeSubstitutionsType, SomeSubstitutionsType] | None = None,
        arguments: Iterable[SomeSubstitutionsType] | None = None,
    ) -> None:
        from ar4sim.launch.substitutions.launch_configuration import LaunchConfiguration

        if isinstance(cmd, str):
            # One text is one argument, as a one-element list would be.
            cmd = [cmd]
        self.__cmd: list[Subs] = [normalize_to_list_of_substitutions(arg) for arg in cmd]
        self.__cmd += [normalize_to_list_of_substitutions(arg) for arg in arguments or []]
        self.__arguments = arguments
        self.__own_prefix = prefix is not None
        self.__prefix = normalize_to_list_of_substitutions(
            LaunchConfiguration("launch-prefix", default="") if prefix is None else prefix
        )
        self.__prefix_filter = (
            None
            if prefix is not None
            else normalize_to_list_of_substitutions(
                LaunchConfiguration("launch-prefix-filter", default="")
            )
        )
        self.__name = None if name is None else normalize_to_list_of_substitutions(name)
        self.__cwd = None if cwd is None else normalize_to_list_of_substitutions(cwd)
        self.__env = _subst_pairs(env, "env")
        self.__additional_env = _subst_pairs(additional_env, "additional_env")
        self.final_cmd: list[str] | None = None
        self.final_prefix: list[str] = []
        """The words of the prefix put in front of `final_cmd` (none when filtered out)."""
        """The command after `prepare`, prefix included."""
        self.final_name: str | None = None
        """`<name>-<N>` after `prepare`."""
        self.final_cwd: str | None = None
        self.final_env: dict[str, str] | None = None
        self.final_number = 0
        """The N of `final_name`."""

    # -- the description ---------------------------------------------------------------------
    @property
    def cmd(self) -> list[Subs]:
        """Return the command, one list of substitutions per argument."""
        return self.__cmd

    @property
    def prefix(self) -> Subs:
        """Return the prefix (the `launch-prefix` configuration unless one was given)."""
        return self.__prefix

    @property
    def name(self) -> Subs | None:
        """Return the name, or None for the executable's base name."""
        return self.__name

    @property
    def cwd(self) -> Subs | None:
        """Return the working directory, or None for the launch's own."""
        return self.__cwd

    @property
    def env(self) -> list[tuple[Subs, Subs]] | None:
        """Return the whole environment, or None for the context's."""
        return self.__env

    @property
    def additional_env(self) -> list[tuple[Subs, Subs]] | None:
        """Return the variables added to the environment."""
        return self.__additional_env

    @property
    def arguments(self) -> Iterable[SomeSubstitutionsType] | None:
        """Return the extra arguments as given."""
        return self.__arguments

    # -- evaluation --------------------------------------------------------------------------
    def prefix_words(self, context: LaunchContext, executable: str) -> list[str]:
        """Return the prefix's words for `executable` (none where the prefix filter says no)."""
        if self.__prefix_filter is not None:
            pattern = perform_substitutions(context, self.__prefix_filter)
            try:
                if re.match(pattern, executable) is None:
                    return []
            except re.error as exc:
                raise ValueError(
                    f"launch-prefix-filter '{pattern}' is not a valid regular expression: {exc}"
                ) from None
        return shlex.split(perform_substitutions(context, self.__prefix))

    def perform_cmd(self, context: LaunchContext) -> list[str]:
        """Return the command evaluated in `context`, without the prefix."""
        return [perform_substitutions(context, arg) for arg in self.__cmd]

    def prepare(self, context: LaunchContext, action: Any) -> None:
        """Evaluate command, name, directory and environment into the `final_*` fields.

        An action that builds its own command line (a launch_ros Node) supplies it through its
        `perform_command(context)` and the base of the name through `default_process_name(cmd)`.
        """
        perform_command = getattr(action, "perform_command", None)
        cmd = perform_command(context) if callable(perform_command) else self.perform_cmd(context)
        if not cmd:
            raise ValueError("an Executable's command is empty; give at least the executable")
        default_name = getattr(action, "default_process_name", None)
        # The filter looks at the executable's name (a Node's, whatever runs it here).
        executable = default_name(cmd) if callable(default_name) else os.path.basename(cmd[0])
        self.final_prefix = self.prefix_words(context, executable)
        cmd = self.final_prefix + cmd
        self.final_cmd = cmd
        if self.__name is not None:
            base = perform_substitutions(context, self.__name)
        else:
            default_name = getattr(action, "default_process_name", None)
            base = default_name(cmd) if callable(default_name) else os.path.basename(cmd[0])
        runtime = getattr(context, "runtime", None)
        if runtime is not None:
            self.final_number = runtime.next_process_number()
        else:
            with _fallback_lock:
                self.final_number = next(_fallback_numbers)
        self.final_name = f"{base}-{self.final_number}"
        self.final_cwd = None if self.__cwd is None else perform_substitutions(context, self.__cwd)
        env: dict[str, str]
        if self.__env is not None:
            env = {
                perform_substitutions(context, k): perform_substitutions(context, v)
                for k, v in self.__env
            }
        else:
            env = dict(context.environment)
        for k, v in self.__additional_env or []:
            env[perform_substitutions(context, k)] = perform_substitutions(context, v)
        self.final_env = env


def _subst_pairs(
    values: Mapping[SomeSubstitutionsType, SomeSubstitutionsType] | None, what: str
) -> list[tuple[Subs, Subs]] | None:
    if values is None:
        return None
    if not isinstance(values, Mapping):
        raise TypeError(f"Executable's {what} must be a mapping of name to value, got {values!r}")
    return [
        (normalize_to_list_of_substitutions(k), normalize_to_list_of_substitutions(v))
        for k, v in values.items()
    ]
