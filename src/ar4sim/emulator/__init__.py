"""An emulator of the AR4's Teensy and Nano firmware on pseudo-terminals, for the real-arm driver.

`Emulator(EmulatorOptions(...)).start()` opens the devices a driver talks to; see
docs/ar4-emulator.md for the wire behaviour it reproduces and the faults it can inject.
"""

from ar4sim.emulator.faults import Fault, FaultError, parse_fault
from ar4sim.emulator.hardware import Emulator
from ar4sim.emulator.options import (
    NANO_FIRMWARE_VERSION,
    TEENSY_FIRMWARE_VERSION,
    EmulatorError,
    EmulatorOptions,
)

__all__ = [
    "NANO_FIRMWARE_VERSION",
    "TEENSY_FIRMWARE_VERSION",
    "Emulator",
    "EmulatorError",
    "EmulatorOptions",
    "Fault",
    "FaultError",
    "parse_fault",
]
