"""Readers of the files a ParameterBuilder gathers: text, YAML and xacro, by path."""

from __future__ import annotations

from pathlib import Path
from typing import Any, Union

from ament_index_python.packages import get_package_share_directory

ParameterValueType = Union[str, int, float, bool, list[str], list[int], list[float],  # noqa: UP007
                           list[bool], bytes]
"""What one ROS parameter can hold."""


class ParameterBuilderFileNotFoundError(KeyError):
    """A file named to a ParameterBuilder does not exist (a KeyError, as upstream raises)."""


def _existing(file_path: Path | str) -> Path:
    path = Path(file_path)
    if not path.exists():
        raise ParameterBuilderFileNotFoundError(f"File {path} doesn't exist")
    return path


def load_file(file_path: Path | str) -> str:
    """Return the text of `file_path`; raise ParameterBuilderFileNotFoundError if it is absent."""
    return _existing(file_path).read_text(encoding="utf-8")


def load_yaml(file_path: Path | str) -> Any:
    """Return the YAML document of `file_path` (PyYAML's full loader, as upstream uses)."""
    import yaml

    with open(_existing(file_path), encoding="utf-8") as handle:
        return yaml.load(handle, Loader=yaml.FullLoader)


def load_xacro(file_path: Path | str, mappings: dict[str, str] | None = None) -> str:
    """Return the XML xacro makes of `file_path` with the `name:=value` `mappings`."""
    import xacro

    document = xacro.process_file(str(_existing(file_path)), mappings=mappings or {})
    return str(document.toxml())


def get_path(package_name: str, file_path: str) -> str:
    """Return the path of `file_path` inside the share folder of `package_name`."""
    return str(Path(get_package_share_directory(package_name)) / file_path)
