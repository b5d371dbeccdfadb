"""The AR4 hardware components against the firmware emulator, over real pseudo-terminals.

One controller manager on the wall clock at 60 Hz (as `ros2_control_node` runs it) drives the
arm and gripper of one emulator for the module; tests that break a line get an emulator of their
own. Every check reads the emulator's own joints, not the driver's idea of them.
"""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Iterator
from dataclasses import dataclass

import pytest

from ar4sim.control.controller_manager import ControllerManager
from ar4sim.control.lifecycle import LifecycleState
from ar4sim.control.resource_manager import ResourceManager
from ar4sim.control.wall_clock_driver import WallClockDriver
from ar4sim.description.xacro import process_xacro
from ar4sim.emulator import Emulator, EmulatorOptions
from ar4sim.packages.index import get_package_share_directory

MK3_OFFSETS = [170.0, -42.0, -89.0, -180.0, -105.0, -180.0]
FAST_HOMING = 50.0  # calibration_time_scale: the emulated homing takes under a second
JOINTS = [f"joint_{i}" for i in range(1, 7)]


def driver_urdf(emu: Emulator, **args: str) -> str:
    """The driver's URDF for `emu`; hardware params past upstream's go in as `<param>`s."""
    path = get_package_share_directory("annin_ar4_driver") / "urdf" / "ar.urdf.xacro"
    xacro_args = {"ar_model": emu.options.model, "serial_port": emu.teensy_device,
                  "arduino_serial_port": emu.nano_device or "/dev/null",
                  "include_gripper": "True" if emu.nano_device else "False",
                  "calibrate": args.pop("calibrate", "True")}
    for key in ("assume_calibrated", "guard"):
        if key in args:
            xacro_args[key] = args.pop(key)
    urdf = process_xacro(path, xacro_args)
    arm_extra = "".join(f'<param name="{k}">{v}</param>' for k, v in args.items()
                        if not k.startswith("gripper_"))
    # after the xacro's own params: the last of two same-named params wins
    urdf = urdf.replace("</hardware>", arm_extra + "</hardware>", 1)
    grip_extra = '<param name="boot_wait_s">0</param>' + "".join(
        f'<param name="{k.removeprefix("gripper_")}">{v}</param>' for k, v in args.items()
        if k.startswith("gripper_"))
    head, arm_block, rest = urdf.partition("</hardware>")
    return head + arm_block + rest.replace("</hardware>", grip_extra + "</hardware>", 1)


def arm_urdf_deg(emu: Emulator) -> list[float]:
    """The emulator's joints in URDF degrees."""
    return [math.degrees(q) for q in emu.urdf_joint_radians()]


def wait_for(condition, timeout_s: float, what: str) -> None:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if condition():
            return
        time.sleep(0.02)
    raise AssertionError(f"timed out after {timeout_s} s waiting for {what}")


@dataclass
class Rig:
    emu: Emulator
    cm: ControllerManager
    driver: WallClockDriver

    @property
    def rm(self) -> ResourceManager:
        return self.cm.resource_manager

    def velocity(self, values: list[float]) -> None:
        """Command the arm through the velocity group controller."""
        controller = self.cm.get("arm_velocity").controller
        assert controller.set_command(values) is None  # type: ignore[attr-defined]

    def jaw(self, value: float) -> None:
        controller = self.cm.get("jaw").controller
        assert controller.set_command([value]) is None  # type: ignore[attr-defined]

    def state(self, name: str) -> str:
        return self.cm.get(name).state.label

    def switch(self, activate: list[str], deactivate: list[str]) -> None:
        result = self.cm.switch_controllers(activate, deactivate, strictness=2,
                                            activate_asap=True, timeout_s=2.0)
        assert result.ok, result.message


