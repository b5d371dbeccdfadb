"""A pseudo-terminal pair standing in for a USB serial device, with the line's faults.

The driver opens the slave side (`device`, e.g. /dev/pts/7) as it would /dev/ttyACM0; this side
reads the master, hands each complete line to the firmware and writes back what it answers. The
slave is put in raw mode at once and kept open here, so no byte is echoed or edited before the
driver's own open sets raw mode, and the device survives the driver closing and reopening it.
"""

from __future__ import annotations

import contextlib
import os
import random
import select
import termios
import threading
import time
import tty
from collections.abc import Callable

from ar4sim.emulator.faults import Fault, garble

Handler = Callable[[str], str]
"""Takes one received line (with its "\\n") and returns the reply text, "" for none."""

_POLL_S = 1.0
"""The reader's longest sleep; closing wakes it at once through its wake-up pipe."""


class PtyLink:
    """One emulated serial device: a pty pair, a reader thread and the faults applied to it."""

    def __init__(
        self,
        name: str,
        handler: Handler,
        log: Callable[[str], None],
        baud_sensitive: int | None = None,
        seed: int = 0,
    ) -> None:
        self.name = name
        self._handler = handler
        self._log = log
        # A UART bridge (the Nano's) garbles every byte at a baud rate other than its own; a USB
        # CDC device (the Teensy) ignores the setting.
        self._baud_sensitive = baud_sensitive
        self._rng = random.Random(seed)
        self._master, self._slave = os.openpty()
        tty.setraw(self._slave)
        self.device = os.ttyname(self._slave)
        self._stop = threading.Event()
        self._wake_read, self._wake_write = os.pipe()
        self._thread: threading.Thread | None = None
        self._dropped = False
        self._stalled = False
        self._garble_left = 0
        self._latency_s = 0.0
        self.lines_received = 0
        self.lines_answered = 0

    def start(self) -> None:
        """Start answering on the device."""
        self._thread = threading.Thread(target=self._serve, name=f"ar4-emulator-{self.name}",
                                        daemon=True)
        self._thread.start()

    @property
    def dropped(self) -> bool:
        """True once the line was hung up (`drop`)."""
        return self._dropped

    @property
    def stalled(self) -> bool:
        """True while the line is quiet (`stall`)."""
        return self._stalled

    def apply(self, fault: Fault) -> None:
        """Apply a line fault: drop, garble, stall, latency or resume."""
        if fault.kind == "drop":
            self._hang_up()
        elif fault.kind == "garble":
            self._garble_left += int(fault.value or "1")
        elif fault.kind == "stall":
            self._stalled = True
        elif fault.kind == "latency":
            self._latency_s = float(fault.value) / 1000.0
        elif fault.kind == "resume":
            self._stalled = False
            self._garble_left = 0
            self._latency_s = 0.0

    def _hang_up(self) -> None:
        if self._dropped:
            return
        self._dropped = True
        self._stop.set()
        os.write(self._wake_write, b"x")
        if self._thread is not None and self._thread is not threading.current_thread():
            self._thread.join(timeout=2.0)
        # Closing both ends leaves the driver's open device with nothing behind it: reads fail
        # with EIO or end of file, as on an unplugged USB device.
        for fd in (self._master, self._slave, self._wake_read, self._wake_write):
            with contextlib.suppress(OSError):
                os.close(fd)

    def close(self) -> None:
        """Stop answering and release the device."""
        self._hang_up()

    def _wrong_baud(self) -> bool:
        if self._baud_sensitive is None:
            return False
        try:
            attrs = termios.tcgetattr(self._slave)
        except termios.error:
            return False
        return attrs[5] != self._baud_sensitive  # the output speed the driver set

    def _serve(self) -> None:
        pending = b""
        while not self._stop.is_set():
            try:
                ready, _, _ = select.select([self._master, self._wake_read], [], [], _POLL_S)
                if self._master not in ready:
                    continue
                data = os.read(self._master, 4096)
            except OSError:
                return
            if not data:
                continue
            if self._stalled:
                pending = b""
                continue
            pending += data
            while b"\n" in pending:
                raw, pending = pending.split(b"\n", 1)
                self._answer(raw.decode("latin-1") + "\n")

    def _answer(self, line: str) -> None:
        self.lines_received += 1
        try:
            reply = self._handler(line)
        except Exception as exc:  # a firmware bug must show, not kill the line silently
            self._log(f"{self.name}: the emulated firmware failed on {line!r}: {exc!r}")
            return
        if not reply or self._stalled or self._stop.is_set():
            return
        if self._garble_left > 0:
            self._garble_left -= 1
            reply = garble(reply, self._rng)
        elif self._wrong_baud():
            reply = garble(reply, self._rng)
        if self._latency_s > 0:
            time.sleep(self._latency_s)
        try:
            os.write(self._master, reply.encode("latin-1"))
            self.lines_answered += 1
        except OSError:
            return
