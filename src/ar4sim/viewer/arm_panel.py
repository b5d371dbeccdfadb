"""One arm's panel on the page: its controllers, joint sliders, gripper buttons, goal marker.

A slider move becomes a trajectory goal for every joint of the arm's trajectory controller,
sent at most every `SEND_PERIOD_S` while the slider is dragged. Until the user touches them, the
sliders follow the arm's joint states and the goal marker rides on the end effector; a dragged
marker is published as a geometry_msgs/PoseStamped on `<ns>/viewer/end_effector_goal` (world
frame) for a planner. A "Planning" folder comes when the arm's move_group is found, a "Teleop"
folder when its servo_node is.
"""

from __future__ import annotations

import threading
import time
from typing import TYPE_CHECKING, Any

import numpy as np

from ar4sim.viewer.arm_commands import (
    DEFAULT_GRIPPER_CONTROLLER,
    DEFAULT_TRAJECTORY_CONTROLLER,
    ArmCommands,
    claimed_joints,
    controller_of,
    move_duration_s,
)
from ar4sim.viewer.graph_feed import RobotFeed, in_namespace
from ar4sim.viewer.robot_visuals import MovableJoint, RobotVisuals
from ar4sim.viewer.scene import pose_of
from ar4sim.viewer.tf_buffer import Matrix

if TYPE_CHECKING:
    from ar4sim.graph import Node
    from ar4sim.viewer.planning_panel import PlanningPanel
    from ar4sim.viewer.teleop import KeyboardSeat
    from ar4sim.viewer.teleop_panel import TeleopPanel

SEND_PERIOD_S = 0.1
GOAL_TOPIC = "viewer/end_effector_goal"
GOAL_MARKER_SCALE = 0.12


def controllers_markdown(robot: RobotFeed) -> str:
    """Return the arm's controllers as a markdown table (or why there is none)."""
    if not robot.controllers:
        return f"*{robot.controllers_error or 'asking the controller manager…'}*"
    rows = ["| controller | state |", "|---|---|"]
    rows += [f"| {c.name} | {c.state} |" for c in robot.controllers]
    return "\n".join(rows)