@pytest.fixture(scope="module")
def rig() -> Iterator[Rig]:
    emu = Emulator(EmulatorOptions(model="mk3", gripper=True,
                                   calibration_time_scale=FAST_HOMING)).start()
    controllers = {
        "joint_state_broadcaster": "joint_state_broadcaster/JointStateBroadcaster",
        "arm_velocity": "velocity_controllers/JointGroupVelocityController",
        "jaw": "position_controllers/JointGroupPositionController",
    }
    params: dict[str, object] = {"update_rate": 60}
    params.update({f"{n}.type": t for n, t in controllers.items()})
    cm = ControllerManager(driver_urdf(emu), parameters=params, controller_parameters={
        "arm_velocity": {"joints": JOINTS}, "jaw": {"joints": ["gripper_jaw1_joint"]},
        "joint_state_broadcaster": {}})
    for name in controllers:
        cm.load_controller(name)
        cm.configure_controller(name)
    assert cm.switch_controllers(["joint_state_broadcaster", "jaw"], [], strictness=2).ok
    driver = WallClockDriver(cm)
    driver.start()
    try:
        yield Rig(emu, cm, driver)
    finally:
        driver.stop()
        for record in cm.resource_manager.components():
            cm.resource_manager.set_component_state(record.info.name, LifecycleState.FINALIZED)
        emu.close()


def test_start_up_calibrates_and_the_states_are_the_emulators_joints(rig):
    assert rig.emu.calibrated
    assert [r.state for r in rig.rm.components()] == [LifecycleState.ACTIVE] * 2
    arm = rig.rm.components()[0].component
    assert arm.calibration_counts and len(arm.calibration_counts) == 6
    time.sleep(0.1)
    measured = [math.degrees(rig.rm.loan_state_interface(f"{j}/position").get_value())
                for j in JOINTS]
    assert measured == pytest.approx(arm_urdf_deg(rig.emu), abs=0.05)
    # the rest pose: near the URDF zero on mk3 (spec §2.2)
    assert all(abs(v) < 0.1 for v in measured)


def test_velocity_moves_the_joint_and_the_watchdog_stops_it(rig):
    start = arm_urdf_deg(rig.emu)[0]
    rig.switch(["arm_velocity"], [])
    rig.velocity([0.3, 0, 0, 0, 0, 0])
    wait_for(lambda: arm_urdf_deg(rig.emu)[0] - start > 3.0, 3.0, "joint_1 to move 3°")
    moving_deg_s = [d for d in rig.emu.joint_degrees()]
    assert moving_deg_s  # (kept for the message below)
    rig.switch([], ["arm_velocity"])          # the command stream stops
    stopped_at = time.monotonic()
    # watchdog 0.2 s plus a cycle; a joint still turning at 0.3 rad/s would gain 5.7°/s
    time.sleep(0.35)
    first = arm_urdf_deg(rig.emu)[0]
    time.sleep(0.3)
    assert arm_urdf_deg(rig.emu)[0] == pytest.approx(first, abs=0.02), (
        f"joint_1 still moving {time.monotonic() - stopped_at:.2f} s after the commands stopped")
    # back where it came from, for the tests after this one
    rig.switch(["arm_velocity"], [])
    rig.velocity([-0.3, 0, 0, 0, 0, 0])
    wait_for(lambda: arm_urdf_deg(rig.emu)[0] - start < 0.5, 4.0, "joint_1 to come back")
    rig.switch([], ["arm_velocity"])


def test_the_gripper_opens_and_closes_clamped_to_its_travel(rig):
    rig.jaw(0.014)
    wait_for(lambda: rig.emu.gripper_angle() == 35, 1.0, "the servo at 35° (open)")
    jaw_state = rig.rm.loan_state_interface("gripper_jaw1_joint/position")
    wait_for(lambda: abs(jaw_state.get_value() - 0.014) < 1e-6, 1.0, "jaw state 0.014 m")
    assert rig.rm.loan_state_interface("gripper_jaw2_joint/position").get_value() == (
        pytest.approx(0.014))
    rig.jaw(0.0)
    wait_for(lambda: rig.emu.gripper_angle() == 0, 1.0, "the servo at 0° (closed)")


