"""Node parameters the way launch_ros hands them over: evaluated, typed, written to YAML files."""

from __future__ import annotations

import os
import tempfile
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

from ar4sim.launch.errors import LaunchError
from ar4sim.launch.substitution import Substitution
from ar4sim.launch.utilities.normalize_to_list_of_substitutions import (
    normalize_to_list_of_substitutions,
)
from ar4sim.launch.utilities.perform_substitutions import perform_substitutions

if TYPE_CHECKING:
    from ar4sim.launch.launch_context import LaunchContext


def _is_substitution_text(value: Any) -> bool:
    if isinstance(value, Substitution):
        return True
    return isinstance(value, list | tuple) and any(isinstance(v, Substitution) for v in value)


def yaml_typed(text: str) -> Any:
    """Return `text` read as a YAML scalar (true → True, 2 → 2), or the text itself."""
    import yaml

    try:
        value = yaml.safe_load(text)
    except yaml.YAMLError:
        return text
    if value is None:
        return ""
    if isinstance(value, bool | int | float):
        return value
    if isinstance(value, list) and all(isinstance(v, bool | int | float | str) for v in value):
        return value
    return text


def evaluate_parameter_value(context: LaunchContext, value: Any, name: str) -> Any:
    """Return the value of parameter `name`: substitutions evaluated, then typed like launch_ros."""
    from ar4sim.launch.launch_ros.parameter_descriptions.parameter_value import ParameterValue

    if isinstance(value, ParameterValue):
        return value.evaluate(context)
    if isinstance(value, bool | int | float):
        return value
    if isinstance(value, str):
        return yaml_typed(value)
    if _is_substitution_text(value):
        subs = normalize_to_list_of_substitutions(value)
        return yaml_typed(perform_substitutions(context, subs))
    if isinstance(value, list | tuple):
        return [evaluate_parameter_value(context, item, name) for item in value]
    if isinstance(value, Mapping):
        return evaluate_parameter_dict(context, value)
    raise LaunchError(
        f"parameter '{name}' has a value of type {type(value).__name__} ({value!r}); valid: "
        "text, substitutions, bool, int, float, lists of those, ParameterValue, dicts"
    )


def evaluate_parameter_dict(context: LaunchContext, params: Mapping[Any, Any]) -> dict[str, Any]:
    """Return `params` with names and values evaluated (names may be substitutions too)."""
    result: dict[str, Any] = {}
    for key, value in params.items():
        name = (
            key
            if isinstance(key, str)
            else perform_substitutions(context, normalize_to_list_of_substitutions(key))
        )
        result[name] = evaluate_parameter_value(context, value, name)
    return result


def write_params_file(node_key: str, params: Mapping[str, Any]) -> str:
    """Write `{node_key: {ros__parameters: params}}` to a new temporary file; return its path."""
    import yaml

    return write_temporary_params(
        yaml.safe_dump({node_key: {"ros__parameters": dict(params)}}, default_flow_style=False)
    )


def write_temporary_params(text: str) -> str:
    """Write parameters YAML `text` to a new `launch_params_*.yaml`; return its path.

    The file lives as long as the launch: in a launch, `tempfile`'s folder is the run's scratch
    folder, removed when the run ends.
    """
    handle = tempfile.NamedTemporaryFile(
        "w", prefix="launch_params_", suffix=".yaml", delete=False, encoding="utf-8"
    )
    with handle:
        handle.write(text)
    return handle.name


def params_file_path(context: LaunchContext, value: Any) -> str:
    """Return the evaluated path of a parameters file given as text or substitutions."""
    path = perform_substitutions(
        context,
        normalize_to_list_of_substitutions(
            os.fspath(value) if isinstance(value, os.PathLike) else value
        ),
    )
    return path
