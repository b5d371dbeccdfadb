"""The planning pipeline on the AR4 (left arm at the origin, a second arm at x = +1.0 m): joint
and pose goals, planning around the other arm, and the error code of every refusal."""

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
from ar4sim.planning.constraints import ROTATION_VECTOR, ConstraintSet, merge_constraints
from ar4sim.planning.error_codes import MoveItErrorCodes
from ar4sim.planning.errors import PlanningError
from ar4sim.planning.kinematics import GroupKinematics, IkSettings, pose_matrix
from ar4sim.planning.objects import CollisionObject, Shape
from ar4sim.planning.ompl_planner import set_ompl_log_level
from ar4sim.planning.pipeline import (
    VALIDATION_RESOLUTION,
    Constraints,
    JointConstraint,
    MotionPlanner,
    OrientationConstraint,
    PlanRequest,
    PlanResult,
    PositionConstraint,
)
from ar4sim.planning.planner_config import load_ompl_config
from ar4sim.planning.scene import PlanningScene
from ar4sim.planning.time_parameterization import TimeOptimalParameterization, motion_limits
from ar4sim.sim.pose import Pose
from description.ar4_files import moveit_parameters

GROUP = "ar_manipulator"
JOINTS = tuple(f"joint_{i}" for i in range(1, 7))
HOME = (0.0,) * 6
VMAX = 1.0472  # rad/s, joint_limits.yaml
AMAX = 0.5236  # rad/s²
# The other arm leans towards this one, its wrist low over x ≈ 0.45; this arm reaching the
# same way at either side of it must swing around it, not through it.
OTHER_REACHING = (math.pi / 2, 0.9, -1.0, 0.0, 0.0, 0.0)
LEFT_OF_IT = (-math.pi / 2 - 0.9, 0.9, -1.0, 0.0, 0.0, 0.0)
RIGHT_OF_IT = (-math.pi / 2 + 0.9, 0.9, -1.0, 0.0, 0.0, 0.0)
# Largest joint step (rad) between the states a dense check of a path looks at.
DENSE = VALIDATION_RESOLUTION

set_ompl_log_level("error")
CONFIG = get_package_share_directory("annin_ar4_moveit_config")


@lru_cache(maxsize=1)
def robot() -> tuple[str, UrdfModel, SemanticModel, dict[str, Any]]:
    """Return the URDF text and models move_group loads, and joint_limits.yaml."""
    urdf = get_package_share_directory("annin_ar4_description") / "urdf" / "ar.urdf.xacro"
    text = process_xacro(urdf, {"ar_model": "mk3"})
    srdf = parse_srdf(process_xacro(CONFIG / "srdf" / "ar.srdf.xacro", {"name": "mk3"}))
    limits = moveit_parameters("joint_limits.yaml")["robot_description_planning"]
    return text, parse_urdf(text), srdf, limits


@pytest.fixture
def planner() -> MotionPlanner:
    text, urdf, srdf, limits = robot()
    scene = PlanningScene(urdf, srdf, GROUP, joint_limits=limits)
    scene.add_robot("right", text, Pose((1.0, 0.0, 0.0)))
    kinematics_yaml = yaml.safe_load((CONFIG / "config" / "kinematics.yaml").read_text())
    kinematics = GroupKinematics(
        urdf, srdf, GROUP, IkSettings.from_parameters(kinematics_yaml, GROUP), random_seed=3
    )
    timing = TimeOptimalParameterization(
        motion_limits(urdf, scene.group_joints, limits["joint_limits"])
    )
    planners = load_ompl_config(CONFIG / "config" / "ompl_planning.yaml")
    return MotionPlanner(scene, kinematics, timing, planners)


def joint_goal(q: Sequence[float], tolerance: float = 1e-4) -> Constraints:
    """Return the goal RViz sends for a joint target: every group joint, ± tolerance."""
    return Constraints(
        joints=tuple(
            JointConstraint(n, v, tolerance, tolerance) for n, v in zip(JOINTS, q, strict=True)
        )
    )


