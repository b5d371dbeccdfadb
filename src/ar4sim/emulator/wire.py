"""Numbers parsed and printed as the Arduino/Teensy libraries do, so replies match byte for byte.

The sketches read numbers with `String::toFloat`/`toInt` (C `atof`/`atol`: the longest numeric
prefix, 0 when there is none) and print them with `String(value, 6)`, `printf("%f")` or
`Serial.println(float)` (two decimals).
"""

from __future__ import annotations

import re

import numpy as np

CRLF = "\r\n"
"""What `Serial.println` ends a line with."""
LF = "\n"
"""What the sketches' `printf` lines end with."""

# strtod also reads "nan" and "inf", which a careless driver could send.
_FLOAT_PREFIX = re.compile(
    r"\s*([+-]?(?:(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?|nan|inf(?:inity)?))", re.IGNORECASE
)
_INT_PREFIX = re.compile(r"\s*([+-]?\d+)")


def to_float(text: str) -> float:
    """Return `text` as `String::toFloat` reads it: its numeric prefix in float32, else 0."""
    match = _FLOAT_PREFIX.match(text)
    if match is None:
        return 0.0
    with np.errstate(over="ignore"):
        return float(np.float32(float(match.group(1))))


def to_int(text: str) -> int:
    """Return `text` as `String::toInt` reads it: its integer prefix, else 0."""
    match = _INT_PREFIX.match(text)
    return int(match.group(1)) if match else 0


def six_decimals(value: float) -> str:
    """Return `String(value, 6)`: fixed point, six decimals; zero prints unsigned."""
    return f"{value + 0.0:.6f}"


def printf_f(value: float) -> str:
    """Return C's `%f` of `value` (six decimals, as the firmware's DB and ER lines print)."""
    return f"{value:.6f}"


def println_float(value: float) -> str:
    """Return `Serial.println(float)`'s text: two decimals."""
    return f"{value + 0.0:.2f}"


def substring(text: str, left: int, right: int | None = None) -> str:
    """Return Arduino's `String::substring(left, right)`, indices as the sketch passes them.

    The sketch feeds `indexOf` results straight in, so -1 (not found) arrives as a huge unsigned
    index; the library swaps reversed bounds and clips them to the string.
    """
    size = len(text)
    lo = left % 2**32
    hi = size if right is None else right % 2**32
    if lo > hi:
        lo, hi = hi, lo
    if lo >= size:
        return ""
    return text[lo : min(hi, size)]
