"""`$(find-pkg-prefix pkg)` and `$(find-pkg-share pkg)`: package folders from ar4sim's index.

Both look in AMENT_PREFIX_PATH first, then at ar4sim's own packages (`ar4sim.packages.index`).
"""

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
    from typing import Self

    from ar4sim.launch.launch_context import LaunchContext
    from ar4sim.launch.some_substitutions_type import SomeSubstitutionsType


class FindPackage(Substitution):
    """A folder of `package`; subclasses say which one in `find`."""

    tag = "find-pkg"
    """The markup name, for messages."""

    def __init__(self, package: SomeSubstitutionsType) -> None:
        super().__init__()
        self.__package = normalize_to_list_of_substitutions(package)

    @classmethod
    def parse(cls, data: Sequence[Sequence[Substitution]]) -> Self:
        """Build from `$(find-pkg-… pkg)`."""
        if len(data) != 1:
            raise ValueError(f"$({cls.tag}) takes exactly one package name, got {len(data)}")
        return cls(list(data[0]))

    @property
    def package(self) -> list[Substitution]:
        """Return the package name, as substitutions."""
        return self.__package

    def find(self, package_name: str, context: LaunchContext) -> str:
        """Return the folder of `package_name` (PackageNotFoundError when there is none)."""
        raise NotImplementedError(f"{type(self).__name__} does not say which folder it finds")

    def describe(self) -> str:
        """Return `FindPackage…(pkg)`."""
        return f"{type(self).__name__}({describe_substitutions(self.__package)})"

    def perform(self, context: LaunchContext) -> str:
        """Return the folder; raise SubstitutionFailure naming the prefixes searched."""
        from ar4sim.packages.index import PackageNotFoundError

        name = perform_substitutions(context, self.__package)
        try:
            return self.find(name, context)
        except PackageNotFoundError as exc:
            raise SubstitutionFailure(str(exc)) from exc


@expose_substitution("find-pkg-prefix")
class FindPackagePrefix(FindPackage):
    """The install prefix of `package`."""

    tag = "find-pkg-prefix"

    def find(self, package_name: str, context: LaunchContext) -> str:
        """Return the prefix."""
        from ar4sim.packages.index import get_package_prefix

        return str(get_package_prefix(package_name, context.environment))


@expose_substitution("find-pkg-share")
class FindPackageShare(FindPackage):
    """The share folder of `package`."""

    tag = "find-pkg-share"

    def find(self, package_name: str, context: LaunchContext) -> str:
        """Return the share folder."""
        from ar4sim.packages.index import get_package_share_directory

        return str(get_package_share_directory(package_name, context.environment))
