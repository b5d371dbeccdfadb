"""The AR4 driver's pieces that need no board: wire formats, reply parsing, parameters, ports."""

from __future__ import annotations

import math
import os
import pty
import shutil
import subprocess
import sys

import pytest

from ar4sim.control.hardware.ar4 import conversions as cv
from ar4sim.control.hardware.ar4.arm import ARHardwareInterface, check_calib_sequence
from ar4sim.control.hardware.ar4.gripper import ARServoGripperHWInterface, OvercurrentProtection
from ar4sim.control.hardware.ar4.teensy_link import LinkError, TeensyLink
from ar4sim.control.hardware.component_parser import parse_control_resources
from ar4sim.control.hardware.plugins import builtin_hardware
from ar4sim.control.return_type import CallbackReturn
from ar4sim.description.xacro import process_xacro
from ar4sim.packages.index import get_package_share_directory

MK3_OFFSETS = [170.0, -42.0, -89.0, -180.0, -105.0, -180.0]


def driver_urdf(**args: str) -> str:
    path = get_package_share_directory("annin_ar4_driver") / "urdf" / "ar.urdf.xacro"
    return process_xacro(path, {"ar_model": "mk3", **args})


def test_commands_are_fixed_point_six_decimals_all_letters_newline_only():
    line = cv.joint_command("MV", [28.64789, 0, -0.0, 1e-7, 123456.5, -3])
    assert line == ("MVA28.647890B0.000000C0.000000D0.000000E123456.500000F-3.000000\n")
    assert "\r" not in line and "e" not in line  # no exponent (the letters are capitals)
    with pytest.raises(ValueError, match="only finite"):
        cv.joint_command("MT", [math.nan, 0, 0, 0, 0, 0])
    with pytest.raises(ValueError, match="needs 6 values"):
        cv.joint_command("MT", [0.0] * 5)


def test_frames_round_trip_with_the_mk3_offsets():
    # the spec's example: the URDF zero pose is MT -170, 42, 89, 180, 105, 180 on mk3
    fw = cv.urdf_rad_to_firmware([0.0] * 6, MK3_OFFSETS)
    assert fw == pytest.approx([-170.0, 42.0, 89.0, 180.0, 105.0, 180.0])
    rest = cv.parse_joint_values(
        "JPA-169.987503B41.993999C88.991997D180.000000E104.985085F180.000000", "JP")
    rad = cv.firmware_to_urdf_rad(rest, MK3_OFFSETS)
    assert math.degrees(rad[0]) == pytest.approx(0.0125, abs=1e-3)
    assert cv.urdf_rad_to_firmware(rad, MK3_OFFSETS) == pytest.approx(rest)


@pytest.mark.parametrize("line, why", [
    ("JPA1B2C3D4E5", "unparseable 'JP' reply"),          # a letter missing: upstream goes short
    ("JPA1B2C3D4E5Fx", "unparseable 'JP' reply"),
    ("JVA0B0C0D0E0F0", "expected a 'JP' reply"),
    ("!#$%&*+?@^", "expected a 'JP' reply"),
])
def test_malformed_joint_replies_are_refused_with_the_line(line, why):
    with pytest.raises(cv.ReplyError, match=why):
        cv.parse_joint_values(line, "JP")


def test_handshake_and_estop_replies():
    assert cv.parse_handshake("STA1B2.1.0C1Dmk3") == (True, "2.1.0", True, "mk3")
    assert cv.parse_handshake("STA0B2.0.0C1Dmk3") == (False, "2.0.0", True, "mk3")
    assert cv.parse_estop("ES1") is True and cv.parse_estop("ES0") is False
    with pytest.raises(cv.ReplyError, match="ES0 or ES1"):
        cv.parse_estop("ES")
    assert cv.parse_calibration("JCA-12B3C0D7E1F2") == [-12, 3, 0, 7, 1, 2]


