"""The emulated Teensy over its pty, byte for byte as spec ar4-driver §1-2 describes the sketch."""

from __future__ import annotations

import time
from collections.abc import Iterator

import pytest

from ar4sim.emulator import Emulator, EmulatorError, EmulatorOptions
from ar4sim.emulator.models import model_constants

from .serial_client import Port, angles, handshake, mt, mv

MK3_REST_JP = b"JPA-169.987503B41.993999C88.991997D180.000000E104.985085F180.000000\r\n"
ZERO_JP = b"JPA0.000000B0.000000C0.000000D0.000000E0.000000F0.000000\r\n"
FAST_CAL = 1000.0


def _start(**fields: object) -> tuple[Emulator, Port]:
    emu = Emulator(EmulatorOptions(**fields), log=lambda text: None).start()  # type: ignore[arg-type]
    return emu, Port(emu.teensy_device)


@pytest.fixture
def fresh() -> Iterator[tuple[Emulator, Port]]:
    """A just-powered mk3 box and a port on it, no handshake yet."""
    emu, port = _start(calibration_time_scale=FAST_CAL)
    yield emu, port
    port.close()
    emu.close()


@pytest.fixture(scope="module")
def homed() -> Iterator[tuple[Emulator, Port]]:
    """One mk3 box, handshaken and calibrated, shared by the motion tests (4x firmware time)."""
    emu, port = _start(calibration_time_scale=FAST_CAL, time_scale=4.0)
    assert handshake(port) == b"STA1B2.1.0C1Dmk3\r\n"
    assert port.exchange("JC0012345\n", timeout_s=30).startswith(b"JCA")
    time.sleep(0.1)
    yield emu, port
    port.close()
    emu.close()


def _settle(port: Port) -> None:
    """Stop every joint and drop any reply still in flight."""
    port.exchange(mv(0, 0, 0, 0, 0, 0))
    port.serial.reset_input_buffer()


# -- handshake ---------------------------------------------------------------------------------


def test_handshake_match_reports_versions_and_model(fresh: tuple[Emulator, Port]) -> None:
    emu, port = fresh
    assert handshake(port) == b"STA1B2.1.0C1Dmk3\r\n"
    assert emu.model == "mk3"


def test_driver_version_mismatch_still_sets_the_model_and_keeps_answering(
    fresh: tuple[Emulator, Port],
) -> None:
    _, port = fresh
    assert handshake(port, version="1.9.0") == b"STA0B2.1.0C1Dmk3\r\n"
    assert port.exchange("JP\n") == ZERO_JP


def test_firmware_version_option_makes_the_reply_name_it() -> None:
    emu, port = _start(firmware_version="2.0.0")
    try:
        assert handshake(port) == b"STA0B2.0.0C1Dmk3\r\n"
    finally:
        port.close()
        emu.close()


def test_carriage_return_before_newline_breaks_the_model(fresh: tuple[Emulator, Port]) -> None:
    _, port = fresh
    # The model would read "mk3\r": no model is set, and nothing else is answered.
    assert port.exchange("STA2.1.0Bmk3\r\n") == b"STA1B2.1.0C0D\r\n"
    assert port.silent("JP\n")


def test_unknown_model_keeps_the_previous_one(fresh: tuple[Emulator, Port]) -> None:
    _, port = fresh
    assert handshake(port, model="mk1") == b"STA1B2.1.0C1Dmk1\r\n"
    assert handshake(port, model="mk9") == b"STA1B2.1.0C0Dmk1\r\n"


def test_silence_before_a_model_and_for_unknown_commands(fresh: tuple[Emulator, Port]) -> None:
    _, port = fresh
    assert port.silent("JP\nJV\nMVA0B0C0D0E0F0\nRE\nJC0012345\n")
    handshake(port)
    assert port.silent("XX\n\nJ\n")
    # Power-up: the encoders read 0 wherever the arm stands, so JP is all zeros.
    assert port.exchange("JP\n") == ZERO_JP


# -- calibration -------------------------------------------------------------------------------


