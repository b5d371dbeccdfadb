"""The real arm's guard and its MuJoCo twin: real numbers in, decisions (and log lines) out."""

from __future__ import annotations

import math

import pytest

from ar4sim.control.errors import DescriptionError
from ar4sim.control.hardware.ar4.guard import (
    ASSUME_CALIBRATED,
    GUARD_OFF,
    Guard,
    GuardConfig,
    GuardConfigError,
)
from ar4sim.control.hardware.ar4.twin import CollisionTwin

JOINTS = [f"joint_{i}" for i in range(1, 7)]
# mk3's URDF limits (spec/ar4-facts.md), degrees → rad
LIMITS_DEG = [(-170, 170), (-42, 90), (-89, 52), (-180, 180), (-105, 105), (-180, 180)]
POSITION_LIMITS = {j: (math.radians(lo), math.radians(hi))
                   for j, (lo, hi) in zip(JOINTS, LIMITS_DEG, strict=True)}
VELOCITY_LIMITS = dict.fromkeys(JOINTS, 1.0472)
PERIOD = 1.0 / 60.0
NAN6 = [math.nan] * 6
HOME = [0.0] * 6


@pytest.fixture(scope="module")
def twin() -> CollisionTwin:
    """Return the mk3 arm's twin (one xacro run and compile for the whole module)."""
    return CollisionTwin.for_ar4("mk3")


class Recorder:
    """A guard log that keeps (level, message) lines."""

    def __init__(self) -> None:
        self.lines: list[tuple[str, str]] = []

    def __call__(self, level: str, message: str) -> None:
        self.lines.append((level, message))

    def matching(self, text: str) -> list[str]:
        return [m for _, m in self.lines if text in m]


def make_guard(
    twin: CollisionTwin | None = None, calibrated: bool = True, **params: str
) -> tuple[Guard, Recorder]:
    log = Recorder()
    config = GuardConfig.from_parameters(params)
    guard = Guard(config, JOINTS, POSITION_LIMITS, VELOCITY_LIMITS, twin, log)
    if calibrated:
        guard.mark_calibrated("test: JC succeeded")
    return guard, log


def run_velocity(guard: Guard, q: list[float], v: list[float], cycles: int, t0: float = 0.0):
    """Run `cycles` cycles commanding `v` from pose `q` (held still); return the decisions."""
    return [guard.check(t0 + k * PERIOD, q, None, v, True) for k in range(cycles)]


# -- configuration ------------------------------------------------------------------------------

def test_config_defaults_and_values_from_hardware_parameters() -> None:
    config = GuardConfig.from_parameters({"serial_port": "/dev/ttyACM0"})
    assert config.enabled and not config.assume_calibrated
    assert config.watchdog_s == 0.2 and config.margin_rad == pytest.approx(0.0175)
    config = GuardConfig.from_parameters(
        {"guard_margin_rad": "0.05", "guard_watchdog_s": "0.5", "guard": GUARD_OFF,
         "assume_calibrated": ASSUME_CALIBRATED})
    assert (config.margin_rad, config.watchdog_s) == (0.05, 0.5)
    assert not config.enabled and config.assume_calibrated


@pytest.mark.parametrize(("params", "names"), [
    ({"guard_margin_rad": "abc"}, ["guard_margin_rad", "[0.0, 0.2]", "'abc'"]),
    ({"guard_margin_rad": "-0.01"}, ["guard_margin_rad", "[0.0, 0.2]"]),
    ({"guard_margin_rad": "nan"}, ["guard_margin_rad"]),
    ({"guard_watchdog_s": "0"}, ["guard_watchdog_s", "(0.0, 5.0]"]),
    ({"guard_watchdog_s": "-1"}, ["guard_watchdog_s"]),
    ({"guard": "off"}, ["guard 'off'", "'on'", GUARD_OFF]),
    ({"guard": "false"}, [GUARD_OFF]),
    ({"assume_calibrated": "true"}, ["assume_calibrated", ASSUME_CALIBRATED]),
    ({"guard_margn_rad": "0.1"}, ["unknown guard parameter guard_margn_rad", "guard_margin_rad"]),
])
def test_bad_config_names_what_is_valid(params: dict[str, str], names: list[str]) -> None:
    with pytest.raises(GuardConfigError) as caught:
        GuardConfig.from_parameters(params)
    for name in names:
        assert name in str(caught.value)


def test_guard_needs_limits_for_every_joint() -> None:
    with pytest.raises(GuardConfigError, match="joint_6.*no position or velocity limit"):
        Guard(GuardConfig(), JOINTS, {j: POSITION_LIMITS[j] for j in JOINTS[:5]},
              VELOCITY_LIMITS, None, Recorder())
    with pytest.raises(GuardConfigError, match="margin"):
        Guard(GuardConfig(margin_rad=0.2), JOINTS, {**POSITION_LIMITS, "joint_1": (0.0, 0.3)},
              VELOCITY_LIMITS, None, Recorder())


