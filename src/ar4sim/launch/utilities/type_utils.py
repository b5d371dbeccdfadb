"""Typed values from text: the scalar and list types launch arguments and parameters may have.

Values that are given as text (launch arguments, markup attributes) are read with YAML rules,
as ROS 2 does: '1' is an int, '1.' a float, 'on' a bool, '[a, b]' a list of strings. A value
may also be a substitution (or a list mixing plain values and substitutions), normalized once
with `normalize_typed_substitution` and evaluated and coerced later, when the launch runs, with
`perform_typed_substitution`.
"""

from __future__ import annotations

from collections.abc import Collection, Iterable, Sequence
from typing import TYPE_CHECKING, Any, List, Union, cast  # noqa: UP035 - see ListTypesTuple

import yaml

from ar4sim.launch.substitution import Substitution
from ar4sim.launch.utilities.ensure_argument_type_impl import ensure_argument_type
from ar4sim.launch.utilities.normalize_to_list_of_substitutions import (
    normalize_to_list_of_substitutions,
)
from ar4sim.launch.utilities.perform_substitutions import perform_substitutions

if TYPE_CHECKING:
    from ar4sim.launch.launch_context import LaunchContext
    from ar4sim.launch.some_substitutions_type import SomeSubstitutionsType

ScalarTypesTuple = (int, float, bool, str)
"""The scalar types a typed value may have."""

# typing.List, not list: these are the spellings launch's users pass (and compare against)
ListTypesTuple = (List[int], List[float], List[bool], List[str])  # noqa: UP006
"""The uniform list types a typed value may have."""

AllowedTypesTuple = ScalarTypesTuple + ListTypesTuple
"""Every type a typed value may have."""

ScalarTypesType = type[Union[int, float, bool, str]]  # noqa: UP007
ListTypesType = type[Union[List[int], List[float], List[bool], List[str]]]  # noqa: UP006, UP007
AllowedTypesType = Union[ScalarTypesType, ListTypesType]  # noqa: UP007

ScalarValueType = Union[int, float, bool, str]  # noqa: UP007
ListValueType = Union[List[int], List[float], List[bool], List[str]]  # noqa: UP006, UP007
SequenceValueType = Union[  # noqa: UP007
    Sequence[int], Sequence[float], Sequence[bool], Sequence[str]
]
AllowedValueType = Union[ScalarValueType, SequenceValueType]  # noqa: UP007

SomeScalarType = Union["SomeSubstitutionsType", ScalarValueType]  # noqa: UP007
"""A scalar, or substitutions that evaluate to one."""
SomeSequenceType = Sequence[Union[ScalarValueType, "SomeSubstitutionsType"]]  # noqa: UP007
"""A list whose items are scalars or substitutions."""
SomeValueType = Union[SomeScalarType, SomeSequenceType]  # noqa: UP007

NormalizedScalarType = Union[List[Substitution], ScalarValueType]  # noqa: UP006, UP007
NormalizedSequenceType = List[Union[ScalarValueType, List[Substitution]]]  # noqa: UP006, UP007
NormalizedValueType = Union[NormalizedScalarType, NormalizedSequenceType]  # noqa: UP007
"""What `normalize_typed_substitution` returns: plain values with substitutions as lists."""

StrSomeScalarType = SomeScalarType
StrSomeSequenceType = Sequence[ScalarValueType]
StrSomeValueType = Union[StrSomeScalarType, StrSomeSequenceType]  # noqa: UP007
"""A coerced value; with `can_be_str`, text that did not coerce stays text."""

_ALLOWED_NAMES = "int, float, bool, str, List[int], List[float], List[bool], List[str]"


def is_typing_list(data_type: Any) -> bool:
    """Return True for `typing.List` and its subscriptions such as `List[int]`."""
    if data_type is List:  # noqa: UP006
        return True
    return getattr(data_type, "__origin__", None) is list and hasattr(data_type, "__args__")


def is_valid_scalar_type(data_type: Any) -> bool:
    """Return True when `data_type` is one of int, float, bool, str."""
    return any(data_type is scalar for scalar in ScalarTypesTuple)


def extract_type(data_type: Any) -> tuple[ScalarTypesType, bool]:
    """Return (scalar type, is_list): `List[int]` gives (int, True), `bool` (bool, False)."""
    scalar, is_list = data_type, False
    args = getattr(data_type, "__args__", None)
    if is_typing_list(data_type) and args:
        scalar, is_list = args[0], True
    if not is_valid_scalar_type(scalar):
        raise ValueError(f"Unrecognized data type: {data_type}; valid: {_ALLOWED_NAMES}")
    return cast("ScalarTypesType", scalar), is_list


