"""`ar4sim ar4-emulator`: the AR4's Teensy (and Nano) firmware on pseudo-terminals, until Ctrl-C.

It prints the device paths to give the driver (`teensy: /dev/pts/5`, `nano: /dev/pts/6`), then
takes operator commands on stdin (`help` lists them: e-stop, faults, status) and offers the same
on the graph as `/ar4_emulator/estop` and `/ar4_emulator/fault`.
"""

from __future__ import annotations

import argparse
import signal
import sys
import threading
from types import FrameType
from typing import Any

from ar4sim.cli import _graph

FAST_CALIBRATION_SCALE = 10.0
"""What --fast makes calibration: ten times quicker (the firmware's time limits scale alike)."""

_DRIVER_LAUNCH = (
    "ar4sim launch annin_ar4_driver driver.launch.py serial_port:={teensy}"
    " arduino_serial_port:={nano} ar_model:={model} calibrate:=True"
)


def register(subparsers: Any) -> None:
    """Add the `ar4-emulator` verb."""
    from ar4sim.emulator.models import CALIBRATION_SPEED_CHOICES, MODELS
    from ar4sim.emulator.options import NANO_FIRMWARE_VERSION, TEENSY_FIRMWARE_VERSION

    parser = subparsers.add_parser(
        "ar4-emulator",
        help="emulate the real AR4's Teensy and Nano firmware on pseudo-terminals",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--model", choices=MODELS, default="mk3", help="the emulated arm")
    parser.add_argument(
        "--gripper", action="store_true", help="also emulate the Nano and its servo gripper"
    )
    parser.add_argument(
        "--firmware-version",
        default=TEENSY_FIRMWARE_VERSION,
        metavar="V",
        help=f"the version the Teensy reports (default {TEENSY_FIRMWARE_VERSION}, which the "
        "driver expects; another makes the handshake fail)",
    )
    parser.add_argument(
        "--nano-firmware-version",
        default=NANO_FIRMWARE_VERSION,
        metavar="V",
        help=f"the version the Nano reports (default {NANO_FIRMWARE_VERSION})",
    )
    speed = parser.add_mutually_exclusive_group()
    speed.add_argument(
        "--fast",
        action="store_const",
        const=FAST_CALIBRATION_SCALE,
        dest="calibration_time_scale",
        help=f"run calibration {FAST_CALIBRATION_SCALE:g} times faster than the real arm",
    )
    speed.add_argument(
        "--calibration-time-scale",
        type=_graph.positive_float,
        metavar="X",
        dest="calibration_time_scale",
        help="run calibration X times faster than the real arm (default 1)",
    )
    parser.add_argument(
        "--calibration-speed",
        choices=CALIBRATION_SPEED_CHOICES,
        default="doubled",
        help="mk3 homing speed: 'doubled' homes within the firmware's 20 s limit; 'published' "
        "is the sketch's 500 steps/s, with which mk3 calibration from rest times out",
    )
    parser.add_argument(
        "--no-graph",
        action="store_true",
        help="do not offer /ar4_emulator/estop, /ar4_emulator/fault and joint states on the graph",
    )
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Start the emulator, print its devices, serve the console and the graph until stopped."""
    from ar4sim.emulator import Emulator, EmulatorError, EmulatorOptions
    options = EmulatorOptions(
        model=args.model,
        gripper=args.gripper,
        firmware_version=args.firmware_version,
        nano_firmware_version=args.nano_firmware_version,
        calibration_time_scale=args.calibration_time_scale or 1.0,
        calibration_speed=args.calibration_speed,
    )
    try:
        emu = Emulator(options, log=_say).start()
    except (EmulatorError, OSError) as exc:
        raise _graph.CommandFailedError(f"cannot start the emulator: {exc}") from exc
    stop = threading.Event()
    # SIGTERM ends it as Ctrl-C does, so a launch or a test can stop it and the ptys are freed.
    previous = signal.signal(signal.SIGTERM, _interrupt)
    graph = None
    try:
        _graph.print_line(f"teensy: {emu.teensy_device}")
        if emu.nano_device is not None:
            _graph.print_line(f"nano: {emu.nano_device}")
        sys.stdout.flush()
        nano = emu.nano_device or "<none: add --gripper>"
        _say(
            "start the driver with: "
            + _DRIVER_LAUNCH.format(teensy=emu.teensy_device, nano=nano, model=args.model)
            + ("" if emu.nano_device else " include_gripper:=False")
        )
        if not args.no_graph:
            graph = _join_graph(emu)
        _say("type 'help' for the operator commands; Ctrl-C stops the emulator")
        console = threading.Thread(target=_console, args=(emu, stop), daemon=True)
        console.start()
        while not stop.wait(0.5):
            pass
    finally:
        signal.signal(signal.SIGTERM, previous)
        if graph is not None:
            graph.close()
        emu.close()
    return 0


def _interrupt(signum: int, frame: FrameType | None) -> None:
    raise KeyboardInterrupt


def _say(text: str) -> None:
    """Operator messages go to stderr, so that stdout carries only the device lines."""
    print(f"[ar4-emulator] {text}", file=sys.stderr, flush=True)


def _console(emu: Any, stop: threading.Event) -> None:
    from ar4sim.emulator.control import run_console

    # A closed stdin (a background run) leaves the emulator serving until a signal; `quit` ends it.
    if run_console(emu, sys.stdin, lambda text: print(text, flush=True)):
        stop.set()


def _join_graph(emu: Any) -> Any:
    """Offer the e-stop and fault controls on the graph; a graph that cannot be joined is noted."""
    from ar4sim.emulator.control import GraphControl
    from ar4sim.graph import Context, GraphError

    try:
        ctx = Context()
    except GraphError as exc:
        _say(f"not on the graph ({exc}); the console still works")
        return None
    control = GraphControl(ctx, emu, _say)
    _say("on the graph: /ar4_emulator/estop (std_srvs/srv/SetBool), /ar4_emulator/fault "
         "(std_msgs/msg/String), /ar4_emulator/joint_states")
    return _GraphHandle(ctx, control)


class _GraphHandle:
    """The graph context and the control node, closed together."""

    def __init__(self, ctx: Any, control: Any) -> None:
        self.ctx = ctx
        self.control = control

    def close(self) -> None:
        self.control.close()
        self.ctx.close()