def pose_goal(
    position: Sequence[float],
    quaternion_xyzw: Sequence[float],
    link: str = "link_6",
    frame: str = "base_link",
    tolerance: float = 0.001,
    parameterization: int = 0,
) -> Constraints:
    """Return a pose goal as pymoveit2 builds it: a sphere of `tolerance` m, axes ± tolerance."""
    x, y, z = position
    return Constraints(
        positions=(
            PositionConstraint(link, frame, (0.0, 0.0, 0.0),
                               (("sphere", (tolerance,), Pose((x, y, z))),)),
        ),
        orientations=(
            OrientationConstraint(link, frame, tuple(quaternion_xyzw),  # type: ignore[arg-type]
                                  tolerance, tolerance, tolerance, parameterization),
        ),
    )


def request(
    goal: Constraints | Sequence[Constraints], start: Sequence[float] = HOME, **fields: Any
) -> PlanRequest:
    goals = (goal,) if isinstance(goal, Constraints) else tuple(goal)
    return PlanRequest(GROUP, dict(zip(JOINTS, start, strict=True)), goals, **fields)


def positions(result: PlanResult) -> np.ndarray:
    return np.array([p.positions for p in result.points])


def assert_timed_path(result: PlanResult, start: Sequence[float]) -> None:
    """The trajectory is TOTG's: 0.1 s samples from rest to rest within the joint limits."""
    times = np.array([p.time_from_start_s for p in result.points])
    steps = np.diff(times)
    assert times[0] == 0.0
    np.testing.assert_allclose(steps[:-1], 0.1, atol=1e-9)
    assert 0.0 < steps[-1] <= 0.1 + 1e-9
    np.testing.assert_allclose(result.points[0].positions, start, atol=1e-9)
    assert np.all(np.array(result.points[0].velocities) == 0.0)
    assert np.all(np.array(result.points[-1].velocities) == 0.0)
    velocities = np.array([p.velocities for p in result.points])
    accelerations = np.array([p.accelerations for p in result.points])
    assert np.abs(velocities).max() <= VMAX * (1 + 1e-5)
    # The timing is stretched until no sample exceeds a limit by more than rounding.
    assert np.abs(accelerations).max() <= AMAX * (1 + 1e-5)


# -- successes ----------------------------------------------------------------------------------


def test_rviz_style_joint_goal_is_timed_at_a_tenth_of_a_second(planner: MotionPlanner) -> None:
    goal = (1.0, 0.3, -0.3, 0.5, 0.2, 0.1)
    result = planner.plan(request(joint_goal(goal), num_planning_attempts=10,
                                  allowed_planning_time_s=5.0,
                                  max_velocity_scaling_factor=1.0,
                                  max_acceleration_scaling_factor=1.0))
    assert result.error_code == MoveItErrorCodes.SUCCESS, result.message
    assert result.joint_names == JOINTS
    assert result.planner_id == "RRTConnectkConfigDefault"  # the group default
    assert 0.0 < result.planning_time_s < 5.0
    assert_timed_path(result, HOME)
    assert np.abs(positions(result)[-1] - goal).max() <= 1e-4
    # joint_1 moves farthest (1 rad), at 60°/s and 30°/s²: TOTG's triangular profile, ≈ 2.76 s.
    assert result.points[-1].time_from_start_s == pytest.approx(2.76, abs=0.05)
    assert result.start["gripper_jaw1_joint"] == 0.0  # the full start state comes back


def test_scaling_factors_slow_the_trajectory_and_zero_means_full_speed(
    planner: MotionPlanner,
) -> None:
    goal = joint_goal((0.5, 0.0, 0.0, 0.0, 0.0, 0.0))
    full = planner.plan(request(goal, max_velocity_scaling_factor=0.0,
                                max_acceleration_scaling_factor=0.0))
    slow = planner.plan(request(goal, max_velocity_scaling_factor=0.1,
                                max_acceleration_scaling_factor=0.1))
    assert full.success and slow.success
    assert full.points[-1].time_from_start_s == pytest.approx(2.0 * math.sqrt(0.5 / AMAX),
                                                              rel=0.02)
    assert slow.points[-1].time_from_start_s > 3.0 * full.points[-1].time_from_start_s


