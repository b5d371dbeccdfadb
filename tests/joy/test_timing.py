"""When joy publishes: buttons at once, axes after the coalesce interval, repeats while idle."""

from __future__ import annotations

import pytest

from ar4sim.joy.parameters import JoyParameters
from ar4sim.joy.timing import PublishTiming


def _timing(**kw: object) -> PublishTiming:
    params = {"coalesce_interval_ms": 10, "autorepeat_rate": 20.0, **kw}
    return PublishTiming(JoyParameters(**params))  # type: ignore[arg-type]


def test_nothing_is_published_while_no_device_is_open() -> None:
    t = _timing()
    assert t.deadline_s() is None
    assert not t.button(0, True, 1.0)
    assert not t.axis(0, 0.5, 1.0)
    assert not t.poll(100.0)
    t.open([0.0, 0.5], 2, now_s=0.0)
    t.close()
    assert (t.axes, t.buttons, t.deadline_s()) == ([], [], None)
    assert not t.button(0, True, 2.0)
    assert not t.poll(100.0)


def test_autorepeat_every_period_while_idle() -> None:
    t = _timing()
    t.open([0.25, -1.0], 3, now_s=10.0)
    assert (t.axes, t.buttons) == ([0.25, -1.0], [0, 0, 0])
    assert t.deadline_s() == pytest.approx(10.05)
    assert not t.poll(10.049)
    assert t.poll(10.05)
    assert t.deadline_s() == pytest.approx(10.10)
    assert not t.poll(10.06)  # just sent: the next repeat is one period after it
    # A button publish restarts the idle period.
    assert t.button(1, True, 10.07)
    assert t.deadline_s() == pytest.approx(10.12)


def test_buttons_publish_at_once_and_index_out_of_range_is_ignored() -> None:
    t = _timing()
    t.open([], 2, now_s=0.0)
    assert t.button(0, True, 0.001)
    assert t.buttons == [1, 0]
    assert t.button(0, False, 0.002)
    assert t.buttons == [0, 0]
    assert not t.button(2, True, 0.003)
    assert not t.axis(0, 1.0, 0.003)


def test_axis_changes_wait_the_coalesce_interval() -> None:
    t = _timing()
    t.open([0.0, 0.0], 1, now_s=0.0)
    assert not t.axis(0, 0.5, 0.020)  # first change: held for 10 ms
    assert t.deadline_s() == pytest.approx(0.030)
    assert not t.axis(1, -0.5, 0.025)  # within the interval: joins the same message
    assert not t.poll(0.0299)
    assert t.poll(0.030)
    assert t.axes == [0.5, -0.5]
    assert t.deadline_s() == pytest.approx(0.080)  # back to autorepeat
    # The same value again is no change.
    assert not t.axis(0, 0.5, 0.040)
    assert t.deadline_s() == pytest.approx(0.080)
    # A change arriving after the interval has passed sends at once.
    assert not t.axis(0, 0.6, 0.050)
    assert t.axis(0, 0.7, 0.061)
    assert t.axes[0] == 0.7
    # A button sends a pending axis change with it.
    assert not t.axis(1, 0.1, 0.070)
    assert t.button(0, True, 0.071)
    assert t.deadline_s() == pytest.approx(0.121)


def test_immediate_axes_and_zero_coalescing_send_at_once() -> None:
    t = _timing()
    t.open([0.0, 0.0], 0, now_s=0.0)
    assert t.axis(1, 1.0, 0.01, immediate=True)  # a hat / D-pad axis
    assert not t.axis(1, 1.0, 0.02, immediate=True)  # unchanged
    z = _timing(coalesce_interval_ms=0)
    z.open([0.0], 0, now_s=0.0)
    assert z.axis(0, -0.3, 0.01)


def test_without_autorepeat_only_changes_publish() -> None:
    t = _timing(autorepeat_rate=0.0)
    t.open([0.0], 1, now_s=0.0)
    assert t.deadline_s() is None
    assert not t.poll(1e6)
    assert not t.axis(0, 0.2, 5.0)
    assert t.deadline_s() == pytest.approx(5.01)
    assert t.poll(5.01)
    assert t.deadline_s() is None


def test_sticky_buttons_toggle_on_press_and_ignore_release() -> None:
    t = _timing(sticky_buttons=True)
    t.open([], 1, now_s=0.0)
    assert t.button(0, True, 0.01)
    assert t.buttons == [1]
    assert not t.button(0, False, 0.02)
    assert t.buttons == [1]
    assert t.button(0, True, 0.03)
    assert t.buttons == [0]
