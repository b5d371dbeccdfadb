"""compute_cartesian_path's logic on the AR4 (a second arm at x = +1.0 m): straight lines, the
fraction, frames, per-step validity, the branch-flip guard and the error codes."""

from __future__ import annotations

import math
from collections.abc import Sequence
from functools import lru_cache
from typing import Any

import numpy as np
import pytest
import yaml

from ar4sim.description.srdf import SemanticModel, parse_srdf
from ar4sim.description.urdf import UrdfModel, parse_urdf
from ar4sim.description.xacro import process_xacro
from ar4sim.packages.index import get_package_share_directory
from ar4sim.planning.cartesian import CartesianPlanner, CartesianRequest
from ar4sim.planning.error_codes import MoveItErrorCodes
from ar4sim.planning.kinematics import GroupKinematics, IkSettings
from ar4sim.planning.objects import CollisionObject, Shape
from ar4sim.planning.pipeline import Constraints, JointConstraint, MotionPlanner
from ar4sim.planning.planner_config import load_ompl_config
from ar4sim.planning.scene import PlanningScene
from ar4sim.planning.time_parameterization import TimeOptimalParameterization, motion_limits
from ar4sim.sim.pose import Pose
from description.ar4_files import moveit_parameters

GROUP = "ar_manipulator"
JOINTS = tuple(f"joint_{i}" for i in range(1, 7))
# The arm bent forward, well inside the workspace and clear of everything.
READY = (0.0, 0.6, -0.3, 0.0, 0.9, 0.0)
CONFIG = get_package_share_directory("annin_ar4_moveit_config")


@lru_cache(maxsize=1)
def robot() -> tuple[str, UrdfModel, SemanticModel, dict[str, Any]]:
    urdf = get_package_share_directory("annin_ar4_description") / "urdf" / "ar.urdf.xacro"
    text = process_xacro(urdf, {"ar_model": "mk3"})
    srdf = parse_srdf(process_xacro(CONFIG / "srdf" / "ar.srdf.xacro", {"name": "mk3"}))
    limits = moveit_parameters("joint_limits.yaml")["robot_description_planning"]
    return text, parse_urdf(text), srdf, limits


class Rig:
    """A Cartesian planner over the AR4's scene, with FK to check where the path went."""

    def __init__(self) -> None:
        text, urdf, srdf, limits = robot()
        self.scene = PlanningScene(urdf, srdf, GROUP, joint_limits=limits)
        self.scene.add_robot("right", text, Pose((1.0, 0.0, 0.0)))
        kinematics_yaml = yaml.safe_load((CONFIG / "config" / "kinematics.yaml").read_text())
        self.kinematics = GroupKinematics(
            urdf, srdf, GROUP, IkSettings.from_parameters(kinematics_yaml, GROUP), random_seed=5)
        self.timing = TimeOptimalParameterization(
            motion_limits(urdf, self.scene.group_joints, limits["joint_limits"]))
        motion = MotionPlanner(self.scene, self.kinematics, self.timing,
                               load_ompl_config(CONFIG / "config" / "ompl_planning.yaml"))
        self.planner = CartesianPlanner(motion, self.kinematics, self.timing)

    def tip(self, q: Sequence[float], link: str | None = None) -> np.ndarray:
        return np.asarray(self.kinematics.link_pose(list(q), link))

    def request(self, waypoints: Sequence[np.ndarray], start: Sequence[float] = READY,
                **fields: Any) -> CartesianRequest:
        fields.setdefault("max_step_m", 0.01)
        return CartesianRequest(group=fields.pop("group", GROUP),
                                start=dict(zip(JOINTS, start, strict=True)),
                                waypoints=tuple(waypoints), **fields)


@pytest.fixture(scope="module")
def rig() -> Rig:
    return Rig()


def moved(t: np.ndarray, dx: float = 0.0, dy: float = 0.0, dz: float = 0.0) -> np.ndarray:
    out = t.copy()
    out[:3, 3] += (dx, dy, dz)
    return out


