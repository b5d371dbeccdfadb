"""Load a Python launch file and call its generate_launch_description()."""

from __future__ import annotations

import importlib.util
import os
from types import ModuleType
from typing import TYPE_CHECKING

from ar4sim.launch.compat_aliases import ros_launch_aliases
from ar4sim.launch.errors import InvalidLaunchFileError, LaunchError, LaunchFileNotFoundError

if TYPE_CHECKING:
    from ar4sim.launch.launch_description import LaunchDescription


class InvalidPythonLaunchFileError(InvalidLaunchFileError):
    """A Python file loaded, but is no launch file.

    It has no generate_launch_description(), or that gave back something other than a
    LaunchDescription.
    """


class LaunchFileRaisedError(InvalidLaunchFileError):
    """The user's launch file raised; `__cause__` holds the original exception and traceback."""

    def __init__(self, path: str, when: str, cause: BaseException) -> None:
        self.path = path
        super().__init__(f"{path}: {when} raised {type(cause).__name__}: {cause}")


def _check_file(path: str) -> None:
    if not os.path.isfile(path):
        raise LaunchFileNotFoundError(f"launch file not found: {path}")


def load_python_launch_file_as_module(python_launch_file_path: str) -> ModuleType:
    """Execute the file as a module, with `launch` and friends resolving to ar4sim."""
    path = os.path.abspath(python_launch_file_path)
    _check_file(path)
    name = "ar4sim_launch_file_" + "".join(
        c if c.isalnum() else "_" for c in os.path.basename(path)
    )
    spec = importlib.util.spec_from_file_location(name, path)
    if spec is None or spec.loader is None:
        raise InvalidLaunchFileError(f"{path}: cannot be loaded as Python")
    module = importlib.util.module_from_spec(spec)
    with ros_launch_aliases():
        try:
            spec.loader.exec_module(module)
        except LaunchError:
            raise
        except Exception as exc:
            raise LaunchFileRaisedError(path, "loading it", exc) from exc
    return module


def get_launch_description_from_python_launch_file(
    python_launch_file_path: str,
) -> LaunchDescription:
    """Return what the file's generate_launch_description() returns (it must be a description)."""
    from ar4sim.launch.launch_description import LaunchDescription

    path = os.path.abspath(python_launch_file_path)
    module = load_python_launch_file_as_module(path)
    generate = getattr(module, "generate_launch_description", None)
    if not callable(generate):
        raise InvalidPythonLaunchFileError(
            f"launch file at '{path}' does not contain the required function "
            "'generate_launch_description()'"
        )
    with ros_launch_aliases():
        try:
            description = generate()
        except LaunchError:
            raise
        except Exception as exc:
            raise LaunchFileRaisedError(path, "generate_launch_description()", exc) from exc
    if not isinstance(description, LaunchDescription):
        raise InvalidPythonLaunchFileError(
            f"{path}: generate_launch_description() returned {type(description).__name__}, "
            "not a LaunchDescription"
        )
    return description
