"""The emulated AR4 controller box: the Teensy (and optionally the Nano) on pseudo-terminals."""

from __future__ import annotations

import logging
import math
import termios
import threading
from collections.abc import Callable
from types import TracebackType

from ar4sim.emulator.faults import Fault, parse_fault
from ar4sim.emulator.models import NUM_JOINTS
from ar4sim.emulator.nano import NanoFirmware
from ar4sim.emulator.options import EmulatorError, EmulatorOptions
from ar4sim.emulator.pty_link import PtyLink
from ar4sim.emulator.teensy import TeensyFirmware

TICK_S = 0.02
"""How often the motors are advanced between commands, so motion runs without a driver too."""

_LOGGER = logging.getLogger("ar4sim.emulator")


class Emulator:
    """An AR4's firmware answering on pseudo-terminals, as the real board does over USB.

    Use as a context manager, or call start() and close(). The device paths exist from start().
    """

    def __init__(
        self,
        options: EmulatorOptions | None = None,
        log: Callable[[str], None] | None = None,
    ) -> None:
        self.options = options or EmulatorOptions()
        self.options.validate()
        self._log = log or _LOGGER.warning
        self.teensy = TeensyFirmware(self.options, self._log)
        self.nano = (
            NanoFirmware(self.options.nano_firmware_version, self.options.gripper_current_a)
            if self.options.gripper
            else None
        )
        self._teensy_link: PtyLink | None = None
        self._nano_link: PtyLink | None = None
        self._stop = threading.Event()
        self._ticker: threading.Thread | None = None

    # -- lifecycle -------------------------------------------------------------------------------
    def start(self) -> Emulator:
        """Open the pty pairs and start answering; return self."""
        if self._teensy_link is not None:
            raise EmulatorError("this emulator was started already")
        self._teensy_link = PtyLink("teensy", self.teensy.handle_line, self._log)
        if self.nano is not None:
            self._nano_link = PtyLink(
                "nano", self.nano.handle_line, self._log, baud_sensitive=termios.B115200
            )
        for link in self._links():
            link.start()
        self._ticker = threading.Thread(target=self._tick, name="ar4-emulator-motors", daemon=True)
        self._ticker.start()
        return self

    def _links(self) -> list[PtyLink]:
        return [link for link in (self._teensy_link, self._nano_link) if link is not None]

    def _tick(self) -> None:
        while not self._stop.wait(TICK_S):
            self.teensy.advance()

    def close(self) -> None:
        """Stop the firmware and hang up both devices."""
        self._stop.set()
        self.teensy.close()
        for link in self._links():
            link.close()
        if self._ticker is not None:
            self._ticker.join(timeout=2.0)

    def __enter__(self) -> Emulator:
        return self.start()

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()

    # -- devices ---------------------------------------------------------------------------------
    @property
    def teensy_device(self) -> str:
        """The arm's device path (the side a driver opens), e.g. /dev/pts/7."""
        if self._teensy_link is None:
            raise EmulatorError("the emulator has no devices before start()")
        return self._teensy_link.device

    @property
    def nano_device(self) -> str | None:
        """The gripper's device path, None without --gripper."""
        if self._teensy_link is None:
            raise EmulatorError("the emulator has no devices before start()")
        return self._nano_link.device if self._nano_link is not None else None

    # -- operator --------------------------------------------------------------------------------
    def press_estop(self) -> None:
        """Press and hold the e-stop button: the arm halts, and ES replies say 1."""
        self.teensy.press_estop()
        self._log("e-stop pressed")

    def release_estop(self) -> None:
        """Release the button; motion stays refused until the driver sends RE."""
        self.teensy.release_estop()
        self._log("e-stop released (latched until RE)")

    def inject(self, fault: str | Fault) -> None:
        """Apply a fault (`faults` module): drop, garble[:N], stall, latency:MS, version:V, resume.

        Raises FaultError for an unknown fault and EmulatorError for the Nano without --gripper.
        """
        parsed = parse_fault(fault) if isinstance(fault, str) else fault
        if parsed.device == "nano" and self.nano is None:
            raise EmulatorError("there is no Nano to fault: start the emulator with the gripper")
        link = self._teensy_link if parsed.device == "teensy" else self._nano_link
        if link is None:
            raise EmulatorError("the emulator has no devices before start()")
        if parsed.kind == "version":
            firmware = self.teensy if parsed.device == "teensy" else self.nano
            assert firmware is not None
            firmware.version = parsed.value
        if parsed.kind == "resume" and self.nano is not None and parsed.device == "nano":
            self.nano.blocked = False
        link.apply(parsed)
        suffix = f":{parsed.value}" if parsed.value else ""
        self._log(f"fault {parsed.device}:{parsed.kind}{suffix}")

    def set_gripper_current(self, amps: float) -> None:
        """Set the current the gripper's ACS712 measures (A), e.g. to emulate a stalled servo."""
        if self.nano is None:
            raise EmulatorError("there is no gripper: start the emulator with the gripper")
        self.nano.current_a = float(amps)

    # -- observation -----------------------------------------------------------------------------
    def joint_degrees(self) -> list[float]:
        """Return the six angles the firmware reports (JP), firmware frame, °."""
        return self.teensy.joint_degrees()

    def true_joint_degrees(self) -> list[float]:
        """Return where the six joints physically are (firmware frame, °), calibrated or not."""
        return self.teensy.true_degrees()

    def urdf_offsets_deg(self) -> list[float]:
        """Return the model's joint offsets: URDF angle = firmware angle + offset (spec §1.6).

        They are joint_offsets/mkN.yaml's: the URDF's maximum for joint_1, its minimum for the
        others, which is where the switches put each joint's firmware zero.
        """
        constants = self.teensy.constants
        return [float(constants.limit_max_deg[i] if i == 0 else constants.limit_min_deg[i])
                for i in range(6)]

    def urdf_joint_radians(self, physical: bool = False) -> list[float]:
        """Return the six joints in the URDF frame (rad): as JP reports them, or where they are."""
        degrees = self.true_joint_degrees() if physical else self.joint_degrees()
        return [math.radians(d + o) for d, o in zip(degrees, self.urdf_offsets_deg(), strict=True)]

    def gripper_angle(self) -> float:
        """Return the gripper servo's angle (°) as SP0 reports it."""
        if self.nano is None:
            raise EmulatorError("there is no gripper: start the emulator with the gripper")
        return float(self.nano.servo_angle(0))

    @property
    def calibrated(self) -> bool:
        """True once every joint's encoder was set at its switch since power-up."""
        return len(self.teensy.calibrated_joints) == NUM_JOINTS

    @property
    def calibrating(self) -> bool:
        """True while a JC runs."""
        return self.teensy.calibrating

    @property
    def estop_latched(self) -> bool:
        """True while the firmware refuses to step (pressed since the last accepted RE)."""
        return self.teensy.estop_latched

    @property
    def estop_held(self) -> bool:
        """True while the button is held down."""
        return self.teensy.estop_button_held

    @property
    def model(self) -> str:
        """The model the driver set with ST ("" until then)."""
        return self.teensy.model
