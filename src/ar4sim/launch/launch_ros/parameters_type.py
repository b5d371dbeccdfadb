"""Types of node parameters: as a launch file gives them, normalized, and evaluated."""

from __future__ import annotations

import pathlib
from collections.abc import Mapping, Sequence
from typing import Any, Union

from ar4sim.launch.launch_ros.parameter_descriptions import Parameter as ParameterDescription
from ar4sim.launch.launch_ros.parameter_descriptions import ParameterFile
from ar4sim.launch.launch_ros.parameter_descriptions import (
    ParameterValue as ParameterValueDescription,
)
from ar4sim.launch.some_substitutions_type import (
    SomeSubstitutionsType,
    SomeSubstitutionsType_types_tuple,
)
from ar4sim.launch.substitution import Substitution

_SingleValueType_types_tuple = (str, int, float, bool)
_SingleValueType = Union[str, int, float, bool]  # noqa: UP007 - a runtime alias users import
_MultiValueType = Union[  # noqa: UP007
    Sequence[str], Sequence[int], Sequence[float], Sequence[bool], bytes
]

SomeParameterFile = Union[SomeSubstitutionsType, pathlib.Path, ParameterFile]  # noqa: UP007
SomeParameterName = Sequence[Union[Substitution, str]]  # noqa: UP007
SomeParameterValue = Union[  # noqa: UP007
    ParameterValueDescription,
    SomeSubstitutionsType,
    Sequence[SomeSubstitutionsType],
    _SingleValueType,
    _MultiValueType,
]
SomeParameterValue_types_tuple = (
    *SomeSubstitutionsType_types_tuple,
    *_SingleValueType_types_tuple,
    bytes,
)
SomeParametersDict = Mapping[Any, Any]
"""A dict of parameters: names (text or substitutions) to values or nested dicts."""
SomeParameters = Sequence[Union[SomeParameterFile, ParameterDescription, SomeParametersDict]]  # noqa: UP007

ParameterName = Sequence[Substitution]
ParameterValue = Union[  # noqa: UP007
    Sequence[Substitution],
    Sequence[Sequence[Substitution]],
    _SingleValueType,
    _MultiValueType,
    ParameterValueDescription,
]
ParametersDict = dict[tuple[Substitution, ...], ParameterValue]
Parameters = Sequence[Union[ParameterFile, ParametersDict, ParameterDescription]]  # noqa: UP007

EvaluatedParameterValue = Union[_SingleValueType, _MultiValueType]  # noqa: UP007
EvaluatedParameters = Sequence[
    Union[pathlib.Path, ParameterDescription, dict[str, EvaluatedParameterValue]]  # noqa: UP007
]

__all__ = [
    "EvaluatedParameterValue",
    "EvaluatedParameters",
    "ParameterFile",
    "ParameterName",
    "ParameterValue",
    "Parameters",
    "ParametersDict",
    "SomeParameterFile",
    "SomeParameterName",
    "SomeParameterValue",
    "SomeParameterValue_types_tuple",
    "SomeParameters",
    "SomeParametersDict",
]
