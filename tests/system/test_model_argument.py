"""`ar_model:=mk1` reaches the robot: its description, its link lengths in tf, its controllers."""

from __future__ import annotations

from collections.abc import Iterator

import pytest

from . import checks
from .rig import System, start_system

# joint_6's origin along link_5's z axis (m), per model.
LINK_6_LENGTH_M = {"mk1": 0.03625, "mk3": 0.041}


@pytest.fixture(scope="module")
def system() -> Iterator[System]:
    running = start_system(["annin_ar4_multi_arm", "gazebo.launch.py", "ar_model:=mk1"],
                           AR4SIM_RTF="4")
    try:
        yield running
    finally:
        running.close()


def test_mk1_arms_come_up_with_their_controllers(system: System) -> None:
    checks.run_together(checks.check_joint_states, checks.check_controllers, system=system)


def test_robot_description_and_tf_are_the_mk1(system: System) -> None:
    for namespace in ("/left", "/right"):
        urdf = checks.robot_description(system, namespace)
        assert urdf.name == "mk1", urdf.name
        joint_6 = urdf.joints["joint_6"]
        assert joint_6.origin.xyz[2] == pytest.approx(LINK_6_LENGTH_M["mk1"])
    tf = system.echo_once("/left/tf")
    edge = next(t for t in tf["transforms"] if t["child_frame_id"] == "link_6")
    assert edge["transform"]["translation"]["z"] == pytest.approx(LINK_6_LENGTH_M["mk1"])
    checks.check_tf_matches_kinematics(system, "/right")
