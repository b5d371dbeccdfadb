"""`$(exec-in-pkg exe pkg)`: the path of executable `exe` in `<prefix of pkg>/lib/<pkg>`."""

from __future__ import annotations

import os
import shutil
from collections.abc import Sequence
from typing import TYPE_CHECKING

from ar4sim.launch.errors import SubstitutionFailure
from ar4sim.launch.frontend.expose import expose_substitution
from ar4sim.launch.launch_ros.substitutions.find_package import FindPackagePrefix
from ar4sim.launch.substitution import Substitution
from ar4sim.launch.utilities.normalize_to_list_of_substitutions import (
    describe_substitutions,
    normalize_to_list_of_substitutions,
)
from ar4sim.launch.utilities.perform_substitutions import perform_substitutions

if TYPE_CHECKING:
    from ar4sim.launch.launch_context import LaunchContext
    from ar4sim.launch.some_substitutions_type import SomeSubstitutionsType


@expose_substitution("exec-in-pkg")
class ExecutableInPackage(FindPackagePrefix):
    """The file of `executable` under `lib/<package>` of the package's install prefix.

    ar4sim's registered executables are Python functions with no file there: for them this
    fails, naming the package's registered executables (a Node runs those by name).
    """

    tag = "exec-in-pkg"

    def __init__(self, executable: SomeSubstitutionsType, package: SomeSubstitutionsType) -> None:
        super().__init__(package)
        self.__executable = normalize_to_list_of_substitutions(executable)

    @classmethod
    def parse(cls, data: Sequence[Sequence[Substitution]]) -> ExecutableInPackage:
        """Build from `$(exec-in-pkg executable package)`."""
        if len(data) != 2:
            raise ValueError(
                f"$(exec-in-pkg) takes an executable and a package, got {len(data)} argument(s)"
            )
        return cls(list(data[0]), list(data[1]))

    @property
    def executable(self) -> list[Substitution]:
        """Return the executable name, as substitutions."""
        return self.__executable

    def describe(self) -> str:
        """Return `ExecInPkg(pkg=…, exec=…)`."""
        return (
            f"ExecInPkg(pkg={describe_substitutions(self.package)}, "
            f"exec={describe_substitutions(self.__executable)})"
        )

    def perform(self, context: LaunchContext) -> str:
        """Return the executable's path; SubstitutionFailure when the folder or file is missing."""
        executable = perform_substitutions(context, self.__executable)
        package = perform_substitutions(context, self.package)
        libexec = os.path.join(super().perform(context), "lib", package)
        if not os.path.isdir(libexec):
            raise SubstitutionFailure(
                f"package '{package}' has no folder '{libexec}' for executables"
                + _registered_note(context, package)
            )
        found = shutil.which(executable, path=libexec)
        if found is None:
            raise SubstitutionFailure(
                f"executable '{executable}' not found in '{libexec}'"
                + _registered_note(context, package)
            )
        return found


def _registered_note(context: LaunchContext, package: str) -> str:
    runtime = getattr(context, "runtime", None)
    names = runtime.registry.executables(package) if runtime is not None else []
    if not names:
        return ""
    return (
        f"; '{package}' has registered executables ({', '.join(names)}), which run by name "
        "from a Node and have no file"
    )