@pytest.mark.parametrize("parameterization", [0, ROTATION_VECTOR])
def test_joystick_reset_pose_is_reached_through_ik(
    planner: MotionPlanner, parameterization: int
) -> None:
    # annin_ar4_joystick_servo's Start: link_6 to (0, -0.35, 0.30), quaternion x0 y1 z0 w0, in
    # base_link (which sits at world's origin here), as pymoveit2 sends it (5 attempts, 0.5 s).
    target = pose_goal((0.0, -0.35, 0.30), (0.0, 1.0, 0.0, 0.0),
                       parameterization=parameterization)
    result = planner.plan(request(target, planner_id="RRTConnectkConfigDefault",
                                  num_planning_attempts=5, allowed_planning_time_s=0.5))
    assert result.success, result.message
    assert result.planner_id == "RRTConnectkConfigDefault"
    assert_timed_path(result, HOME)
    reached = planner._kinematics.link_pose(positions(result)[-1], "link_6")
    wanted = pose_matrix(Pose((0.0, -0.35, 0.30), (0.0, 0.0, 1.0, 0.0)))
    assert np.linalg.norm(reached[:3, 3] - wanted[:3, 3]) <= 0.001
    cos = (np.trace(reached[:3, :3].T @ wanted[:3, :3]) - 1.0) / 2.0
    assert math.acos(min(1.0, cos)) <= 0.001


def test_an_or_goal_is_reached_at_one_of_its_elements(planner: MotionPlanner) -> None:
    blocked = joint_goal((0.0, 1.5, 0.9, 0.0, 0.0, 0.0))  # the arm folded into itself
    free = joint_goal((0.4, 0.2, 0.0, 0.0, 0.0, 0.0))
    result = planner.plan(request((blocked, free)))
    assert result.success, result.message
    assert np.abs(positions(result)[-1] - (0.4, 0.2, 0.0, 0.0, 0.0, 0.0)).max() <= 1e-4


def test_a_path_through_the_other_arm_is_planned_around_it(planner: MotionPlanner) -> None:
    scene = planner.scene
    scene.set_robot_positions("right", dict(zip(JOINTS, OTHER_REACHING, strict=True)))
    straight = scene.path_is_valid([LEFT_OF_IT, RIGHT_OF_IT], DENSE)
    assert not straight.valid
    assert any(c.second.startswith("right/") for c in straight.validity.contacts)
    for _ in range(3):  # OMPL is randomised: a few runs, each checked densely
        result = planner.plan(request(joint_goal(RIGHT_OF_IT), start=LEFT_OF_IT))
        assert result.success, result.message
        assert_timed_path(result, LEFT_OF_IT)
        assert scene.path_is_valid(positions(result), DENSE).valid
        assert np.abs(positions(result)[-1] - RIGHT_OF_IT).max() <= 1e-4


def test_joint_path_constraints_hold_at_every_point(planner: MotionPlanner) -> None:
    # joint_4 must stay within ±0.05 rad while joint_1 swings: the constraint, not the shortest
    # path, decides joint_4's course.
    path = Constraints(joints=(JointConstraint("joint_4", 0.0, 0.05, 0.05),))
    goal = joint_goal((0.8, 0.3, -0.2, 0.0, 0.3, 0.0))
    result = planner.plan(request(goal, path_constraints=path))
    assert result.success, result.message
    assert np.abs(positions(result)[:, 3]).max() <= 0.05 + 1e-9


def test_position_and_orientation_path_constraints_are_enforced(planner: MotionPlanner) -> None:
    # link_6 kept inside a 30 cm box around its start while the wrist turns.
    start_pose = planner._kinematics.link_pose(HOME, "link_6")
    box = PositionConstraint("link_6", "world", (0.0, 0.0, 0.0),
                             (("box", (0.3, 0.3, 0.3), Pose(tuple(start_pose[:3, 3]))),))
    path = Constraints(positions=(box,))
    result = planner.plan(request(joint_goal((0.0, 0.0, 0.0, 0.5, 0.3, 1.0)),
                                  path_constraints=path))
    assert result.success, result.message
    check = ConstraintSet(path, planner._kinematics.fork(), planner.scene.bounds)
    assert all(check.satisfied(q) for q in positions(result))
    # A joint_1 swing cannot keep link_6 in the box: the goal itself violates it.
    far = planner.plan(request(joint_goal((1.0, 0.0, 0.0, 0.0, 0.0, 0.0)),
                               path_constraints=path, allowed_planning_time_s=0.3))
    assert far.error_code == MoveItErrorCodes.GOAL_STATE_INVALID


