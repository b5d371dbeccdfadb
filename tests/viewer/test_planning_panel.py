"""The planning panel's logic below its GUI: named states, requests, preview paths, objects."""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
import pytest

from ar4sim.description.kinematics import KinematicTree
from ar4sim.description.urdf import parse_urdf
from ar4sim.msgs import default_store
from ar4sim.msgs.yaml import fill_message
from ar4sim.viewer.errors import ViewerError
from ar4sim.viewer.ghost_path import (
    path_from_display,
    path_from_trajectory,
    timed_path,
)
from ar4sim.viewer.planning_objects import (
    ADD,
    REMOVE,
    apply_request,
    box_object,
    geometry_request,
    remove_object,
    scene_object,
    scene_objects,
)
from ar4sim.viewer.planning_requests import (
    DEFAULT_PLANNER,
    PlanSettings,
    error_name,
    execute_goal,
    ik_request,
    ik_solution,
    move_group_goal,
    plan_summary,
    planner_choice,
    planner_ids,
)
from ar4sim.viewer.planning_states import named_states

from .arms_rig import ar4_urdf

STORE = default_store()
JOINTS = [f"joint_{i}" for i in range(1, 7)]


def _ar4_srdf() -> str:
    from ar4sim.description.xacro import process_xacro
    from ar4sim.packages.index import get_package_share_directory

    share = get_package_share_directory("annin_ar4_moveit_config")
    return process_xacro(share / "srdf" / "ar.srdf.xacro", {"name": "mk3"})


SRDF = """<?xml version="1.0"?>
<robot name="mk3">
  <group name="ar_manipulator"><joint name="joint_1"/><joint name="joint_2"/></group>
  <group name="ar_gripper"><joint name="gripper_jaw1_joint"/></group>
  <group_state name="open" group="ar_gripper"><joint name="gripper_jaw1_joint" value="0.014"/>
  </group_state>
  <group_state name="home" group="ar_manipulator">
    <joint name="joint_1" value="0"/><joint name="joint_2" value="0"/></group_state>
  <group_state name="upright" group="ar_manipulator">
    <joint name="joint_1" value="0"/><joint name="joint_2" value="-0.087"/></group_state>
</robot>
"""


# -- named states ----------------------------------------------------------------------------------

def test_named_states_list_the_arm_group_first_and_other_groups_by_name() -> None:
    states = named_states(SRDF, "/left/robot_description_semantic")
    assert states.arm_group == "ar_manipulator"
    assert states.labels() == ["home", "upright", "ar_gripper: open"]
    upright = states.by_label("upright")
    assert upright.group == "ar_manipulator"
    assert upright.positions == {"joint_1": 0.0, "joint_2": -0.087}
    assert states.by_label("ar_gripper: open").positions == {"gripper_jaw1_joint": 0.014}
    with pytest.raises(ViewerError, match="no named state 'sideways'; valid: home, upright"):
        states.by_label("sideways")


def test_the_ar4s_srdf_offers_home_upright_and_the_grippers_open_and_closed() -> None:
    states = named_states(_ar4_srdf(), "ar.srdf.xacro")
    assert states.labels() == ["home", "upright", "ar_gripper: open", "ar_gripper: closed"]
    assert states.by_label("upright").positions == {
        "joint_1": 0.0, "joint_2": -0.087, "joint_3": -1.4, "joint_4": 0.0, "joint_5": 0.0,
        "joint_6": 0.0}
    assert states.by_label("ar_gripper: closed").positions == {"gripper_jaw1_joint": 0.0}


def test_named_states_of_a_bad_or_empty_srdf_say_where() -> None:
    with pytest.raises(ViewerError, match="/left/robot_description_semantic is empty"):
        named_states("  ", "/left/robot_description_semantic")
    with pytest.raises(ViewerError, match="cannot read the named states of /left/x"):
        named_states("<robot name='x'><group_state/></robot", "/left/x")


# -- requests --------------------------------------------------------------------------------------

