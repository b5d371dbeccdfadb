"""Where an included launch description comes from: a description object or a file location."""

from __future__ import annotations

from typing import TYPE_CHECKING

from ar4sim.launch.errors import InvalidLaunchFileError, LaunchError
from ar4sim.launch.utilities.normalize_to_list_of_substitutions import (
    describe_substitutions,
    normalize_to_list_of_substitutions,
)
from ar4sim.launch.utilities.perform_substitutions import perform_substitutions
from ar4sim.launch.utilities.plain_text import plain_text

if TYPE_CHECKING:
    from ar4sim.launch.launch_context import LaunchContext
    from ar4sim.launch.launch_description import LaunchDescription
    from ar4sim.launch.some_substitutions_type import SomeSubstitutionsType


class LaunchDescriptionSource:
    """A description given directly, or one loaded from `location` when first asked for."""

    method = "description"

    def __init__(
        self,
        launch_description: LaunchDescription | None = None,
        location: SomeSubstitutionsType = "<string>",
        method: str | None = None,
    ) -> None:
        self.__description = launch_description
        self.__location_subs = normalize_to_list_of_substitutions(location)
        plain = plain_text(self.__location_subs)
        self.__location: str | None = (
            plain if launch_description is not None and plain != "<string>" else None
        )
        if method is not None:
            self.method = method

    @property
    def location(self) -> str | None:
        """Return the evaluated location, once known (None before the first load)."""
        return self.__location

    def describe(self) -> str:
        """Return the source's kind and location, unevaluated."""
        return f"{type(self).__name__}({describe_substitutions(self.__location_subs)})"

    def try_get_launch_description_without_context(self) -> LaunchDescription | None:
        """Return the description if it can be had without evaluating substitutions."""
        if self.__description is not None:
            return self.__description
        plain = plain_text(self.__location_subs)
        if plain is None:
            return None
        try:
            self.__location = plain
            self.__description = self.load(plain)
        except LaunchError:
            return None
        return self.__description

    def get_launch_description(self, context: LaunchContext) -> LaunchDescription:
        """Return the description, loading it from the evaluated location on first use."""
        if self.__description is None:
            self.__location = perform_substitutions(context, self.__location_subs)
            self.__description = self.load(self.__location)
        return self.__description

    def load(self, path: str) -> LaunchDescription:
        """Load the description at `path` (subclasses know the file kinds)."""
        raise InvalidLaunchFileError(f"{type(self).__name__} cannot load files ({path})")
