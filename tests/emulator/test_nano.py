"""The emulated Nano gripper board over its pty (spec ar4-driver §3)."""

from __future__ import annotations

from collections.abc import Iterator

import pytest

from ar4sim.emulator import Emulator, EmulatorError, EmulatorOptions

from .serial_client import Port


@pytest.fixture(scope="module")
def gripper() -> Iterator[tuple[Emulator, Port]]:
    emu = Emulator(EmulatorOptions(gripper=True), log=lambda text: None).start()
    assert emu.nano_device is not None
    port = Port(emu.nano_device)
    yield emu, port
    port.close()
    emu.close()


def test_version_and_boot_angle(gripper: tuple[Emulator, Port]) -> None:
    emu, port = gripper
    assert port.exchange("ST\n") == b"0.1.0\r\n"
    # setup() writes 30°: the first SP0 the driver sends returns it.
    assert port.exchange("SP0\n") == b"30\r\n"
    assert emu.gripper_angle() == 30.0


@pytest.mark.parametrize(
    ("command", "angle"),
    [("SV0P25\n", b"25"), ("SV0P35\n", b"35"), ("SV0P0\n", b"0"), ("SV0P200\n", b"180"),
     ("SV0P-7\n", b"0"), ("SV0P1500\n", b"92")],
)
def test_servo_write_then_read(gripper: tuple[Emulator, Port], command: str, angle: bytes) -> None:
    emu, port = gripper
    assert port.exchange(command) == b"Done\r\n"
    assert port.exchange("SP0\n") == angle + b"\r\n"
    assert emu.gripper_angle() == float(angle)


def test_current_sensor_follows_the_part_rating(gripper: tuple[Emulator, Port]) -> None:
    emu, port = gripper
    emu.set_gripper_current(0.0)
    assert port.exchange("CR\n") == b"0.00\r\n"
    emu.set_gripper_current(2.5)
    # 5 A part, 185 mV/A: 2.9625 V reads as ADC 606, which is 2.48 A.
    assert port.exchange("CR\n") == b"2.48\r\n"
    assert port.exchange("ACX20\n") == b"Done\r\n"
    assert port.exchange("CR\n") == b"2.49\r\n"  # 100 mV/A: ADC 563
    assert port.exchange("ACX5\n") == b"Done\r\n"
    emu.set_gripper_current(0.0)


def test_echo_keeps_the_newline_and_unknown_is_silent(gripper: tuple[Emulator, Port]) -> None:
    _, port = gripper
    assert port.exchange("TMhello\n", lines=2) == b"hello\n\r\n"
    assert port.silent("XX\nSP9\n")
    assert port.exchange("SP0\n").endswith(b"\r\n")


def test_wrong_nano_version_option() -> None:
    emu = Emulator(EmulatorOptions(gripper=True, nano_firmware_version="0.0.9")).start()
    try:
        assert emu.nano_device is not None
        port = Port(emu.nano_device)
        assert port.exchange("ST\n") == b"0.0.9\r\n"
        port.close()
    finally:
        emu.close()


def test_wrong_baud_garbles_the_uart_but_not_the_teensy() -> None:
    emu = Emulator(EmulatorOptions(gripper=True), log=lambda text: None).start()
    try:
        assert emu.nano_device is not None
        nano = Port(emu.nano_device, baudrate=9600)
        reply = nano.exchange("ST\n")
        assert len(reply) == len(b"0.1.0\r\n") and reply.endswith(b"\r\n")
        assert reply != b"0.1.0\r\n"
        nano.close()
        teensy = Port(emu.teensy_device, baudrate=9600)  # USB CDC ignores the rate
        assert teensy.exchange("STA2.1.0Bmk3\n") == b"STA1B2.1.0C1Dmk3\r\n"
        teensy.close()
    finally:
        emu.close()


def test_no_gripper_without_the_option() -> None:
    with Emulator(EmulatorOptions(), log=lambda text: None) as emu:
        assert emu.nano_device is None
        with pytest.raises(EmulatorError, match="start the emulator with the gripper"):
            emu.gripper_angle()
        with pytest.raises(EmulatorError, match="no Nano"):
            emu.inject("nano:stall")
