"""The real arm's hardware cycle against the firmware emulator, at 60 Hz, with the guard in it.

Each cycle is what the controller manager runs for `annin_ar4_driver/ARHardwareInterface`:
read() (JP and JV round trips), a controller's commands, write() (the guard, then one MV round
trip), over a pseudo-terminal to `ar4sim.emulator`'s Teensy. The commands are a smooth velocity
wave on all six joints (peak 0.31 rad/s, accelerations inside the guard's 0.5236 rad/s^2) plus
the matching position reference, as the trajectory controller writes both. Prints one JSON
line: cycle_ms_p50/p99/max (read + write wall time), missed_cycles (periods that started late
by a whole period or more), guard_us_p50/p99 (the guard's check inside write()), refusals and
clips, and how far the emulated joints moved. Before it, the figure a user meets: the shipped
`driver.launch.py` against the emulator, its cycle period read from another process
(`launch_period_ms_p50/p99`, `launch_missed_cycles`).

    python bench/driver.py [--seconds 10] [--model mk3] [--rate 60]
"""

from __future__ import annotations

import argparse
import json
import math
import statistics
import subprocess
import sys
import time
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import replace
from typing import Any

AMPLITUDE_RAD = 0.2
WAVE_PERIOD_S = 4.0
SIGNS = (1.0, 1.0, -1.0, 1.0, 1.0, 1.0)  # joint_3 folds away from the upper arm
ARM_PLUGIN = "annin_ar4_driver/ARHardwareInterface"


def percentile(values: list[float], fraction: float) -> float:
    """Return the `fraction` quantile of `values` (nearest rank)."""
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, max(0, math.ceil(fraction * len(ordered)) - 1))]


# The emulator runs in a process of its own, as the firmware runs on its own board: in this
# process its threads would compete with the cycle for the GIL and inflate the numbers.
_EMULATOR = """
import sys
from ar4sim.emulator import Emulator, EmulatorOptions
scale = float(sys.argv[2])
options = EmulatorOptions(model=sys.argv[1], gripper=False, calibration_time_scale=scale)
with Emulator(options) as emu:
    print(emu.teensy_device, flush=True)
    sys.stdin.readline()
"""


