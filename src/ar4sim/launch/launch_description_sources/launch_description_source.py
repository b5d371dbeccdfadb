"""Where an included launch description comes from: a description object or a file location."""

from __future__ import annotations

import logging
from typing import TYPE_CHECKING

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

NO_LOCATION = "<string>"
"""The location of a description given as an object, with no file behind it."""


class LaunchDescriptionSource:
    """A description given directly, or one loaded from `location` when first asked for.

    Subclasses know a kind of file: they override `load(path)` (or, as in ROS 2,
    `_get_launch_description(location)`) and name their `method`.
    """

    method = "unspecified mechanism from a script"
    """How the description is produced ("interpreted python launch file", ...)."""

    def __init__(
        self,
        launch_description: LaunchDescription | None = None,
        location: SomeSubstitutionsType = NO_LOCATION,
        method: str | None = None,
    ) -> None:
        self.__description = launch_description
        self.__location_subs = normalize_to_list_of_substitutions(location)
        self.__expanded: str | None = None
        # What a context-free load (introspection) found, keyed by the location it evaluated.
        self.__loaded_without_context: tuple[str, LaunchDescription] | None = None
        if method is not None:
            self.method = method

    @property
    def location(self) -> str:
        """Return the evaluated location once loaded, before that its unevaluated description."""
        if self.__expanded is not None:
            return self.__expanded
        plain = plain_text(self.__location_subs)
        return plain if plain is not None else describe_substitutions(self.__location_subs)

    @property
    def has_file(self) -> bool:
        """Return whether the description comes from a location (not given as an object)."""
        return self.location != NO_LOCATION

    def describe(self) -> str:
        """Return the source's kind and location, unevaluated."""
        return f"{type(self).__name__}({describe_substitutions(self.__location_subs)})"

    def try_get_launch_description_without_context(self) -> LaunchDescription | None:
        """Return the description if it can be had without a launch running, else None.

        The location is evaluated in an empty context: one that needs launch configurations
        cannot be, and neither can a file that does not load; both are left to the run.
        """
        if self.__description is not None:
            return self.__description
        from ar4sim.launch.launch_context import LaunchContext

        try:
            expanded = perform_substitutions(LaunchContext(), self.__location_subs)
            if (
                self.__loaded_without_context is None
                or self.__loaded_without_context[0] != expanded
            ):
                self.__loaded_without_context = (expanded, self._get_launch_description(expanded))
        except Exception as exc:
            logging.getLogger("launch").debug(
                f"cannot load {self.describe()} without a context: {type(exc).__name__}: {exc}"
            )
            return None
        return self.__loaded_without_context[1]

    def get_launch_description(self, context: LaunchContext) -> LaunchDescription:
        """Return the description, loading it from the evaluated location on first use."""
        if self.__expanded is None:
            self.__expanded = perform_substitutions(context, self.__location_subs)
        if self.__description is None:
            early = self.__loaded_without_context
            if early is not None and early[0] == self.__expanded:
                self.__description = early[1]
            else:
                self.__description = self._get_launch_description(self.__expanded)
        return self.__description

    def _get_launch_description(self, location: str) -> LaunchDescription:
        """Load the description at `location` (the ROS 2 name of `load`)."""
        return self.load(location)

    def load(self, path: str) -> LaunchDescription:
        """Load the description at `path` (subclasses know the file kinds)."""
        raise RuntimeError(
            f"{type(self).__name__}.get_launch_description() called without a launch "
            f"description set, and it cannot load files (location: {path}); give it a "
            "LaunchDescription, or use PythonLaunchDescriptionSource / AnyLaunchDescriptionSource"
        )
