"""move_group of /left against the running dual-arm world: plan, execute, kinematics, codes.

The dual-arm launch and the examples' moveit.launch.py (a move_group and a viewer per arm),
started as a user starts them in two terminals, serve every test of this module.
"""

from __future__ import annotations

import time
from collections.abc import Iterator
from typing import Any

import pytest

from nodes.moveit_rig import JOINTS, GraphPeer, moveit_system
from system.rig import System

GOAL = [0.4, 0.25, -0.3, 0.2, 0.3, -0.2]
FOLDED = [0.0, 1.5, 0.9, 0.0, 0.0, 0.0]  # the forearm swung back onto the upper arm
FAILURE, SUCCESS, INVALID_GROUP_NAME = 99999, 1, -15


class Peer(GraphPeer):
    """The test's node, with the latest joint state of each arm."""

    def __init__(self, env: dict[str, str]) -> None:
        super().__init__(env, "move_group_checker")
        self.states: dict[str, dict[str, float]] = {}
        for ns in ("/left", "/right"):
            self.node.create_subscription("sensor_msgs/msg/JointState", f"{ns}/joint_states",
                                          self._keeper(ns), 10)
        self.spin()

    def _keeper(self, ns: str) -> Any:
        def keep(msg: Any) -> None:
            self.states[ns] = dict(zip(msg.name, msg.position, strict=True))

        return keep

    def arm(self, ns: str) -> list[float]:
        deadline = time.monotonic() + 5.0
        while ns not in self.states and time.monotonic() < deadline:
            time.sleep(0.05)
        return [float(self.states[ns][j]) for j in JOINTS]


@pytest.fixture(scope="module")
def rig() -> Iterator[tuple[System, Peer]]:
    """The dual-arm world, then the examples' moveit.launch.py on its graph, as a user runs them."""
    with moveit_system() as (system, moveit):
        # Each move_group has the other arm from the world, at its true place in its own frame.
        printed = moveit.output()
        assert "[left.move_group]: arm 'right_arm' in the scene at (1.0, 0.0, 0.0)" in printed
        assert "[right.move_group]: arm 'left_arm' in the scene at (-1.0, 0.0, 0.0)" in printed
        peer = Peer(system.env)
        try:
            yield system, peer
        finally:
            peer.close()


def joint_goal(store: Any, positions: list[float], tolerance: float = 1e-3) -> Any:
    return store.new("moveit_msgs/msg/Constraints", joint_constraints=[
        store.new("moveit_msgs/msg/JointConstraint", joint_name=j, position=p,
                  tolerance_above=tolerance, tolerance_below=tolerance, weight=1.0)
        for j, p in zip(JOINTS, positions, strict=True)])


def move_goal(store: Any, group: str, positions: list[float], plan_only: bool) -> Any:
    request = store.new(
        "moveit_msgs/msg/MotionPlanRequest", group_name=group,
        goal_constraints=[joint_goal(store, positions)], num_planning_attempts=1,
        allowed_planning_time=5.0, max_velocity_scaling_factor=1.0,
        max_acceleration_scaling_factor=1.0)
    options = store.new("moveit_msgs/msg/PlanningOptions", plan_only=plan_only)
    return store.new("moveit_msgs/action/MoveGroup_Goal", request=request,
                     planning_options=options)


def send_move(peer: Peer, goal: Any) -> Any:
    from ar4sim.graph import ActionClient

    client = ActionClient(peer.node, "moveit_msgs/action/MoveGroup", "/left/move_action")
    assert client.wait_for_server(10.0), "no /left/move_action"
    return client.send_goal(goal, timeout_s=60.0)


def robot_state(store: Any, positions: list[float]) -> Any:
    joint_state = store.new("sensor_msgs/msg/JointState", name=JOINTS, position=positions)
    return store.new("moveit_msgs/msg/RobotState", joint_state=joint_state, is_diff=True)


def fk(peer: Peer, positions: list[float], link: str = "ee_link") -> Any:
    response = peer.call("moveit_msgs/srv/GetPositionFK", "/left/compute_fk",
                         fk_link_names=[link], robot_state=robot_state(peer.store, positions))
    assert response.error_code.val == SUCCESS
    return response.pose_stamped[0]