def test_calibration_reaches_the_rest_pose(fresh: tuple[Emulator, Port]) -> None:
    emu, port = fresh
    handshake(port)
    assert not emu.calibrated
    started = time.monotonic()
    reply = port.exchange("JC0012345\n", timeout_s=30)
    assert reply.startswith(b"JCA") and reply.endswith(b"\r\n"), reply
    counts = angles(reply)
    assert all(value == int(value) for value in counts)
    # The raw counts are the encoders at the switches, measured from the power-up pose: J1's
    # switch lies 170° below rest, counted up (ENC_DIR -1) at 5 counts per motor step.
    assert counts[0] == pytest.approx(170 * 88.8889 * 5, rel=0.02)
    assert emu.calibrated
    # Seconds of firmware time: about 30 s for mk3, run here FAST_CAL times faster.
    assert time.monotonic() - started < 10
    time.sleep(0.3)
    assert port.exchange("JP\n") == MK3_REST_JP


def test_mk1_rest_pose_is_the_rest_steps() -> None:
    emu, port = _start(model="mk1", calibration_time_scale=FAST_CAL)
    try:
        handshake(port, model="mk1")
        assert port.exchange("JC3012345\n", timeout_s=30).startswith(b"JCA")
        time.sleep(0.3)
        constants = model_constants("mk1")
        expected = [constants.rest_deg(i) for i in range(6)]
        assert angles(port.exchange("JP\n")) == pytest.approx(expected, abs=1e-6)
        assert expected[0] == pytest.approx(-7555 / 44.44444444)
    finally:
        port.close()
        emu.close()


@pytest.mark.parametrize(
    ("command", "reply"),
    [
        ("JC9012345\n", b"ER: Invalid calibration sequence.\r\n"),
        ("JC00123\n", b"ER: Invalid sequence length.\r\n"),
        ("JC\n", b"ER: Invalid sequence length.\r\n"),
    ],
)
def test_calibration_sequence_errors(
    fresh: tuple[Emulator, Port], command: str, reply: bytes
) -> None:
    emu, port = fresh
    handshake(port)
    assert port.exchange(command) == reply
    assert not emu.calibrated


def test_published_mk3_calibration_speed_times_out_at_the_switch() -> None:
    emu, port = _start(calibration_time_scale=FAST_CAL, calibration_speed="published")
    try:
        handshake(port)
        # joint_1 needs 30 s at 500 steps/s from rest: over the sketch's 20 s limit.
        assert port.exchange("JC0012345\n", timeout_s=30) == (
            b"ER: Failed to move to limit switches.\r\n"
        )
        assert not emu.calibrated
    finally:
        port.close()
        emu.close()


def test_estop_during_calibration_fails_it(fresh: tuple[Emulator, Port]) -> None:
    emu, port = fresh
    handshake(port)
    emu.press_estop()
    before = emu.true_joint_degrees()
    assert port.exchange("JC0012345\n", timeout_s=30) == (
        b"ER: Failed to move to limit switches.\r\n"
    )
    assert emu.true_joint_degrees() == before


def test_joint_pressing_its_switch_backs_off_first() -> None:
    constants = model_constants("mk1")
    start = [constants.rest_deg(i) for i in range(6)]
    start[1] = -1.0  # joint_2 already past its switch (firmware 0°)
    emu, port = _start(model="mk1", calibration_time_scale=FAST_CAL, power_up_deg=start)
    try:
        handshake(port, model="mk1")
        assert port.exchange("JC3102345\n", timeout_s=30).startswith(b"JCA")
        time.sleep(0.3)
        assert angles(port.exchange("JP\n"))[1] == pytest.approx(constants.rest_deg(1))
    finally:
        port.close()
        emu.close()


# -- motion ------------------------------------------------------------------------------------