def test_gripper_mapping_clamps_before_mapping():
    mapping = cv.GripperMapping(0.0, 0.014, 0, 35)
    assert mapping.to_angle(0.01) == 25           # upstream's truncation
    assert mapping.to_angle(0.014) == 35
    assert mapping.to_angle(-0.5) == 0            # upstream would send a negative angle
    assert mapping.to_angle(1.0) == 35            # … or 2500, read as microseconds by Servo
    assert mapping.to_position(30) == pytest.approx(0.012)
    with pytest.raises(ValueError, match="must be below"):
        cv.GripperMapping(0.0, 0.014, 35, 0)


def test_calib_sequence_checks():
    assert check_calib_sequence("0012345") == "0012345"
    assert check_calib_sequence("3543210") == "3543210"
    with pytest.raises(ValueError, match="Invalid calib_sequence length: 6. Expected: 7"):
        check_calib_sequence("001234")
    with pytest.raises(ValueError, match="first digit"):
        check_calib_sequence("4012345")
    with pytest.raises(ValueError, match="each exactly once"):
        check_calib_sequence("0012344")


def test_overcurrent_protection_backs_the_jaws_off_while_stalled():
    lines: list[tuple[str, str]] = []
    guard = OvercurrentProtection(lambda level, msg: lines.append((level, msg)))
    t = 0.0
    for _ in range(60):                            # 1 s of 3 A at 60 Hz: over the 75 % mark
        guard.sample(t, 3.0)
        t += 1 / 60
    assert guard.active
    sent = [guard.adjust(0.0) for _ in range(60)]
    assert sent[-1] == pytest.approx(60 * OvercurrentProtection.STEP_M)
    assert any("exceeded" in m for level, m in lines if level == "warn")
    for _ in range(200):                           # currents back to normal
        guard.sample(t, 0.1)
        t += 1 / 60
    assert not guard.active
    assert guard.adjust(0.0) == pytest.approx(sent[-1])    # stays backed off …
    assert guard.adjust(0.01) == 0.01                        # … until a more open command


def test_plugins_are_registered_by_their_upstream_names():
    hardware = builtin_hardware()
    assert isinstance(hardware["annin_ar4_driver/ARHardwareInterface"](), ARHardwareInterface)
    assert isinstance(hardware["annin_ar4_driver/ARServoGripperHWInterface"](),
                      ARServoGripperHWInterface)


def test_driver_urdf_carries_upstream_parameters():
    infos = {i.name: i for i in parse_control_resources(
        driver_urdf(serial_port="/dev/ttyACM3", arduino_serial_port="/dev/ttyUSB4"))}
    arm, gripper = infos["mk3"], infos["ar_servo_gripper"]
    assert arm.plugin_name == "annin_ar4_driver/ARHardwareInterface"
    assert arm.hardware_parameters["serial_port"] == "/dev/ttyACM3"
    assert arm.hardware_parameters["calib_sequence"] == "0012345"
    assert [float(j.parameters["position_offset"]) for j in arm.joints] == MK3_OFFSETS
    assert gripper.plugin_name == "annin_ar4_driver/ARServoGripperHWInterface"
    assert gripper.hardware_parameters["serial_port"] == "/dev/ttyUSB4"
    no_gripper = parse_control_resources(driver_urdf(include_gripper="False"))
    assert [i.name for i in no_gripper] == ["mk3"]


def arm_info(**params: str):
    info = parse_control_resources(driver_urdf())[0]
    from dataclasses import replace

    return replace(info, hardware_parameters={**info.hardware_parameters, **params})