class ArmPanel:
    """The GUI of one arm, and the goals it sends."""

    def __init__(self, server: Any, node: Node, robot: RobotFeed, visuals: RobotVisuals,
                 commands: ArmCommands) -> None:
        self.server = server
        self.robot = robot
        self.visuals = visuals
        self.commands = commands
        self._lock = threading.Lock()
        self._touched = False
        # The thread setting the sliders to the joint states: viser runs a handle's callbacks
        # in the setting thread, so its own updates are told from a user's (viser's thread)
        # by thread, and a user's move during a follow is not lost.
        self._syncing_thread: int | None = None
        self._dirty = False
        self._last_send = 0.0
        self.sent_goals = 0
        self.goal_pose: Matrix | None = None
        self._placing = False
        self.planning: PlanningPanel | None = None
        self.teleop: TeleopPanel | None = None
        gui = server.gui
        self.folder = gui.add_folder(f"arm {robot.label}")
        with self.folder:
            self.controllers_md = gui.add_markdown(controllers_markdown(robot))
            self.sliders: dict[str, Any] = {}
            for joint in self.arm_joints():
                slider = gui.add_slider(
                    joint.name, min=joint.lower, max=joint.upper,
                    step=(joint.upper - joint.lower) / 1000.0, initial_value=_clamp(0.0, joint),
                )
                slider.on_update(self._on_slider)
                self.sliders[joint.name] = slider
            self.open_button = gui.add_button("open gripper")
            self.close_button = gui.add_button("close gripper")
            self.status_md = gui.add_markdown("")
            self.planning_md = gui.add_markdown(
                f"*planning: no move_group is running for {robot.namespace or '/'} (no "
                f"{in_namespace(robot.namespace, 'move_action')})*")
            self.teleop_md = gui.add_markdown(
                f"*teleop: no servo_node is running for {robot.namespace or '/'} (no "
                f"{in_namespace(robot.namespace, 'servo_node/switch_command_type')})*")
        # When the viewer last set each slider itself: a slider updated later was moved on the
        # page, even if viser has not called `_on_slider` for it yet.
        self._followed_at = {name: slider.update_timestamp
                             for name, slider in self.sliders.items()}
        self.open_button.on_click(lambda _event: self._gripper(open_jaws=True))
        self.close_button.on_click(lambda _event: self._gripper(open_jaws=False))
        self.goal_publisher = node.create_publisher(
            "geometry_msgs/msg/PoseStamped", in_namespace(robot.namespace, GOAL_TOPIC), 10
        )
        self.goal_marker = server.scene.add_transform_controls(
            f"/goals/{robot.label}", scale=GOAL_MARKER_SCALE, visible=False
        )
        self.goal_marker.on_update(self._on_goal_moved)

    # -- which joints ------------------------------------------------------------------------
    def arm_joints(self) -> list[MovableJoint]:
        """Return the joints of the trajectory controller (else the URDF's revolute joints)."""
        name = controller_of(self.robot.controllers, "JointTrajectoryController",
                             DEFAULT_TRAJECTORY_CONTROLLER)
        claimed = [self.visuals.joint(j) for j in claimed_joints(self.robot.controllers, name)]
        joints = [j for j in claimed if j is not None]
        return joints or [j for j in self.visuals.joints if j.kind in ("revolute", "continuous")]

    def gripper_joint(self) -> MovableJoint | None:
        """Return the gripper controller's joint (else the URDF's first prismatic joint)."""
        name = controller_of(self.robot.controllers, "GripperActionController",
                             DEFAULT_GRIPPER_CONTROLLER)
        for joint_name in claimed_joints(self.robot.controllers, name):
            joint = self.visuals.joint(joint_name)
            if joint is not None:
                return joint
        return next((j for j in self.visuals.joints if j.kind == "prismatic"), None)

    # -- user input (viser's threads) ------------------------------------------------------------
    def _on_slider(self, event: Any) -> None:
        if self._syncing_thread == threading.get_ident():
            return
        # A page may echo back a value the viewer set while following the joint states, after
        # the follow has ended: an update that only repeats where the joint is commands nothing.
        for name, slider in self.sliders.items():
            if slider is event.target:
                current = self.robot.joint_positions.get(name)
                if current is not None and abs(float(slider.value) - current) < 1e-3:
                    return
        with self._lock:
            self._touched = True
            self._dirty = True

    def _gripper(self, open_jaws: bool) -> None:
        joint = self.gripper_joint()
        if joint is None:
            self.status_md.content = "*this arm has no gripper joint*"
            return
        target = joint.upper if open_jaws else joint.lower
        self.status_md.content = self.commands.send_gripper(self.robot.controllers, target)

    def _on_goal_moved(self, _event: Any) -> None:
        from ar4sim.sim.pose import quat_to_matrix

        if self._placing:
            return
        T = np.eye(4)
        T[:3, :3] = quat_to_matrix(np.asarray(self.goal_marker.wxyz, dtype=float))
        T[:3, 3] = self.goal_marker.position
        self.goal_pose = T
        if self.planning is not None:
            self.planning.set_marker_goal(T)
        store = self.commands.store
        w, x, y, z = (float(v) for v in self.goal_marker.wxyz)
        px, py, pz = (float(v) for v in self.goal_marker.position)
        self.goal_publisher.publish(store.new(
            "geometry_msgs/msg/PoseStamped",
            header=store.new("std_msgs/msg/Header", frame_id="world"),
            pose=store.new(
                "geometry_msgs/msg/Pose",
                position=store.new("geometry_msgs/msg/Point", x=px, y=py, z=pz),
                orientation=store.new("geometry_msgs/msg/Quaternion", x=x, y=y, z=z, w=w),
            ),
        ))

    def move_goal_marker(self, T_world_goal: Matrix) -> None:
        """Put the goal marker at `T_world_goal`, as a drag on the page does (tests, tools)."""
        wxyz, position = pose_of(np.asarray(T_world_goal, dtype=float))
        self._placing = True
        try:
            self.goal_marker.wxyz, self.goal_marker.position = wxyz, position
            self.goal_marker.visible = True
        finally:
            self._placing = False
        self._on_goal_moved(None)

    def attach_planning(self, node: Node, robot_path: str) -> PlanningPanel:
        """Add the "Planning" folder for the arm's move_group (found on the graph)."""
        from ar4sim.description.kinematics import KinematicTree
        from ar4sim.description.urdf import parse_urdf
        from ar4sim.viewer.planning_panel import PlanningPanel

        tree = KinematicTree(parse_urdf(self.robot.description,
                                        f"{self.robot.namespace}/robot_description"))
        self.planning = PlanningPanel(self, node, tree, robot_path)
        self.planning_md.visible = False
        return self.planning

    def attach_teleop(self, node: Node, keyboard: KeyboardSeat) -> TeleopPanel:
        """Add the "Teleop" folder for the arm's servo_node (found on the graph)."""
        from ar4sim.viewer.teleop_panel import TeleopPanel

        self.teleop = TeleopPanel(self, node, keyboard)
        self.teleop_md.visible = False
        return self.teleop

    # -- the viewer's loop ------------------------------------------------------------------------
    def tick(self, T_world_ee: Matrix | None) -> None:
        """Follow joint states, send a pending slider goal, place the marker, update teleop."""
        now = time.monotonic()
        with self._lock:
            send = self._dirty and now - self._last_send >= SEND_PERIOD_S
            if send:
                self._dirty = False
                self._last_send = now
        if send:
            self._send_sliders()
        elif not self._touched:
            self._follow_joint_states()
        if T_world_ee is not None and self.goal_pose is None:
            self._place_marker(T_world_ee)
        if self.teleop is not None:
            self.teleop.tick(T_world_ee)

    def _place_marker(self, T_world_ee: Matrix) -> None:
        # The marker rides on the end effector until the user drags it somewhere.
        wxyz, position = pose_of(T_world_ee)
        self._placing = True
        try:
            if tuple(self.goal_marker.position) != position:
                self.goal_marker.wxyz, self.goal_marker.position = wxyz, position
            if not self.goal_marker.visible:
                self.goal_marker.visible = True
        finally:
            self._placing = False

    def refresh_controllers(self) -> None:
        """Show the controllers' latest states."""
        text = controllers_markdown(self.robot)
        if self.controllers_md.content != text:
            self.controllers_md.content = text

    def _send_sliders(self) -> None:
        joints = list(self.sliders)
        goal = [float(self.sliders[j].value) for j in joints]
        start = [self.robot.joint_positions.get(j, g) for j, g in zip(joints, goal, strict=True)]
        status = self.commands.send_joint_goal(
            self.robot.controllers, joints, goal, move_duration_s(start, goal)
        )
        self.sent_goals += 1
        self.status_md.content = status

    def _follow_joint_states(self) -> None:
        positions = self.robot.joint_positions
        moved = [name for name, slider in self.sliders.items()
                 if slider.update_timestamp > self._followed_at[name] and name in positions
                 and abs(float(slider.value) - positions[name]) >= 1e-3]
        if moved:
            # Moved on the page since the last follow: the user's value stays, and is sent.
            with self._lock:
                self._touched = True
                self._dirty = True
            return
        self._syncing_thread = threading.get_ident()
        try:
            for name, slider in self.sliders.items():
                if name in positions:
                    joint = self.visuals.joint(name)
                    value = positions[name] if joint is None else _clamp(positions[name], joint)
                    if abs(float(slider.value) - value) > 1e-4:
                        slider.value = value
                    self._followed_at[name] = slider.update_timestamp
        finally:
            self._syncing_thread = None

    def remove(self) -> None:
        """Take the panel and the marker off the page."""
        if self.planning is not None:
            self.planning.remove()
        if self.teleop is not None:
            self.teleop.remove()
        self.folder.remove()
        self.goal_marker.remove()


def _clamp(value: float, joint: MovableJoint) -> float:
    return min(max(value, joint.lower), joint.upper)