def test_estop_is_a_hardware_error_that_stops_the_controllers_until_reset(rig, caplog):
    caplog.set_level(logging.WARNING, logger="ar4sim")
    rig.switch(["arm_velocity"], [])
    rig.velocity([0.2, 0, 0, 0, 0, 0])
    time.sleep(0.2)
    rig.emu.press_estop()
    wait_for(lambda: rig.state("arm_velocity") == "inactive", 1.0, "the controller to stop")
    record = rig.rm.components()[0]
    assert record.state is LifecycleState.UNCONFIGURED
    assert record.last_error == "e-stop pressed"
    # ros2_control deactivates every controller of the failed component, the broadcaster too;
    # the gripper's controller runs on
    assert rig.state("joint_state_broadcaster") == "inactive"
    assert rig.state("jaw") == "active"
    text = caplog.text
    assert "Hardware in EStop state" in text and "set_hardware_component_state mk3 active" in text
    assert "hardware component 'mk3' failed and is now unconfigured: e-stop pressed" in text
    # while the button is held, re-activation (reset_estop.sh) is refused
    assert rig.rm.set_component_state("mk3", LifecycleState.ACTIVE) is LifecycleState.INACTIVE
    assert "still pressed" in record.component.last_error
    rig.emu.release_estop()
    assert rig.rm.set_component_state("mk3", LifecycleState.ACTIVE) is LifecycleState.ACTIVE
    assert not rig.emu.estop_latched
    held = arm_urdf_deg(rig.emu)
    rig.switch(["joint_state_broadcaster"], [])
    time.sleep(0.3)                              # nothing commands: the arm stays put
    assert arm_urdf_deg(rig.emu) == pytest.approx(held, abs=0.02)


# --- emulators of their own --------------------------------------------------------------------

@pytest.fixture()
def lone_emulator(request) -> Iterator[Emulator]:
    options = getattr(request, "param", {})
    emu = Emulator(EmulatorOptions(**{"model": "mk3", "calibration_time_scale": FAST_HOMING,
                                      **options})).start()
    try:
        yield emu
    finally:
        emu.close()


def bring_up(emu: Emulator, **args: str) -> ResourceManager:
    return ResourceManager(driver_urdf(emu, **args))


def command(rm: ResourceManager, interface: str, values: list[float]) -> None:
    for joint, value in zip(JOINTS, values, strict=True):
        name = f"{joint}/{interface}"
        if not rm.is_claimed(name):
            rm.claim_command_interface(name)
        rm._command[name].set_value(value)


def run_cycles(rm: ResourceManager, seconds: float, interface: str | None = None,
               values: list[float] | None = None) -> list[str]:
    failed: list[str] = []
    end = time.monotonic() + seconds
    while time.monotonic() < end and not failed:
        now = time.monotonic()
        failed += rm.read(now, 1 / 60)
        if interface is not None and values is not None:
            command(rm, interface, values)
        failed += rm.write(now, 1 / 60)
        time.sleep(1 / 60)
    return failed


def finalize(rm: ResourceManager) -> None:
    for record in rm.components():
        rm.set_component_state(record.info.name, LifecycleState.FINALIZED)


def test_deactivate_stops_the_arm_at_once(lone_emulator):
    rm = bring_up(lone_emulator)
    try:
        assert run_cycles(rm, 0.8, "velocity", [0.3, 0, 0, 0, 0, 0]) == []
        assert arm_urdf_deg(lone_emulator)[0] > 2.0
        # JV in deg/s becomes rad/s: at full speed after the 30°/s² ramp
        speed = rm.loan_state_interface("joint_1/velocity").get_value()
        assert speed == pytest.approx(0.3, abs=0.02)
        assert rm.set_component_state("mk3", LifecycleState.INACTIVE) is LifecycleState.INACTIVE
        first = arm_urdf_deg(lone_emulator)[0]
        time.sleep(0.2)  # upstream sends nothing here, and the joint would run on at 17°/s
        assert arm_urdf_deg(lone_emulator)[0] == pytest.approx(first, abs=0.02)
    finally:
        finalize(rm)