def test_a_joint_goal_through_move_action_is_reached_and_the_other_arm_stays(
    rig: tuple[System, Peer],
) -> None:
    _, peer = rig
    right_before = peer.arm("/right")
    response = send_move(peer, move_goal(peer.store, "ar_manipulator", GOAL, plan_only=False))
    assert response.result.error_code.val == SUCCESS, response
    points = response.result.planned_trajectory.joint_trajectory.points
    assert len(points) > 2
    time.sleep(0.3)
    assert peer.arm("/left") == pytest.approx(GOAL, abs=0.01)
    assert peer.arm("/right") == pytest.approx(right_before, abs=1e-3)


def test_plan_only_answers_a_timed_trajectory_and_moves_nothing(rig: tuple[System, Peer]) -> None:
    _, peer = rig
    left_before = peer.arm("/left")
    response = send_move(peer, move_goal(peer.store, "ar_manipulator", [0.0] * 6, plan_only=True))
    assert response.result.error_code.val == SUCCESS
    trajectory = response.result.planned_trajectory.joint_trajectory
    assert list(trajectory.joint_names) == JOINTS and trajectory.header.frame_id == "world"
    times = [p.time_from_start.sec + p.time_from_start.nanosec / 1e9 for p in trajectory.points]
    assert times[1] == pytest.approx(0.1, abs=1e-6)
    assert list(trajectory.points[-1].positions) == pytest.approx([0.0] * 6, abs=1e-3)
    assert peer.arm("/left") == pytest.approx(left_before, abs=1e-3)


def test_compute_ik_then_compute_fk_agree_within_a_millimetre(rig: tuple[System, Peer]) -> None:
    _, peer = rig
    target = fk(peer, [0.3, 0.4, -0.2, 0.1, 0.5, 0.0])
    ik_request = peer.store.new(
        "moveit_msgs/msg/PositionIKRequest", group_name="ar_manipulator", avoid_collisions=True,
        pose_stamped=target, robot_state=robot_state(peer.store, [0.0] * 6))
    ik_request.timeout.sec = 1
    response = peer.call("moveit_msgs/srv/GetPositionIK", "/left/compute_ik",
                         ik_request=ik_request)
    assert response.error_code.val == SUCCESS
    solution = dict(zip(response.solution.joint_state.name, response.solution.joint_state.position,
                        strict=True))
    reached = fk(peer, [float(solution[j]) for j in JOINTS])
    a, b = target.pose.position, reached.pose.position
    assert ((a.x - b.x) ** 2 + (a.y - b.y) ** 2 + (a.z - b.z) ** 2) ** 0.5 < 1e-3


def test_an_unknown_group_answers_the_specs_codes(rig: tuple[System, Peer]) -> None:
    _, peer = rig
    ik_request = peer.store.new("moveit_msgs/msg/PositionIKRequest", group_name="ghost")
    ik = peer.call("moveit_msgs/srv/GetPositionIK", "/left/compute_ik", ik_request=ik_request)
    assert ik.error_code.val == INVALID_GROUP_NAME
    plan = send_move(peer, move_goal(peer.store, "ghost", GOAL, plan_only=True))
    assert plan.result.error_code.val == FAILURE
    fk_unknown = peer.call("moveit_msgs/srv/GetPositionFK", "/left/compute_fk",
                           fk_link_names=["ee_link", "no_such_link"])
    assert fk_unknown.error_code.val == -18 and list(fk_unknown.fk_link_names) == ["ee_link"]


def test_state_validity_and_the_planner_list(rig: tuple[System, Peer]) -> None:
    from ar4sim.msgs.errors import UnknownTypeError

    _, peer = rig
    try:
        for srv in ("GetStateValidity", "QueryPlannerInterfaces"):
            peer.store.service(f"moveit_msgs/srv/{srv}")
    except UnknownTypeError as exc:
        pytest.skip(f"the message store lacks the interface: {exc}")
    folded = peer.call("moveit_msgs/srv/GetStateValidity", "/left/check_state_validity",
                       group_name="ar_manipulator", robot_state=robot_state(peer.store, FOLDED))
    assert not folded.valid and folded.contacts
    home = peer.call("moveit_msgs/srv/GetStateValidity", "/left/check_state_validity",
                     group_name="ar_manipulator", robot_state=robot_state(peer.store, [0.0] * 6))
    assert home.valid
    planners = peer.call("moveit_msgs/srv/QueryPlannerInterfaces", "/left/query_planner_interface")
    (ompl,) = planners.planner_interfaces
    assert (ompl.name, ompl.pipeline_id) == ("OMPL", "ompl")
    assert len(ompl.planner_ids) == 24
    assert "ar_manipulator[RRTConnectkConfigDefault]" in ompl.planner_ids