def is_instance_of_valid_type(value: Any, *, can_be_str: bool = False) -> bool:
    """Return True for a scalar, or a uniform list of scalars (with text too, if `can_be_str`).

    An empty list is valid; the type of a list is that of its first item that is not text.
    """
    if not isinstance(value, list):
        return isinstance(value, ScalarTypesTuple)
    member = next((type(item) for item in value if type(item) is not str), str)
    if not is_valid_scalar_type(member):
        return False
    accepted = (member, str) if can_be_str else (member,)
    return all(isinstance(item, accepted) for item in value)


def is_instance_of(
    value: Any, data_type: AllowedTypesType | None = None, *, can_be_str: bool = False
) -> bool:
    """Return True when `value` is a `data_type` (any allowed type when None).

    With `can_be_str`, text is accepted in place of a scalar (markup values that hold
    substitutions). Raises ValueError when `data_type` is not an allowed type.
    """
    if data_type is None:
        return is_instance_of_valid_type(value, can_be_str=can_be_str)
    scalar, is_list = extract_type(data_type)
    accepted: tuple[type, ...] = (str, scalar) if can_be_str else (scalar,)
    if not is_list:
        return isinstance(value, accepted)
    return isinstance(value, list) and all(isinstance(item, accepted) for item in value)


def _load_yaml(value: str, can_be_str: bool, failure: str) -> Any:
    """Return `value` read as YAML, when the result is an allowed value."""
    if not value:
        return value  # empty text stays empty text: YAML would make it None
    try:
        loaded = yaml.safe_load(value)
    except yaml.YAMLError as exc:
        if can_be_str:
            return value
        raise ValueError(f"{failure}: it is not valid YAML ({exc})") from exc
    if not is_instance_of_valid_type(loaded, can_be_str=can_be_str):
        raise ValueError(f"{failure}: YAML reads it as a {type(loaded).__name__}, not allowed")
    return loaded


def coerce_to_type(
    value: str, data_type: AllowedTypesType | None = None, *, can_be_str: bool = False
) -> StrSomeValueType:
    """Return text `value` as a `data_type`; with None, as whatever YAML reads it as.

    int and float use Python's own parsing; bool accepts YAML booleans and '1'/'0'; lists are
    YAML lists whose items must all be of the list's type. With `can_be_str`, text that does
    not coerce is returned as it is (and kept as list items). Raises ValueError when `value`
    does not coerce, TypeError when it is not text.
    """
    ensure_argument_type(value, str, "value", "coerce_to_type")
    if data_type is None:
        return cast("StrSomeValueType", _load_yaml(value, can_be_str, f"cannot read '{value}'"))
    scalar, is_list = extract_type(data_type)
    accepted: tuple[type, ...] = (str, scalar) if can_be_str else (scalar,)
    if is_list:
        failure = f"cannot read '{value}' as a list of {scalar.__name__}"
        loaded = _load_yaml(value, can_be_str, failure)
        if not isinstance(loaded, list) or not all(isinstance(x, accepted) for x in loaded):
            raise ValueError(f"{failure}, e.g. [1, 2]; it reads as {loaded!r}")
        return cast("StrSomeValueType", loaded)
    if scalar is str:
        return value
    if scalar is int or scalar is float:
        try:
            return scalar(value)
        except ValueError:
            if can_be_str:
                return value
            raise ValueError(f"cannot read '{value}' as {scalar.__name__}") from None
    # bool: YAML's words (true, on, yes and their opposites) and, as launch adds, 1 and 0
    word = {"1": "true", "0": "false"}.get(value, value)
    failure = f"cannot read '{value}' as bool (true/false, on/off, yes/no or 1/0)"
    loaded = _load_yaml(word, can_be_str, failure)
    if isinstance(loaded, accepted):
        return cast("StrSomeValueType", loaded)
    raise ValueError(failure)


def coerce_list(
    value: list[str], data_type: ScalarTypesType | None = None, *, can_be_str: bool = False
) -> StrSomeSequenceType:
    """Return each text item of `value` coerced to `data_type`; the result must be uniform."""
    ensure_argument_type(value, list, "value", "coerce_list")
    output = [coerce_to_type(item, data_type, can_be_str=can_be_str) for item in value]
    if not is_instance_of_valid_type(output, can_be_str=can_be_str):
        raise ValueError(
            f"cannot read {value!r} as a list of one type ({data_type or 'any'}): got {output!r}"
        )
    return cast("StrSomeSequenceType", output)


def get_typed_value(
    value: str | list[str], data_type: AllowedTypesType | None, *, can_be_str: bool = False
) -> StrSomeValueType:
    """Return text, or a list of text, coerced to `data_type` (see coerce_to_type).

    Raises TypeError for a list when `data_type` is a scalar type, ValueError when a coercion
    fails.
    """
    if not isinstance(value, list):
        return coerce_to_type(value, data_type, can_be_str=can_be_str)
    scalar: ScalarTypesType | None = None
    if data_type is not None:
        scalar, is_list = extract_type(data_type)
        if not is_list:
            raise TypeError(f"cannot convert the list {value!r} to the scalar type {data_type}")
    return coerce_list(value, scalar, can_be_str=can_be_str)


