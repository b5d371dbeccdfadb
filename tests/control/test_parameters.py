import pytest

from ar4sim.control.errors import ParameterError
from ar4sim.control.parameters import (
    ParameterSchema,
    ParameterSpec,
    at_least,
    one_of,
    unique_non_empty,
)

SCHEMA = ParameterSchema(
    [
        ParameterSpec("joints", "string_array", [], "joint names", unique_non_empty),
        ParameterSpec("rate", "double", 20.0, "Hz", at_least(0.1)),
        ParameterSpec("method", "string", "splines", "interpolation", one_of("splines", "none")),
        ParameterSpec("constraints.{joint}.goal", "double", 0.0, "goal tolerance", per="joints"),
    ]
)


def test_resolve_fills_defaults_expands_per_joint_and_accepts_ints_as_doubles():
    p = SCHEMA.resolve({"joints": ["a", "b"], "rate": 5, "constraints.b.goal": 0.5, "x": 1}, "c")
    assert p["rate"] == 5.0 and isinstance(p["rate"], float)
    assert p["constraints.a.goal"] == 0.0 and p["constraints.b.goal"] == 0.5
    assert "x" not in p  # unknown keys are ignored


def test_resolve_reports_every_problem_with_what_is_valid():
    with pytest.raises(ParameterError) as info:
        SCHEMA.resolve({"joints": [], "rate": "fast", "method": "spline"}, "controller 'c'")
    text = str(info.value)
    assert "controller 'c'" in text
    assert "'joints'" in text and "at least one" in text
    assert "'rate'" in text and "expected double" in text
    assert "must be one of: splines, none" in text


def test_bool_is_not_a_number():
    with pytest.raises(ParameterError, match="expected double"):
        SCHEMA.resolve({"joints": ["a"], "rate": True}, "c")