def test_mv_clips_with_a_db_line_before_es(homed: tuple[Emulator, Port]) -> None:
    _, port = homed
    reply = port.exchange(mv(75, 0, 0, 0, 0, -61.5), lines=3)
    assert reply == (
        b"DB: joint A speed 75.000000 > 60.000000, clipping.\n"
        b"DB: joint F speed -61.500000 > 60.000000, clipping.\n"
        b"ES0\r\n"
    )
    _settle(port)


def test_mv_moves_at_the_clipped_speed(homed: tuple[Emulator, Port]) -> None:
    emu, port = homed
    _settle(port)
    port.exchange(mv(45, 0, 0, 0, -90, 0), lines=2)
    time.sleep(0.75)  # 3 s of firmware time: the 2 s ramp at 30 °/s² is over
    # JV divides whole steps by the time between two step edges: joint_1's speed comes out
    # exact; joint_5's encoder (2.5 counts a step) makes its estimate jitter.
    assert angles(port.exchange("JV\n"))[0] == pytest.approx(45.0, abs=0.3)
    first = angles(port.exchange("JP\n"))
    t0 = time.monotonic()
    time.sleep(0.25)
    second = angles(port.exchange("JP\n"))
    elapsed_fw = (time.monotonic() - t0) * 4.0
    speed = (second[4] - first[4]) / elapsed_fw
    assert speed == pytest.approx(-60.0, abs=6.0)
    assert angles(port.exchange("JV\n"))[4] == pytest.approx(-60.0, abs=6.0)
    # Other joints stayed; positions are whole motor steps.
    assert second[1:4] == first[1:4]
    steps = second[4] * model_constants("mk3").steps_per_deg[4]
    assert steps == pytest.approx(round(steps), abs=1e-3)
    # A zero MV stops the joint at once.
    port.exchange(mv(0, 0, 0, 0, 0, 0))
    stopped = angles(port.exchange("JP\n"))
    time.sleep(0.1)
    assert angles(port.exchange("JP\n")) == stopped
    assert emu.joint_degrees() == pytest.approx(stopped, abs=1e-6)


def test_mv_speeds_up_at_the_acceleration_limit(homed: tuple[Emulator, Port]) -> None:
    _, port = homed
    _settle(port)
    start = angles(port.exchange("JP\n"))[1]
    port.exchange(mv(0, 30, 0, 0, 0, 0))
    time.sleep(0.25)  # 1 s of firmware time: 30 °/s² reaches 30 °/s, having moved ~15°
    moved = angles(port.exchange("JP\n"))[1] - start
    port.exchange(mv(0, 0, 0, 0, 0, 0))
    assert 8.0 < moved < 24.0


def _wait_until_at(emu: Emulator, target: list[float], timeout_s: float = 5.0) -> None:
    """Wait until the joints stand still near `target` (°)."""
    deadline = time.monotonic() + timeout_s
    last = emu.joint_degrees()
    while time.monotonic() < deadline:
        time.sleep(0.05)
        now = emu.joint_degrees()
        if now == last and now == pytest.approx(target, abs=0.05):
            return
        last = now


def test_mt_reaches_the_target_and_does_not_check_limits(homed: tuple[Emulator, Port]) -> None:
    emu, port = homed
    _settle(port)
    here = angles(port.exchange("JP\n"))
    target = list(here)
    target[2] = here[2] + 10.0
    target[1] = -2.0  # below joint_2's firmware range [0, 132]: the sketch moves there anyway
    assert port.exchange(mt(*target)) == b"ES0\r\n"
    _wait_until_at(emu, target)
    reached = angles(port.exchange("JP\n"))
    assert reached[2] == pytest.approx(target[2], abs=0.05)
    assert reached[1] == pytest.approx(-2.0, abs=0.05)
    # An MT within 2 motor steps of here keeps the previous target: no motion.
    nudged = list(reached)
    nudged[2] += 0.01
    assert port.exchange(mt(*nudged)) == b"ES0\r\n"
    time.sleep(0.1)
    assert angles(port.exchange("JP\n")) == reached
    # Back where it was, for the next test.
    port.exchange(mt(*here))
    _wait_until_at(emu, here)
    assert angles(port.exchange("JP\n")) == pytest.approx(here, abs=0.05)


