"""`$(file-content path)`: the text of a file, read when the launch runs."""

from __future__ import annotations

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


@expose_substitution("file-content")
class FileContent(Substitution):
    """The whole text of the file at `path` (UTF-8); a missing file is a SubstitutionFailure."""

    def __init__(self, path: SomeSubstitutionsType) -> None:
        super().__init__()
        self.__path = normalize_to_list_of_substitutions(path)

    @classmethod
    def parse(cls, data: Sequence[Sequence[Substitution]]) -> FileContent:
        """Build from `$(file-content path)`."""
        if len(data) != 1:
            raise ValueError("$(file-content) takes exactly one path")
        return cls(list(data[0]))

    @property
    def path(self) -> list[Substitution]:
        """Return the path, as substitutions."""
        return self.__path

    def describe(self) -> str:
        """Return `FileContent(path)`."""
        return f"FileContent({describe_substitutions(self.__path)})"

    def perform(self, context: LaunchContext) -> str:
        """Return the file's text; raise SubstitutionFailure naming the path if unreadable."""
        path = perform_substitutions(context, self.__path)
        try:
            with open(path, encoding="utf-8") as file:
                return file.read()
        except FileNotFoundError:
            raise SubstitutionFailure(f"File not found: {path}") from None
        except (OSError, UnicodeDecodeError) as exc:
            raise SubstitutionFailure(f"cannot read file {path}: {exc}") from exc
