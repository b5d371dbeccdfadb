"""The line protocol to the AR4's Teensy board over pyserial, with a deadline on every reply.

Upstream blocks for ever on a silent board and stays one reply behind after a stray line; here
each exchange has a timeout, a timed-out exchange flushes what arrived late before the next one,
and lines that are not the expected reply are discarded (and named in the error if none comes).
`SerialLine` is the shared part (open, write, read one line), also used by the Nano link.
"""

from __future__ import annotations

import errno
import select
import time
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from ar4sim.control.hardware.ar4.conversions import (
    ReplyError,
    joint_command,
    parse_calibration,
    parse_estop,
    parse_handshake,
    parse_joint_values,
)

if TYPE_CHECKING:
    from collections.abc import Sequence

LogFn = Callable[[str, str], None]
"""(level, message): level is one of debug, info, warn, error."""

DRIVER_VERSION = "2.1.0"
"""The Teensy firmware version this driver speaks (upstream hard-codes it on both sides)."""
DEFAULT_BAUD = 115200
MAX_LINE = 4096
"""Bytes without a newline after which the stream is taken for noise (wrong baud, bad cable)."""


class LinkError(RuntimeError):
    """The serial link failed: open, write, read, or a reply that cannot be used."""


class LinkTimeout(LinkError):
    """No expected reply arrived before the deadline."""


class GarbledReply(LinkError):
    """What came back was noise, not a reply (bad cable, electrical noise, wrong baud rate)."""


class FirmwareError(LinkError):
    """The board answered with an `ER: …` line."""


def _no_log(level: str, message: str) -> None:
    del level, message


class SerialLine:
    """One serial port in raw mode: write whole lines, read LF-ended lines by a deadline."""

    def __init__(self, port: str, board: str, baud: int = DEFAULT_BAUD, log: LogFn = _no_log,
                 write_timeout_s: float = 0.5) -> None:
        self.port = port
        self.board = board
        self.log = log
        self._buffer = bytearray()
        self._serial = _open(port, board, baud, write_timeout_s)
        self._fd = self._serial.fileno()

    @property
    def is_open(self) -> bool:
        """Return True until `close`."""
        return bool(self._serial.is_open)

    def close(self) -> None:
        """Close the port (idempotent)."""
        try:
            self._serial.close()
        except Exception as exc:  # closing a vanished device must not mask the first error
            self.log("debug", f"closing {self.port}: {exc}")

    def flush_input(self) -> int:
        """Drop everything received and not read yet; return how many bytes were dropped."""
        dropped = len(self._buffer)
        self._buffer.clear()
        try:
            while self._readable(0.0):
                chunk = self._serial.read(self._serial.in_waiting or 1)
                if not chunk:
                    break
                dropped += len(chunk)
        except Exception as exc:
            raise self._gone(exc) from exc
        return dropped

    def write_line(self, text: str) -> None:
        """Send `text` (which ends in newline only) or raise LinkError."""
        data = text.encode("ascii")
        try:
            written = self._serial.write(data)
            self._serial.flush()
        except Exception as exc:  # pyserial raises SerialException, SerialTimeoutException, OSError
            if getattr(exc, "errno", None) == errno.EIO or "Errno 5]" in str(exc):
                raise self._gone(exc) from exc
            raise LinkError(f"cannot send {text.strip()!r} to the {self.board} on {self.port}: "
                            f"{exc}") from exc
        if written is not None and written != len(data):
            raise LinkError(f"sent only {written} of {len(data)} bytes of {text.strip()!r} to the "
                            f"{self.board} on {self.port}")

    def read_line(self, deadline: float) -> str | None:
        """Return the next line without CR/newline, or None when `deadline` (monotonic) passes."""
        while True:
            cut = self._buffer.find(b"\n")
            if cut >= 0:
                raw = bytes(self._buffer[:cut]).replace(b"\r", b"")
                del self._buffer[:cut + 1]
                return raw.decode("ascii", errors="replace")
            if len(self._buffer) > MAX_LINE:
                self._buffer.clear()
                raise LinkError(f"the {self.board} on {self.port} sent {MAX_LINE} bytes without a "
                                f"line end: noise on the line or a wrong baud rate (the boards "
                                f"use {DEFAULT_BAUD})")
            remaining = deadline - time.monotonic()
            if remaining <= 0.0:
                return None
            try:
                if not self._readable(remaining):
                    continue
                chunk = self._serial.read(self._serial.in_waiting or 1)
            except LinkError:
                raise
            except Exception as exc:
                raise self._gone(exc) from exc
            if not chunk:
                raise self._gone(None)
            self._buffer += chunk

    def _readable(self, wait_s: float) -> bool:
        try:
            ready, _, _ = select.select([self._fd], [], [], wait_s)
        except (OSError, ValueError) as exc:
            raise self._gone(exc) from exc
        return bool(ready)

    def _gone(self, exc: BaseException | None) -> LinkError:
        why = f": {exc}" if exc is not None else ""
        return LinkError(f"the line to the {self.board} on {self.port} is gone (device unplugged, "
                         f"powered off or closed){why}")


