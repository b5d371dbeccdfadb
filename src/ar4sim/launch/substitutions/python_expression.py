"""`$(eval 'expr')`: a Python expression evaluated with only the named modules in scope."""

from __future__ import annotations

import importlib
from collections.abc import Iterable, Sequence
from typing import TYPE_CHECKING, Any

from ar4sim.launch.errors import SubstitutionFailure
from ar4sim.launch.frontend.expose import expose_substitution
from ar4sim.launch.substitution import Substitution
from ar4sim.launch.utilities.ensure_argument_type_impl import ensure_argument_type
from ar4sim.launch.utilities.normalize_to_list_of_substitutions import (
    describe_substitutions,
    normalize_to_list_of_substitutions,
)
from ar4sim.launch.utilities.perform_substitutions import perform_substitutions

if TYPE_CHECKING:
    from ar4sim.launch.launch_context import LaunchContext
    from ar4sim.launch.some_substitutions_type import SomeSubstitutionsType


def _failure_like(kind: type) -> type[SubstitutionFailure] | None:
    """Return a SubstitutionFailure that is also a `kind`, or None where they cannot combine.

    An expression's error keeps its own type, as under ROS 2 (a launch file may catch the
    NameError), and is a SubstitutionFailure too, so that launch reports it with the expression.
    """
    if issubclass(kind, SubstitutionFailure):
        return kind
    try:
        return type(kind.__name__, (SubstitutionFailure, kind), {"__module__": kind.__module__})
    except TypeError:  # e.g. a C type whose memory layout no second base can share
        return None


@expose_substitution("eval")
class PythonExpression(Substitution):
    """`str(eval(expression))` with the modules `python_modules` (default: math) in scope.

    The names of `math` are in scope unqualified as well (`ceil(1.6)`), as in ROS 2. Each
    module substitution names one module, or several separated by commas.
    """

    def __init__(
        self,
        expression: SomeSubstitutionsType,
        python_modules: SomeSubstitutionsType = ("math",),
    ) -> None:
        super().__init__()
        ensure_argument_type(
            expression, (str, Substitution, Iterable), "expression", "PythonExpression"
        )
        ensure_argument_type(
            python_modules, (str, Substitution, Iterable), "python_modules", "PythonExpression"
        )
        self.__expression = normalize_to_list_of_substitutions(expression)
        # One group per module argument: from markup, one argument ('math, sys') may be several
        # substitutions that only together spell the names.
        self.__modules = [[sub] for sub in normalize_to_list_of_substitutions(python_modules)]

    @classmethod
    def parse(cls, data: Sequence[Sequence[Substitution]]) -> PythonExpression:
        """Build from `$(eval 'expr' ['module, module'])`."""
        if len(data) not in (1, 2):
            raise ValueError("$(eval) takes an expression and an optional module list")
        made = cls(list(data[0]))
        if len(data) == 2:
            made.__modules = [list(data[1])] if data[1] else []
        return made

    @property
    def expression(self) -> list[Substitution]:
        """Return the expression, as substitutions."""
        return self.__expression

    @property
    def python_modules(self) -> list[Substitution]:
        """Return the module names, as substitutions."""
        return [sub for group in self.__modules for sub in group]

    def describe(self) -> str:
        """Return `PythonExpr('expr', ['math'])`, the form ROS 2 shows."""
        modules = ", ".join(describe_substitutions(group) for group in self.__modules)
        return f"PythonExpr({describe_substitutions(self.__expression)}, [{modules}])"

    def perform(self, context: LaunchContext) -> str:
        """Evaluate; an error keeps its type and is also a SubstitutionFailure naming the text."""
        expression = perform_substitutions(context, self.__expression)
        scope: dict[str, Any] = {}
        for group in self.__modules:
            for name in perform_substitutions(context, group).replace(",", " ").split():
                try:
                    module = importlib.import_module(name)
                except ImportError as exc:
                    raise SubstitutionFailure(
                        f"Python expression {expression!r}: cannot import module '{name}': {exc}"
                    ) from exc
                scope[name] = module
                if name == "math":
                    scope.update({k: v for k, v in vars(module).items() if not k.startswith("_")})
        try:
            return str(eval(expression, scope))  # noqa: S307 - launch files are trusted code
        except Exception as exc:
            message = f"Python expression {expression!r} failed: {type(exc).__name__}: {exc}"
            failure = _failure_like(type(exc))
            try:
                error = failure(message) if failure is not None else SubstitutionFailure(message)
            except TypeError:  # an error type whose constructor wants more than a message
                error = SubstitutionFailure(message)
            raise error from exc
