"""Normalized node parameters evaluated in a launch context: file paths and name/value dicts."""

from __future__ import annotations

import pathlib
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

import yaml

from ar4sim.launch.launch_ros.parameter_descriptions import Parameter as ParameterDescription
from ar4sim.launch.launch_ros.parameter_descriptions import ParameterFile
from ar4sim.launch.launch_ros.parameter_descriptions import (
    ParameterValue as ParameterValueDescription,
)
from ar4sim.launch.substitution import Substitution
from ar4sim.launch.utilities.perform_substitutions import perform_substitutions

if TYPE_CHECKING:
    from ar4sim.launch.launch_context import LaunchContext
    from ar4sim.launch.launch_ros.parameters_type import (
        EvaluatedParameters,
        EvaluatedParameterValue,
        Parameters,
    )

_AS_STR = (
    "If the parameter is meant to be a string, try wrapping it in "
    "launch_ros.parameter_descriptions.ParameterValue(value, value_type=str)"
)


def _uniform(items: Sequence[Any], name: str) -> tuple[Any, ...]:
    """Return `items` as a tuple; TypeError unless non-empty and of one of bool/int/float/str."""
    kinds = {type(item) for item in items}
    if len(kinds) != 1 or not kinds <= {bool, int, float, str}:
        raise TypeError(
            "Expected a non-empty sequence, with items of uniform type. Allowed sequence item "
            f"types are bool, int, float, str. Got {list(items)!r} for '{name}'"
        )
    return tuple(items)


def _read_yaml(text: str, name: str) -> Any:
    try:
        # Empty text reads as YAML null; a parameter gets the empty string instead.
        return yaml.safe_load(text) if text else ""
    except yaml.YAMLError:
        raise TypeError(
            f"Unable to parse the value of parameter '{name}' as yaml ({text!r}). {_AS_STR}"
        ) from None


def _evaluate_value(context: LaunchContext, value: Any, name: str) -> EvaluatedParameterValue:
    if isinstance(value, ParameterValueDescription):
        return value.evaluate(context)
    if isinstance(value, bool | int | float | str | bytes):
        return value
    if not isinstance(value, tuple) or not value:
        raise TypeError(f"parameter '{name}' was not normalized: {value!r}")
    if isinstance(value[0], Substitution):
        loaded = _read_yaml(perform_substitutions(context, list(value)), name)
        if isinstance(loaded, bool | int | float | str | bytes):
            return loaded
        if isinstance(loaded, list):
            return _uniform(loaded, name)
        raise TypeError(
            "Allowed value types are bytes, bool, int, float, str, Sequence[bool], "
            f"Sequence[int], Sequence[float], Sequence[str]. Got {type(loaded)} for '{name}'. "
            f"{_AS_STR}"
        )
    if isinstance(value[0], Sequence) and not isinstance(value[0], str):
        # A list of texts, each read as YAML: the items must come out of one type.
        texts = [perform_substitutions(context, list(item)) for item in value]
        return _uniform([_read_yaml(text, name) for text in texts], name)
    return _uniform(list(value), name)


def evaluate_parameter_dict(
    context: LaunchContext, parameters: Mapping[Any, Any]
) -> dict[str, EvaluatedParameterValue]:
    """Return a normalized parameters dict evaluated: names as text, values typed."""
    if not isinstance(parameters, Mapping):
        raise TypeError(f"expected a normalized dict of parameters, got {parameters!r}")
    evaluated: dict[str, EvaluatedParameterValue] = {}
    for key, value in parameters.items():
        if not isinstance(key, tuple):
            raise TypeError(f"expected a parameter name as a tuple of substitutions, got {key!r}")
        name = perform_substitutions(context, list(key))
        evaluated[name] = _evaluate_value(context, value, name)
    return evaluated


def evaluate_parameters(context: LaunchContext, parameters: Parameters) -> EvaluatedParameters:
    """Return normalized `parameters` evaluated: files as paths, dicts evaluated.

    A Parameter description is passed on as it is (it is evaluated where it is applied).
    """
    output: list[Any] = []
    for entry in parameters:
        if isinstance(entry, ParameterFile):
            output.append(pathlib.Path(entry.evaluate(context)))
        elif isinstance(entry, ParameterDescription):
            output.append(entry)
        elif isinstance(entry, Mapping):
            output.append(evaluate_parameter_dict(context, entry))
        else:
            raise TypeError(f"parameters entry {entry!r} was not normalized")
    return tuple(output)