def _open(port: str, board: str, baud: int, write_timeout_s: float) -> Any:
    """Open `port` raw at `baud`; raise LinkError with what went wrong and what to do."""
    import serial  # pyserial only when a real link is wanted

    if not port:
        raise LinkError(f"no serial port given for the {board} (set serial_port)")
    if baud not in serial.Serial.BAUDRATES:
        valid = ", ".join(str(b) for b in serial.Serial.BAUDRATES if b >= 9600)
        raise LinkError(f"baud rate {baud} is not valid for the {board}; valid: {valid} (the AR4 "
                        f"boards use {DEFAULT_BAUD})")
    link = serial.Serial()
    link.port = port
    link.baudrate = baud
    link.bytesize = serial.EIGHTBITS
    link.parity = serial.PARITY_NONE
    link.stopbits = serial.STOPBITS_ONE
    link.timeout = 0  # reads never block: select() waits, with the caller's deadline
    link.write_timeout = write_timeout_s
    link.exclusive = True  # two drivers on one board would interleave replies
    try:
        link.open()
    except serial.SerialException as exc:
        code = exc.errno if isinstance(exc.errno, int) else None
        if code == errno.ENOENT:
            raise LinkError(f"cannot open the {board} port {port}: no such device (is the board "
                            "plugged in? check `ls /dev/ttyACM* /dev/ttyUSB*`)") from exc
        if code in (errno.EACCES, errno.EPERM):
            raise LinkError(f"cannot open the {board} port {port}: permission denied; add your "
                            "user to the 'dialout' group (`sudo usermod -aG dialout $USER`, then "
                            "log in again)") from exc
        if code in (errno.EBUSY, errno.EAGAIN, errno.EWOULDBLOCK):
            raise LinkError(f"cannot open the {board} port {port}: it is in use by another "
                            "process") from exc
        text = str(exc)
        if "configure" in text.lower() or code == errno.ENOTTY:
            raise LinkError(f"cannot open the {board} port {port}: it is not a serial device "
                            f"({text})") from exc
        raise LinkError(f"cannot open the {board} port {port}: {text}") from exc
    except (OSError, ValueError) as exc:
        raise LinkError(f"cannot open the {board} port {port}: {exc}") from exc
    return link


def _looks_like_protocol(line: str) -> bool:
    """Return True for a line shaped like some Teensy reply (two capitals, then printable)."""
    return len(line) >= 2 and line[:2].isalpha() and line[:2].isupper() and line.isprintable()


