"""`driver.launch.py` against the firmware emulator, the way an operator starts the real arm.

One launch for the module, on a graph of its own: `ar4sim launch annin_ar4_driver
driver.launch.py serial_port:=<teensy> arduino_serial_port:=<nano> calibrate:=True` with an
emulator (fast homing) standing in for the boards. Checks go through `ar4sim` commands, as a
second terminal would, and are judged on the emulator's own joints and servo.
"""

from __future__ import annotations

import re
import time
from collections.abc import Iterator
from typing import Any

import pytest

from ar4sim.emulator import Emulator
from system.rig import System, controller_states, positions, wait_until

from .emulated_driver import ALL_ACTIVE, emulated_driver

JOINTS = [f"joint_{i}" for i in range(1, 7)]
GOAL = [0.4, 0.2, -0.3, 0.3, 0.5, -0.2]
FJT = "control_msgs/action/FollowJointTrajectory"
GRIPPER = "control_msgs/action/GripperCommand"



@pytest.fixture(scope="module")
def driver() -> Iterator[tuple[System, Emulator]]:
    with emulated_driver() as (system, emu):
        system.wait_for_line("ready:", 60)
        yield system, emu


def listing(system: System) -> dict[str, str]:
    return controller_states(system.cli("control", "list_controllers").ok().stdout)


def send_goal(system: System, action: str, action_type: str, goal: str) -> Any:
    return system.cli("action", "send_goal", action, action_type, goal, timeout_s=60).ok()


def test_start_up_calibrates_and_brings_the_controllers_up(driver):
    system, emu = driver
    assert emu.calibrated
    assert listing(system) == ALL_ACTIVE, system.output()
    assert not re.search(r"\[(ERROR|FATAL)\]", system.output()), system.output()


def test_joint_states_report_the_emulators_joints(driver):
    system, emu = driver
    message = system.echo_once("/joint_states")
    assert positions(message, JOINTS) == pytest.approx(emu.urdf_joint_radians(), abs=2e-3)


def test_a_trajectory_goal_moves_the_emulated_arm(driver):
    system, emu = driver
    goal = ("{trajectory: {joint_names: [" + ", ".join(JOINTS) + "], points: [{positions: "
            f"{GOAL}, time_from_start: {{sec: 3}}}}]}}}}")
    done = send_goal(system, "/joint_trajectory_controller/follow_joint_trajectory", FJT, goal)
    assert "SUCCEEDED" in done.stdout, done.explain()
    assert emu.urdf_joint_radians() == pytest.approx(GOAL, abs=0.02)


def test_the_gripper_action_opens_and_closes_the_emulated_gripper(driver):
    system, emu = driver
    action = "/gripper_controller/gripper_cmd"
    send_goal(system, action, GRIPPER, "{command: {position: 0.014, max_effort: 10.0}}")
    wait_until(lambda: emu.gripper_angle() == 35, 3.0, "the servo at 35° (open)")
    send_goal(system, action, GRIPPER, "{command: {position: 0.0, max_effort: 10.0}}")
    wait_until(lambda: emu.gripper_angle() == 0, 3.0, "the servo at 0° (closed)")


def test_the_estop_stops_the_controllers_until_the_operator_resets_it(driver):
    system, emu = driver
    emu.press_estop()
    system.wait_for_line("Hardware in EStop state", 5)
    assert listing(system) == {**ALL_ACTIVE, "joint_trajectory_controller": "inactive",
                               "joint_state_broadcaster": "inactive"}
    emu.release_estop()
    time.sleep(0.1)
    system.cli("control", "set_hardware_component_state", "mk3", "active").ok()
    system.cli("control", "switch_controllers", "--activate", "joint_trajectory_controller",
               "joint_state_broadcaster").ok()
    assert listing(system) == ALL_ACTIVE, system.output()
    assert not emu.estop_latched
