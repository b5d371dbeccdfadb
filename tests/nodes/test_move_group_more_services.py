"""move_group's remaining services against the running dual-arm world: compute_cartesian_path,
get_planner_params / set_planner_params, clear_octomap.

One world and one moveit.launch.py (started as a user starts them) serve every test here.
"""

from __future__ import annotations

import math
import time
from collections.abc import Iterator
from typing import Any

import pytest

from nodes.moveit_rig import JOINTS, GraphPeer, moveit_system
from system.rig import System

SUCCESS, FAILURE, INVALID_GROUP_NAME, FRAME_TRANSFORM_FAILURE = 1, 99999, -15, -21
RRTCONNECT = "ar_manipulator[RRTConnectkConfigDefault]"


class Peer(GraphPeer):
    """The test's node: /left's joint states and the paths it displays."""

    def __init__(self, env: dict[str, str]) -> None:
        super().__init__(env, "more_services_checker")
        self.state: dict[str, float] = {}
        self.displayed: list[Any] = []
        self.node.create_subscription("sensor_msgs/msg/JointState", "/left/joint_states",
                                      self._keep, 10)
        self.node.create_subscription("moveit_msgs/msg/DisplayTrajectory",
                                      "/left/display_planned_path", self.displayed.append, 10)
        self.spin()

    def _keep(self, msg: Any) -> None:
        self.state = dict(zip(msg.name, msg.position, strict=True))

    def left(self) -> list[float]:
        deadline = time.monotonic() + 5.0
        while not self.state and time.monotonic() < deadline:
            time.sleep(0.05)
        return [float(self.state[j]) for j in JOINTS]

    def fk(self, positions: list[float]) -> Any:
        state = self.store.new("moveit_msgs/msg/RobotState", is_diff=True,
                               joint_state=self.store.new("sensor_msgs/msg/JointState",
                                                          name=JOINTS, position=positions))
        response = self.call("moveit_msgs/srv/GetPositionFK", "/left/compute_fk",
                             fk_link_names=["ee_link"], robot_state=state)
        assert response.error_code.val == SUCCESS
        return response.pose_stamped[0].pose

    def cartesian(self, waypoints: list[Any], **fields: Any) -> Any:
        fields.setdefault("group_name", "ar_manipulator")
        fields.setdefault("max_step", 0.01)
        fields.setdefault("avoid_collisions", True)
        header = self.store.new("std_msgs/msg/Header", frame_id=fields.pop("frame_id", "world"))
        return self.call("moveit_msgs/srv/GetCartesianPath", "/left/compute_cartesian_path",
                         header=header, waypoints=waypoints, **fields)

    def get_params(self, planner_config: str, group: str = "") -> dict[str, str]:
        response = self.call("moveit_msgs/srv/GetPlannerParams", "/left/get_planner_params",
                             planner_config=planner_config, group=group)
        return dict(zip(response.params.keys, response.params.values, strict=True))

    def set_params(self, planner_config: str, values: dict[str, str], group: str = "",
                   replace: bool = False) -> None:
        params = self.store.new("moveit_msgs/msg/PlannerParams", keys=list(values),
                                values=list(values.values()))
        self.call("moveit_msgs/srv/SetPlannerParams", "/left/set_planner_params",
                  planner_config=planner_config, group=group, params=params, replace=replace)


@pytest.fixture(scope="module")
def rig() -> Iterator[tuple[System, Peer]]:
    with moveit_system() as (system, moveit):
        peer = Peer(system.env)
        try:
            yield moveit, peer
        finally:
            peer.close()


def shifted(store: Any, pose: Any, dx: float = 0.0, dz: float = 0.0) -> Any:
    return store.new("geometry_msgs/msg/Pose",
                     position=store.new("geometry_msgs/msg/Point", x=pose.position.x + dx,
                                        y=pose.position.y, z=pose.position.z + dz),
                     orientation=pose.orientation)


def seconds(point: Any) -> float:
    return point.time_from_start.sec + point.time_from_start.nanosec / 1e9


def gap(a: Any, b: Any) -> float:
    return math.dist((a.position.x, a.position.y, a.position.z),
                     (b.position.x, b.position.y, b.position.z))


