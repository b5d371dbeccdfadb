"""A substitution that reads a local of the launch context (what an event handler sets)."""

from __future__ import annotations

from typing import TYPE_CHECKING

from ar4sim.launch.errors import SubstitutionFailure
from ar4sim.launch.substitution import Substitution
from ar4sim.launch.utilities.ensure_argument_type_impl import ensure_argument_type

if TYPE_CHECKING:
    from ar4sim.launch.launch_context import LaunchContext


class LocalSubstitution(Substitution):
    """The text of `context.locals.<expression>`, e.g. `event.reason` inside an OnShutdown."""

    def __init__(self, expression: str, description: str | None = None) -> None:
        super().__init__()
        ensure_argument_type(expression, str, "expression", "LocalSubstitution")
        self.__expression = expression
        self.__description = description

    @property
    def expression(self) -> str:
        """Return the dotted path (with optional indexing) below `context.locals`."""
        return self.__expression

    @property
    def description(self) -> str | None:
        """Return the text describe() shows instead of the expression, if one was given."""
        return self.__description

    def describe(self) -> str:
        """Return `LocalVar('expression')`."""
        return f"LocalVar('{self.__description or self.__expression}')"

    def perform(self, context: LaunchContext) -> str:
        """Return the local's value as text; raise SubstitutionFailure when it is not set."""
        # The expression is Python below `context.locals` (attributes, indexing), as in ROS 2;
        # launch files are trusted code.
        try:
            value = eval("locals_." + self.__expression, {}, {"locals_": context.locals})  # noqa: S307
        except (AttributeError, KeyError, IndexError) as exc:
            raise SubstitutionFailure(
                f"local '{self.__expression}' is not set here ({type(exc).__name__}: {exc})"
            ) from exc
        return str(value)
