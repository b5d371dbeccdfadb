"""Field values checked against their base types: range, kind and length, with clear errors."""

from __future__ import annotations

import math
import re
from typing import Any

import numpy as np

from .errors import FieldError

INT_RANGES = {
    "int8": (-(2**7), 2**7 - 1),
    "uint8": (0, 2**8 - 1),
    "byte": (0, 2**8 - 1),
    "char": (0, 2**8 - 1),
    "int16": (-(2**15), 2**15 - 1),
    "uint16": (0, 2**16 - 1),
    "int32": (-(2**31), 2**31 - 1),
    "uint32": (0, 2**32 - 1),
    "int64": (-(2**63), 2**63 - 1),
    "uint64": (0, 2**64 - 1),
}
_FLOAT32_MAX = float(np.finfo(np.float32).max)
_EXPONENT_FLOAT = re.compile(r"^[-+]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)[eE][-+]?[0-9]+$")


def describe(value: Any) -> str:
    """Return a short description of a wrong value for an error message."""
    text = repr(value)
    if len(text) > 40:
        text = text[:37] + "..."
    return f"{type(value).__name__} {text}"


def base_value(
    value: Any, base: str, bound: int, path: str, owner: str, *, lenient: bool = True
) -> Any:
    """Return ``value`` checked and converted for a field of base type ``base``.

    ``lenient`` also takes what ``ros2 topic pub`` takes from text: a number for a string,
    ``1e-3`` written as text for a float, a whole float for an integer, a character for a byte.
    Without it, only values already of the field's Python type pass.
    """
    if base in ("string", "wstring"):
        if lenient and isinstance(value, int | float) and not isinstance(value, bool):
            # ros2 topic pub turns a number given for a string into its text.
            value = str(value)
        if not isinstance(value, str):
            raise FieldError(path, owner, f"expected {base}, got {describe(value)}")
        if bound and len(value) > bound:
            raise FieldError(path, owner, f"expected at most {bound} characters, got {len(value)}")
        return value
    if base == "bool":
        if not isinstance(value, bool | np.bool_):
            raise FieldError(path, owner, f"expected bool (true or false), got {describe(value)}")
        return bool(value)
    if base.startswith("float"):
        if lenient and isinstance(value, str) and _EXPONENT_FLOAT.match(value):
            # YAML 1.1 (PyYAML) wants a dot in a float and reads 1e-3 as text; YAML 1.2 and
            # ros2 topic pub take it as a number.
            value = float(value)
        if isinstance(value, bool) or not isinstance(value, int | float | np.number):
            raise FieldError(path, owner, f"expected {base} (a number), got {describe(value)}")
        number = float(value)
        if base == "float32" and math.isfinite(number) and abs(number) > _FLOAT32_MAX:
            raise FieldError(path, owner, f"{number} is out of range for float32")
        return number
    if lenient and base in ("byte", "char") and isinstance(value, str | bytes) and len(value) == 1:
        value = ord(value)
    if lenient and isinstance(value, float) and value.is_integer():
        # 3.0 for an integer field is plainly 3; 3.5 is refused below rather than cut.
        value = int(value)
    if isinstance(value, bool) or not isinstance(value, int | np.integer):
        raise FieldError(path, owner, f"expected {base} (an integer), got {describe(value)}")
    low, high = INT_RANGES[base]
    if not low <= int(value) <= high:
        raise FieldError(path, owner, f"{value} is out of range for {base} [{low}, {high}]")
    return int(value)
