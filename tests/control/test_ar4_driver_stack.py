"""The simulated arm's stack on the real (emulated) arm: planning, teleop and the simulated twin.

One emulator and one `driver.launch.py … sim_twin:=True` for the module, on a graph of their
own, as an operator starts the real arm; then upstream's planning launch and joystick servo
launch run next to it, one after the other (both hold a root-namespace move_group). Every
check is judged on the emulator's own joints, not on what the driver reports.
"""

from __future__ import annotations

import os
import re
import signal
import socket
import subprocess
import sys
import time
from collections.abc import Iterator

import pytest

from ar4sim.emulator import Emulator
from system.rig import PrintedLines, System, controller_states, positions, wait_until

from .emulated_driver import ALL_ACTIVE, emulated_driver

pytestmark = pytest.mark.timeout(240)

JOINTS = [f"joint_{i}" for i in range(1, 7)]
UPRIGHT = [0.0, -0.087, -1.4, 0.0, 0.0, 0.0]  # the SRDF's named state
# Away from the home pose's wrist singularity (joint_5 = 0), where servo halts.
OFF_SINGULAR = ["0", "0.3", "-0.5", "0", "0.8", "0"]
PLANNING_READY = "You can start planning now!"
# The left stick pushed up: +y of base_link at 0.02 m/s (triggers resting at +1).
JOY = ("{axes: [0, 0.5, 1, 0, 0, 1, 0, 0], buttons: [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]}")



@pytest.fixture(scope="module")
def arm() -> Iterator[tuple[System, Emulator]]:
    with emulated_driver("sim_twin:=True") as (driver, emu):

        def all_active() -> bool:
            results = driver.cli_many([["control", "list_controllers"],
                                       ["control", "list_controllers", "-c",
                                        "/twin/controller_manager"]])
            return all(r.returncode == 0 and controller_states(r.stdout) == ALL_ACTIVE
                       for r in results)

        wait_until(all_active, 60, "the arm's and the twin's controllers active")
        yield driver, emu


def start_beside(driver: System, *launch_args: str) -> System:
    """Start another launch on the driver's graph; return it once its move_group is ready."""
    other = System(list(launch_args), driver.env)
    other.start()
    try:
        other.wait_for_line(PLANNING_READY, 60)
    except BaseException:
        other.close()
        raise
    return other


def test_sim_twin_is_off_by_default(arm):
    driver, _emu = arm
    shown = driver.cli("launch", "annin_ar4_driver", "driver.launch.py", "--show-args").ok()
    block = shown.stdout.split("'sim_twin'", 1)[1].split("\n\n", 1)[0]
    assert "(default: 'False')" in block, shown.explain()


def test_the_planning_launch_plans_and_executes_a_named_goal_on_the_arm(arm):
    driver, emu = arm
    moveit = start_beside(driver, "annin_ar4_moveit_config", "moveit.launch.py",
                          "use_sim_time:=False")
    try:
        done = driver.cli("moveit", "go", "/", "--named", "upright", timeout_s=60)
        assert "go: SUCCESS" in done.stdout, done.explain() + "\n" + moveit.output()
    finally:
        moveit.close()
    # the emulator's own joints (what `ar4-emulator` publishes on /ar4_emulator/joint_states)
    assert emu.urdf_joint_radians() == pytest.approx(UPRIGHT, abs=0.02)