def test_a_plan_goal_holds_the_panels_settings_and_one_joint_constraint_per_joint() -> None:
    settings = PlanSettings(planner_id="RRTstar", attempts=3, planning_time_s=2.5,
                            velocity_scaling=0.5, acceleration_scaling=0.25)
    goal = move_group_goal(STORE, "ar_manipulator", {"joint_1": 0.1, "joint_2": -0.087},
                           settings, plan_only=True)
    request = goal.request
    assert goal.__msgtype__ == "moveit_msgs/action/MoveGroup_Goal"
    assert request.group_name == "ar_manipulator" and request.planner_id == "RRTstar"
    assert request.num_planning_attempts == 3 and request.allowed_planning_time == 2.5
    assert request.max_velocity_scaling_factor == 0.5
    assert request.max_acceleration_scaling_factor == 0.25
    assert request.start_state.is_diff
    (constraints,) = request.goal_constraints
    rows = [(c.joint_name, c.position, c.tolerance_above, c.tolerance_below, c.weight)
            for c in constraints.joint_constraints]
    assert rows == [("joint_1", 0.1, 1e-4, 1e-4, 1.0), ("joint_2", -0.087, 1e-4, 1e-4, 1.0)]
    assert goal.planning_options.plan_only is True
    assert goal.planning_options.planning_scene_diff.is_diff
    again = move_group_goal(STORE, "ar_manipulator", {"joint_1": 0.1}, settings, plan_only=False)
    assert again.planning_options.plan_only is False


@pytest.mark.parametrize(("fields", "message"), [
    ({"attempts": 0}, "planning attempts 0 is not a whole number in 1..1000"),
    ({"attempts": 2.5}, "planning attempts 2.5"),
    ({"planning_time_s": 0.0}, r"planning time 0.0 s is not in \(0, 600\]"),
    ({"velocity_scaling": 1.5}, r"velocity scaling 1.5 is not in \(0, 1\]"),
    ({"acceleration_scaling": 0.0}, r"acceleration scaling 0.0 is not in \(0, 1\]"),
])
def test_bad_settings_are_refused_naming_the_valid_range(fields: dict[str, float],
                                                          message: str) -> None:
    with pytest.raises(ViewerError, match=message):
        PlanSettings(**fields)  # type: ignore[arg-type]


def test_an_empty_goal_and_an_empty_plan_are_refused() -> None:
    with pytest.raises(ViewerError, match="at least one joint"):
        move_group_goal(STORE, "ar_manipulator", {}, PlanSettings(), plan_only=True)
    with pytest.raises(ViewerError, match="no planned trajectory to execute"):
        execute_goal(STORE, STORE.new("moveit_msgs/msg/RobotTrajectory"))


def test_an_ik_request_puts_the_tip_at_the_pose_seeded_by_the_current_joints() -> None:
    tree = KinematicTree(parse_urdf(ar4_urdf("/left")))
    q = {"joint_1": 0.3, "joint_2": 0.25, "joint_3": -0.7, "joint_4": 0.1, "joint_5": 0.6,
         "joint_6": 0.0}
    T = tree.link_pose("ee_link", q)
    request = ik_request(STORE, "ar_manipulator", "ee_link", T, q).ik_request
    assert request.avoid_collisions and request.ik_link_name == "ee_link"
    assert request.pose_stamped.header.frame_id == "world"
    p, o = request.pose_stamped.pose.position, request.pose_stamped.pose.orientation
    assert (p.x, p.y, p.z) == pytest.approx(tuple(T[:3, 3]))
    from ar4sim.sim.pose import quat_to_matrix

    assert quat_to_matrix(np.array([o.w, o.x, o.y, o.z])) == pytest.approx(T[:3, :3], abs=1e-9)
    assert list(request.robot_state.joint_state.name) == JOINTS
    assert list(request.robot_state.joint_state.position) == pytest.approx(list(q.values()))
    assert request.timeout.sec >= 1
    with pytest.raises(ViewerError, match="finite 4x4 pose"):
        ik_request(STORE, "ar_manipulator", "ee_link", np.full((4, 4), np.nan), q)


