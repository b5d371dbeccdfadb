"""A parameters file for a node, optionally with `$(var …)` substitutions in its text."""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ar4sim.launch.some_substitutions_type import SomeSubstitutionsType_types_tuple
from ar4sim.launch.substitutions.substitution_failure import SubstitutionFailure
from ar4sim.launch.utilities.ensure_argument_type_impl import ensure_argument_type
from ar4sim.launch.utilities.normalize_to_list_of_substitutions import (
    describe_substitutions,
    normalize_to_list_of_substitutions,
)
from ar4sim.launch.utilities.perform_substitutions import perform_substitutions
from ar4sim.launch.utilities.type_utils import (
    normalize_typed_substitution,
    perform_typed_substitution,
)

if TYPE_CHECKING:
    from ar4sim.launch.launch_context import LaunchContext
    from ar4sim.launch.some_substitutions_type import SomeSubstitutionsType


class ParameterFile:
    """The file at `param_file`; with `allow_substs` its text is evaluated into a copy first.

    The first evaluation fixes the path (and writes the copy); later evaluations and
    `param_file` return that path. The copy lives until `cleanup`, or, in a launch, until the
    launch's scratch folder goes: not until this object is collected, since the node that
    reads the file may start after the description is gone.
    """

    def __init__(
        self,
        param_file: SomeSubstitutionsType | os.PathLike[str],
        *,
        allow_substs: bool | SomeSubstitutionsType = False,
    ) -> None:
        # Set first: a failing check below still leaves an object that cleanup can run on.
        self.__evaluated: str | None = None
        self.__copy = False
        ensure_argument_type(
            param_file,
            (*SomeSubstitutionsType_types_tuple, os.PathLike),
            "param_file",
            "ParameterFile",
        )
        self.__path: Any = (
            param_file
            if isinstance(param_file, os.PathLike)
            else normalize_to_list_of_substitutions(param_file)
        )
        self.__allow = normalize_typed_substitution(allow_substs, bool)
        self.__allow_evaluated: bool | None = None

    @property
    def param_file(self) -> Any:
        """Return the evaluated path once evaluated, else the path or its substitutions."""
        return self.__path if self.__evaluated is None else self.__evaluated

    @property
    def allow_substs(self) -> Any:
        """Return whether the file's text is substituted (substitutions until evaluated)."""
        return self.__allow if self.__allow_evaluated is None else self.__allow_evaluated

    def describe(self) -> str:
        """Return `ParameterFile(path)`."""
        if isinstance(self.__path, list):
            return f"ParameterFile({describe_substitutions(self.__path)})"
        return f"ParameterFile({os.fspath(self.__path)!r})"

    def __str__(self) -> str:
        return (
            f"launch_ros.description.ParameterFile(param_file={self.param_file}, "
            f"allow_substs={self.allow_substs})"
        )

    def evaluate(self, context: LaunchContext) -> str:
        """Return the path a node should read (a substituted copy when `allow_substs`).

        Text, as ar4sim has always returned it; `evaluate_parameters` hands it on as a
        pathlib.Path, as launch_ros does.
        """
        from ar4sim.launch.frontend.parse_substitution import parse_substitution
        from ar4sim.launch.launch_ros.parameters import write_temporary_params

        if self.__evaluated is not None:
            return self.__evaluated
        if isinstance(self.__path, list):
            path = Path(perform_substitutions(context, self.__path))
        else:
            path = Path(os.fspath(self.__path))
        allow = bool(perform_typed_substitution(context, self.__allow, bool))
        self.__allow_evaluated = allow
        if allow:
            import yaml

            try:
                text = path.read_text(encoding="utf-8")
            except OSError as exc:
                raise SubstitutionFailure(f"cannot read parameters file {path}: {exc}") from exc
            evaluated = perform_substitutions(context, parse_substitution(text, str(path)))
            try:
                yaml.safe_load(evaluated)
            except yaml.YAMLError as exc:
                raise SubstitutionFailure(
                    f"parameters file {path} is not valid YAML once substituted: {exc}"
                ) from exc
            path = Path(write_temporary_params(evaluated))
            self.__copy = True
        self.__evaluated = str(path)
        return self.__evaluated

    def cleanup(self) -> None:
        """Remove the substituted copy, if one was written."""
        if self.__copy and self.__evaluated is not None:
            try:
                os.unlink(self.__evaluated)
            except FileNotFoundError:
                pass
            self.__evaluated = None
            self.__copy = False