# -- speed, acceleration, limits ----------------------------------------------------------------

def test_velocity_is_ramped_at_the_acceleration_limit_then_clipped_to_the_speed_limit() -> None:
    guard, log = make_guard()
    v = [2.0, -0.5, 0.0, 0.0, 0.0, 0.0]
    decisions = run_velocity(guard, HOME, v, 200)
    step_deg = math.degrees(0.5236 * PERIOD)
    assert decisions[0].velocity_deg[0] == pytest.approx(step_deg)
    assert decisions[0].velocity_deg[1] == pytest.approx(-step_deg)
    assert decisions[1].velocity_deg[0] == pytest.approx(2 * step_deg)
    assert decisions[0].clipped and not decisions[0].stop
    # 2 rad/s is clipped to 1.0472 rad/s (60 deg/s) once the ramp gets there (2 s at 0.5236)
    assert decisions[-1].velocity_deg[0] == pytest.approx(60.0, abs=1e-3)
    assert decisions[-1].velocity_deg[1] == pytest.approx(math.degrees(-0.5))
    # one line per episode, not one per cycle
    assert len(log.matching("joint_1 velocity 2.0000 rad/s clipped")) == 1
    assert len(log.matching("joint_1 speed-up limited")) == 1
    # slowing down passes at once
    slower = guard.check(200 * PERIOD, HOME, None, [0.1, 0.0, 0, 0, 0, 0], True)
    assert slower.velocity_deg[:2] == pytest.approx([math.degrees(0.1), 0.0])


def drive(guard: Guard, q: list[float], v: list[float], seconds: float) -> list[float]:
    """Integrate what the guard sends (an ideal arm) while commanding `v`; return the path."""
    path = []
    for k in range(round(seconds / PERIOD)):
        decision = guard.check(k * PERIOD, q, None, v, True)
        q = [qi + math.radians(d) * PERIOD for qi, d in zip(q, decision.velocity_deg, strict=True)]
        path.append(q[:])
    return path


def test_velocity_toward_a_limit_is_zeroed_before_it_can_cross_it() -> None:
    guard, log = make_guard()
    high = math.radians(170) - 0.0175
    path = drive(guard, [high - 0.3, 0, 0, 0, 0, 0], [0.5, 0, 0, 0, 0, 0], 3.0)
    assert max(q[0] for q in path) <= high
    assert path[-1][0] == pytest.approx(high, abs=0.02)  # it got there, and stopped
    assert len(log.matching("joint_1 stopped at")) == 1
    # moving away from the limit is allowed at once
    back = guard.check(3.0, path[-1], None, [-0.5, 0, 0, 0, 0, 0], True)
    assert back.velocity_deg[0] < 0 and not back.refused
    # the lower limit too, on another joint
    guard2, _ = make_guard()
    low = math.radians(-42) + 0.0175
    path = drive(guard2, [0, low + 0.2, 0, 0, 0, 0], [0, -1.0, 0, 0, 0, 0], 3.0)
    assert min(q[1] for q in path) >= low


def test_position_targets_are_clamped_inside_the_limits_minus_the_margin() -> None:
    guard, log = make_guard()
    target = [3.5, -1.0, 0.2, 0.0, 0.0, 0.0]
    decision = guard.check(0.0, HOME, target, None, False)
    assert decision.velocity_deg is None and not decision.stop
    assert decision.position_rad[0] == pytest.approx(math.radians(170) - 0.0175)
    assert decision.position_rad[1] == pytest.approx(math.radians(-42) + 0.0175)
    assert decision.position_rad[2:] == pytest.approx(target[2:])
    assert decision.clipped
    assert log.matching("joint_1 target 3.5000 rad clamped")
    # a joint already outside the band may hold where it is, but not go further out
    at_limit = [math.radians(170), 0, 0, 0, 0, 0]
    hold = make_guard()[0].check(0.0, at_limit, at_limit, None, False)
    assert hold.position_rad == pytest.approx(at_limit) and not hold.clipped
    further = make_guard()[0].check(0.0, at_limit, [3.1, 0, 0, 0, 0, 0], None, False)
    assert further.position_rad[0] == pytest.approx(math.radians(170))
    # NaN entries hold the last target of that joint
    again = guard.check(PERIOD, HOME, [math.nan, 0.1, math.nan, 0, 0, 0], None, False)
    assert again.position_rad[0] == pytest.approx(math.radians(170) - 0.0175)
    assert again.position_rad[1:3] == pytest.approx([0.1, 0.2])


# -- watchdog, start, calibration, e-stop -------------------------------------------------------