def test_an_ik_answer_gives_the_group_joints_or_none() -> None:
    response = fill_message(STORE, "moveit_msgs/srv/GetPositionIK_Response", {
        "error_code": {"val": 1},
        "solution": {"joint_state": {"name": [*JOINTS, "gripper_jaw1_joint"],
                                     "position": [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.01]}}})
    assert ik_solution(response, JOINTS) == dict(zip(JOINTS, [0.1, 0.2, 0.3, 0.4, 0.5, 0.6],
                                                       strict=True))
    response.error_code.val = -31
    assert ik_solution(response, JOINTS) is None
    response.error_code.val = 1
    with pytest.raises(ViewerError, match="lacks joints joint_7"):
        ik_solution(response, [*JOINTS, "joint_7"])


def test_planner_choices_are_the_default_then_the_groups_configs() -> None:
    response = fill_message(STORE, "moveit_msgs/srv/QueryPlannerInterfaces_Response", {
        "planner_interfaces": [{"name": "OMPL", "pipeline_id": "ompl", "planner_ids": [
            "ar_manipulator", "ar_manipulator[RRTConnectkConfigDefault]",
            "ar_manipulator[RRTstarkConfigDefault]", "ar_gripper", "ar_gripper[PRMkConfigDefault]",
        ]}]})
    choices = planner_ids(response, "ar_manipulator")
    assert choices == [DEFAULT_PLANNER, "RRTConnectkConfigDefault", "RRTstarkConfigDefault"]
    assert planner_choice(DEFAULT_PLANNER) == "" and planner_choice("RRTstar") == "RRTstar"


def test_the_status_line_names_the_code_and_the_times() -> None:
    trajectory = fill_message(STORE, "trajectory_msgs/msg/JointTrajectory", {
        "joint_names": ["joint_1"], "points": [
            {"positions": [0.0], "time_from_start": {"sec": 0}},
            {"positions": [0.5], "time_from_start": {"sec": 2, "nanosec": 500_000_000}}]})
    line = plan_summary(STORE, 1, 0.1234, trajectory, "plan")
    assert line == "plan: SUCCESS, planned in 0.123 s, trajectory 2.500 s (2 points)"
    assert plan_summary(STORE, 99999, 5.0, trajectory, "plan") == \
        "plan: FAILURE (99999) after 5.000 s of planning"
    assert error_name(STORE, -31) == "NO_IK_SOLUTION"
    assert error_name(STORE, 12345) == "error code 12345"


# -- preview paths ---------------------------------------------------------------------------------

def _robot_trajectory(rows: list[list[float]], times: list[float]) -> object:
    return fill_message(STORE, "moveit_msgs/msg/RobotTrajectory", {"joint_trajectory": {
        "joint_names": ["joint_1", "joint_2"],
        "points": [{"positions": r, "time_from_start": {"sec": int(t),
                                                         "nanosec": int(round((t % 1) * 1e9))}}
                   for r, t in zip(rows, times, strict=True)]}})


def test_a_planned_trajectory_plays_interpolated_and_loops_with_a_hold() -> None:
    path = path_from_trajectory(_robot_trajectory([[0.0, 1.0], [1.0, 0.0], [1.0, 2.0]],
                                                  [0.0, 1.0, 1.5]))
    assert path.joints == ("joint_1", "joint_2") and path.duration_s == 1.5
    assert path.at(0.25) == pytest.approx({"joint_1": 0.25, "joint_2": 0.75})
    assert path.at(1.25) == pytest.approx({"joint_1": 1.0, "joint_2": 1.0})
    assert path.at(-1.0) == {"joint_1": 0.0, "joint_2": 1.0}
    assert path.at(9.0) == path.end() == {"joint_1": 1.0, "joint_2": 2.0}
    # Looped: the end is held for a second, then playback starts over.
    assert path.looped(2.0, hold_s=1.0) == path.end()
    assert path.looped(2.5 + 0.25, hold_s=1.0) == pytest.approx(path.at(0.25))