# -- refusals, each with its code ---------------------------------------------------------------


def test_start_out_of_bounds_is_start_state_invalid(planner: MotionPlanner) -> None:
    start = (0.0, 2.0, 0.0, 0.0, 0.0, 0.0)  # joint_2 ≤ 90° = 1.5708 rad
    result = planner.plan(request(joint_goal(HOME), start=start))
    assert result.error_code == MoveItErrorCodes.START_STATE_INVALID
    assert "joint_2" in result.message and "out of bounds" in result.message
    assert result.points == ()
    # A hair beyond the bound (a controller settling on it) starts on the bound instead.
    upper = planner.scene.bounds[1].upper
    resting = planner.plan(request(joint_goal(HOME), start=(0.0, upper + 5e-5, 0, 0, 0, 0)))
    assert resting.success, resting.message
    assert resting.points[0].positions[1] == upper
    beyond = planner.plan(request(joint_goal(HOME), start=(0.0, upper + 1e-3, 0, 0, 0, 0)))
    assert beyond.error_code == MoveItErrorCodes.START_STATE_INVALID
    unknown = planner.plan(PlanRequest(GROUP, {"joint_9": 0.0}, (joint_goal(HOME),)))
    assert unknown.error_code == MoveItErrorCodes.START_STATE_INVALID
    assert "joint_9" in unknown.message
    garbled = planner.plan(PlanRequest(GROUP, {"joint_1": "up"}, (joint_goal(HOME),)))  # type: ignore[dict-item]
    assert garbled.error_code == MoveItErrorCodes.START_STATE_INVALID
    assert "no finite value for joint_1" in garbled.message
    # A mimic joint's value (joint_states carry gripper_jaw2_joint) is accepted and ignored.
    mimic = planner.plan(PlanRequest(GROUP, {"gripper_jaw2_joint": 0.01},
                                     (joint_goal((0.2, 0, 0, 0, 0, 0)),)))
    assert mimic.success, mimic.message


def test_start_in_collision_names_the_contact(planner: MotionPlanner) -> None:
    folded = (0.0, 1.5, 0.9, 0.0, 0.0, 0.0)
    result = planner.plan(request(joint_goal(HOME), start=folded))
    assert result.error_code == MoveItErrorCodes.START_STATE_IN_COLLISION
    assert "link_2–link_4" in result.message
    planner.scene.set_robot_positions("right", dict(zip(JOINTS, OTHER_REACHING, strict=True)))
    reaching = (-math.pi / 2, 0.9, -1.0, 0.0, 0.0, 0.0)
    touching = planner.plan(request(joint_goal(HOME), start=reaching))
    assert touching.error_code == MoveItErrorCodes.START_STATE_IN_COLLISION
    assert "right/" in touching.message


def test_joint_goal_in_collision_with_the_other_arm_is_goal_state_invalid(
    planner: MotionPlanner,
) -> None:
    planner.scene.set_robot_positions("right", dict(zip(JOINTS, OTHER_REACHING, strict=True)))
    goal = joint_goal((-math.pi / 2, 0.9, -1.0, 0.0, 0.0, 0.0))
    result = planner.plan(request(goal))
    assert result.error_code == MoveItErrorCodes.GOAL_STATE_INVALID
    assert "goal state in collision" in result.message and "right/" in result.message
    # With several attempts upstream's parallel solve answers FAILURE for any failed solve.
    parallel = planner.plan(request(goal, num_planning_attempts=4))
    assert parallel.error_code == MoveItErrorCodes.FAILURE


def test_joint_goal_beyond_the_limits_is_clamped_onto_them(planner: MotionPlanner) -> None:
    result = planner.plan(request(joint_goal((0.0, 3.0, 0.0, 0.0, 0.0, 0.0))))
    assert result.success, result.message
    assert positions(result)[-1][1] == pytest.approx(math.radians(90), abs=1e-4)


