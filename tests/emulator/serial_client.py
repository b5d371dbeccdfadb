"""Talk to the emulator as the driver does: pyserial on the pty, one request, then its reply."""

from __future__ import annotations

import time

import serial

SILENCE_S = 0.3
"""How long a test waits before it calls a command unanswered."""


class Port:
    """A driver-side serial port: write a command, read back the raw bytes of its reply."""

    def __init__(self, device: str, baudrate: int = 115200) -> None:
        self.serial = serial.Serial(device, baudrate, timeout=0.05)

    def exchange(self, command: str, lines: int = 1, timeout_s: float = 5.0) -> bytes:
        """Send `command` and return the bytes up to the `lines`-th "\\n" (b"" if none came)."""
        self.serial.write(command.encode("latin-1"))
        return self.read_lines(lines, timeout_s)

    def read_lines(self, lines: int = 1, timeout_s: float = 5.0) -> bytes:
        """Return the bytes up to the `lines`-th "\\n", or what came before `timeout_s`."""
        data = b""
        deadline = time.monotonic() + timeout_s
        while data.count(b"\n") < lines and time.monotonic() < deadline:
            data += self.serial.read(256)
        return data

    def silent(self, command: str) -> bool:
        """Send `command`; return True when nothing at all comes back within SILENCE_S."""
        self.serial.write(command.encode("latin-1"))
        time.sleep(SILENCE_S)
        return self.serial.read(4096) == b""

    def close(self) -> None:
        """Close the port."""
        self.serial.close()


def handshake(port: Port, model: str = "mk3", version: str = "2.1.0") -> bytes:
    """Send the driver's ST and return the reply."""
    return port.exchange(f"STA{version}B{model}\n")


def command(header: str, values: tuple[float, ...]) -> str:
    """Return an MV/MT line as the driver formats it (std::to_string: six fixed decimals)."""
    fields = "".join(f"{letter}{value:.6f}" for letter, value in zip("ABCDEF", values, strict=True))
    return f"{header}{fields}\n"


def mv(*deg_s: float) -> str:
    """Return an MV line for six joint velocities (°/s)."""
    return command("MV", deg_s)


def mt(*deg: float) -> str:
    """Return an MT line for six joint positions (firmware frame, °)."""
    return command("MT", deg)


def angles(jp_reply: bytes) -> list[float]:
    """Parse a JP or JV reply into its six numbers."""
    text = jp_reply.decode().strip()[2:]
    values = []
    for letter, following in zip("ABCDEF", "BCDEF\0", strict=True):
        start = text.index(letter) + 1
        end = text.index(following) if following != "\0" else len(text)
        values.append(float(text[start:end]))
    return values
