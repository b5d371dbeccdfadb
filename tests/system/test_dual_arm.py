"""The shipped dual-arm launch, driven from other processes as a new user would, in real time.

One `ar4sim launch annin_ar4_multi_arm gazebo.launch.py` serves the whole module (the world's
own real-time factor, 1.0, as a user gets it); the last test stops it with Ctrl-C.
"""

from __future__ import annotations

import signal
from collections.abc import Iterator

import numpy as np
import pytest

from . import checks
from .rig import ARM_JOINTS, FJT, System, controller_states, positions, start_system

LEFT_FJT = "/left/joint_trajectory_controller/follow_joint_trajectory"


@pytest.fixture(scope="module")
def system() -> Iterator[System]:
    running = start_system(["annin_ar4_multi_arm", "gazebo.launch.py"])
    try:
        yield running
    finally:
        running.close()


@pytest.fixture(scope="module")
def left_goal(system: System) -> checks.LeftGoalRun:
    return checks.run_left_goal(system)


def test_joint_states_of_both_arms_name_every_joint(system: System) -> None:
    checks.check_joint_states(system)


def test_three_controllers_active_in_each_namespace(system: System) -> None:
    checks.check_controllers(system)


def test_left_trajectory_goal_succeeds_and_right_arm_stays(left_goal: checks.LeftGoalRun) -> None:
    checks.check_left_goal(left_goal)


def test_right_gripper_goal_opens_both_jaws(system: System) -> None:
    checks.check_right_gripper(system)


def test_left_tf_agrees_with_forward_kinematics(
    system: System, left_goal: checks.LeftGoalRun
) -> None:
    q = checks.check_tf_matches_kinematics(system, "/left")
    # The arm stands at the goal, so the check covers a pose where every joint is turned.
    assert np.allclose([q[j] for j in ARM_JOINTS], left_goal.left_after, atol=1e-3)


def test_each_manager_logs_under_its_own_name(system: System) -> None:
    # As ros2_control does: `[left.controller_manager]: Activated controller '…'`, so the two
    # arms' start-up lines can be told apart.
    output = system.output()
    for ns in ("left", "right"):
        for name in ("joint_state_broadcaster", "joint_trajectory_controller",
                     "gripper_controller"):
            line = f"[{ns}.controller_manager]: Activated controller '{name}'"
            assert line in output, f"no {line!r} in:\n{output}"


def test_clock_advances(system: System) -> None:
    checks.check_clock_advances(system)


def test_bad_goals_are_refused_and_the_controller_keeps_running(system: System) -> None:
    bad = {
        "unknown joint": "{trajectory: {joint_names: [joint_1, joint_2, joint_3, joint_4, "
        "joint_5, joint_9], points: [{positions: [0, 0, 0, 0, 0, 0], time_from_start: {sec: 1}}]}}",
        "beyond joint_1's limit of 170 deg": "{trajectory: {joint_names: [joint_1, joint_2, "
        "joint_3, joint_4, joint_5, joint_6], points: [{positions: [4.0, 0, 0, 0, 0, 0], "
        "time_from_start: {sec: 1}}]}}",
        "not a number": "{trajectory: {joint_names: [joint_1, joint_2, joint_3, joint_4, joint_5, "
        "joint_6], points: [{positions: [.nan, 0, 0, 0, 0, 0], time_from_start: {sec: 1}}]}}",
        "too few positions": "{trajectory: {joint_names: [joint_1, joint_2, joint_3, joint_4, "
        "joint_5, joint_6], points: [{positions: [0.1, 0.1], time_from_start: {sec: 1}}]}}",
    }
    # The arm stands still, so a read beside the refused goals shows where it stood.
    *results, before_msg = system.cli_many(
        [["action", "send_goal", LEFT_FJT, FJT, goal] for goal in bad.values()]
        + [["topic", "echo", "/left/joint_states", "--once"]]
    )
    before = positions(before_msg.ok().first_message(), ARM_JOINTS)
    for why, result in zip(bad, results, strict=True):
        assert "Goal was rejected." in result.ok().stdout, (why, result.explain())
        assert "Goal accepted" not in result.stdout, (why, result.explain())

    # Still running: unmoved, listed active, and the next good goal is carried out.
    after_msg, listing = system.cli_many(
        [["topic", "echo", "/left/joint_states", "--once"],
         ["control", "list_controllers", "-c", "/left/controller_manager"]]
    )
    after = positions(after_msg.ok().first_message(), ARM_JOINTS)
    assert np.allclose(before, after, atol=1e-3), "a refused goal moved the arm"
    assert controller_states(listing.ok().stdout)["joint_trajectory_controller"] == "active"
    target = [round(v + 0.1, 3) for v in after]
    good = (
        "{trajectory: {joint_names: [joint_1, joint_2, joint_3, joint_4, joint_5, joint_6], "
        f"points: [{{positions: {target}, time_from_start: {{nanosec: 500000000}}}}]}}}}"
    )
    sent = system.cli("action", "send_goal", LEFT_FJT, FJT, good).ok()
    assert "Goal finished with status: SUCCEEDED" in sent.stdout, sent.explain()
    reached = positions(system.echo_once("/left/joint_states"), ARM_JOINTS)
    assert np.abs(np.subtract(reached, target)).max() <= checks.JOINT_GOAL_TOLERANCE_RAD


def test_ctrl_c_stops_everything_within_2_s_and_leaves_no_process(system: System) -> None:
    # Runs last: it ends the module's system.
    elapsed = system.stop(signal.SIGINT)
    assert system.proc is not None
    output = system.output()
    assert elapsed <= 2.0, f"Ctrl-C took {elapsed:.2f} s:\n{output}"
    assert system.proc.returncode == 0, output
    assert "user asked to stop (SIGINT)" in output, output
    assert system.leftovers() == [], system.leftovers()