def test_mt_over_380_panics_in_two_lines_without_moving(homed: tuple[Emulator, Port]) -> None:
    emu, port = homed
    _settle(port)
    before = emu.true_joint_degrees()
    reply = port.exchange("MTA-100.000000B400.000000C0D0E0F0\n", lines=2)
    assert reply == b"ER: panic, joint B value 400.000000 out of range\nES0\r\n"
    time.sleep(0.2)
    assert emu.true_joint_degrees() == before


def test_missing_joint_letter_panics_then_answers_es(homed: tuple[Emulator, Port]) -> None:
    _, port = homed
    _settle(port)
    assert port.exchange("MVA1.0B2.0\n", lines=2) == b"ER: panic, missing joint C\nES0\r\n"
    _settle(port)


def test_jv_below_5_deg_s_reports_the_commanded_speed(homed: tuple[Emulator, Port]) -> None:
    _, port = homed
    _settle(port)
    port.exchange(mv(0, 0, 3, 0, 0, 0))
    time.sleep(0.2)  # 0.8 s of firmware time: the 0.1 s ramp to 3 °/s is long over
    assert port.exchange("JV\n") == (
        b"JVA0.000000B0.000000C3.000000D0.000000E0.000000F0.000000\r\n"
    )
    port.exchange(mv(0, 0, 0, 0, 0, 0))
    time.sleep(0.05)
    assert port.exchange("JV\n") == (
        b"JVA0.000000B0.000000C0.000000D0.000000E0.000000F0.000000\r\n"
    )


def test_estop_halts_at_once_and_jv_holds_its_last_value(homed: tuple[Emulator, Port]) -> None:
    emu, port = homed
    _settle(port)
    port.exchange(mv(0, 0, 0, 0, 0, -3))
    time.sleep(0.2)
    emu.press_estop()
    held = emu.true_joint_degrees()
    time.sleep(0.1)
    assert emu.true_joint_degrees() == held
    assert angles(port.exchange("JV\n"))[5] == pytest.approx(-3.0)
    emu.release_estop()
    assert port.exchange("RE\n") == b"ES0\r\n"
    time.sleep(0.05)
    assert angles(port.exchange("JV\n"))[5] == 0.0
    assert emu.true_joint_degrees() == held


# -- e-stop ------------------------------------------------------------------------------------


def test_estop_latches_until_re_after_release(homed: tuple[Emulator, Port]) -> None:
    emu, port = homed
    _settle(port)
    emu.press_estop()
    held_at = emu.true_joint_degrees()
    assert port.exchange(mv(0, 0, 10, 0, 0, 0)) == b"ES1\r\n"
    time.sleep(0.2)
    assert emu.true_joint_degrees() == held_at
    assert port.exchange("RE\n") == b"ES1\r\n"  # still held: refused
    emu.release_estop()
    assert port.exchange(mv(0, 0, 10, 0, 0, 0)) == b"ES1\r\n"  # latched
    time.sleep(0.2)
    assert emu.true_joint_degrees() == held_at
    assert port.exchange("RE\n") == b"ES0\r\n"
    # RE dropped the MV given while stopped: nothing resumes.
    time.sleep(0.2)
    assert emu.true_joint_degrees() == held_at
    assert port.exchange(mv(0, 0, 0, 0, 0, 0)) == b"ES0\r\n"


def test_options_are_validated() -> None:
    with pytest.raises(EmulatorError, match="valid models are mk1, mk2, mk3"):
        Emulator(EmulatorOptions(model="mk4"))
    with pytest.raises(EmulatorError, match="calibration_time_scale must be"):
        Emulator(EmulatorOptions(calibration_time_scale=0))
    with pytest.raises(EmulatorError, match="6 finite angles"):
        Emulator(EmulatorOptions(power_up_deg=[0.0, 1.0]))
    with pytest.raises(EmulatorError, match="before start"):
        _ = Emulator(EmulatorOptions()).teensy_device