def test_the_joystick_servo_launch_jogs_the_arm_and_the_arm_stops_with_the_stream(arm):
    driver, emu = arm
    teleop = start_beside(driver, "annin_ar4_joystick_servo", "joystick_servo.launch.py")
    try:
        driver.cli("moveit", "go", "/", "--joints", *OFF_SINGULAR, timeout_s=60).ok()
        wait_until(lambda: "servo of arm '/' takes twists" in teleop.output(), 10,
                   "the teleop node to find servo_node")
        before = emu.urdf_joint_radians()
        guard_lines = driver.output().count("guard:")
        streamed = driver.cli("topic", "pub", "/joy", "sensor_msgs/msg/Joy", JOY,
                              "--rate", "20", "--times", "50", timeout_s=30)
        assert streamed.returncode == 0, streamed.explain()
        stream_end = time.monotonic()
        moved = max(abs(a - b) for a, b in zip(emu.urdf_joint_radians(), before, strict=True))
        assert moved > 0.02, f"the stick moved the emulated arm by {moved:.4f} rad only"
        # The servo's commands reach the boards through the guard (its rate limiting logs).
        assert driver.output().count("guard:") > guard_lines, driver.output()

        # Stream gone: the teleop node sends nothing after 0.5 s, servo stops the arm.
        def at_rest() -> bool:
            first = emu.joint_degrees()
            time.sleep(0.2)
            return max(abs(a - b) for a, b in zip(first, emu.joint_degrees(),
                                                  strict=True)) < 0.01

        wait_until(at_rest, 3.0, "the emulated arm at rest after the /joy stream stopped")
        assert time.monotonic() - stream_end < 3.0
        teleop.wait_for_line("no /joy for 0.5 s", 5)
    finally:
        teleop.close()
    assert not re.search(r"\[(ERROR|FATAL)\] \[\d+\.\d+\] \[(controller_manager|AR)",
                         driver.output()), driver.output()


def test_the_twin_follows_the_measured_joints_and_the_viewer_draws_both(arm):
    driver, emu = arm
    measured = positions(driver.echo_once("/joint_states"), JOINTS)
    assert measured == pytest.approx(emu.urdf_joint_radians(), abs=2e-3)

    def twin_there() -> bool:
        twin = positions(driver.echo_once("/twin/joint_states"), JOINTS)
        return bool(max(abs(a - b) for a, b in zip(twin, measured, strict=True)) < 0.01)

    wait_until(twin_there, 5.0, "the twin at the measured joints")
    # The viewer a user opens beside them draws the measured arm and the twin.
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        port = probe.getsockname()[1]
    viewer = subprocess.Popen(
        [sys.executable, "-m", "ar4sim", "run", "rviz2", "rviz2", "--port", str(port)],
        env=driver.env, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT, text=True, start_new_session=True)
    printed = PrintedLines(viewer, "the viewer")
    try:
        drawn = {printed.wait_for_line("drawing robot 'mk3' of /", 30),
                 printed.wait_for_line("drawing robot 'mk3' of /", 30)}
    finally:
        viewer.send_signal(signal.SIGINT)
        try:
            viewer.wait(10)
        except subprocess.TimeoutExpired:
            os.killpg(viewer.pid, signal.SIGKILL)
            viewer.wait(5)
    assert {line.rsplit(" ", 1)[1] for line in drawn} == {"/", "/twin"}, printed.output()


class ScriptedNano:
    """A Nano line whose replies are scripted: each read returns the next one (None: silence)."""

    port = "scripted"

    def __init__(self, replies: list[str | None]) -> None:
        self.replies = replies
        self.sent: list[str] = []

    def flush_input(self) -> int:
        return 0  # the late reply has not arrived yet when the next command goes out

    def write_line(self, text: str) -> None:
        self.sent.append(text)

    def read_line(self, deadline: float) -> str | None:
        return self.replies.pop(0) if self.replies else None


def test_a_nano_reply_landing_after_the_resync_flush_is_not_taken_for_the_next_one():
    # Seen under this stack's load: SP0 answered late, its '30' arrived just after the flush
    # and was read as the reply to SV0P30, which failed the gripper (and its broadcaster).
    from ar4sim.control.hardware.ar4.nano_link import NanoLink
    from ar4sim.control.hardware.ar4.teensy_link import LinkError, LinkTimeout

    line = ScriptedNano([None, "30", "Done"])
    link = NanoLink(line)  # type: ignore[arg-type]
    with pytest.raises(LinkTimeout, match="no reply to 'SP0'"):
        link.servo_angle()
    link.set_servo(30)
    assert line.sent == ["SP0\n", "SV0P30\n"] and not line.replies
    # Without a late reply owed, a wrong answer is still an error that names it.
    with pytest.raises(LinkError, match="the Nano answered '30' to 'SV0P30', expected 'Done'"):
        NanoLink(ScriptedNano(["30", "Done"])).set_servo(30)  # type: ignore[arg-type]
