"""Axis scaling as joy 3.3.0 does it: int16 in, deadzone, exactly [-1, 1], sign flipped."""

from __future__ import annotations

import numpy as np
import pytest

from ar4sim.joy.scaling import (
    HAT_DOWN,
    HAT_LEFT,
    HAT_RIGHT,
    HAT_UP,
    AxisScale,
    hat_axes,
    trigger_to_int16,
)


def test_full_deflection_is_exactly_one_with_the_sign_flipped() -> None:
    for deadzone in (0.0, 0.05, 0.3, 0.9):
        scale = AxisScale(deadzone)
        assert scale(32767) == -1.0  # SDL right/down is negative in ROS
        assert scale(-32767) == 1.0
        assert scale(-32768) == 1.0  # -32768 is read as -32767
        assert scale(0) == 0.0


def test_deadzone_edges_and_the_smooth_ramp_past_them() -> None:
    scale = AxisScale(0.05)
    dead = 32767 * 0.05  # 1638.35
    assert scale(1638) == 0.0
    assert scale(-1638) == 0.0
    assert scale(1639) == pytest.approx(-(1639 - dead) / (32767 - dead), rel=1e-12)
    assert scale(-1639) == pytest.approx((1639 - dead) / (32767 - dead), rel=1e-12)
    # Upstream's formula, (v - dead) * -1 / (1 - deadzone) / 32767, gives the same values.
    for raw in (2000, 10000, 20000, 32000):
        assert scale(raw) == pytest.approx((raw - dead) * -1.0 / 0.95 / 32767, rel=1e-12)
    # Without a deadzone the scale is linear.
    assert AxisScale(0.0)(16384) == -16384 / 32767
    # A deadzone of the whole travel reads 0 everywhere (and divides by nothing).
    whole = AxisScale(1.0)
    assert [whole(v) for v in (-32768, -1, 0, 1, 32767)] == [0.0] * 5


def test_scaled_range_is_symmetric_monotonic_and_bounded() -> None:
    scale = AxisScale(0.05)
    half = np.append(np.arange(1, 32767, 97), 32767)
    raws = np.concatenate([-half[::-1], [0], half])
    values = np.array([scale(int(v)) for v in raws])
    assert values.max() <= 1.0 and values.min() >= -1.0
    assert np.all(np.diff(values) <= 0.0)  # more positive raw, more negative published
    np.testing.assert_array_equal(values, -values[::-1])


def test_trigger_spans_the_int16_range_so_it_rests_at_plus_one() -> None:
    assert trigger_to_int16(0) == -32767
    assert trigger_to_int16(32767) == 32767
    assert trigger_to_int16(16384) == 1
    scale = AxisScale(0.05)
    assert scale(trigger_to_int16(0)) == 1.0  # released
    assert scale(trigger_to_int16(32767)) == -1.0  # fully pressed


def test_hat_pairs_left_and_up_positive() -> None:
    assert hat_axes(0) == (0.0, 0.0)
    assert hat_axes(HAT_LEFT) == (1.0, 0.0)
    assert hat_axes(HAT_RIGHT) == (-1.0, 0.0)
    assert hat_axes(HAT_UP) == (0.0, 1.0)
    assert hat_axes(HAT_DOWN) == (0.0, -1.0)
    assert hat_axes(HAT_LEFT | HAT_DOWN) == (1.0, -1.0)