def test_execute_trajectory_runs_a_plan_and_refuses_one_that_starts_elsewhere(
    rig: tuple[System, Peer],
) -> None:
    from ar4sim.graph import ActionClient

    _, peer = rig
    target = [-0.3, 0.1, -0.1, 0.0, 0.2, 0.1]
    plan = send_move(peer, move_goal(peer.store, "ar_manipulator", target, plan_only=True))
    assert plan.result.error_code.val == SUCCESS
    client = ActionClient(peer.node, "moveit_msgs/action/ExecuteTrajectory",
                          "/left/execute_trajectory")
    assert client.wait_for_server(10.0)
    goal = peer.store.new("moveit_msgs/action/ExecuteTrajectory_Goal",
                          trajectory=plan.result.planned_trajectory)
    assert client.send_goal(goal, timeout_s=60.0).result.error_code.val == SUCCESS
    time.sleep(0.3)
    assert peer.arm("/left") == pytest.approx(target, abs=0.01)
    # The same plan again starts 0.3 rad away from where the arm now is: CONTROL_FAILED.
    again = client.send_goal(goal, timeout_s=60.0)
    assert again.result.error_code.val == -4
    assert peer.arm("/left") == pytest.approx(target, abs=0.01)


def test_moveit_go_reaches_a_named_state_of_the_srdf(rig: tuple[System, Peer]) -> None:
    system, peer = rig
    done = system.cli("moveit", "go", "right", "--named", "upright").ok()
    assert "go: SUCCESS" in done.stdout and "trajectory:" in done.stdout
    # ar_manipulator/upright: joint_2 -0.087, joint_3 -1.4, the others 0 (the SRDF's state).
    reached = peer.arm("/right")
    expected = [0.0, -0.087, -1.4, 0.0, 0.0, 0.0]
    assert max(abs(a - b) for a, b in zip(reached, expected, strict=True)) < 0.01, reached


def test_the_gripper_group_opens_through_its_gripper_command_controller(
    rig: tuple[System, Peer],
) -> None:
    system, peer = rig
    arm_before = peer.arm("/left")
    done = system.cli("moveit", "go", "left", "--group", "ar_gripper", "--named", "open").ok()
    assert "go: SUCCESS" in done.stdout, done.explain()
    # ar_gripper/open: jaw1 at 0.014 m, moved by gripper_controller's gripper_cmd; the arm stays.
    time.sleep(0.3)  # the next joint state after the goal ended
    jaws = peer.states["/left"]
    assert jaws["gripper_jaw1_joint"] == pytest.approx(0.014, abs=1e-3)
    assert jaws["gripper_jaw2_joint"] == pytest.approx(0.014, abs=1e-3)  # its mimic
    assert peer.arm("/left") == pytest.approx(arm_before, abs=1e-3)
    closed = system.cli("moveit", "go", "left", "--group", "ar_gripper", "--named", "closed").ok()
    assert "go: SUCCESS" in closed.stdout, closed.explain()


def test_moveit_plan_refuses_bad_goals_naming_what_is_valid(rig: tuple[System, Peer]) -> None:
    system, _peer = rig
    unknown = system.cli("moveit", "plan", "left", "--named", "nosuch")
    assert unknown.returncode == 2
    assert "no named state 'nosuch'; it has: home, upright" in unknown.stderr
    short = system.cli("moveit", "plan", "left", "--joints", "0.1", "0.2")
    assert short.returncode == 2 and "has 6 joints" in short.stderr
    planned = system.cli("moveit", "plan", "left", "--joints", "0.2", "0.1", "0", "0", "0", "0")
    assert planned.returncode == 0 and "plan: SUCCESS" in planned.stdout
