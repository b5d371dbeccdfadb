"""joy's parameters: defaults, and a clear error naming the parameter, value and valid range."""

from __future__ import annotations

import math

import pytest

from ar4sim.joy.errors import JoyParameterError
from ar4sim.joy.parameters import JoyParameters


def test_defaults_are_joy_3_3_0s() -> None:
    p = JoyParameters()
    assert (p.device_id, p.device_name, p.deadzone, p.autorepeat_rate, p.sticky_buttons,
            p.coalesce_interval_ms) == (0, "", 0.05, 20.0, False, 1)
    assert p.autorepeat_period_s == pytest.approx(0.05)
    assert p.coalesce_interval_s == pytest.approx(0.001)
    assert JoyParameters(autorepeat_rate=0.0).autorepeat_period_s is None
    # The range edges are valid.
    JoyParameters(deadzone=0.0)
    JoyParameters(deadzone=1)
    JoyParameters(autorepeat_rate=1000.0, coalesce_interval_ms=0)


@pytest.mark.parametrize(
    ("field", "value", "valid"),
    [
        ("deadzone", 1.5, "[0, 1]"),
        ("deadzone", -0.1, "[0, 1]"),
        ("deadzone", math.nan, "[0, 1]"),
        ("autorepeat_rate", 1000.5, "[0, 1000]"),
        ("autorepeat_rate", -1.0, "[0, 1000]"),
        ("device_id", -1, ">= 0"),
        ("device_id", True, ">= 0"),
        ("device_id", 1.0, ">= 0"),
        ("coalesce_interval_ms", -5, ">= 0"),
        ("sticky_buttons", "yes", "true or false"),
        ("device_name", 3, "a string"),
    ],
)
def test_bad_value_names_parameter_value_and_range(field: str, value: object,
                                                   valid: str) -> None:
    with pytest.raises(JoyParameterError) as caught:
        JoyParameters(**{field: value})  # type: ignore[arg-type]
    text = str(caught.value)
    assert f"'{field}'" in text
    assert repr(value) in text
    assert valid in text
