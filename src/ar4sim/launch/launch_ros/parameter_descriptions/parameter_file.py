"""A parameters file for a node, optionally with `$(var …)` substitutions in its text."""

from __future__ import annotations

import os
from typing import TYPE_CHECKING, Any

from ar4sim.launch.errors import LaunchError
from ar4sim.launch.utilities.normalize_to_list_of_substitutions import (
    describe_substitutions,
    normalize_to_list_of_substitutions,
)
from ar4sim.launch.utilities.perform_substitutions import perform_substitutions

if TYPE_CHECKING:
    from ar4sim.launch.launch_context import LaunchContext
    from ar4sim.launch.some_substitutions_type import SomeSubstitutionsType


class ParameterFile:
    """The file at `param_file`; with `allow_substs` its text is evaluated into a copy first."""

    def __init__(
        self,
        param_file: SomeSubstitutionsType | os.PathLike[str],
        *,
        allow_substs: bool | SomeSubstitutionsType = False,
    ) -> None:
        if isinstance(param_file, os.PathLike):
            param_file = os.fspath(param_file)
        self.__path = normalize_to_list_of_substitutions(param_file)
        self.__allow = normalize_to_list_of_substitutions(
            ("true" if allow_substs else "false")
            if isinstance(allow_substs, bool)
            else allow_substs
        )

    @property
    def param_file(self) -> list[Any]:
        """Return the path, as substitutions."""
        return self.__path

    def describe(self) -> str:
        """Return `ParameterFile(path)`."""
        return f"ParameterFile({describe_substitutions(self.__path)})"

    def evaluate(self, context: LaunchContext) -> str:
        """Return the path a node should read (a substituted copy when `allow_substs`)."""
        from ar4sim.launch.frontend.parser import Parser
        from ar4sim.launch.launch_ros.parameters import write_temporary_params

        path = perform_substitutions(context, self.__path)
        allow = perform_substitutions(context, self.__allow).lower() in ("true", "1")
        if not allow:
            return path
        try:
            with open(path, encoding="utf-8") as handle:
                text = handle.read()
        except OSError as exc:
            raise LaunchError(f"cannot read parameters file {path}: {exc}") from exc
        evaluated = perform_substitutions(context, Parser().parse_substitution(text, path))
        return write_temporary_params(evaluated)