def test_first_cycles_hold_the_arm_until_a_command_arrives() -> None:
    guard, log = make_guard()
    for mode in (True, False):
        decision = guard.check(0.0, HOME, NAN6, NAN6, mode)
        assert decision.stop and decision.velocity_deg == [0.0] * 6
        assert decision.position_rad is None and not decision.refused
    assert not log.lines[1:]  # only the calibration line of make_guard


def test_watchdog_stops_the_arm_once_commands_go_stale_and_resumes_on_a_new_one() -> None:
    guard, log = make_guard()
    v = [0.3, 0, 0, 0, 0, 0]
    t = 0.0
    for _ in range(30):
        last = guard.check(t, HOME, None, v, True)
        t += PERIOD
    assert last.velocity_deg[0] > 0
    stale_at = t - PERIOD
    # within watchdog_s the last command stands (a controller may skip a cycle)
    decisions = []
    while t < stale_at + 0.5:
        decisions.append((t, guard.check(t, HOME, None, NAN6, True)))
        t += PERIOD
    moving = [d for (tt, d) in decisions if tt - stale_at <= 0.2 - 1e-9]
    stopped = [d for (tt, d) in decisions if tt - stale_at > 0.2 + 1e-9]
    assert moving and all(not d.stop and d.velocity_deg[0] > 0 for d in moving)
    assert stopped and all(d.stop and d.velocity_deg == [0.0] * 6 for d in stopped)
    assert len(log.matching("watchdog: no command for more than 0.2 s")) == 1
    # a fresh command starts from rest again (ramped, not the old velocity)
    resumed = guard.check(t, HOME, None, v, True)
    assert 0 < resumed.velocity_deg[0] <= math.degrees(0.5236 * PERIOD) + 1e-9


def test_halt_sends_zeros_and_forgets_the_command() -> None:
    guard, log = make_guard()
    assert not guard.overdue(100.0)  # never run: nothing to supervise yet
    run_velocity(guard, HOME, [0.3, 0, 0, 0, 0, 0], 10)
    last = 9 * PERIOD
    assert not guard.overdue(last + 0.2) and guard.overdue(last + 0.21)
    decision = guard.halt("deactivate")
    assert decision.stop and decision.velocity_deg == [0.0] * 6
    assert log.matching("arm stopped (deactivate)")
    assert guard.check(1.0, HOME, None, NAN6, True).stop


def test_motion_is_refused_until_calibrated_or_asserted() -> None:
    guard, log = make_guard(calibrated=False)
    out = run_velocity(guard, HOME, [0.3, 0, 0, 0, 0, 0], 60)
    assert all(d.stop and d.refused and d.velocity_deg == [0.0] * 6 for d in out)
    assert len(log.matching("not calibrated")) == 1
    # holding still is not motion: no refusal
    assert not guard.check(1.0, HOME, None, [0.0] * 6, True).refused
    guard.mark_calibrated("JC succeeded")
    assert guard.check(1.0 + PERIOD, HOME, None, [0.3, 0, 0, 0, 0, 0], True).velocity_deg[0] > 0
    asserted, log2 = make_guard(calibrated=False, assume_calibrated=ASSUME_CALIBRATED)
    assert asserted.calibrated and log2.matching("calibration asserted by the operator")
    assert run_velocity(asserted, HOME, [0.3, 0, 0, 0, 0, 0], 1)[0].velocity_deg[0] > 0


def test_estop_latches_until_an_operator_reset_then_waits_for_a_fresh_command() -> None:
    guard, log = make_guard()
    run_velocity(guard, HOME, [0.3, 0, 0, 0, 0, 0], 10)
    guard.on_estop()
    guard.on_estop()
    out = run_velocity(guard, HOME, [0.3, 0, 0, 0, 0, 0], 30, t0=1.0)
    assert all(d.stop and d.refused for d in out)
    assert len(log.matching("e-stop pressed")) == 1
    guard.reset_after_operator()
    assert guard.check(2.0, HOME, None, NAN6, True).stop  # the old command does not resume
    assert guard.check(2.0 + PERIOD, HOME, None, [0.3, 0, 0, 0, 0, 0], True).velocity_deg[0] > 0


def test_lost_track_in_velocity_mode_holds_the_arm() -> None:
    guard, log = make_guard()
    decision = guard.check(0.0, HOME, [0.3, 0, 0, 0, 0, 0], [0.2, 0, 0, 0, 0, 0], True)
    assert decision.stop and decision.refused
    assert log.matching("joint_1 is 0.300 rad from the controller's position")
    fine = guard.check(PERIOD, HOME, [0.01, 0, 0, 0, 0, 0], [0.2, 0, 0, 0, 0, 0], True)
    assert not fine.stop


