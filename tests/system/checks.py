"""The checks of a new user's first session, each run against a started System.

Every launch variant (the shipped package, the seed's file, its XML twin) must pass the same
checks, so they live here once and each test module calls them on its own running system.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from typing import Any

import numpy as np
import yaml

from ar4sim.description.kinematics import KinematicTree
from ar4sim.description.urdf import UrdfModel, parse_urdf

from .rig import (
    ARM_JOINTS,
    CONTROLLERS,
    FJT,
    GRIPPER,
    JAWS,
    LEFT_GOAL,
    LEFT_GOAL_POSITIONS,
    NAMESPACES,
    RIGHT_GRIPPER_GOAL,
    Result,
    System,
    controller_states,
    positions,
)

JOINT_GOAL_TOLERANCE_RAD = 0.02
UNMOVED_RAD = 1e-3
JAW_OPEN_M = 0.014
JAW_TOLERANCE_M = 0.001


def run_together(*checks: Callable[[System], None], system: System) -> None:
    """Run independent checks side by side (each mostly waits on the graph); raise the first."""
    with ThreadPoolExecutor(max_workers=len(checks)) as pool:
        for future in [pool.submit(check, system) for check in checks]:
            future.result()


def check_joint_states(system: System) -> None:
    """Both arms publish joint_states naming joint_1 … joint_6 and both jaws."""
    results = system.cli_many([["topic", "echo", f"{ns}/joint_states", "--once"]
                               for ns in NAMESPACES])
    for ns, result in zip(NAMESPACES, results, strict=True):
        message = result.ok().first_message()
        assert sorted(message["name"]) == sorted(ARM_JOINTS + JAWS), (ns, message["name"])
        assert len(message["position"]) == len(message["name"]), message


def check_controllers(system: System) -> None:
    """Each controller manager lists the three controllers, all active, one line each."""
    results = system.cli_many([["control", "list_controllers", "-c", f"{ns}/controller_manager"]
                               for ns in NAMESPACES])
    for result in results:
        result.ok()
        assert controller_states(result.stdout) == dict.fromkeys(CONTROLLERS, "active"), (
            result.explain()
        )
        assert len(result.stdout.strip().splitlines()) == len(CONTROLLERS), result.explain()


@dataclass
class LeftGoalRun:
    """The requirement's trajectory goal on /left, with both arms read before and after."""

    result: Result
    left_after: list[float]
    right_before: list[float]
    right_after: list[float]


def run_left_goal(system: System) -> LeftGoalRun:
    """Send the requirement's FollowJointTrajectory goal to /left and read both arms around it."""
    right_before = positions(system.echo_once("/right/joint_states"), ARM_JOINTS)
    result = system.cli(
        "action", "send_goal", "/left/joint_trajectory_controller/follow_joint_trajectory",
        FJT, LEFT_GOAL,
    )
    left, right = (
        r.ok().first_message()
        for r in system.cli_many([["topic", "echo", f"{ns}/joint_states", "--once"]
                                  for ns in NAMESPACES])
    )
    return LeftGoalRun(result, positions(left, ARM_JOINTS), right_before,
                       positions(right, ARM_JOINTS))


def check_left_goal(run: LeftGoalRun) -> None:
    """The goal ends SUCCEEDED, error_code 0; left at the goal, right where it was."""
    out = run.result.ok().stdout
    assert "Goal accepted with ID:" in out, run.result.explain()
    assert "Goal finished with status: SUCCEEDED" in out, run.result.explain()
    # As in ros2 action, the result's first line is indented and the rest is not.
    block = out.split("Result:", 1)[1].split("Goal finished", 1)[0].strip()
    result = yaml.safe_load(block)
    assert result["error_code"] == 0, run.result.explain()
    error = np.abs(np.subtract(run.left_after, LEFT_GOAL_POSITIONS))
    assert error.max() <= JOINT_GOAL_TOLERANCE_RAD, (run.left_after, LEFT_GOAL_POSITIONS)
    drift = np.abs(np.subtract(run.right_after, run.right_before))
    assert drift.max() <= UNMOVED_RAD, (run.right_before, run.right_after)


