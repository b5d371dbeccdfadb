"""Faults on the emulated lines, seen from the driver's side of the pty."""

from __future__ import annotations

import time
from collections.abc import Iterator

import pytest
import serial

from ar4sim.emulator import Emulator, EmulatorOptions, FaultError, parse_fault
from ar4sim.emulator.control import QuitRequested, execute

from .serial_client import Port, handshake, mv

JP_PREFIX = b"JPA"


@pytest.fixture
def box() -> Iterator[tuple[Emulator, Port]]:
    emu = Emulator(EmulatorOptions(gripper=True), log=lambda text: None).start()
    port = Port(emu.teensy_device)
    assert handshake(port) == b"STA1B2.1.0C1Dmk3\r\n"
    yield emu, port
    port.close()
    emu.close()


def test_garble_corrupts_only_the_next_reply(box: tuple[Emulator, Port]) -> None:
    emu, port = box
    emu.inject("garble")
    noisy = port.exchange("JP\n")
    clean = port.exchange("JP\n")
    assert clean.startswith(JP_PREFIX) and clean.endswith(b"\r\n")
    assert len(noisy) == len(clean) and noisy.endswith(b"\r\n")
    assert not any(chr(c).isalnum() for c in noisy[:-2])


def test_garble_keeps_the_line_structure_of_two_line_replies(box: tuple[Emulator, Port]) -> None:
    emu, port = box
    emu.inject("garble:2")
    first = port.exchange(mv(90, 0, 0, 0, 0, 0), lines=2)
    assert first.count(b"\n") == 2 and first.endswith(b"\r\n")
    assert b"ES" not in first
    assert port.exchange("JP\n")[:2] != b"JP"
    assert port.exchange(mv(0, 0, 0, 0, 0, 0)) == b"ES0\r\n"


def test_stall_goes_quiet_while_the_last_mv_keeps_running(box: tuple[Emulator, Port]) -> None:
    emu, port = box
    assert port.exchange(mv(0, 0, 0, 0, 0, 20)) == b"ES0\r\n"
    emu.inject("stall")
    before = emu.true_joint_degrees()[5]
    assert port.silent("JP\n")
    assert port.silent(mv(0, 0, 0, 0, 0, 0))  # lost: the stop never arrives
    assert emu.true_joint_degrees()[5] > before + 0.5
    emu.inject("resume")
    assert port.exchange(mv(0, 0, 0, 0, 0, 0)) == b"ES0\r\n"


def test_latency_delays_each_reply(box: tuple[Emulator, Port]) -> None:
    emu, port = box
    emu.inject("latency:150")
    started = time.monotonic()
    assert port.exchange("JP\n").startswith(JP_PREFIX)
    assert time.monotonic() - started >= 0.15
    emu.inject("resume")
    started = time.monotonic()
    assert port.exchange("JP\n").startswith(JP_PREFIX)
    assert time.monotonic() - started < 0.15


def test_version_fault_changes_the_next_handshake(box: tuple[Emulator, Port]) -> None:
    emu, port = box
    emu.inject("version:2.0.0")
    assert handshake(port) == b"STA0B2.0.0C1Dmk3\r\n"
    emu.inject("nano:version:0.2.0")
    assert emu.nano_device is not None
    nano = Port(emu.nano_device)
    assert nano.exchange("ST\n") == b"0.2.0\r\n"
    nano.close()


def test_drop_hangs_the_device_up(box: tuple[Emulator, Port]) -> None:
    emu, port = box
    emu.inject("drop")
    with pytest.raises(serial.SerialException):
        port.exchange("JP\n", timeout_s=1.0)
    with pytest.raises(serial.SerialException):
        Port(emu.teensy_device).exchange("JP\n", timeout_s=1.0)


def test_nano_stall_and_resume(box: tuple[Emulator, Port]) -> None:
    emu, _ = box
    assert emu.nano_device is not None
    nano = Port(emu.nano_device)
    emu.inject("nano:stall")
    assert nano.silent("SP0\n")
    emu.inject("nano:resume")
    assert nano.exchange("SP0\n") == b"30\r\n"
    nano.close()


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("explode", "unknown fault 'explode'"),
        ("arm:stall", "DEVICE one of teensy, nano"),
        ("garble:0", "count of replies >= 1"),
        ("latency:-3", "milliseconds >= 0"),
        ("latency", "milliseconds >= 0"),
        ("version:", "version to report"),
        ("stall:5", "takes no value"),
    ],
)
def test_bad_fault_descriptions_say_what_is_valid(text: str, message: str) -> None:
    with pytest.raises(FaultError, match=message):
        parse_fault(text)


def test_console_commands(box: tuple[Emulator, Port]) -> None:
    emu, port = box
    assert "model mk3" in execute(emu, "status")
    assert execute(emu, "estop") == "e-stop pressed and held"
    assert port.exchange("RE\n") == b"ES1\r\n"
    assert "e-stop held" in execute(emu, "s")
    execute(emu, "release")
    assert port.exchange("RE\n") == b"ES0\r\n"
    assert execute(emu, "fault nano:garble") == "fault nano:garble injected"
    assert "unknown fault" in execute(emu, "fault nope")
    assert execute(emu, "current 1.5") == "gripper current 1.5 A"
    assert "one number of amperes" in execute(emu, "current x")
    assert "unknown command 'dance'" in execute(emu, "dance")
    assert "estop" in execute(emu, "help")
    assert execute(emu, "   ") == ""
    with pytest.raises(QuitRequested):
        execute(emu, "quit")
