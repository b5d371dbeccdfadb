"""Node parameters as given in a launch file, normalized to files, descriptions and dicts.

A normalized dict maps a name (a tuple of substitutions; nested dicts flattened with '.') to
a value that `evaluate_parameters` can read later: a plain scalar or bytes, a typed tuple, a
tuple of substitutions (one text, read as YAML), a tuple of such tuples (a list of texts),
or a ParameterValue.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import yaml

from ar4sim.launch.launch_ros.parameter_descriptions import Parameter as ParameterDescription
from ar4sim.launch.launch_ros.parameter_descriptions import ParameterFile
from ar4sim.launch.launch_ros.parameter_descriptions import (
    ParameterValue as ParameterValueDescription,
)
from ar4sim.launch.launch_ros.parameters_type import Parameters, ParametersDict
from ar4sim.launch.substitution import Substitution
from ar4sim.launch.substitutions.text_substitution import TextSubstitution
from ar4sim.launch.utilities.normalize_to_list_of_substitutions import (
    normalize_to_list_of_substitutions,
)


def _quoted(value: Any) -> str:
    """Return `value` as YAML text that reads back as exactly `value` (a str stays a str)."""
    return yaml.safe_dump(value)


def _kind(item: Any) -> type:
    if isinstance(item, Substitution):
        return Substitution
    for kind in (str, bool, int, float):  # bool before int: True is an int too
        if isinstance(item, kind):
            return kind
    if isinstance(item, Sequence):
        return tuple
    raise TypeError(
        f"a parameter list holds text, bool, int, float or substitutions; got {item!r} "
        f"of type {type(item).__name__}"
    )


def _normalize_list(value: Sequence[Any]) -> tuple[Any, ...]:
    """Return a list value in one uniform normalized form (see the module's text)."""
    kinds = {_kind(item) for item in value}
    if kinds == {int}:
        return tuple(int(item) for item in value)
    if kinds in ({float}, {int, float}):
        return tuple(float(item) for item in value)
    if kinds == {bool}:
        return tuple(bool(item) for item in value)
    if Substitution in kinds and kinds <= {str, Substitution}:
        # Text and substitutions side by side make one text, as in a command line.
        return tuple(normalize_to_list_of_substitutions(value))
    # Anything else is a list of texts: each item its own substitutions; plain items are quoted
    # so that evaluation reads them back as they were, and a mix of types fails there.
    return tuple(
        tuple(
            normalize_to_list_of_substitutions(
                _quoted(item) if isinstance(item, str | bool | int | float) else item
            )
        )
        for item in value
    )


def normalize_parameter_dict(
    parameters: Mapping[Any, Any], *, _prefix: Sequence[Substitution] | None = None
) -> ParametersDict:
    """Return `parameters` normalized: names as substitution tuples, nested dicts flattened."""
    if not isinstance(parameters, Mapping):
        raise TypeError(f"expected a dict of parameters, got {parameters!r}")
    normalized: ParametersDict = {}
    for key, value in parameters.items():
        name = normalize_to_list_of_substitutions(key)
        if _prefix:
            name = [*_prefix, TextSubstitution(text="."), *name]
        if isinstance(value, Mapping):
            normalized.update(normalize_parameter_dict(value, _prefix=name))
        elif isinstance(value, ParameterValueDescription):
            normalized[tuple(name)] = value
        elif isinstance(value, str):
            normalized[tuple(name)] = tuple(normalize_to_list_of_substitutions(_quoted(value)))
        elif isinstance(value, Substitution):
            normalized[tuple(name)] = (value,)
        elif isinstance(value, bool | int | float | bytes):
            normalized[tuple(name)] = value
        elif isinstance(value, Sequence):
            normalized[tuple(name)] = _normalize_list(value)
        else:
            raise TypeError(
                f"parameter value {value!r} of type {type(value).__name__} is not valid; valid: "
                "text, bool, int, float, bytes, substitutions, lists, dicts, ParameterValue"
            )
    return normalized


def normalize_parameters(parameters: Sequence[Any]) -> Parameters:
    """Return each entry normalized: dicts (see above), descriptions, and files (paths).

    Raises TypeError when `parameters` is not a list (a dict or text given alone).
    """
    if isinstance(parameters, str | Mapping) or not isinstance(parameters, Sequence):
        raise TypeError(
            f"expected a list of parameters (dicts, files, Parameter), got {parameters!r}"
        )
    normalized: list[Any] = []
    for entry in parameters:
        if isinstance(entry, Mapping):
            normalized.append(normalize_parameter_dict(entry))
        elif isinstance(entry, ParameterDescription | ParameterFile):
            normalized.append(entry)
        else:
            normalized.append(ParameterFile(entry))
    return tuple(normalized)