def test_an_uncalibrated_arm_refuses_motion(lone_emulator, caplog):
    caplog.set_level(logging.INFO, logger="ar4sim")
    rm = bring_up(lone_emulator, calibrate="False")
    try:
        assert not lone_emulator.calibrated
        before = lone_emulator.joint_degrees()
        assert run_cycles(rm, 0.4, "velocity", [0.3, 0, 0, 0, 0, 0]) == []
        assert lone_emulator.joint_degrees() == pytest.approx(before, abs=1e-6)
        assert "motion refused, the arm is not calibrated" in caplog.text
    finally:
        finalize(rm)


def test_calibrate_lowercase_true_calibrates_and_says_upstream_would_not(lone_emulator, caplog):
    caplog.set_level(logging.INFO, logger="ar4sim")
    rm = bring_up(lone_emulator, calibrate="true")
    try:
        assert lone_emulator.calibrated
        assert "upstream's driver only calibrates for exactly 'True'" in caplog.text
    finally:
        finalize(rm)


@pytest.mark.parametrize("lone_emulator", [{"firmware_version": "2.0.0"}], indirect=True)
def test_a_wrong_firmware_version_fails_at_once_naming_both(lone_emulator):
    start = time.monotonic()
    with pytest.raises(Exception, match=r"runs 2\.0\.0, this driver needs 2\.1\.0"):
        bring_up(lone_emulator, handshake_retries="0")
    assert time.monotonic() - start < 2.0


@pytest.mark.parametrize("lone_emulator", [{"firmware_version": "2.0.0"}], indirect=True)
def test_handshake_retries_only_when_asked(lone_emulator, caplog):
    caplog.set_level(logging.INFO, logger="ar4sim")
    with pytest.raises(Exception, match="version mismatch"):
        bring_up(lone_emulator, handshake_retries="2", handshake_retry_interval_s="0.05")
    assert caplog.text.count("Waiting for response from Teensy") == 3


@pytest.mark.parametrize("fault, message", [
    ("garble", "garbled: noise on the line or a wrong baud rate"),
    ("stall", "no 'JP' reply to 'JP'"),
    ("drop", "is gone (device unplugged"),
])
def test_line_faults_are_errors_that_stop_without_hanging(lone_emulator, fault, message):
    rm = bring_up(lone_emulator, calibrate="False",
                  assume_calibrated="yes-calibrated-since-power-on")
    try:
        assert run_cycles(rm, 0.2) == []
        lone_emulator.inject(fault)
        start = time.monotonic()
        failed = run_cycles(rm, 2.0)
        assert failed == ["mk3"]
        # a stall is three late replies in a row (two are only held cycles), 0.1 s each
        assert time.monotonic() - start < 2.0
        record = rm.components()[0]
        assert record.state is LifecycleState.UNCONFIGURED
        assert message in record.last_error
    finally:
        finalize(rm)


@pytest.mark.parametrize("lone_emulator", [{"gripper": True}], indirect=True)
def test_a_wrong_baud_rate_on_the_nano_is_named(lone_emulator):
    with pytest.raises(Exception, match="wrong baud rate"):
        bring_up(lone_emulator, gripper_baud_rate="9600")


@pytest.mark.parametrize("lone_emulator", [{"time_scale": 10.0}], indirect=True)
def test_position_mode_clamps_a_target_beyond_the_limit(lone_emulator, caplog):
    caplog.set_level(logging.WARNING, logger="ar4sim")
    rm = bring_up(lone_emulator, velocity_control_enabled="False")
    try:
        target = [0.0, 0.0, 0.0, 0.0, 2.5, 0.0]    # joint_5 limit: 105° = 1.8326 rad
        # the resource manager clamps into the URDF limit first; the guard keeps a margin
        assert run_cycles(rm, 1.5, "position", target) == []
        joint_5 = arm_urdf_deg(lone_emulator)[4]
        assert 100.0 < joint_5 <= 105.0 - 0.9, joint_5
        assert "target" in caplog.text and "clamped" in caplog.text
    finally:
        finalize(rm)


