"""The cycle of servo_node: stale commands halt, pausing silences it, other kinds are ignored."""

from __future__ import annotations

import numpy as np
import pytest

from ar4sim.servo.commands import CommandType, JointJogCommand, TwistCommand
from ar4sim.servo.loop import ALREADY_TEXT, PAUSED_TEXT, RESUMED_TEXT
from ar4sim.servo.status import ServoStatus

from .helpers import READY, drive, make_loop, params

T0 = 100.0


def test_a_command_stops_acting_once_stale_and_the_arm_halts_smoothly() -> None:
    p = params()  # incoming_command_timeout 0.5 s, 25 Hz
    loop = make_loop(p, CommandType.JOINT_JOG, [])
    once = JointJogCommand(T0, ("joint_1",), (0.5,))
    seen = drive(loop, READY, 40, lambda now: once if now == T0 else None, t0=T0)
    moving = [o.state is not None for o in seen.outputs]
    fresh = int(p.incoming_command_timeout / p.publish_period)  # cycles it keeps acting
    assert all(moving[:fresh])
    j1 = np.array([q[0] for q in seen.positions])
    speeds = np.diff(j1) / p.publish_period
    assert speeds[fresh - 2] == pytest.approx(0.5, rel=0.01)
    # Stale: a few decelerating states (each slower), then no command at all.
    halting = speeds[fresh - 1:]
    stopped = int(np.argmax(halting < 1e-4))
    assert 0 < stopped < 8  # the filter's decay: ×0.6, then ×0.2 per cycle
    assert np.all(np.diff(halting[:stopped + 1]) < 0)
    assert not any(moving[fresh + stopped + 1:])
    assert np.allclose(seen.positions[-1], seen.positions[fresh + stopped + 1])


def test_an_idle_servo_follows_an_arm_moved_by_something_else() -> None:
    p = params()
    loop = make_loop(p, CommandType.JOINT_JOG, [])
    drive(loop, np.zeros(6), 20, lambda now: None, t0=T0)  # idle at home
    # move_group (say) takes the arm to READY; servo keeps cycling, idle, meanwhile.
    period = p.publish_period
    drive(loop, READY, 10, lambda now: None, t0=T0 + 20 * period)
    seen = drive(loop, READY, 1, lambda now: JointJogCommand(now, ("joint_1",), (0.5,)),
                 t0=T0 + 30 * period)
    first = seen.outputs[0]
    assert first.state is not None and first.trajectory is not None
    assert np.abs(first.state.positions - READY).max() < 0.5 * p.publish_period + 1e-9
    # Every point sent lies at READY or beyond it: nothing pulls the arm back home.
    for point in first.trajectory.points:
        assert np.allclose(point.positions[1:], READY[1:])


def test_an_unstamped_command_never_moves_the_arm() -> None:
    loop = make_loop(params(), CommandType.TWIST, [])
    seen = drive(loop, READY, 10,
                 lambda now: TwistCommand(0.0, "base_link", np.array([0, 0.02, 0, 0, 0, 0.])))
    assert np.allclose(seen.positions[-1], READY)
    assert all(o.state is None for o in seen.outputs)


def test_a_command_stamped_ahead_of_servos_clock_goes_stale_after_its_receipt() -> None:
    # Wall-time stamps (`topic pub`'s) against a sim-time servo lie far in the future.
    p = params()
    loop = make_loop(p, CommandType.JOINT_JOG, [])
    once = JointJogCommand(1.8e9, ("joint_1",), (0.5,), received_s=T0)
    seen = drive(loop, READY, 25, lambda now: once if now == T0 else None, t0=T0)
    acting = int(p.incoming_command_timeout / p.publish_period)
    assert all(o.state is not None for o in seen.outputs[:acting])
    assert all(o.state is None for o in seen.outputs[acting + 8:])


def test_a_paused_servo_publishes_nothing_and_resumes_from_the_measured_state() -> None:
    loop = make_loop(params(), CommandType.TWIST, [])
    assert loop.set_paused(True, READY) == PAUSED_TEXT
    assert loop.set_paused(True, READY) == ALREADY_TEXT
    command = lambda now: TwistCommand(now, "base_link", np.array([0, 0.02, 0, 0, 0, 0.]))  # noqa: E731
    paused = drive(loop, READY, 10, command)
    assert all(o.status is None and o.state is None for o in paused.outputs)
    elsewhere = READY + 0.05  # the arm was moved meanwhile
    assert loop.set_paused(False, elsewhere) == RESUMED_TEXT
    resumed = drive(loop, elsewhere, 3, command, t0=T0 + 1)
    first = resumed.outputs[0].state
    assert first is not None
    # One short step from where the arm is now, nothing from before the pause.
    assert np.abs(first.positions - elsewhere).max() < 5e-3


def test_commands_of_another_kind_are_ignored_with_a_warning() -> None:
    warnings: list[str] = []
    loop = make_loop(params(), CommandType.TWIST, warnings)
    seen = drive(loop, READY, 5, lambda now: JointJogCommand(now, ("joint_1",), (0.5,)),
                 warnings=warnings)
    assert np.allclose(seen.positions[-1], READY)
    assert set(seen.statuses) == {ServoStatus.NO_WARNING}
    assert any("JOINT_JOG command(s) ignored" in w for w in warnings)


def test_switching_to_an_unknown_command_type_fails_and_keeps_the_current_one() -> None:
    warnings: list[str] = []
    loop = make_loop(params(), CommandType.POSE, warnings)
    assert not loop.switch_command_type(7)
    assert loop.servo.command_type is CommandType.POSE
    assert any("unknown command type 7" in w and "1 (TWIST)" in w for w in warnings)


def test_the_trajectory_output_is_a_window_a_latency_ahead() -> None:
    p = params()  # max_expected_latency 0.2 s
    loop = make_loop(p, CommandType.JOINT_JOG, [])
    seen = drive(loop, READY, 20, lambda now: JointJogCommand(now, ("joint_1",), (0.5,)),
                 t0=T0)
    last = seen.outputs[-1]
    now = T0 + 19 * p.publish_period
    assert last.trajectory is not None and last.state is not None
    points = last.trajectory.points
    assert len(points) >= 2
    times = [pt.stamp_s for pt in points]
    assert times[0] == 0.0 and np.all(np.diff(times) > 0)
    # The newest state (not sent yet) lies a latency ahead; the oldest no more behind.
    assert last.trajectory.stamp_s >= now - p.max_expected_latency - 1e-9
    assert last.trajectory.stamp_s + times[-1] == pytest.approx(
        now + p.max_expected_latency - p.publish_period)
    assert points[-1].velocities[0] == pytest.approx(0.5, rel=0.01)