@pytest.mark.parametrize("params, message", [
    ({"ar_model": "mk4"}, "'ar_model' = 'mk4'; valid: mk1, mk2, mk3"),
    ({"calibrate": "yes"}, "'calibrate' = 'yes'; valid: True, False"),
    ({"velocity_control_enabled": "maybe"}, "velocity_control_enabled"),
    ({"reply_timeout_s": "soon"}, "'reply_timeout_s' = 'soon' is not a number"),
    ({"guard": "off"}, "off-i-accept-the-risk"),
    ({"serial_port": "/dev/ar4sim-no-such-port"}, "no such device"),
    ({"serial_port": "/dev/null"}, "not a serial device"),
    ({"serial_port": "/dev/null", "baud_rate": "12345"}, "baud rate 12345 is not valid"),
])
def test_arm_on_init_fails_fast_naming_the_problem(params, message):
    arm = ARHardwareInterface()
    assert arm.on_init(arm_info(**params)) is CallbackReturn.ERROR
    assert message in arm.last_error


def test_permission_denied_names_the_dialout_group():
    # A device nobody may open; the check runs without the capabilities that let root pass
    # (as an ordinary user outside 'dialout' is), so the open fails for real.
    if shutil.which("setpriv") is None:
        pytest.fail("setpriv (util-linux) is needed to open a device without root's overrides")
    master, slave = pty.openpty()
    try:
        device = os.ttyname(slave)
        os.chmod(device, 0)
        code = ("from ar4sim.control.hardware.ar4.teensy_link import TeensyLink, LinkError\n"
                f"try:\n    TeensyLink.open({device!r})\n"
                "except LinkError as exc:\n    print(exc)\n")
        caps = "-dac_override,-dac_read_search"
        done = subprocess.run(["setpriv", f"--bounding-set={caps}", f"--inh-caps={caps}",
                               sys.executable, "-c", code], capture_output=True, text=True,
                              timeout=60)
        assert "permission denied" in done.stdout and "dialout" in done.stdout, done
    finally:
        os.close(slave)
        os.close(master)


def test_a_silent_line_times_out_instead_of_hanging():
    # A pseudo-terminal with nobody answering at the far end: the deadline has to end the wait.
    master, slave = pty.openpty()
    try:
        link = TeensyLink.open(os.ttyname(slave), reply_timeout_s=0.05)
        with pytest.raises(LinkError, match="no 'JP' reply to 'JP' .* within 50 ms"):
            link.read_positions()
        assert os.read(master, 100) == b"JP\n"          # what went out: newline only
        os.write(master, b"JPA0B0C0D0E0F0\r\n")           # too late: flushed before the next
        with pytest.raises(LinkError, match="within 50 ms"):
            link.read_velocities()
        link.close()
    finally:
        os.close(slave)
        os.close(master)


def test_a_failed_write_runs_on_error_and_a_failed_on_error_finalizes():
    from ar4sim.control.lifecycle import LifecycleState
    from ar4sim.control.resource_manager import ResourceManager
    from ar4sim.control.return_type import ReturnType

    from .ar4_urdf import ar4_urdf

    rm = ResourceManager(ar4_urdf())
    arm, gripper = (r.component for r in rm.components())
    calls: list[str] = []

    def failing_write(time_s, period_s):
        return ReturnType.ERROR

    def recovering_on_error():
        calls.append("arm")
        return CallbackReturn.SUCCESS

    def failing_on_error():
        calls.append("gripper")
        return CallbackReturn.FAILURE

    arm.write = failing_write  # type: ignore[method-assign]
    gripper.write = failing_write  # type: ignore[method-assign]
    arm.on_error = recovering_on_error  # type: ignore[method-assign]
    gripper.on_error = failing_on_error  # type: ignore[method-assign]
    assert rm.write(0.0, 0.01) == ["mk1", "ar_gripper"]
    assert calls == ["arm", "gripper"]
    states = {r.info.name: r.state for r in rm.components()}
    assert states == {"mk1": LifecycleState.UNCONFIGURED, "ar_gripper": LifecycleState.FINALIZED}
    # unconfigured is recoverable (what reset_estop.sh does); finalized is not
    assert rm.set_component_state("mk1", LifecycleState.ACTIVE) is LifecycleState.ACTIVE
    assert rm.set_component_state("ar_gripper", LifecycleState.ACTIVE) is (
        LifecycleState.FINALIZED)