def check_right_gripper(system: System, settle_s: float = 10.0) -> None:
    """The GripperCommand goal on /right succeeds, then both right jaws read 0.014 ± 0.001."""
    sent = system.cli("action", "send_goal", "/right/gripper_controller/gripper_cmd",
                      GRIPPER, RIGHT_GRIPPER_GOAL).ok()
    assert "Goal finished with status: SUCCEEDED" in sent.stdout, sent.explain()
    # The action may succeed inside its goal tolerance while the jaws still travel: read again
    # until they arrive, within a bound.
    deadline = time.monotonic() + settle_s
    while True:
        jaws = positions(system.echo_once("/right/joint_states"), JAWS)
        if all(abs(q - JAW_OPEN_M) <= JAW_TOLERANCE_M for q in jaws):
            return
        assert time.monotonic() < deadline, f"right jaws at {jaws}, not {JAW_OPEN_M} ± 0.001"
        time.sleep(0.2)


def robot_description(system: System, namespace: str) -> UrdfModel:
    """Return the URDF the running robot_state_publisher of `namespace` publishes."""
    got = system.cli("topic", "echo", f"{namespace}/robot_description", "--once",
                     "--full-length").ok()
    text = got.first_message()["data"]
    assert isinstance(text, str) and "<robot" in text, got.explain()
    return parse_urdf(text, f"{namespace}/robot_description")


def transform_matrix(transform: dict[str, Any]) -> np.ndarray:
    """Return the 4×4 matrix of a geometry_msgs/Transform."""
    t, r = transform["translation"], transform["rotation"]
    x, y, z, w = (float(r[k]) for k in "xyzw")
    m = np.eye(4)
    m[:3, :3] = [
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ]
    m[:3, 3] = [float(t[k]) for k in "xyz"]
    return m


def check_tf_matches_kinematics(system: System, namespace: str = "/left") -> dict[str, float]:
    """The arm's tf carries link_1 … link_6, each as forward kinematics puts it; return joints."""
    urdf = robot_description(system, namespace)
    tree = KinematicTree(urdf)
    tf, states = (
        r.ok().first_message()
        for r in system.cli_many([["topic", "echo", f"{namespace}/tf", "--once"],
                                  ["topic", "echo", f"{namespace}/joint_states", "--once"]])
    )
    q = dict(zip(states["name"], map(float, states["position"]), strict=True))
    # Mimic joints are outputs of the tree; the arm links do not depend on them anyway.
    poses = tree.forward({name: value for name, value in q.items() if name in tree.joint_names})
    edges = {t["child_frame_id"]: t for t in tf["transforms"]}
    links = [f"link_{i}" for i in range(1, 7)]
    assert set(links) <= set(edges), sorted(edges)
    T_base_tip = np.eye(4)
    for link in links:
        edge = edges[link]
        parent = edge["header"]["frame_id"]
        expected = np.linalg.inv(poses[parent]) @ poses[link]
        got = transform_matrix(edge["transform"])
        assert np.allclose(got, expected, atol=1e-6), (link, got, expected)
        T_base_tip = T_base_tip @ got
    expected_tip = np.linalg.inv(poses["base_link"]) @ poses["link_6"]
    assert np.allclose(T_base_tip, expected_tip, atol=1e-6)
    return q


def check_clock_advances(system: System) -> None:
    """Two reads of /clock, one after the other, show simulated time moving on."""
    first = system.echo_once("/clock")["clock"]
    second = system.echo_once("/clock")["clock"]
    t0 = first["sec"] + first["nanosec"] * 1e-9
    t1 = second["sec"] + second["nanosec"] * 1e-9
    assert t1 > t0, (first, second)