def test_a_few_centimetres_down_from_the_current_pose(rig: tuple[System, Peer]) -> None:
    _, peer = rig
    current = peer.left()
    goal = shifted(peer.store, peer.fk(current), dz=-0.04)
    shown = len(peer.displayed)
    response = peer.cartesian([goal])
    assert response.error_code.val == SUCCESS
    assert response.fraction == 1.0
    trajectory = response.solution.joint_trajectory
    assert list(trajectory.joint_names) == JOINTS
    times = [seconds(p) for p in trajectory.points]
    assert len(times) > 2 and times[0] == 0.0
    assert all(b > a for a, b in zip(times, times[1:], strict=False))
    assert list(trajectory.points[0].positions) == pytest.approx(current, abs=1e-3)
    assert gap(peer.fk(list(trajectory.points[-1].positions)), goal) < 1e-3
    deadline = time.monotonic() + 5.0
    while len(peer.displayed) == shown and time.monotonic() < deadline:
        time.sleep(0.05)
    assert len(peer.displayed) > shown, "no path on display_planned_path"
    shown_path = peer.displayed[-1].trajectory[0].joint_trajectory
    assert len(shown_path.points) == len(trajectory.points)


def test_a_waypoint_out_of_reach_gives_part_of_the_path(rig: tuple[System, Peer]) -> None:
    _, peer = rig
    here = peer.fk(peer.left())
    near = shifted(peer.store, here, dz=-0.03)
    far = shifted(peer.store, near, dx=3.0)
    response = peer.cartesian([near, far])
    assert response.error_code.val == SUCCESS
    assert 0.5 <= response.fraction < 1.0
    end = peer.fk(list(response.solution.joint_trajectory.points[-1].positions))
    assert end.position.x > near.position.x  # it set out along the line before it stopped


def test_cartesian_error_codes(rig: tuple[System, Peer]) -> None:
    _, peer = rig
    goal = shifted(peer.store, peer.fk(peer.left()), dz=-0.02)
    no_step = peer.cartesian([goal], max_step=0.0)
    assert no_step.error_code.val == FAILURE and not no_step.solution.joint_trajectory.points
    assert peer.cartesian([goal], group_name="ghost").error_code.val == INVALID_GROUP_NAME
    assert peer.cartesian([goal], frame_id="map").error_code.val == FRAME_TRANSFORM_FAILURE


def test_planner_params_are_read_set_and_used_by_later_plans(
    rig: tuple[System, Peer],
) -> None:
    moveit, peer = rig
    before = peer.get_params(RRTCONNECT)
    assert before["type"] == "geometric::RRTConnect" and before["range"] == "0.0"
    assert peer.get_params("RRTConnectkConfigDefault", "ar_manipulator") == before
    peer.set_params("RRTConnectkConfigDefault", {"range": "0.3"}, group="ar_manipulator")
    assert peer.get_params(RRTCONNECT)["range"] == "0.3"
    # A value OMPL cannot take is refused (and logged); the config keeps its value.
    peer.set_params(RRTCONNECT, {"range": "-2"})
    moveit.wait_for_line(f"set_planner_params {RRTCONNECT}.range: must be in [0, inf)", 5.0)
    assert peer.get_params(RRTCONNECT)["range"] == "0.3"
    goal = peer.store.new("moveit_msgs/msg/Constraints", joint_constraints=[
        peer.store.new("moveit_msgs/msg/JointConstraint", joint_name=j, position=p,
                       tolerance_above=1e-3, tolerance_below=1e-3, weight=1.0)
        for j, p in zip(JOINTS, [0.3, 0.2, -0.2, 0.0, 0.3, 0.0], strict=True)])
    request = peer.store.new("moveit_msgs/msg/MotionPlanRequest", group_name="ar_manipulator",
                             planner_id="RRTConnectkConfigDefault", goal_constraints=[goal],
                             num_planning_attempts=1, allowed_planning_time=5.0)
    plan = peer.call("moveit_msgs/srv/GetMotionPlan", "/left/plan_kinematic_path",
                     motion_plan_request=request)
    assert plan.motion_plan_response.error_code.val == SUCCESS
    assert plan.motion_plan_response.trajectory.joint_trajectory.points


def test_clear_octomap_answers(rig: tuple[System, Peer]) -> None:
    moveit, peer = rig
    peer.call("std_srvs/srv/Empty", "/left/clear_octomap")
    moveit.wait_for_line("clear_octomap: the planning scene holds no octomap", 5.0)
