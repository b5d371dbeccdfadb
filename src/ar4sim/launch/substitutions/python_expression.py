"""`$(eval 'expr')`: a Python expression evaluated with only the named modules in scope."""

from __future__ import annotations

import importlib
from collections.abc import Iterable, Sequence
from typing import TYPE_CHECKING, Any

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


@expose_substitution("eval")
class PythonExpression(Substitution):
    """`str(eval(expression))` with the symbols of `python_modules` (default: math) in scope."""

    def __init__(
        self,
        expression: SomeSubstitutionsType,
        python_modules: Iterable[SomeSubstitutionsType] = ("math",),
    ) -> None:
        super().__init__()
        self.__expression = normalize_to_list_of_substitutions(expression)
        self.__modules = [normalize_to_list_of_substitutions(m) for m in python_modules]

    @classmethod
    def parse(cls, data: Sequence[Sequence[Substitution]]) -> PythonExpression:
        """Build from `$(eval 'expr' [modules])`."""
        if len(data) not in (1, 2):
            raise ValueError("$(eval) takes an expression and an optional module list")
        if len(data) == 1:
            return cls(list(data[0]))
        return cls(list(data[0]), python_modules=[list(data[1])])

    @property
    def expression(self) -> list[Substitution]:
        """Return the expression, as substitutions."""
        return self.__expression

    def describe(self) -> str:
        """Return `PythonExpr(...)`."""
        return f"PythonExpr({describe_substitutions(self.__expression)})"

    def perform(self, context: LaunchContext) -> str:
        """Evaluate; raise SubstitutionFailure showing the expression on error."""
        expression = perform_substitutions(context, self.__expression)
        scope: dict[str, Any] = {}
        for mod_subs in self.__modules:
            for name in perform_substitutions(context, mod_subs).replace(",", " ").split():
                module = importlib.import_module(name)
                scope[name] = module
                if name == "math":
                    scope.update({k: v for k, v in vars(module).items() if not k.startswith("_")})
        try:
            return str(eval(expression, scope))  # noqa: S307 - launch files are trusted code
        except Exception as exc:
            raise SubstitutionFailure(
                f"Python expression {expression!r} failed: {type(exc).__name__}: {exc}"
            ) from exc