def gripper_cycles(rm: ResourceManager, seconds: float, jaw: float) -> list[str]:
    name = "gripper_jaw1_joint/position"
    if not rm.is_claimed(name):
        rm.claim_command_interface(name)
    failed: list[str] = []
    end = time.monotonic() + seconds
    while time.monotonic() < end and not failed:
        now = time.monotonic()
        failed += rm.read(now, 1 / 60)
        rm._command[name].set_value(jaw)
        failed += rm.write(now, 1 / 60)
        time.sleep(1 / 60)
    return failed


@pytest.mark.parametrize("lone_emulator", [{"gripper": True}], indirect=True)
def test_overcurrent_protection_backs_the_stalled_jaws_off(lone_emulator, caplog):
    caplog.set_level(logging.INFO, logger="ar4sim")
    rm = bring_up(lone_emulator, calibrate="False", gripper_use_overcurrent_protection="true",
                  gripper_ACS712_version_current="20")
    try:
        assert gripper_cycles(rm, 0.3, 0.0) == []
        assert lone_emulator.gripper_angle() == 0
        lone_emulator.set_gripper_current(3.0)          # the jaws press on something
        assert gripper_cycles(rm, 2.5, 0.0) == []
        # > 75 % of 2 s above 2 A, then 0.02 mm more open per cycle: 0.4 mm is one degree
        assert lone_emulator.gripper_angle() >= 1
        assert "exceeded 2.0 A" in caplog.text
        lone_emulator.set_gripper_current(0.1)
        assert gripper_cycles(rm, 2.0, 0.0) == []
        assert "Current levels normalized" in caplog.text
        backed_off = lone_emulator.gripper_angle()
        assert backed_off >= 1                            # stays backed off …
        assert gripper_cycles(rm, 0.2, 0.010) == []
        assert lone_emulator.gripper_angle() == 25        # … until a more open command
    finally:
        finalize(rm)


@pytest.mark.parametrize("lone_emulator", [{"gripper": True}], indirect=True)
def test_a_silent_nano_is_an_error_not_a_hang(lone_emulator):
    rm = bring_up(lone_emulator, calibrate="False")
    try:
        assert gripper_cycles(rm, 0.2, 0.005) == []
        lone_emulator.inject("nano:stall")
        start = time.monotonic()
        assert gripper_cycles(rm, 3.0, 0.005) == ["ar_servo_gripper"]
        assert time.monotonic() - start < 2.0  # three 100 ms deadlines in a row, then the error
        record = rm.components()[1]
        assert "no reply to 'SP0' from the Nano" in record.last_error
        assert record.state is LifecycleState.UNCONFIGURED
    finally:
        finalize(rm)


def test_the_link_logs_db_lines_and_raises_er_lines(lone_emulator):
    from ar4sim.control.hardware.ar4.teensy_link import FirmwareError, TeensyLink

    lines: list[tuple[str, str]] = []
    link = TeensyLink.open(lone_emulator.teensy_device, log=lambda lv, m: lines.append((lv, m)))
    try:
        assert link.handshake("mk3") == "2.1.0"
        # 75 °/s is above the firmware's 60: it says so in a DB line before its ES reply
        assert link.move_velocity([75.0, 0, 0, 0, 0, 0]) is False
        assert ("debug", "DB: joint A speed 75.000000 > 60.000000, clipping.") in lines
        assert link.move_velocity([0.0] * 6) is False
        with pytest.raises(FirmwareError, match="ER: Invalid calibration sequence"):
            link.calibrate("4012345", 5.0)
        assert link.read_positions() == pytest.approx(lone_emulator.joint_degrees(), abs=1e-5)
    finally:
        link.close()
