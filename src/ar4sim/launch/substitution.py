"""The base class of substitutions: values that are only known once the launch runs."""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from ar4sim.launch.launch_context import LaunchContext


class Substitution:
    """A value evaluated lazily, in `perform(context)` and nowhere else."""

    def __init__(self) -> None:
        pass

    def describe(self) -> str:
        """Return a readable form of the substitution without evaluating it."""
        return f"{type(self).__name__}()"

    def perform(self, context: LaunchContext) -> str:
        """Evaluate the substitution in `context` and return its text."""
        raise NotImplementedError(f"{type(self).__name__} does not implement perform(context)")

    def __repr__(self) -> str:
        return self.describe()