def test_unreachable_pose_is_goal_state_invalid_and_says_ik_found_nothing(
    planner: MotionPlanner,
) -> None:
    result = planner.plan(request(pose_goal((2.0, 0.0, 0.5), (0.0, 0.0, 0.0, 1.0)),
                                  allowed_planning_time_s=0.5))
    assert result.error_code == MoveItErrorCodes.GOAL_STATE_INVALID
    assert "without an IK solution" in result.message
    assert result.planning_time_s < 0.5


def test_pose_reachable_only_inside_an_object_is_goal_state_invalid(
    planner: MotionPlanner,
) -> None:
    planner.scene.add_object(
        CollisionObject("crate", (Shape.box(0.2, 0.2, 0.2),), Pose((0.0, -0.35, 0.30)))
    )
    result = planner.plan(request(pose_goal((0.0, -0.35, 0.30), (0.0, 1.0, 0.0, 0.0)),
                                  allowed_planning_time_s=0.3))
    assert result.error_code == MoveItErrorCodes.GOAL_STATE_INVALID
    assert "in collision" in result.message


def test_a_goal_walled_off_from_the_start_times_out(planner: MotionPlanner) -> None:
    # A full-height wall along +x from near the base: joint_1's ±170° cannot go round it.
    planner.scene.add_object(
        CollisionObject("wall", (Shape.box(0.9, 0.02, 2.0),), Pose((0.55, 0.0, 0.5)))
    )
    start = (-math.pi / 2 - 0.9, 0.3, -0.3, 0.0, 0.0, 0.0)
    goal = joint_goal((-math.pi / 2 + 0.9, 0.3, -0.3, 0.0, 0.0, 0.0))
    result = planner.plan(request(goal, start=start, allowed_planning_time_s=0.2))
    assert result.error_code == MoveItErrorCodes.TIMED_OUT
    assert result.points == ()
    assert 0.2 <= result.planning_time_s < 1.0


@pytest.mark.parametrize(
    ("change", "code", "words"),
    [
        ({"pipeline_id": "pilz"}, MoveItErrorCodes.FAILURE, "no planning pipeline 'pilz'"),
        ({"group": "ar_gripper"}, MoveItErrorCodes.PLANNING_FAILED, "'ar_gripper'"),
        ({"group": ""}, MoveItErrorCodes.PLANNING_FAILED, "cannot plan for group ''"),
        ({"goals": ()}, MoveItErrorCodes.PLANNING_FAILED, "no goal constraints"),
        ({"goals": (Constraints(),)}, MoveItErrorCodes.PLANNING_FAILED, "no goal constraints"),
    ],
)
def test_requests_that_cannot_be_posed(
    planner: MotionPlanner, change: dict[str, Any], code: int, words: str
) -> None:
    base = request(joint_goal(HOME))
    fields = {**base.__dict__, **change}
    result = planner.plan(PlanRequest(**fields))
    assert result.error_code == code
    assert words in result.message


@pytest.mark.parametrize(
    ("goal", "words"),
    [
        (Constraints(joints=(JointConstraint("joint_1", 0.1, -0.1, 0.1),)), "tolerances ≥ 0"),
        (Constraints(joints=(JointConstraint("gripper_jaw1_joint", 0.0, 0.1, 0.1),)),
         "not a joint of the planning group"),
        (pose_goal((0.0, -0.35, 0.3), (0, 1, 0, 0), link="tool0"), "unknown link 'tool0'"),
        (pose_goal((0.0, -0.35, 0.3), (0, 1, 0, 0), frame="table"), "unknown link 'table'"),
        (pose_goal((0.0, -0.35, 0.3), (0, 0, 0, 0)), "is no rotation"),
        (Constraints(positions=(PositionConstraint("link_6", "", (0, 0, 0),
                                                   (("cone", (1.0, 1.0), Pose()),)),)),
         "region primitive 'cone'"),
        (Constraints(positions=(PositionConstraint("link_6", "", (0, 0, 0),
                                                   (("box", (1.0, 1.0), Pose()),)),)),
         "a box needs 3 dimensions"),
    ],
)
def test_unusable_constraints_are_planning_failed_with_what_was_wrong(
    planner: MotionPlanner, goal: Constraints, words: str
) -> None:
    result = planner.plan(request(goal))
    assert result.error_code == MoveItErrorCodes.PLANNING_FAILED
    assert words in result.message


