"""ParameterBuilder: parameters gathered from one package's share folder into a dict."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from ament_index_python.packages import get_package_share_directory
from launch_param_builder.utils import ParameterValueType, load_file, load_xacro, load_yaml


class ParameterBuilder:
    """Collect parameters from files under the share folder of `package_name`; chainable."""

    def __init__(self, package_name: str) -> None:
        self._package_path = Path(get_package_share_directory(package_name))
        self._parameters: dict[str, Any] = {}

    def yaml(self, file_path: str, parameter_namespace: str | None = None) -> ParameterBuilder:
        """Merge the YAML file `file_path` (relative to the share folder), under a namespace."""
        loaded = load_yaml(self._package_path / file_path) or {}
        if parameter_namespace:
            self._parameters.setdefault(parameter_namespace, {}).update(loaded)
        else:
            self._parameters.update(loaded)
        return self

    def file_parameter(self, parameter_name: str, file_path: str) -> ParameterBuilder:
        """Set `parameter_name` to the text of `file_path` (deprecated upstream; use yaml)."""
        self._parameters[parameter_name] = load_file(self._package_path / file_path)
        return self

    def xacro_parameter(
        self, parameter_name: str, file_path: str, mappings: dict[str, str] | None = None
    ) -> ParameterBuilder:
        """Set `parameter_name` to what xacro makes of `file_path` with `mappings`."""
        self._parameters[parameter_name] = load_xacro(self._package_path / file_path, mappings)
        return self

    def parameter(
        self, parameter_name: str, parameter_value: ParameterValueType
    ) -> ParameterBuilder:
        """Set `parameter_name` to `parameter_value`."""
        self._parameters[parameter_name] = parameter_value
        return self

    def path_parameter(self, parameter_name: str, file_path: str) -> ParameterBuilder:
        """Set `parameter_name` to the absolute path of `file_path` in the share folder."""
        self._parameters[parameter_name] = str(self._package_path / file_path)
        return self

    def to_dict(self) -> dict[str, Any]:
        """Return the parameters gathered so far (the builder's own dict, as upstream)."""
        return self._parameters
