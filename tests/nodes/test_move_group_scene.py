"""move_group's planning scene interface against the running dual-arm world.

Objects come through `/left/collision_object` and `/left/apply_planning_scene`, the scene is read
back with `/left/get_planning_scene` and `monitored_planning_scene`; whatever a client clears,
the other arm (a robot of the scene, never a world object) still blocks a goal inside it.
"""

from __future__ import annotations

import math
import time
from collections.abc import Iterator
from typing import Any

import pytest

from nodes.moveit_rig import JOINTS, GraphPeer, moveit_system
from system.rig import System

SUCCESS, FAILURE = 1, 99999
NEAR_BOX = [0.3, 0.4, -0.2, 0.1, 0.5, 0.0]
# /right leaning over towards /left, and a /left pose reaching into it (1 m apart).
RIGHT_REACHING = [math.pi / 2, 0.9, -1.0, 0.0, 0.0, 0.0]
LEFT_INTO_RIGHT = [-math.pi / 2, 0.9, -1.0, 0.0, 0.0, 0.0]
WORLD_OBJECT_NAMES, WORLD_OBJECT_GEOMETRY, ACM, ATTACHED = 8, 16, 128, 4


class Client(GraphPeer):
    """The test's node: a collision_object publisher, the monitored scenes."""

    def __init__(self, env: dict[str, str]) -> None:
        super().__init__(env, "scene_checker")
        self.objects = self.node.create_publisher("moveit_msgs/msg/CollisionObject",
                                                  "/left/collision_object", 10)
        self.attach = self.node.create_publisher("moveit_msgs/msg/AttachedCollisionObject",
                                                 "/left/attached_collision_object", 10)
        self.monitored: list[Any] = []
        self.node.create_subscription("moveit_msgs/msg/PlanningScene",
                                      "/left/monitored_planning_scene", self.monitored.append, 100)
        self.spin()

    def scene(self, components: int) -> Any:
        return self.call("moveit_msgs/srv/GetPlanningScene", "/left/get_planning_scene",
                         components=self.store.new("moveit_msgs/msg/PlanningSceneComponents",
                                                   components=components)).scene

    def world_ids(self) -> list[str]:
        return sorted(str(o.id) for o in self.scene(WORLD_OBJECT_NAMES).world.collision_objects)

    def wait_for_ids(self, ids: list[str], timeout_s: float = 5.0) -> None:
        deadline = time.monotonic() + timeout_s
        while self.world_ids() != ids:
            assert time.monotonic() < deadline, f"world objects {self.world_ids()}, not {ids}"
            time.sleep(0.05)

    def plan(self, positions: list[float]) -> int:
        """Plan /left (plan only, upstream codes) to a joint goal; return the error code."""
        goal = self.store.new("moveit_msgs/msg/Constraints", joint_constraints=[
            self.store.new("moveit_msgs/msg/JointConstraint", joint_name=j, position=p,
                           tolerance_above=1e-3, tolerance_below=1e-3, weight=1.0)
            for j, p in zip(JOINTS, positions, strict=True)])
        request = self.store.new("moveit_msgs/msg/MotionPlanRequest", group_name="ar_manipulator",
                                 goal_constraints=[goal], allowed_planning_time=2.0,
                                 num_planning_attempts=1)
        response = self.call("moveit_msgs/srv/GetMotionPlan", "/left/plan_kinematic_path",
                             motion_plan_request=request)
        return int(response.motion_plan_response.error_code.val)

@pytest.fixture(scope="module")
def rig() -> Iterator[tuple[System, Client]]:
    """The dual-arm world and the examples' moveit.launch.py, with the test's client."""
    with moveit_system() as (system, _moveit):
        client = Client(system.env)
        try:
            yield system, client
        finally:
            client.close()


def box_msg(store: Any, object_id: str, at: Any, operation: int = 0, frame: str = "world") -> Any:
    return store.new(
        "moveit_msgs/msg/CollisionObject", id=object_id, operation=operation,
        header=store.new("std_msgs/msg/Header", frame_id=frame),
        pose=store.new("geometry_msgs/msg/Pose", position=at),
        primitives=[store.new("shape_msgs/msg/SolidPrimitive", type=1,
                              dimensions=[0.12, 0.12, 0.12])])


def ee_point(client: Client, positions: list[float]) -> Any:
    joint_state = client.store.new("sensor_msgs/msg/JointState", name=JOINTS, position=positions)
    state = client.store.new("moveit_msgs/msg/RobotState", is_diff=True, joint_state=joint_state)
    response = client.call("moveit_msgs/srv/GetPositionFK", "/left/compute_fk",
                           fk_link_names=["ee_link"], robot_state=state)
    assert response.error_code.val == SUCCESS
    return response.pose_stamped[0].pose.position


def test_a_box_on_collision_object_blocks_a_goal_and_is_listed(
    rig: tuple[System, Client],
) -> None:
    _, client = rig
    assert client.plan(NEAR_BOX) == SUCCESS
    client.monitored.clear()
    client.objects.publish(box_msg(client.store, "box", ee_point(client, NEAR_BOX)))
    client.wait_for_ids(["box"])
    # The goal's hand is inside the box: no plan, upstream's plan-only code.
    assert client.plan(NEAR_BOX) == FAILURE
    scene = client.scene(WORLD_OBJECT_GEOMETRY | ACM)
    (box,) = scene.world.collision_objects
    assert list(box.primitives[0].dimensions) == pytest.approx([0.12, 0.12, 0.12])
    assert box.header.frame_id == "world" and not scene.is_diff
    acm = scene.allowed_collision_matrix
    names = list(acm.entry_names)
    assert "link_1" in names and "base_link" in names
    assert len(acm.entry_values) == len(names)
    pair = acm.entry_values[names.index("base_link")].enabled[names.index("link_1")]
    assert pair  # adjacent links may touch (SRDF)
    assert not any("/" in n for n in names)  # the other arm is no scene entry a client sees
    # monitored_planning_scene brought a full scene with the box (≤ 4 Hz).
    deadline = time.monotonic() + 2.0
    while not any(not m.is_diff and [str(o.id) for o in m.world.collision_objects] == ["box"]
                  for m in list(client.monitored)):
        assert time.monotonic() < deadline, "no full monitored scene with the box"
        time.sleep(0.05)