class TeensyLink:
    """Request → reply exchanges with the Teensy firmware (`AR4_teensy.ino`)."""

    def __init__(self, line: SerialLine, reply_timeout_s: float = 0.1) -> None:
        self.line = line
        self.reply_timeout_s = reply_timeout_s
        self.warnings: list[str] = []
        self._resync = False

    @classmethod
    def open(cls, port: str, baud: int = DEFAULT_BAUD, reply_timeout_s: float = 0.1,
             log: LogFn = _no_log) -> TeensyLink:
        """Open `port` and return a link (no handshake yet)."""
        return cls(SerialLine(port, "Teensy", baud, log), reply_timeout_s)

    @property
    def port(self) -> str:
        """Return the device path."""
        return self.line.port

    def close(self) -> None:
        """Close the port."""
        self.line.close()

    def exchange(self, command: str, expect: str, timeout_s: float | None = None) -> str:
        """Send `command`, return the first reply line whose header is `expect`.

        `DB` lines are logged at debug and `WN` at warn, as upstream does; any other line is
        a stale or garbled reply and is discarded. An `ER` line is raised as FirmwareError, after
        the `ES` that follows it for motion commands, so the stream stays in step.
        """
        log = self.line.log
        if self._resync:
            dropped = self.line.flush_input()
            if dropped:
                log("debug", f"resync: dropped {dropped} late byte(s) from the Teensy")
            self._resync = False
        self.line.write_line(command)
        wait = self.reply_timeout_s if timeout_s is None else timeout_s
        deadline = time.monotonic() + wait
        discarded: list[str] = []
        firmware_error = ""
        while True:
            try:
                reply = self.line.read_line(deadline)
            except LinkError:
                self._resync = True
                raise
            if reply is None:
                self._resync = True
                message = (f"no '{expect}' reply to {command.strip()!r} from the Teensy on "
                           f"{self.port} within {wait * 1000:.0f} ms")
                if discarded:
                    message += (f"; discarded {len(discarded)} other line(s), last "
                                f"{discarded[-1]!r}")
                    if not all(_looks_like_protocol(d) for d in discarded):
                        raise GarbledReply(message + " (garbled: noise on the line or a wrong "
                                           f"baud rate; the boards use {DEFAULT_BAUD})")
                raise LinkTimeout(message)
            head = reply[:2]
            if head == "DB":
                log("debug", reply)
            elif head == "WN":
                log("warn", f"Warning: {reply}")
                self.warnings.append(reply)
            elif head == "ER":
                log("error", f"Teensy: {reply}")
                firmware_error = reply
                if expect != "ES":
                    raise FirmwareError(f"the Teensy refused {command.strip()!r}: {reply}")
            elif head == expect:
                if firmware_error:
                    raise FirmwareError(f"the Teensy refused {command.strip()!r}: "
                                        f"{firmware_error} (then {reply})")
                return reply
            else:
                log("debug", f"discarding unexpected line {reply!r} while waiting for {expect}")
                discarded.append(reply)

    # commands -----------------------------------------------------------------------------
    def handshake(self, model: str, timeout_s: float = 2.0) -> str:
        """Send `ST`; return the firmware version, or raise LinkError naming both versions."""
        reply = self.exchange(f"STA{DRIVER_VERSION}B{model}\n", "ST", timeout_s)
        version_ok, version, model_ok, model_set = parse_handshake(reply)
        if not version_ok:
            raise LinkError(f"Teensy firmware version mismatch: the board runs {version or '?'}, "
                            f"this driver needs {DRIVER_VERSION} (flash "
                            "annin_ar4_firmware/AR4_teensy at that version)")
        if not model_ok:
            raise LinkError(f"model mismatch: the driver asked for {model}, the Teensy has "
                            f"{model_set or 'none set'} (check the ar_model argument)")
        return version

    def calibrate(self, sequence: str, timeout_s: float) -> list[int]:
        """Run `JC<sequence>` (blocks for the whole homing); return the raw encoder counts."""
        self.warnings.clear()
        reply = self.exchange(f"JC{sequence}\n", "JC", timeout_s)
        return parse_calibration(reply)

    def read_positions(self) -> list[float]:
        """Return the six joint positions in firmware degrees (`JP`)."""
        return parse_joint_values(self.exchange("JP\n", "JP"), "JP")

    def read_velocities(self) -> list[float]:
        """Return the six joint velocities in deg/s (`JV`)."""
        return parse_joint_values(self.exchange("JV\n", "JV"), "JV")

    def move_velocity(self, degps: Sequence[float]) -> bool:
        """Send `MV` with six deg/s values; return the e-stop flag of the reply."""
        return parse_estop(self.exchange(joint_command("MV", degps), "ES"))

    def move_position(self, degrees: Sequence[float]) -> bool:
        """Send `MT` with six firmware-frame degrees; return the e-stop flag of the reply."""
        return parse_estop(self.exchange(joint_command("MT", degrees), "ES"))

    def reset_estop(self) -> bool:
        """Send `RE`; return True when the e-stop is still latched (button held)."""
        return parse_estop(self.exchange("RE\n", "ES"))


__all__ = [
    "DRIVER_VERSION",
    "FirmwareError",
    "GarbledReply",
    "LinkError",
    "LinkTimeout",
    "ReplyError",
    "SerialLine",
    "TeensyLink",
]