def test_a_display_trajectory_plays_its_trajectories_one_after_another() -> None:
    first = _robot_trajectory([[0.0, 0.0], [1.0, 0.0]], [0.0, 1.0])
    second = _robot_trajectory([[1.0, 0.0], [1.0, 1.0]], [0.0, 2.0])
    display = STORE.new("moveit_msgs/msg/DisplayTrajectory", trajectory=[first, second])
    path = path_from_display(display)
    assert path.duration_s == 3.0
    assert path.at(2.0) == pytest.approx({"joint_1": 1.0, "joint_2": 0.5})
    with pytest.raises(ViewerError, match="holds no trajectory points"):
        path_from_display(STORE.new("moveit_msgs/msg/DisplayTrajectory"))


def test_bad_paths_are_refused_saying_what_is_wrong() -> None:
    with pytest.raises(ViewerError, match="at least one point"):
        timed_path(["joint_1"], [])
    with pytest.raises(ViewerError, match="go backwards"):
        timed_path(["joint_1"], [([0.0], 1.0), ([1.0], 0.5)])
    bad = _robot_trajectory([[0.0, 0.0]], [0.0])
    bad.joint_trajectory.points[0].positions = np.array([0.0])  # type: ignore[attr-defined]
    with pytest.raises(ViewerError, match="point 0 has 1 positions for 2 joints"):
        path_from_trajectory(bad)


# -- scene objects ---------------------------------------------------------------------------------

def test_collision_objects_become_shapes_posed_in_their_frame() -> None:
    msg = fill_message(STORE, "moveit_msgs/msg/CollisionObject", {
        "id": "table", "header": {"frame_id": "world"},
        "pose": {"position": {"x": 1.0, "y": 0.0, "z": 0.0}, "orientation": {"w": 1.0}},
        "primitives": [{"type": 1, "dimensions": [0.5, 0.4, 0.1]},
                       {"type": 2, "dimensions": [0.05]},
                       {"type": 3, "dimensions": [0.3, 0.02]},
                       {"type": 5, "dimensions": [0.1, 0.1]}],
        "primitive_poses": [{"position": {"z": 0.2}, "orientation": {"w": 1.0}},
                            {"position": {"y": 0.1}, "orientation": {"z": 1.0, "w": 0.0}}],
    })
    obj = scene_object(msg)
    assert obj.object_id == "table" and obj.frame == "world" and obj.skipped == 1
    box, sphere, cylinder = obj.shapes
    assert box.kind == "box" and box.size == (0.5, 0.4, 0.1)
    assert box.T_link_shape[:3, 3] == pytest.approx([1.0, 0.0, 0.2])
    assert sphere.kind == "sphere" and sphere.size == (0.05,)
    assert sphere.T_link_shape[:3, 3] == pytest.approx([1.0, 0.1, 0.0])
    assert sphere.T_link_shape[:3, :3] == pytest.approx(np.diag([-1.0, -1.0, 1.0]))
    # A SolidPrimitive cylinder is [height, radius]; the drawn one is radius, length.
    assert cylinder.kind == "cylinder" and cylinder.size == (0.02, 0.3)
    # The missing third pose is the object's own.
    assert cylinder.T_link_shape[:3, 3] == pytest.approx([1.0, 0.0, 0.0])
    scene = fill_message(STORE, "moveit_msgs/msg/PlanningScene", {})
    scene.world.collision_objects = [msg, fill_message(
        STORE, "moveit_msgs/msg/CollisionObject", {"id": "a_box"})]
    assert [o.object_id for o in scene_objects(scene)] == ["a_box", "table"]