@contextmanager
def emulator(model: str, calibration_scale: float) -> Iterator[str]:
    """Run the Teensy emulator in a child process; yield its device path."""
    child = subprocess.Popen(
        [sys.executable, "-c", _EMULATOR, model, str(calibration_scale)],
        stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
    try:
        assert child.stdout is not None
        device = child.stdout.readline().strip()
        if not device:
            raise RuntimeError(f"the emulator did not start (exit status {child.wait(10)})")
        yield device
    finally:
        if child.stdin is not None:
            child.stdin.close()  # the child leaves its `with` and closes the pty
        try:
            child.wait(10)
        except subprocess.TimeoutExpired:
            child.kill()
            child.wait()


def arm_info(model: str, device: str) -> Any:
    """Return the arm's HardwareInfo from annin_ar4_description's URDF, on `device`."""
    from ar4sim.control.hardware.component_parser import parse_control_resources
    from ar4sim.description.xacro import process_xacro
    from ar4sim.packages.index import get_package_share_directory

    urdf = process_xacro(
        get_package_share_directory("annin_ar4_description") / "urdf" / "ar.urdf.xacro",
        {"ar_model": model, "serial_port": device, "calibrate": "True",
         "include_gripper": "false"},
    )
    info = next(h for h in parse_control_resources(urdf) if h.name == model)
    # Whatever plugin name the description carries, this bench loads the real arm component.
    return replace(info, plugin_name=ARM_PLUGIN)


def run(seconds: float, model: str, rate_hz: float, calibration_scale: float) -> dict[str, Any]:
    """Start the emulator, bring the arm component up, run the cycle; return the results."""
    from ar4sim.control.hardware.ar4.arm import ARHardwareInterface
    from ar4sim.control.return_type import CallbackReturn, ReturnType

    period = 1.0 / rate_hz
    with emulator(model, calibration_scale) as device:
        arm = ARHardwareInterface()
        started = time.perf_counter()
        if arm.on_init(arm_info(model, device)) != CallbackReturn.SUCCESS:
            raise RuntimeError(f"the arm component did not start: {arm.last_error}")
        calibration_s = time.perf_counter() - started
        for step in (arm.on_configure, arm.on_activate):
            if step() != CallbackReturn.SUCCESS:
                raise RuntimeError(f"{step.__name__} failed: {arm.last_error}")
        states = {(s.prefix_name, s.interface_name): s for s in arm.export_state_interfaces()}
        commands = {(c.prefix_name, c.interface_name): c for c in arm.export_command_interfaces()}
        joints = list(arm.joints)
        guard_costs: list[float] = []
        outcomes = {"refused": 0, "clipped": 0, "stopped": 0}
        check = arm.guard.check

        def timed_check(*args: Any) -> Any:
            begin = time.perf_counter()
            decision = check(*args)
            guard_costs.append(time.perf_counter() - begin)
            outcomes["refused"] += decision.refused
            outcomes["clipped"] += decision.clipped
            outcomes["stopped"] += decision.stop
            return decision

        arm.guard.check = timed_check
        arm.read(0.0, period)
        q0 = [states[(j, "position")].get_value() for j in joints]
        omega = 2 * math.pi / WAVE_PERIOD_S
        cycle_ms: list[float] = []
        errors = missed = 0
        peak_rad = [0.0] * len(joints)
        t0 = time.perf_counter()
        next_start = t0
        cycles = round(seconds * rate_hz)
        for _ in range(cycles):
            now = time.perf_counter()
            if now - next_start >= period:
                skipped = int((now - next_start) / period)
                missed += skipped
                next_start += skipped * period
            begin = time.perf_counter()
            t = begin - t0
            errors += arm.read(t, period) != ReturnType.OK
            # what the trajectory controller writes: q = q0 + s·A·(1 − cos ωt), v its derivative
            for j, sign, start in zip(joints, SIGNS, q0, strict=True):
                commands[(j, "position")].set_value(
                    start + sign * AMPLITUDE_RAD * (1 - math.cos(omega * t)))
                commands[(j, "velocity")].set_value(
                    sign * AMPLITUDE_RAD * omega * math.sin(omega * t))
            errors += arm.write(t, period) != ReturnType.OK
            cycle_ms.append((time.perf_counter() - begin) * 1000)
            # measured by JP, i.e. how far the emulated joints really went
            peak_rad = [max(p, abs(states[(j, "position")].get_value() - start))
                        for p, j, start in zip(peak_rad, joints, q0, strict=True)]
            next_start += period
            pause = next_start - time.perf_counter()
            if pause > 0:
                time.sleep(pause)
        elapsed = time.perf_counter() - t0
        arm.on_deactivate()
        arm.on_cleanup()
    guard_us = [c * 1e6 for c in guard_costs]
    return {
        "bench": "driver",
        "via": "ARHardwareInterface over a pty to ar4sim.emulator in its own process",
        "model": model,
        "rate_hz": rate_hz,
        "cycles": cycles,
        "seconds": round(elapsed, 3),
        "round_trips_per_cycle": 3,
        "cycle_ms_p50": round(statistics.median(cycle_ms), 3),
        "cycle_ms_p99": round(percentile(cycle_ms, 0.99), 3),
        "cycle_ms_max": round(max(cycle_ms), 3),
        "missed_cycles": missed,
        "loop_errors": errors,
        "guard_us_p50": round(statistics.median(guard_us), 1),
        "guard_us_p99": round(percentile(guard_us, 0.99), 1),
        "guard_refused_cycles": outcomes["refused"],
        "guard_clipped_cycles": outcomes["clipped"],
        "guard_stopped_cycles": outcomes["stopped"],
        "moved_deg_max": round(math.degrees(max(peak_rad)), 2),
        "calibration_s": round(calibration_s, 2),
    }


def shipped_launch(seconds: float, model: str, rate_hz: float,
                   calibration_scale: float) -> dict[str, Any]:
    """Measure `driver.launch.py` as a user runs it: the manager's cycle from another process.

    The emulator (its own process) and `ar4sim launch annin_ar4_driver driver.launch.py` (its
    own process, calibrating first); this process subscribes to /joint_states while the arm
    holds and reads the cycle from the broadcaster's stamps (the manager's time of each
    cycle): the period p50/p99 and the cycles missed (a period over 1.5 of the nominal one).
    """
    from ar4sim.graph import Context, Node
    from startup import isolate_graph  # siblings; `python bench/driver.py` puts bench/ first
    from system_rig import Launch

    isolate_graph()
    stamps: list[float] = []
    with emulator(model, calibration_scale) as device, Launch(
        ["annin_ar4_driver", "driver.launch.py", f"serial_port:={device}",
         "include_gripper:=False", "calibrate:=True", f"ar_model:={model}"],
        real_time_factor=None,
    ) as launch:
        ready_s = launch.wait_ready(120.0)
        with Context() as context:
            node = Node(context, "driver_bench")
            node.create_subscription(
                "sensor_msgs/msg/JointState", "/joint_states",
                lambda m: stamps.append(m.header.stamp.sec + m.header.stamp.nanosec * 1e-9),
                100, direct=True)
            time.sleep(1.0)  # discovery, and the first messages
            stamps.clear()
            time.sleep(seconds)
    periods = [(b - a) * 1000 for a, b in zip(stamps, stamps[1:], strict=False)]
    if not periods:
        raise RuntimeError("no /joint_states from the launched driver")
    nominal_ms = 1000 / rate_hz
    return {
        "launch_ready_s": round(ready_s, 2),
        "launch_cycles": len(stamps),
        "launch_period_ms_p50": round(statistics.median(periods), 3),
        "launch_period_ms_p99": round(percentile(periods, 0.99), 3),
        "launch_missed_cycles": sum(max(0, round(p / nominal_ms) - 1) for p in periods
                                    if p > 1.5 * nominal_ms),
    }


def main(argv: list[str] | None = None) -> int:
    """Parse the arguments, run the bench and print its JSON line."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=10.0, help="how long to run (s)")
    parser.add_argument("--model", default="mk3", choices=("mk1", "mk2", "mk3"))
    parser.add_argument("--rate", type=float, default=60.0, help="cycle rate (Hz)")
    parser.add_argument("--calibration-scale", type=float, default=20.0,
                        help="how many times faster than real the emulator calibrates")
    args = parser.parse_args(argv)
    if not (args.seconds > 0 and args.rate > 0 and args.calibration_scale > 0):
        parser.error("--seconds, --rate and --calibration-scale must be > 0")
    # The shipped launch as a user runs it, then the reduced figure: the component's own
    # read/write timed in this process, with the guard's share.
    line = shipped_launch(args.seconds, args.model, args.rate, args.calibration_scale)
    line.update(run(args.seconds, args.model, args.rate, args.calibration_scale))
    print(json.dumps(line))
    return 0


if __name__ == "__main__":
    sys.exit(main())
