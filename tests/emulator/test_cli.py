"""`ar4sim ar4-emulator` as a user runs it: device lines on stdout, operator commands on stdin."""

from __future__ import annotations

import signal
import subprocess
import sys
import time
from collections.abc import Iterator

import pytest

from .serial_client import Port, handshake, mv


def _start(*args: str) -> subprocess.Popen[str]:
    return subprocess.Popen(
        [sys.executable, "-m", "ar4sim", "ar4-emulator", *args],
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )


@pytest.fixture(scope="module")
def running() -> Iterator[tuple[subprocess.Popen[str], dict[str, str]]]:
    process = _start("--gripper", "--fast", "--no-graph")
    assert process.stdout is not None
    devices = {}
    for _ in range(2):
        name, _, path = process.stdout.readline().strip().partition(": ")
        devices[name] = path
    yield process, devices
    if process.poll() is None:
        process.kill()
        process.wait(timeout=10)


def test_prints_both_devices_and_serves_them(
    running: tuple[subprocess.Popen[str], dict[str, str]],
) -> None:
    _, devices = running
    assert sorted(devices) == ["nano", "teensy"]
    assert all(path.startswith("/dev/") for path in devices.values())
    teensy = Port(devices["teensy"])
    assert handshake(teensy) == b"STA1B2.1.0C1Dmk3\r\n"
    nano = Port(devices["nano"])
    assert nano.exchange("ST\n") == b"0.1.0\r\n"
    teensy.close()
    nano.close()


def test_console_presses_the_estop_and_quits(
    running: tuple[subprocess.Popen[str], dict[str, str]],
) -> None:
    process, devices = running
    assert process.stdin is not None and process.stdout is not None
    teensy = Port(devices["teensy"])
    handshake(teensy)
    process.stdin.write("estop\n")
    process.stdin.flush()
    assert process.stdout.readline().strip() == "e-stop pressed and held"
    assert teensy.exchange(mv(0, 0, 0, 0, 0, 0)) == b"ES1\r\n"
    process.stdin.write("release\n")
    process.stdin.flush()
    process.stdout.readline()
    assert teensy.exchange("RE\n") == b"ES0\r\n"
    teensy.close()
    process.stdin.write("quit\n")
    process.stdin.flush()
    assert process.wait(timeout=10) == 0


def test_sigterm_stops_it_even_with_stdin_closed() -> None:
    process = _start("--no-graph", "--model", "mk1", "--firmware-version", "2.0.0")
    assert process.stdin is not None and process.stdout is not None
    process.stdin.close()  # a background run: the emulator keeps serving
    name, _, path = process.stdout.readline().strip().partition(": ")
    assert name == "teensy"
    time.sleep(0.3)
    assert process.poll() is None
    port = Port(path)
    assert handshake(port, model="mk1") == b"STA0B2.0.0C1Dmk1\r\n"
    port.close()
    process.send_signal(signal.SIGTERM)
    assert process.wait(timeout=10) == 130


def test_bad_arguments_are_refused() -> None:
    bad_model = subprocess.run(
        [sys.executable, "-m", "ar4sim", "ar4-emulator", "--model", "mk9"],
        capture_output=True, text=True, timeout=30,
    )
    assert bad_model.returncode == 2
    assert "invalid choice: 'mk9'" in bad_model.stderr
    bad_version = subprocess.run(
        [sys.executable, "-m", "ar4sim", "ar4-emulator", "--no-graph", "--firmware-version", ""],
        capture_output=True, text=True, timeout=30, stdin=subprocess.DEVNULL,
    )
    assert bad_version.returncode != 0
    assert "is not a version" in bad_version.stderr
