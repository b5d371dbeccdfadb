"""How `ar4sim param` turns command-line text into parameter values and a params file."""

from __future__ import annotations

import pytest

from ar4sim.cli.param import nest, value_fields


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("true", {"type": 1, "bool_value": True}),
        ("5", {"type": 2, "integer_value": 5}),
        ("2.5", {"type": 3, "double_value": 2.5}),
        ("hello", {"type": 4, "string_value": "hello"}),
        ("[1, 2]", {"type": 7, "integer_array_value": [1, 2]}),
        ("[true, false]", {"type": 6, "bool_array_value": [True, False]}),
        ("[1.5, 2.0]", {"type": 8, "double_array_value": [1.5, 2.0]}),
        ("[a, b]", {"type": 9, "string_array_value": ["a", "b"]}),
        ("[1, a]", {"type": 4, "string_value": "[1, a]"}),
        ("{a: 1", {"type": 4, "string_value": "{a: 1"}),
    ],
)
def test_param_values_are_typed_as_ros2_param_set_does(text: str, expected: dict) -> None:
    assert value_fields(text) == expected


def test_dotted_parameter_names_nest() -> None:
    assert nest({"a.b": 1, "a.c": 2, "d": 3}) == {"a": {"b": 1, "c": 2}, "d": 3}
