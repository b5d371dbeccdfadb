"""The Nano sketch `AR4_nano.ino` 0.1.0 (spec ar4-driver §3): the servo gripper and its I/O.

Every reply is a `println` (CRLF). The servo keeps what the Servo library would: angles clamp to
0-180, values from 544 up are microseconds, and `read()` maps the pulse back to degrees, so SP
returns the commanded angle after the library's integer round trip. The current sensor reads
the emulator's `current_a` through the ACS712 and the 10-bit ADC.
"""

from __future__ import annotations

import threading

from ar4sim.emulator.wire import CRLF, println_float, substring, to_int

SERVO_COUNT = 7
MIN_PULSE_US = 544
MAX_PULSE_US = 2400
BOOT_ANGLE_DEG = 30
"""The sketch's setup() writes 30° to servo 0, so the gripper starts slightly open."""
INPUT_PINS = range(2, 8)
"""Pins with pull-ups: nothing is wired to them, so they read HIGH."""

SENSITIVITY_MV_A = {20: 100.0, 30: 66.0}
"""ACS712 parts by rated current (A); any other value means the 5 A part, 185 mV/A."""
DEFAULT_SENSITIVITY_MV_A = 185.0


def _pin_high(pin: int) -> bool:
    """Return the level an unwired pin reads: HIGH on the pulled-up inputs, LOW elsewhere."""
    return pin in INPUT_PINS


def _map(value: int, in_min: int, in_max: int, out_min: int, out_max: int) -> int:
    """Arduino's integer `map()` (C division truncates toward zero)."""
    numerator = (value - in_min) * (out_max - out_min)
    span = in_max - in_min
    quotient = abs(numerator) // abs(span)
    return (quotient if (numerator >= 0) == (span > 0) else -quotient) + out_min


class NanoFirmware:
    """The emulated Nano: feed it complete lines; it returns the reply text ("" for none)."""

    def __init__(self, version: str, current_a: float = 0.0) -> None:
        self.version = version
        self.current_a = current_a
        self._lock = threading.Lock()
        self._pulse_us = [0] * SERVO_COUNT
        self._sensitivity_mv_a = DEFAULT_SENSITIVITY_MV_A
        self.blocked = False
        self._write_servo(0, BOOT_ANGLE_DEG)

    def _write_servo(self, servo: int, value: int) -> None:
        """`Servo::write`: an angle (clamped 0-180) below 544, else a pulse width in µs."""
        if value < MIN_PULSE_US:
            angle = min(max(value, 0), 180)
            value = _map(angle, 0, 180, MIN_PULSE_US, MAX_PULSE_US)
        self._pulse_us[servo] = min(max(value, MIN_PULSE_US), MAX_PULSE_US)

    def _read_servo(self, servo: int) -> int:
        """`Servo::read`: the pulse width mapped back to degrees (+1 µs as the library does)."""
        return _map(self._pulse_us[servo] + 1, MIN_PULSE_US, MAX_PULSE_US, 0, 180)

    def servo_angle(self, servo: int = 0) -> int:
        """Return what SP would answer for `servo` (the gripper is servo 0)."""
        with self._lock:
            return self._read_servo(servo)

    def _current_reading_a(self) -> float:
        """Return what `readCurrent` computes from the ADC for the emulated current."""
        sensitivity = self._sensitivity_mv_a / 1000.0
        volts = 2.5 + self.current_a * sensitivity
        adc = min(max(int(volts * 1024.0 / 5.0), 0), 1023)
        return (adc * (5.0 / 1024.0) - 2.5) / sensitivity

    def handle_line(self, line: str) -> str:
        """Act on one received line (ending in a newline); return the bytes to send."""
        with self._lock:
            if self.blocked:
                return ""
            function = line[:2]
            if function == "ST":
                return f"{self.version}{CRLF}"
            if function == "SV":
                servo = to_int(substring(line, line.find("V") + 1, line.find("P")))
                value = to_int(substring(line, line.find("P") + 1))
                if 0 <= servo < SERVO_COUNT:
                    self._write_servo(servo, value)
                return f"Done{CRLF}"
            if function == "SP":
                servo = to_int(substring(line, line.find("P") + 1))
                if 0 <= servo < SERVO_COUNT:
                    return f"{self._read_servo(servo)}{CRLF}"
                return ""
            if function == "CR":
                return f"{println_float(self._current_reading_a())}{CRLF}"
            if function == "AC":
                rating = to_int(substring(line, line.find("X") + 1))
                self._sensitivity_mv_a = SENSITIVITY_MV_A.get(rating, DEFAULT_SENSITIVITY_MV_A)
                return f"Done{CRLF}"
            if function == "JF":
                pin = to_int(substring(line, line.find("X") + 1, line.find("T")))
                return f"{'T' if _pin_high(pin) else 'F'}{CRLF}"
            if function in ("ON", "OF"):
                return f"Done{CRLF}"
            if function in ("WI", "WO"):
                # WI waits while its input reads LOW, WO while it reads HIGH; nothing is wired,
                # so a wait that starts never ends: the sketch, and the emulator, fall silent.
                pin = to_int(substring(line, line.find("N") + 1))
                if _pin_high(pin) == (function == "WO"):
                    self.blocked = True
                    return ""
                return f"Done{CRLF}"
            if function == "TM":
                # The echo keeps the received "\n", and println adds its own CRLF.
                return f"{substring(line, 2)}{CRLF}"
            return ""