def test_goal_and_path_windows_that_do_not_overlap_are_refused(planner: MotionPlanner) -> None:
    path = Constraints(joints=(JointConstraint("joint_1", 1.0, 0.1, 0.1),))
    result = planner.plan(request(joint_goal(HOME), path_constraints=path))
    assert result.error_code == MoveItErrorCodes.PLANNING_FAILED
    assert "do not overlap" in result.message


def test_an_unknown_planner_id_falls_back_to_the_group_default(planner: MotionPlanner) -> None:
    result = planner.plan(request(joint_goal((0.3, 0, 0, 0, 0, 0)), planner_id="NoSuchPlanner"))
    assert result.success
    named = planner.plan(request(joint_goal((0.3, 0, 0, 0, 0, 0)),
                                 planner_id="ar_manipulator[RRTkConfigDefault]"))
    assert named.success and named.planner_id == "ar_manipulator[RRTkConfigDefault]"


def test_parts_that_disagree_are_refused_when_built(planner: MotionPlanner) -> None:
    _, urdf, _, limits = robot()
    gripper_timing = TimeOptimalParameterization(
        motion_limits(urdf, ("gripper_jaw1_joint",), limits["joint_limits"])
    )
    with pytest.raises(PlanningError, match="time parameterisation is for joints"):
        MotionPlanner(planner.scene, planner._kinematics, gripper_timing, planner._planners)
    with pytest.raises(PlanningError, match="planning frame 'base_link'"):
        MotionPlanner(planner.scene, planner._kinematics, planner._timing, planner._planners,
                      frame="base_link")


# -- constraint semantics -----------------------------------------------------------------------


def test_constraint_semantics_on_states(planner: MotionPlanner) -> None:
    kin = planner._kinematics.fork()
    bounds = planner.scene.bounds
    window = ConstraintSet(
        Constraints(joints=(JointConstraint("joint_2", 0.5, 0.1, 0.2),)), kin, bounds
    )
    assert window.satisfied((0, 0.6, 0, 0, 0, 0)) and window.satisfied((0, 0.3, 0, 0, 0, 0))
    assert window.distance((0, 0.7, 0, 0, 0, 0)) == pytest.approx(0.1)
    # The reset pose's orientation: link_6 upside down about y, in XYZ Euler and rotation vector.
    down = (-math.pi / 2, 0.5, -0.5, 0.0, -0.3, 0.0)
    r = kin.link_pose(down, "link_6")
    w, x, y, z = Pose.from_arrays(r[:3, 3], _quat(r)).quaternion
    for kind in (0, ROTATION_VECTOR):
        held = ConstraintSet(Constraints(orientations=(
            OrientationConstraint("link_6", "world", (x, y, z, w), 0.01, 0.01, 0.01, kind),)),
            kin, bounds)
        assert held.satisfied(down)
        turned = (down[0], down[1], down[2], down[3], down[4], 0.05)  # joint_6 turns 0.05 rad
        assert not held.satisfied(turned)
        assert held.distance(turned) == pytest.approx(0.04, abs=2e-3)
    sphere = ConstraintSet(Constraints(positions=(PositionConstraint(
        "link_6", "world", (0.0, 0.0, 0.05), (("sphere", (0.01,), Pose(tuple(r[:3, 3]))),)),)),
        kin, bounds)
    # The point 5 cm out along link_6's z is 5 cm from the link origin: outside by 4 cm.
    assert sphere.distance(down) == pytest.approx(0.04, abs=1e-6)


def test_merging_intersects_joint_windows_and_concatenates_the_rest() -> None:
    goal = Constraints(joints=(JointConstraint("joint_1", 0.0, 0.2, 0.2),
                               JointConstraint("joint_2", 0.0, 0.1, 0.1)))
    path = Constraints(
        joints=(JointConstraint("joint_1", 0.1, 0.2, 0.2),),
        orientations=(OrientationConstraint("link_6", "", (0, 0, 0, 1), 0.1, 0.1, 0.1),),
    )
    merged = merge_constraints(goal, path)
    by_name = {c.joint_name: c for c in merged.joints}
    j1 = by_name["joint_1"]
    assert (j1.position - j1.tolerance_below, j1.position + j1.tolerance_above) == \
        pytest.approx((-0.1, 0.2))
    assert by_name["joint_2"] == goal.joints[1]
    assert merged.orientations == path.orientations


