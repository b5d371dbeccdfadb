"""`$(find-pkg-share pkg)`: the share folder of a package, from ar4sim's package index."""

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


@expose_substitution("find-pkg-share")
class FindPackageShare(Substitution):
    """The share folder of `package` (AMENT_PREFIX_PATH first, then ar4sim's own packages)."""

    def __init__(self, package: SomeSubstitutionsType) -> None:
        super().__init__()
        self.__package = normalize_to_list_of_substitutions(package)

    @classmethod
    def parse(cls, data: Sequence[Sequence[Substitution]]) -> FindPackageShare:
        """Build from `$(find-pkg-share pkg)`."""
        if len(data) != 1:
            raise ValueError("$(find-pkg-share) takes exactly one package name")
        return cls(list(data[0]))

    @property
    def package(self) -> list[Substitution]:
        """Return the package name, as substitutions."""
        return self.__package

    def describe(self) -> str:
        """Return `FindPackageShare(pkg)`."""
        return f"FindPackageShare({describe_substitutions(self.__package)})"

    def perform(self, context: LaunchContext) -> str:
        """Return the folder; raise SubstitutionFailure naming the prefixes searched."""
        from ar4sim.packages.index import PackageNotFoundError, get_package_share_directory

        name = perform_substitutions(context, self.__package)
        try:
            return str(get_package_share_directory(name, context.environment))
        except PackageNotFoundError as exc:
            raise SubstitutionFailure(str(exc)) from exc