def test_a_box_to_add_and_its_removal_are_scene_diffs() -> None:
    box = box_object(STORE, "viewer_box_1", (0.1, 0.2, 0.3), (0.0, -0.35, 0.05), "world")
    assert box.operation == ADD and box.header.frame_id == "world"
    assert list(box.primitives[0].dimensions) == [0.1, 0.2, 0.3]
    assert (box.pose.position.x, box.pose.position.y, box.pose.position.z) == (0.0, -0.35, 0.05)
    drawn = scene_object(box).shapes[0]
    assert drawn.T_link_shape[:3, 3] == pytest.approx([0.0, -0.35, 0.05])
    request = apply_request(STORE, [box, remove_object(STORE, "old", "world")])
    assert request.scene.is_diff and request.scene.robot_state.is_diff
    assert [(o.id, o.operation) for o in request.scene.world.collision_objects] == \
        [("viewer_box_1", ADD), ("old", REMOVE)]
    assert geometry_request(STORE).components.components == 16
    with pytest.raises(ViewerError, match="three edges > 0 m"):
        box_object(STORE, "b", (0.1, 0.0, 0.1), (0, 0, 0), "world")
    with pytest.raises(ViewerError, match="three finite coordinates"):
        box_object(STORE, "b", (0.1, 0.1, 0.1), (0, float("nan"), 0), "world")
    with pytest.raises(ViewerError, match="hold no '/'"):
        box_object(STORE, "right/link_3", (0.1, 0.1, 0.1), (0, 0, 0), "world")


# -- on a page, without a move_group ---------------------------------------------------------------

def test_a_ghost_stands_at_its_joints_by_forward_kinematics(free_port: int) -> None:
    import viser

    from ar4sim.viewer.ghost import GhostDrawing
    from ar4sim.viewer.robot_visuals import robot_visuals
    from ar4sim.viewer.scene import pose_of

    urdf = ar4_urdf("/left")
    tree = KinematicTree(parse_urdf(urdf))
    server = viser.ViserServer(host="127.0.0.1", port=free_port, verbose=False)
    try:
        ghost = GhostDrawing(server.scene, "/robots/left", "ghost", robot_visuals(urdf), tree,
                             (0.2, 0.4, 1.0, 1.0))
        assert not ghost.visible and ghost.shapes
        q = {"joint_1": 0.4, "joint_2": -0.3, "joint_3": 0.2}
        assert ghost.show(q) > 0 and ghost.visible
        wxyz, position = pose_of(tree.link_pose("link_3", q))
        assert tuple(ghost.links["link_3"].position) == pytest.approx(position)
        assert tuple(ghost.links["link_3"].wxyz) == pytest.approx(wxyz)
        assert ghost.show(q) == 0  # nothing moved: nothing sent
        # Every shape in the ghost's colour, see-through.
        assert all(tuple(h.color) == (51, 102, 255) and h.opacity == pytest.approx(0.45)
                   for h in ghost.shapes)
        ghost.hide()
        assert not ghost.visible
    finally:
        server.stop()


def test_an_arm_without_a_move_group_has_no_planning_panel_and_says_so(
        tmp_path: Path, free_port: int) -> None:
    from ar4sim.graph import Context
    from ar4sim.viewer.app import Viewer, ViewerOptions

    from .arms_rig import ArmsRig

    context = Context()
    rig = ArmsRig(context, tmp_path)
    viewer = Viewer(context, ViewerOptions(port=free_port))
    try:
        deadline = time.monotonic() + 20.0
        while time.monotonic() < deadline:
            drawn = sorted(viewer.robot_labels()) == ["left", "right"]
            # The controllers' table comes after a look for move_groups was made.
            table = viewer.panel("/left").controllers_md.content if drawn else ""
            if "joint_trajectory_controller" in table:
                break
            time.sleep(0.05)
        panel = viewer.panel("/left")
        assert "joint_trajectory_controller" in panel.controllers_md.content
        assert panel.planning is None
        assert panel.planning_md.content == (
            "*planning: no move_group is running for /left (no /left/move_action)*")
    finally:
        viewer.close()
        rig.close()
        context.close()