def _quat(t: np.ndarray) -> np.ndarray:
    from ar4sim.sim.pose import quat_from_matrix

    return quat_from_matrix(t[:3, :3])


def test_a_given_path_through_the_other_arm_is_an_invalid_motion_plan(
    planner: MotionPlanner,
) -> None:
    planner.scene.set_robot_positions("right", dict(zip(JOINTS, OTHER_REACHING, strict=True)))
    start = dict(zip(JOINTS, LEFT_OF_IT, strict=True))
    result = planner.time_path(start, [LEFT_OF_IT, RIGHT_OF_IT])
    assert result.error_code == MoveItErrorCodes.INVALID_MOTION_PLAN
    assert "collides" in result.message and "right/" in result.message
    assert len(result.points) > 2  # filled anyway, as MoveIt fills a rejected trajectory
    clear = planner.time_path(start, [LEFT_OF_IT, (LEFT_OF_IT[0] - 0.5, *LEFT_OF_IT[1:])],
                              max_velocity_scaling_factor=0.5)
    assert clear.success, clear.message
    assert_timed_path(clear, LEFT_OF_IT)
    wrong = planner.time_path(start, [LEFT_OF_IT, (0.0, 0.0)])
    assert wrong.error_code == MoveItErrorCodes.FAILURE
    assert "time parameterisation failed" in wrong.message


def test_the_gripper_group_plans_in_the_same_scene_within_its_own_limits() -> None:
    # One scene for the arm; the gripper's planner sees it through a group view.
    text, urdf, srdf, limits = robot()
    scene = PlanningScene(urdf, srdf, GROUP, joint_limits=limits)
    gripper = scene.group_view("ar_gripper")
    assert gripper.group_joints == ("gripper_jaw1_joint",)
    assert (gripper.bounds[0].lower, gripper.bounds[0].upper) == (0.0, 0.014)
    # kinematics.yaml has no solver for the gripper: joint goals need none.
    kinematics = GroupKinematics(urdf, srdf, "ar_gripper", IkSettings())
    timing = TimeOptimalParameterization(
        motion_limits(urdf, gripper.group_joints, limits["joint_limits"]))
    planner = MotionPlanner(gripper, kinematics, timing,
                            load_ompl_config(CONFIG / "config" / "ompl_planning.yaml"))
    goal = Constraints(joints=(JointConstraint("gripper_jaw1_joint", 0.014, 1e-4, 1e-4),))
    result = planner.plan(PlanRequest("ar_gripper", {"gripper_jaw1_joint": 0.0}, (goal,)))
    assert result.success, result.message
    assert result.joint_names == ("gripper_jaw1_joint",)
    assert result.points[-1].positions[0] == pytest.approx(0.014, abs=1e-4)
    velocities = np.abs([p.velocities[0] for p in result.points])
    accelerations = np.abs([p.accelerations[0] for p in result.points])
    assert velocities.max() <= 0.05 * (1 + 1e-5)  # joint_limits.yaml: 0.05 m/s, 0.1 m/s²
    assert accelerations.max() <= 0.1 * (1 + 1e-5)
    # The arm's checks move the arm; the gripper's move only the jaws.
    assert planner.plan(PlanRequest(GROUP, {}, (goal,))).error_code != MoveItErrorCodes.SUCCESS
    # A target beyond the jaw's travel is clamped onto it, as MoveIt does.
    outside = Constraints(joints=(JointConstraint("gripper_jaw1_joint", 0.05, 1e-4, 1e-4),))
    clamped = planner.plan(PlanRequest("ar_gripper", {"gripper_jaw1_joint": 0.0}, (outside,)))
    assert clamped.success and clamped.points[-1].positions[0] == pytest.approx(0.014, abs=1e-9)