def distance_to_segment(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    ab = b - a
    s = float(np.clip(np.dot(p - a, ab) / np.dot(ab, ab), 0.0, 1.0))
    return float(np.linalg.norm(p - (a + s * ab)))


def test_a_few_centimetres_down_is_followed_in_full_along_the_line(rig: Rig) -> None:
    start = rig.tip(READY)
    goal = moved(start, dz=-0.05)
    result = rig.planner.compute(rig.request([goal], avoid_collisions=True))
    assert result.error_code == MoveItErrorCodes.SUCCESS, result.message
    assert result.fraction == 1.0 and result.waypoints_reached == 1
    points = result.path.points
    times = [p.time_from_start_s for p in points]
    assert len(points) > 2 and times[0] == 0.0
    assert all(b > a for a, b in zip(times, times[1:], strict=False))
    assert list(points[0].positions) == pytest.approx(READY, abs=1e-9)
    end = rig.tip(points[-1].positions)
    assert np.linalg.norm(end[:3, 3] - goal[:3, 3]) < 1e-3
    # Every timed sample keeps the tool on the straight line and at its orientation.
    for p in points:
        t = rig.tip(p.positions)
        assert distance_to_segment(t[:3, 3], start[:3, 3], goal[:3, 3]) < 2e-3
        assert np.allclose(t[:3, :3], start[:3, :3], atol=0.02)
    assert result.path.joint_names == JOINTS


def test_several_waypoints_and_a_rotation_count_each_waypoint(rig: Rig) -> None:
    start = rig.tip(READY)
    first = moved(start, dy=0.04)
    turn = np.eye(4)
    c, s = math.cos(0.3), math.sin(0.3)
    turn[:3, :3] = [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]
    second = moved(first, dx=-0.03)
    second[:3, :3] = second[:3, :3] @ turn[:3, :3]
    result = rig.planner.compute(rig.request([first, second], max_step_m=0.005))
    assert result.success and result.fraction == 1.0 and result.waypoints_reached == 2
    end = rig.tip(result.path.points[-1].positions)
    assert np.linalg.norm(end[:3, 3] - second[:3, 3]) < 1e-3
    assert np.allclose(end[:3, :3], second[:3, :3], atol=1e-3)


def test_a_waypoint_out_of_reach_stops_part_way_with_success(rig: Rig) -> None:
    start = rig.tip(READY)
    near = moved(start, dz=-0.03)
    far = moved(near, dx=2.0)
    result = rig.planner.compute(rig.request([near, far]))
    assert result.error_code == MoveItErrorCodes.SUCCESS
    assert result.waypoints_reached == 1
    assert 0.5 < result.fraction < 1.0  # the first waypoint and part of the line to the second
    end = rig.tip(result.path.points[-1].positions)
    # It went along the line towards the far waypoint and stopped where the arm ran out.
    assert end[0, 3] > near[0, 3] + 0.05
    assert distance_to_segment(end[:3, 3], near[:3, 3], far[:3, 3]) < 2e-3


def test_relative_waypoints_in_the_links_own_frame(rig: Rig) -> None:
    start = rig.tip(READY)
    step = np.eye(4)
    step[2, 3] = 0.02  # 2 cm along the link's own z axis, twice
    result = rig.planner.compute(rig.request([step, step], frame_id="ee_link"))
    assert result.success and result.fraction == 1.0
    end = rig.tip(result.path.points[-1].positions)
    expected = start @ step @ step
    assert np.linalg.norm(end[:3, 3] - expected[:3, 3]) < 1e-3


def test_waypoints_in_an_arm_link_frame_are_taken_at_the_start_state(rig: Rig) -> None:
    base = rig.tip(READY, "base_link")
    in_base = np.linalg.inv(base) @ moved(rig.tip(READY), dz=-0.02)
    result = rig.planner.compute(rig.request([in_base], frame_id="base_link"))
    assert result.success and result.fraction == 1.0
    end = rig.tip(result.path.points[-1].positions)
    assert np.linalg.norm(end[:3, 3] - (base @ in_base)[:3, 3]) < 1e-3


def test_the_error_codes_of_the_spec(rig: Rig) -> None:
    goal = moved(rig.tip(READY), dz=-0.02)
    unknown_group = rig.planner.compute(rig.request([goal], group="ghost"))
    assert unknown_group.error_code == MoveItErrorCodes.INVALID_GROUP_NAME
    assert "ghost" in unknown_group.message and GROUP in unknown_group.message
    for step in (0.0, -0.01, 1e-20, math.nan):
        no_step = rig.planner.compute(rig.request([goal], max_step_m=step))
        assert no_step.error_code == MoveItErrorCodes.FAILURE and "max_step" in no_step.message
        assert not no_step.path.points
    frame = rig.planner.compute(rig.request([goal], frame_id="map"))
    assert frame.error_code == MoveItErrorCodes.FRAME_TRANSFORM_FAILURE
    assert "'map'" in frame.message
    link = rig.planner.compute(rig.request([goal], link="wrist"))
    assert link.error_code == MoveItErrorCodes.INVALID_LINK_NAME and "ee_link" in link.message
    broken = goal.copy()
    broken[0, 3] = math.nan
    nan = rig.planner.compute(rig.request([goal, broken]))
    assert nan.error_code == MoveItErrorCodes.FAILURE and "waypoint 1" in nan.message
    empty = rig.planner.compute(rig.request([]))
    assert empty.success and empty.fraction == 0.0 and not empty.path.points


def test_a_box_on_the_line_stops_the_path_before_it_unless_collisions_are_ignored(
    rig: Rig,
) -> None:
    start = rig.tip(READY)
    goal = moved(start, dz=-0.12)
    top = start[:3, 3] + (0.0, 0.0, -0.09)
    box = CollisionObject("block", (Shape.box(0.2, 0.2, 0.02),),
                          Pose((float(top[0]), float(top[1]), float(top[2]))))
    rig.scene.add_object(box)
    try:
        blocked = rig.planner.compute(rig.request([goal], avoid_collisions=True))
        ignored = rig.planner.compute(rig.request([goal], avoid_collisions=False))
    finally:
        rig.scene.remove_object("block")
    assert blocked.success and 0.0 < blocked.fraction < 0.75
    assert ignored.success and ignored.fraction == 1.0
    lowest = min(rig.tip(p.positions)[2, 3] for p in blocked.path.points)
    assert lowest > start[2, 3] - 0.09  # never reached the box's top


def test_path_constraints_are_checked_at_every_step(rig: Rig) -> None:
    start = rig.tip(READY)
    goal = moved(start, dx=0.08)
    # joint_1 must stay within 0.05 rad of its start: a sideways move (the arm reaches along
    # -y) needs more than that.
    keep = Constraints(joints=(JointConstraint("joint_1", READY[0], 0.05, 0.05),))
    free = rig.planner.compute(rig.request([goal]))
    held = rig.planner.compute(rig.request([goal], path_constraints=keep))
    assert free.success and free.fraction == 1.0
    assert held.success and 0.0 < held.fraction < 1.0
    assert all(abs(p.positions[0] - READY[0]) <= 0.05 + 1e-9 for p in held.path.points)


def test_a_step_that_flips_ik_branch_counts_as_failing(
    rig: Rig, monkeypatch: pytest.MonkeyPatch
) -> None:
    start = rig.tip(READY)
    goal = moved(start, dz=-0.055)
    real = GroupKinematics.solve_ik
    calls = [0]

    def flipping(self: GroupKinematics, target: Any, **kw: Any) -> Any:
        # The fourth step's IK lands on the other wrist branch (joint 4 and 6 turned by π,
        # joint 5 mirrored): the same pose, a joint-space jump.
        found = real(self, target, **kw)
        calls[0] += 1
        if calls[0] == 4 and found.found:
            q = list(found.positions)
            q[3] += math.pi if q[3] < 0 else -math.pi
            q[4] = -q[4]
            q[5] += math.pi if q[5] < 0 else -math.pi
            return type(found)(found.status, tuple(q), found.position_error_m,
                               found.orientation_error_rad)
        return found

    monkeypatch.setattr(GroupKinematics, "solve_ik", flipping)
    result = rig.planner.compute(rig.request([goal]))
    assert result.success
    assert result.fraction == pytest.approx(3 / 6)  # 5.5 cm in 6 steps; three before the flip
    steps = [p.positions for p in result.path.points]
    assert max(abs(b[3] - a[3]) for a, b in zip(steps, steps[1:], strict=False)) < 0.2


def test_scaling_slows_the_timing_and_jump_threshold_changes_nothing(rig: Rig) -> None:
    goal = moved(rig.tip(READY), dz=-0.05)
    fast = rig.planner.compute(rig.request([goal]))
    slow = rig.planner.compute(rig.request([goal], max_velocity_scaling_factor=0.2,
                                           max_acceleration_scaling_factor=0.2))
    jumpy = rig.planner.compute(rig.request([goal], jump_threshold=0.5))
    duration = [r.path.points[-1].time_from_start_s for r in (fast, slow, jumpy)]
    assert duration[1] > 2.0 * duration[0]
    assert jumpy.fraction == fast.fraction == 1.0
    assert duration[2] == pytest.approx(duration[0], rel=0.05)


def test_from_the_singular_home_pose_the_wrist_turns_and_the_tool_keeps_to_the_line(
    rig: Rig,
) -> None:
    home = (0.0,) * 6  # joint_5 = 0: joints 4 and 6 share an axis
    start = rig.tip(home)
    goal = moved(start, dx=0.05)
    result = rig.planner.compute(rig.request([goal], start=home))
    assert result.success and result.fraction == 1.0
    # The wrist had to turn a quarter turn first: a large joint change, but on the line.
    assert max(abs(p.positions[3]) for p in result.path.points) > 1.0
    for p in result.path.points:
        t = rig.tip(p.positions)
        assert distance_to_segment(t[:3, 3], start[:3, 3], goal[:3, 3]) < 2e-3
