"""A substitution that is plain text."""

from __future__ import annotations

from typing import TYPE_CHECKING

from ar4sim.launch.substitution import Substitution

if TYPE_CHECKING:
    from ar4sim.launch.launch_context import LaunchContext


class TextSubstitution(Substitution):
    """Text that evaluates to itself."""

    def __init__(self, *, text: str) -> None:
        super().__init__()
        if not isinstance(text, str):
            raise TypeError(f"TextSubstitution wants str, got {type(text).__name__}: {text!r}")
        self.__text = text

    @property
    def text(self) -> str:
        """Return the text."""
        return self.__text

    def describe(self) -> str:
        """Return the text, quoted."""
        return repr(self.__text)

    def perform(self, context: LaunchContext) -> str:
        """Return the text."""
        return self.__text