def is_substitution(x: Any) -> bool:
    """Return True for a Substitution, or a non-empty list of text and substitutions with one."""
    if isinstance(x, Substitution):
        return True
    if isinstance(x, str) or not isinstance(x, Collection) or not x:
        return False
    items = list(x)
    return all(isinstance(i, (Substitution, str)) for i in items) and any(
        isinstance(i, Substitution) for i in items
    )


def is_normalized_substitution(x: Any) -> bool:
    """Return True for a non-empty list that holds substitutions only."""
    return isinstance(x, list) and bool(x) and all(isinstance(i, Substitution) for i in x)


def _list_kind(value: Iterable[Any]) -> set[type]:
    """Return the kinds of the items of `value`: scalar types, and Substitution."""
    kinds: set[type] = set()
    for item in value:
        if isinstance(item, ScalarTypesTuple):
            kinds.add(type(item))
        elif is_substitution(item):
            kinds.add(Substitution)
        else:
            raise TypeError(
                f"a list value holds scalars and substitutions only; got {item!r} in {value!r}"
            )
    return kinds


def normalize_typed_substitution(
    value: SomeValueType, data_type: AllowedTypesType | None
) -> NormalizedValueType:
    """Return `value` in the form `perform_typed_substitution` takes, checking its type now.

    A scalar stays as it is; substitutions (or text mixed with them) become one list of
    substitutions, i.e. one value. To give a list whose items are substitutions, wrap each:
    `['a', [LaunchConfiguration('b')]]`. Raises TypeError when `value` can never become a
    `data_type` (any allowed type when None), ValueError when `data_type` is not allowed.
    """
    if isinstance(value, ScalarTypesTuple):
        if not is_instance_of(value, data_type):
            raise TypeError(f"value {value!r} is not a {data_type}")
        return value
    if is_substitution(value):
        return normalize_to_list_of_substitutions(cast("SomeSubstitutionsType", value))
    if not isinstance(value, Iterable):
        raise TypeError(
            "value must be a scalar, substitutions, or a list of scalars and substitutions; "
            f"got {value!r} of type {type(value).__name__}"
        )
    items: list[Any] = list(value)
    kinds = _list_kind(items)
    scalar: ScalarTypesType | None = None
    if data_type is not None:
        scalar, is_list = extract_type(data_type)
        if not is_list:
            raise TypeError(f"value {value!r} is a list, but {data_type} is a scalar type")

    plain = kinds - {Substitution}
    if not plain:  # substitutions only: each may later coerce to anything
        return cast(
            "NormalizedValueType", [normalize_to_list_of_substitutions(item) for item in items]
        )
    # Item types are exact (a bool is no int here); ints alone stay ints, with floats they
    # become floats.
    for allowed, wanted in (({str}, str), ({bool}, bool), ({int}, int), ({int, float}, float)):
        if plain <= allowed:
            if scalar not in (None, wanted):
                raise TypeError(f"value {value!r} is a list of {wanted.__name__}, not of {scalar}")
            return [
                normalize_to_list_of_substitutions(item)
                if is_substitution(item)
                else (float(item) if wanted is float else item)
                for item in items
            ]
    raise TypeError(f"value {value!r} mixes types a list may not mix")


def perform_typed_substitution(
    context: LaunchContext, value: NormalizedValueType, data_type: AllowedTypesType | None
) -> StrSomeValueType:
    """Evaluate a normalized typed value and coerce the result to `data_type`.

    Raises TypeError when a plain value is not a `data_type`, ValueError when an evaluated one
    does not coerce to it or `data_type` is not allowed.
    """
    if isinstance(value, ScalarTypesTuple):
        if data_type is not None and not is_instance_of(value, data_type):
            raise TypeError(f"value {value!r} is not a {data_type}")
        return value
    if is_normalized_substitution(value):
        text = perform_substitutions(context, cast("List[Substitution]", value))  # noqa: UP006
        return coerce_to_type(text, data_type)
    if not isinstance(value, list):
        raise TypeError(f"value {value!r} is not a normalized typed value")
    scalar: ScalarTypesType | None = None
    if data_type is not None:
        scalar, is_list = extract_type(data_type)
        if not is_list:
            raise ValueError(f"value {value!r} is a list; it cannot become a {scalar.__name__}")
    output = [
        coerce_to_type(perform_substitutions(context, cast("List[Substitution]", item)), scalar)  # noqa: UP006
        if is_normalized_substitution(item)
        else item
        for item in value
    ]
    if not is_instance_of(output, data_type):
        raise ValueError(
            f"the evaluated list {output!r} is not a list of {scalar.__name__}"
            if scalar is not None
            else f"the evaluated list {output!r} does not hold one type"
        )
    return cast("StrSomeValueType", output)