def test_attach_and_detach_move_the_box_between_world_and_hand(
    rig: tuple[System, Client],
) -> None:
    _, client = rig
    client.wait_for_ids(["box"])
    attach = client.store.new("moveit_msgs/msg/AttachedCollisionObject", link_name="link_6",
                              object=client.store.new("moveit_msgs/msg/CollisionObject", id="box",
                                                      operation=0),
                              touch_links=["link_5"])
    client.attach.publish(attach)
    client.wait_for_ids([])
    attached = client.scene(ATTACHED).robot_state.attached_collision_objects
    assert [(str(a.object.id), str(a.link_name)) for a in attached] == [("box", "link_6")]
    attach.object.operation = 1
    client.attach.publish(attach)
    client.wait_for_ids(["box"])
    assert not client.scene(ATTACHED).robot_state.attached_collision_objects


def test_clearing_everything_leaves_the_other_arm_blocking(rig: tuple[System, Client]) -> None:
    system, client = rig
    # REMOVE with an empty id clears the world; the goal near the old box plans again.
    client.objects.publish(client.store.new("moveit_msgs/msg/CollisionObject", id="",
                                            operation=1))
    client.wait_for_ids([])
    assert client.plan(NEAR_BOX) == SUCCESS
    went = system.cli("moveit", "go", "right", "--joints", *(str(v) for v in RIGHT_REACHING))
    assert went.returncode == 0 and "go: SUCCESS" in went.stdout, went.stdout + went.stderr
    assert client.plan(LEFT_INTO_RIGHT) == FAILURE
    # A full scene with an empty world (pymoveit2's clear-all), then an ACM replacement that
    # lets every pair of names the client sees touch: the other arm still blocks.
    full = client.scene(0)
    full.world.collision_objects = []
    assert client.call("moveit_msgs/srv/ApplyPlanningScene", "/left/apply_planning_scene",
                       scene=full).success
    acm = client.scene(ACM).allowed_collision_matrix
    everything = client.store.new("moveit_msgs/msg/AllowedCollisionMatrix",
                                  entry_names=list(acm.entry_names),
                                  entry_values=[client.store.new(
                                      "moveit_msgs/msg/AllowedCollisionEntry",
                                      enabled=[True] * len(acm.entry_names))
                                      for _ in acm.entry_names])
    diff = client.store.new("moveit_msgs/msg/PlanningScene", is_diff=True,
                            allowed_collision_matrix=everything)
    assert client.call("moveit_msgs/srv/ApplyPlanningScene", "/left/apply_planning_scene",
                       scene=diff).success
    assert client.plan(LEFT_INTO_RIGHT) == FAILURE
    # A client cannot take the other arm's names for objects of its own.
    reserved = box_msg(client.store, "right_arm/link_3", ee_point(client, NEAR_BOX))
    assert not client.call("moveit_msgs/srv/ApplyPlanningScene", "/left/apply_planning_scene",
                           scene=client.store.new("moveit_msgs/msg/PlanningScene", is_diff=True,
                                                  world=client.store.new(
                                                      "moveit_msgs/msg/PlanningSceneWorld",
                                                      collision_objects=[reserved]))).success
    assert client.world_ids() == []


def test_scene_messages_that_cannot_be_applied_name_the_field(tmp_path: Any) -> None:
    from ar4sim.msgs.store import default_store
    from ar4sim.nodes.moveit_ros_move_group.scene_interface import (
        SceneMessageError,
        acm_from_msg,
        shapes_from_msg,
    )

    store = default_store()
    ragged = store.new("moveit_msgs/msg/AllowedCollisionMatrix", entry_names=["a", "b"],
                       entry_values=[store.new("moveit_msgs/msg/AllowedCollisionEntry",
                                               enabled=[False, True])])
    with pytest.raises(SceneMessageError, match="2 entry_names need as many entry_values"):
        acm_from_msg(ragged)
    cone = store.new("moveit_msgs/msg/CollisionObject", id="c", primitives=[
        store.new("shape_msgs/msg/SolidPrimitive", type=4, dimensions=[0.1, 0.05])])
    with pytest.raises(SceneMessageError, match="primitive 0 of type 4"):
        shapes_from_msg(cone, tmp_path)
    corners = [(0, 0, 0), (0.1, 0, 0), (0, 0.1, 0), (0, 0, 0.1)]
    tetra = store.new("moveit_msgs/msg/CollisionObject", id="t", meshes=[store.new(
        "shape_msgs/msg/Mesh",
        vertices=[store.new("geometry_msgs/msg/Point", x=x, y=y, z=z) for x, y, z in corners],
        triangles=[store.new("shape_msgs/msg/MeshTriangle", vertex_indices=list(t))
                   for t in ((0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3))])])
    (mesh,) = shapes_from_msg(tetra, tmp_path)
    assert mesh.kind == "mesh" and mesh.mesh_file.endswith(".obj")
    lines = open(mesh.mesh_file).read().splitlines()
    assert sum(line.startswith("f ") for line in lines) == 4