def test_bad_measurement_and_infinite_commands_never_reach_the_wire() -> None:
    guard, log = make_guard()
    held = guard.check(0.0, [math.nan, 0, 0, 0, 0, 0], None, [0.3] * 6, True)
    assert held.stop and held.refused and log.matching("no valid measurement")
    short = guard.check(PERIOD, [0.0] * 5, None, [0.3] * 6, True)
    assert short.stop
    inf = guard.check(2 * PERIOD, HOME, None, [math.inf, 0, 0, 0, 0, 0], True)
    assert inf.velocity_deg == [0.0] * 6 and log.matching("non-finite command inf for joint_1")


def test_guard_off_passes_commands_but_keeps_the_estop_latch() -> None:
    guard, log = make_guard(guard=GUARD_OFF, calibrated=False)
    assert log.matching("guard is OFF")
    decision = guard.check(0.0, HOME, None, [3.0, 0, 0, 0, 0, 0], True)
    assert decision.velocity_deg[0] == pytest.approx(math.degrees(3.0))
    nan_free = guard.check(PERIOD, HOME, [5.0, math.nan, 0, 0, 0, 0], None, False)
    assert nan_free.position_rad == pytest.approx([5.0, 0, 0, 0, 0, 0])
    guard.on_estop()
    assert guard.check(2 * PERIOD, HOME, None, [3.0] * 6, True).stop


# -- the twin -------------------------------------------------------------------------------------

J3_FOLDED = math.radians(40)  # the forearm folded onto the upper arm: link_4 inside link_2


def test_twin_finds_the_forearm_folded_onto_the_upper_arm(twin: CollisionTwin) -> None:
    assert twin.contacts(HOME) == ()
    upright = [0.0, -0.087, -1.4, 0.0, 0.0, 0.0]  # the SRDF's `upright` state
    assert twin.contacts(upright) == ()
    hit = twin.contacts([0.0, 0.0, J3_FOLDED, 0.0, 0.0, 0.0])
    assert hit and {hit[0].first, hit[0].second} == {"link_2", "link_4"}
    assert hit[0].depth_m > 0.005
    segment = twin.first_hit(HOME, [0.0, 0.0, J3_FOLDED, 0.0, 0.0, 0.0])
    assert segment is not None and segment.positions[2] == pytest.approx(J3_FOLDED)


def test_twin_refuses_unknown_joints(twin: CollisionTwin) -> None:
    with pytest.raises(DescriptionError, match="joint_7.*valid: joint_1"):
        CollisionTwin(twin_urdf(), ["joint_1", "joint_7"])
    with pytest.raises(DescriptionError, match="unknown ar_model 'mk9'; valid: mk1, mk2, mk3"):
        CollisionTwin.for_ar4("mk9")


def twin_urdf() -> str:
    from ar4sim.description.xacro import process_xacro
    from ar4sim.packages.index import get_package_share_directory

    path = get_package_share_directory("annin_ar4_description") / "urdf" / "ar.urdf.xacro"
    return process_xacro(path, {"ar_model": "mk3"})


def test_guard_refuses_a_self_colliding_target_and_passes_a_free_one(twin: CollisionTwin) -> None:
    guard, log = make_guard(twin)
    free = guard.check(0.0, HOME, [0.3, 0.2, -0.3, 0.5, 0.4, 0.0], None, False)
    assert free.position_rad is not None and not free.refused
    folded = [0.0, 0.0, J3_FOLDED, 0.0, 0.0, 0.0]
    for k in range(30):
        held = guard.check((k + 1) * PERIOD, HOME, folded, None, False)
        assert held.stop and held.refused and held.velocity_deg == [0.0] * 6
    lines = log.matching("would hit itself")
    assert len(lines) == 1 and "link_2/link_4" in lines[0]


def test_guard_looks_a_horizon_ahead_in_velocity_mode(twin: CollisionTwin) -> None:
    # folding joint_3 at 0.5 rad/s from 11 deg: the forearm meets the upper arm near 27 deg
    guard, log = make_guard(twin)
    path = drive(guard, [0.0, 0.0, 0.2, 0.0, 0.0, 0.0], [0, 0, 0.5, 0, 0, 0], 2.0)
    assert all(twin.contacts(q) == () for q in path)
    assert path[-1][2] > math.radians(20)  # it moved most of the way before being held
    assert len(log.matching("would hit itself within 0.15 s")) == 1
    away = guard.check(2.0, path[-1], None, [0, 0, -0.5, 0, 0, 0], True)
    assert not away.stop and away.velocity_deg[2] < 0


def test_an_arm_already_overlapping_may_only_move_out(twin: CollisionTwin) -> None:
    inside = [0.0, 0.0, math.radians(34), 0.0, 0.0, 0.0]
    assert twin.contacts(inside)
    guard, _ = make_guard(twin)
    assert not guard.check(0.0, inside, [0, 0, math.radians(30), 0, 0, 0], None, False).stop
    assert guard.check(PERIOD, inside, [0, 0, math.radians(45), 0, 0, 0], None, False).stop
