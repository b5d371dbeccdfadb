"""`driver.launch.py` on the firmware emulator, started as an operator starts the real arm."""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager

from ar4sim.emulator import Emulator, EmulatorOptions
from system.rig import System, graph_env

ALL_ACTIVE = {"joint_trajectory_controller": "active", "gripper_controller": "active",
              "joint_state_broadcaster": "active"}


@contextmanager
def emulated_driver(*launch_args: str) -> Iterator[tuple[System, Emulator]]:
    """Yield the launch and its emulator (fast homing) once calibration has succeeded."""
    emu = Emulator(EmulatorOptions(model="mk3", gripper=True,
                                   calibration_time_scale=50.0)).start()
    system = System(["annin_ar4_driver", "driver.launch.py",
                     f"serial_port:={emu.teensy_device}",
                     f"arduino_serial_port:={emu.nano_device}", "calibrate:=True",
                     *launch_args], graph_env())
    system.start()
    try:
        system.wait_for_line("calibration succeeded.", 60)
        yield system, emu
    finally:
        system.close()
        emu.close()
