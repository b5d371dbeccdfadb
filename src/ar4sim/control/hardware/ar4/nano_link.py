"""The line protocol to the AR4 servo gripper's Arduino Nano (`AR4_nano.ino`), with timeouts.

Every command gets exactly one `println` reply; none of them has a header, so a reply that
arrives after its deadline cannot be told from the next one: after a timeout the input is flushed
before the next command (the same resync the Teensy link does, by bytes instead of headers).
"""

from __future__ import annotations

import math
import time

from ar4sim.control.hardware.ar4.teensy_link import (
    DEFAULT_BAUD,
    LinkError,
    LinkTimeout,
    LogFn,
    SerialLine,
    _no_log,
)

NANO_VERSION = "0.1.0"
"""The gripper firmware version this driver speaks."""


class NanoLink:
    """Request → reply exchanges with the gripper board."""

    def __init__(self, line: SerialLine, reply_timeout_s: float = 0.1) -> None:
        self.line = line
        self.reply_timeout_s = reply_timeout_s
        self._resync = False

    @classmethod
    def open(cls, port: str, baud: int = DEFAULT_BAUD, reply_timeout_s: float = 0.1,
             log: LogFn = _no_log) -> NanoLink:
        """Open `port` and return a link (no handshake yet)."""
        return cls(SerialLine(port, "Nano", baud, log), reply_timeout_s)

    @property
    def port(self) -> str:
        """Return the device path."""
        return self.line.port

    def close(self) -> None:
        """Close the port."""
        self.line.close()

    def exchange(self, command: str, timeout_s: float | None = None) -> str:
        """Send `command` and return its one reply line, or raise LinkError/LinkTimeout."""
        if self._resync:
            self.line.flush_input()
            self._resync = False
        self.line.write_line(command)
        wait = self.reply_timeout_s if timeout_s is None else timeout_s
        try:
            reply = self.line.read_line(time.monotonic() + wait)
        except LinkError:
            self._resync = True
            raise
        if reply is None:
            self._resync = True
            raise LinkTimeout(f"no reply to {command.strip()!r} from the Nano on {self.port} "
                              f"within {wait * 1000:.0f} ms")
        return reply

    def handshake(self, timeout_s: float = 2.0) -> str:
        """Send `ST`; return the version, or raise LinkError naming both versions."""
        reply = self.exchange("ST\n", timeout_s).strip()
        if reply and not all(c.isalnum() or c in ".-_ " for c in reply):
            raise LinkError(f"garbled reply {reply!r} to 'ST' from the Nano on {self.port}: "
                            f"noise on the line or a wrong baud rate (the board uses "
                            f"{DEFAULT_BAUD})")
        if reply != NANO_VERSION:
            raise LinkError(f"Nano gripper firmware version mismatch: the board answers "
                            f"{reply!r}, this driver needs {NANO_VERSION} (flash "
                            "annin_ar4_firmware/AR4_nano at that version)")
        return reply

    def _done(self, command: str) -> None:
        resyncing = self._resync
        reply = self.exchange(command)
        if reply.strip() != "Done" and resyncing:
            # The reply of the command that timed out can land just after the flush, so it reads
            # as this one's; only 'Done' answers this command, so one more line may be ours.
            later = self.line.read_line(time.monotonic() + self.reply_timeout_s)
            if later is not None:
                reply = later
        if reply.strip() != "Done":
            self._resync = True
            raise LinkError(f"the Nano answered {reply!r} to {command.strip()!r}, expected 'Done'")

    def set_servo(self, angle: int) -> None:
        """Move the gripper servo (servo 0) to `angle` degrees (`SV0P<angle>`)."""
        if not 0 <= angle <= 180:
            # the Servo library reads values ≥ 544 as microseconds: never send what it can misread
            raise ValueError(f"servo angle {angle} is outside 0-180 degrees")
        self._done(f"SV0P{int(angle)}\n")

    def servo_angle(self) -> int:
        """Return the last angle the servo was commanded (`SP0`; not a measurement)."""
        reply = self.exchange("SP0\n").strip()
        try:
            return int(reply)
        except ValueError:
            self._resync = True
            raise LinkError(f"unparseable reply {reply!r} to 'SP0' from the Nano: expected an "
                            "integer angle") from None

    def current(self) -> float:
        """Return the servo current in amperes (`CR`)."""
        reply = self.exchange("CR\n").strip()
        try:
            value = float(reply)
        except ValueError:
            value = math.nan
        if not math.isfinite(value):
            self._resync = True
            raise LinkError(f"unparseable reply {reply!r} to 'CR' from the Nano: expected a "
                            "number of amperes")
        return value

    def set_current_sensor(self, version_amps: int) -> None:
        """Tell the board which ACS712 part measures the current (`ACX<amps>`)."""
        self._done(f"ACX{int(version_amps)}\n")


__all__ = ["NANO_VERSION", "NanoLink"]
