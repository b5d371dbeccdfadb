"""Declared parameter schemas: each parameter once, with type, default, description and check.

A controller lists its `ParameterSpec`s; `ParameterSchema.resolve` turns the raw values a node was
given (a flat mapping with dotted names, as a ROS 2 parameter file flattens them) into checked
`Parameters`, or raises one `ParameterError` that names every problem and what is valid.
A spec name may hold `{joint}`: it stands for each entry of the string list named by `per`
(`constraints.{joint}.goal` for every name in `joints`). Unknown keys are ignored, as ROS 2's
generated parameter libraries ignore them.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass

from ar4sim.control.errors import ParameterError

Validator = Callable[[object], str | None]
"""Return None when the value is fine, otherwise a sentence saying what is valid."""

_TYPES = ("bool", "int", "double", "string", "bool_array", "int_array", "double_array",
          "string_array")


@dataclass(frozen=True)
class ParameterSpec:
    """One declared parameter."""

    name: str
    type: str
    default: object
    description: str
    validator: Validator | None = None
    read_only: bool = False
    per: str | None = None

    def __post_init__(self) -> None:
        if self.type not in _TYPES:
            raise ValueError(f"parameter '{self.name}': type '{self.type}' is not one of {_TYPES}")


def _coerce(value: object, ptype: str) -> object:
    """Return `value` as `ptype`, or raise TypeError saying what it is."""
    scalar = ptype.removesuffix("_array")
    if ptype.endswith("_array"):
        if isinstance(value, str | bytes) or not isinstance(value, Sequence):
            raise TypeError(f"expected a list of {scalar}, got {type(value).__name__} {value!r}")
        return [_coerce(v, scalar) for v in value]
    if scalar == "bool":
        if isinstance(value, bool):
            return value
    elif scalar == "int":
        if isinstance(value, int) and not isinstance(value, bool):
            return value
    elif scalar == "double":
        if isinstance(value, int | float) and not isinstance(value, bool):
            return float(value)
    elif scalar == "string" and isinstance(value, str):
        return value
    raise TypeError(f"expected {scalar}, got {type(value).__name__} {value!r}")


class Parameters(Mapping[str, object]):
    """Checked parameter values by full dotted name."""

    def __init__(self, values: dict[str, object]) -> None:
        self._values = values

    def __getitem__(self, name: str) -> object:
        try:
            return self._values[name]
        except KeyError:
            raise KeyError(f"no parameter '{name}'; declared: {', '.join(self._values)}") from None

    def __iter__(self) -> Iterator[str]:
        return iter(self._values)

    def __len__(self) -> int:
        return len(self._values)

    def double(self, name: str) -> float:
        """Return parameter `name` as a float."""
        value = self[name]
        assert isinstance(value, float)
        return value

    def integer(self, name: str) -> int:
        """Return parameter `name` as an int."""
        value = self[name]
        assert isinstance(value, int)
        return value

    def flag(self, name: str) -> bool:
        """Return parameter `name` as a bool."""
        return bool(self[name])

    def text(self, name: str) -> str:
        """Return parameter `name` as a string."""
        return str(self[name])

    def strings(self, name: str) -> list[str]:
        """Return parameter `name` as a list of strings."""
        value = self[name]
        assert isinstance(value, list)
        return [str(v) for v in value]

    def doubles(self, name: str) -> list[float]:
        """Return parameter `name` as a list of floats."""
        value = self[name]
        assert isinstance(value, list)
        return [float(v) for v in value]


class ParameterSchema:
    """The declared parameters of one kind of node (a controller type)."""

    def __init__(self, specs: Sequence[ParameterSpec]) -> None:
        self.specs = tuple(specs)
        names = [s.name for s in self.specs]
        if len(set(names)) != len(names):
            raise ValueError(f"parameters declared twice in {names}")

    def __add__(self, other: ParameterSchema) -> ParameterSchema:
        return ParameterSchema([*self.specs, *other.specs])

    def spec(self, name: str) -> ParameterSpec | None:
        """Return the spec declaring full name `name` (templated specs match), or None."""
        for spec in self.specs:
            if spec.name == name:
                return spec
            if spec.per and "{joint}" in spec.name:
                head, _, tail = spec.name.partition("{joint}")
                if name.startswith(head) and name.endswith(tail) and len(name) > len(head + tail):
                    return spec
        return None

    def resolve(self, values: Mapping[str, object], owner: str) -> Parameters:
        """Return checked values for every declared parameter; raise ParameterError otherwise."""
        out: dict[str, object] = {}
        problems: list[str] = []
        plain = [s for s in self.specs if not s.per]
        templated = [s for s in self.specs if s.per]
        for spec in plain:
            self._one(spec, spec.name, values, out, problems)
        for spec in templated:
            items = out.get(spec.per or "", [])
            for item in items if isinstance(items, list) else []:
                self._one(spec, spec.name.replace("{joint}", str(item)), values, out, problems)
        if problems:
            raise ParameterError(f"{owner}: invalid parameters:\n  " + "\n  ".join(problems))
        return Parameters(out)

    @staticmethod
    def _one(
        spec: ParameterSpec,
        name: str,
        values: Mapping[str, object],
        out: dict[str, object],
        problems: list[str],
    ) -> None:
        raw = values.get(name, spec.default)
        try:
            value = _coerce(raw, spec.type)
        except TypeError as exc:
            problems.append(f"'{name}' ({spec.description}): {exc}")
            return
        if spec.validator is not None:
            why = spec.validator(value)
            if why:
                problems.append(f"'{name}' = {value!r}: {why}")
                return
        out[name] = value


# validators ------------------------------------------------------------------------------------
def at_least(bound: float) -> Validator:
    """Return a check that a number is ≥ `bound`."""

    def check(value: object) -> str | None:
        ok = isinstance(value, int | float) and not math.isnan(value) and value >= bound
        return None if ok else f"must be ≥ {bound}"

    return check


def greater_than(bound: float) -> Validator:
    """Return a check that a number is > `bound`."""

    def check(value: object) -> str | None:
        ok = isinstance(value, int | float) and value > bound
        return None if ok else f"must be > {bound}"

    return check


def one_of(*choices: str) -> Validator:
    """Return a check that a string is one of `choices`."""

    def check(value: object) -> str | None:
        return None if value in choices else f"must be one of: {', '.join(choices)}"

    return check


def subset_of(*choices: str) -> Validator:
    """Return a check that every entry of a list is one of `choices`, each at most once."""

    def check(value: object) -> str | None:
        items = list(value) if isinstance(value, list) else []
        bad = [v for v in items if v not in choices]
        if bad:
            return f"unknown entries {bad}; valid: {', '.join(choices)}"
        if len(set(items)) != len(items):
            return "entries must be unique"
        return None

    return check


def unique_non_empty(value: object) -> str | None:
    """Check that a list is non-empty, has unique entries and no empty string."""
    items = list(value) if isinstance(value, list) else []
    if not items:
        return "must list at least one entry"
    if len(set(items)) != len(items):
        return "entries must be unique"
    if any(v == "" for v in items):
        return "entries must not be empty strings"
    return None


def non_empty_string(value: object) -> str | None:
    """Check that a string is not empty."""
    return None if isinstance(value, str) and value else "must not be empty"


def finite(value: object) -> str | None:
    """Check that a number is finite."""
    ok = isinstance(value, int | float) and math.isfinite(value)
    return None if ok else "must be a finite number"
