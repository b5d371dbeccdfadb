"""One arm's "Planning" folder: RViz's MotionPlanning panel for the arm's move_group.

The folder holds the SRDF's named states, the planner, attempts, planning time and scaling,
the buttons Plan, Execute, Plan & Execute and Stop, a goal line and a status line; a "Scene
objects" folder below adds and removes boxes. In the 3D view the panel draws a goal ghost (the
arm at the named state or at the IK solution of the dragged end-effector marker; a red ball at
the marker when it has no collision-free solution), a preview ghost playing the last planned
trajectory, and the collision objects of the arm's planning scene.

Threads: the GUI's handlers (viser's threads, or a test calling them) and the graph's answers
only record what changed; `tick`, run by the viewer's pose loop, sends the rate-limited IK
request and draws. Nothing here waits for an answer.
"""

from __future__ import annotations

import re
import secrets
import threading
import time
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from ar4sim.viewer.errors import ViewerError
from ar4sim.viewer.ghost import GhostDrawing
from ar4sim.viewer.ghost_path import TimedPath, path_from_display, path_from_trajectory
from ar4sim.viewer.planning_client import GoalRun, MoveGroupLink
from ar4sim.viewer.planning_objects import (
    SceneObject,
    apply_request,
    box_object,
    geometry_request,
    remove_object,
    scene_objects,
)
from ar4sim.viewer.planning_requests import (
    DEFAULT_PLANNER,
    PLANNING_FRAME,
    SUCCESS,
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
from ar4sim.viewer.planning_states import ARM_GROUP, NamedStates, named_states
from ar4sim.viewer.scene import add_shape

if TYPE_CHECKING:
    from ar4sim.description.kinematics import KinematicTree
    from ar4sim.graph import Node
    from ar4sim.viewer.arm_panel import ArmPanel
    from ar4sim.viewer.tf_buffer import Matrix

#: At most this often an IK request goes out while the marker is dragged (s).
IK_PERIOD_S = 0.1
#: The preview ghost's frames per second (the pose loop runs faster; the eye needs no more).
PREVIEW_PERIOD_S = 1.0 / 30.0
GOAL_RGBA = (1.0, 0.5, 0.0, 1.0)
PREVIEW_RGBA = (0.15, 0.4, 1.0, 1.0)
UNREACHABLE_RGB = (230, 20, 20)
REACHABLE_RGB = (20, 200, 60)
NO_CHOICE = "(choose)"
BOX_SIZE_M = (0.1, 0.1, 0.1)
BOX_POSITION_M = (0.0, -0.35, 0.05)


@dataclass
class GoalState:
    """Where Plan aims: joint positions of one group, and where they came from."""

    group: str
    positions: dict[str, float]
    source: str  # "named <label>" or "marker"


class PlanningPanel:
    """The planning GUI of one arm and what it sends that arm's move_group."""

    def __init__(self, arm: ArmPanel, node: Node, tree: KinematicTree, robot_path: str) -> None:
        self.arm = arm
        self.node = node
        self.tree = tree
        self.store = node.context.store
        self.namespace = arm.robot.namespace
        self.link = MoveGroupLink(node, self.namespace)
        self._lock = threading.Lock()
        self.states = NamedStates(ARM_GROUP, ())
        self.goal: GoalState | None = None
        self.goal_status = "none"  # none | solving | reachable | unreachable | named
        self.status = "ready"
        self.planned: Any = None  # the last plan's moveit_msgs/RobotTrajectory
        self.preview: TimedPath | None = None
        self.objects: list[SceneObject] = []
        self.added_boxes: list[str] = []
        self.ik_requests = 0
        self._token = secrets.token_hex(2)
        self._boxes_made = 0
        self._goal_seq = 0
        self._marker_pending: Matrix | None = None
        self._marker_world: Matrix | None = None
        self._ik_in_flight = False
        self._last_ik = 0.0
        self._run: GoalRun | None = None
        self._preview_started = 0.0
        self._preview_drawn = 0.0
        self._draw_goal = False
        self._hide_preview = False
        self._objects_dirty = False
        self._drawn_objects: dict[str, tuple[Any, list[Any]]] = {}
        self.T_world_root: Matrix | None = None
        self._build_gui(arm.server)
        scene = arm.server.scene
        self.goal_ghost = GhostDrawing(scene, robot_path, "goal_ghost", arm.visuals, tree,
                                       GOAL_RGBA)
        self.preview_ghost = GhostDrawing(scene, robot_path, "preview_ghost", arm.visuals, tree,
                                          PREVIEW_RGBA)
        self.robot_path = robot_path
        self.goal_ball = scene.add_icosphere(f"/goals/{arm.robot.label}_reach", radius=0.015,
                                             color=UNREACHABLE_RGB, visible=False)
        self.link.listen(self._on_display, self._on_monitored_scene)
        self.link.semantic(self._on_semantic)
        self.link.call("query_planner_interface",
                       self.link.new_request("query_planner_interface"), self._on_planners)
        self.refresh_objects()

    # -- the GUI ------------------------------------------------------------------------------
    def _build_gui(self, server: Any) -> None:
        gui = server.gui
        with self.arm.folder:
            self.folder = gui.add_folder("Planning")
        with self.folder:
            self.named_dropdown = gui.add_dropdown("named state", [NO_CHOICE],
                                                   initial_value=NO_CHOICE)
            self.planner_dropdown = gui.add_dropdown("planner", [DEFAULT_PLANNER],
                                                     initial_value=DEFAULT_PLANNER)
            defaults = PlanSettings()
            self.attempts_number = gui.add_number("attempts", defaults.attempts, min=1,
                                                  max=1000, step=1)
            self.time_number = gui.add_number("planning time (s)", defaults.planning_time_s,
                                              min=0.1, max=600.0, step=0.1)
            self.velocity_slider = gui.add_slider("velocity scaling", min=0.01, max=1.0,
                                                  step=0.01,
                                                  initial_value=defaults.velocity_scaling)
            self.acceleration_slider = gui.add_slider(
                "acceleration scaling", min=0.01, max=1.0, step=0.01,
                initial_value=defaults.acceleration_scaling)
            self.plan_button = gui.add_button("Plan")
            self.execute_button = gui.add_button("Execute")
            self.plan_execute_button = gui.add_button("Plan & Execute")
            self.stop_button = gui.add_button("Stop")
            self.goal_md = gui.add_markdown("*goal: pick a named state or drag the marker*")
            self.status_md = gui.add_markdown("*ready*")
            with gui.add_folder("Scene objects", expand_by_default=False):
                self.box_size = gui.add_vector3("box size (m)", BOX_SIZE_M, step=0.01)
                self.box_position = gui.add_vector3(
                    f"box position in {self.namespace}'s frame (m)", BOX_POSITION_M, step=0.01)
                self.add_box_button = gui.add_button("Add box")
                self.remove_boxes_button = gui.add_button("Remove boxes added here")
                self.objects_md = gui.add_markdown("*no collision objects*")
        self.named_dropdown.on_update(lambda _e: self._on_named_choice())
        self.plan_button.on_click(lambda _e: self.plan())
        self.execute_button.on_click(lambda _e: self.execute())
        self.plan_execute_button.on_click(lambda _e: self.plan_and_execute())
        self.stop_button.on_click(lambda _e: self.stop())
        self.add_box_button.on_click(lambda _e: self.add_box())
        self.remove_boxes_button.on_click(lambda _e: self.remove_boxes())

    def _say(self, text: str) -> None:
        self.status = text
        self.status_md.content = text

    def _say_goal(self, status: str, text: str) -> None:
        self.goal_status = status
        self.goal_md.content = text

    def settings(self) -> PlanSettings:
        """Return the request settings the panel shows; raise ViewerError for bad ones."""
        attempts = float(self.attempts_number.value)
        if attempts != int(attempts):
            raise ViewerError(f"planning attempts {attempts:g} is not a whole number in 1..1000")
        return PlanSettings(
            planner_id=planner_choice(str(self.planner_dropdown.value)),
            attempts=int(attempts),
            planning_time_s=float(self.time_number.value),
            velocity_scaling=float(self.velocity_slider.value),
            acceleration_scaling=float(self.acceleration_slider.value),
        )

    # -- goals --------------------------------------------------------------------------------
    def _on_named_choice(self) -> None:
        label = str(self.named_dropdown.value)
        if label != NO_CHOICE:
            self.pick_named(label)

    def pick_named(self, label: str) -> None:
        """Aim at the named state listed as `label` and show it as the goal ghost."""
        try:
            state = self.states.by_label(label)
        except ViewerError as exc:
            self._say(str(exc))
            return
        with self._lock:
            self._goal_seq += 1
            self._marker_pending = None
            self.goal = GoalState(state.group, dict(state.positions), f"named {label}")
            self._draw_goal = True
        self.goal_ball.visible = False
        self._say_goal("named", f"goal: named state **{label}** of {state.group}")

    def set_marker_goal(self, T_world_goal: Matrix) -> None:
        """Aim at the end-effector pose `T_world_goal` (page frame); IK follows in `tick`."""
        with self._lock:
            # No new epoch: while the marker is dragged, each answer shows on its way to the
            # last pose's, which is asked after the one in flight and so answers last.
            self._marker_pending = np.array(T_world_goal, dtype=float)
            self._marker_world = self._marker_pending
        if self.goal_status != "solving":
            self._say_goal("solving", "goal: solving IK for the marker…")

    def _send_ik(self, now: float) -> None:
        with self._lock:
            T_world_goal = self._marker_pending
            if (T_world_goal is None or self._ik_in_flight or self.T_world_root is None
                    or now - self._last_ik < IK_PERIOD_S):
                return
            self._marker_pending = None
            self._ik_in_flight = True
            self._last_ik = now
            seq = self._goal_seq
        T_root_goal = np.linalg.inv(self.T_world_root) @ T_world_goal
        joints = self.group_joints()
        seed = {j: self.arm.robot.joint_positions.get(j, 0.0) for j in joints}
        try:
            request = ik_request(self.store, self.states.arm_group, self.arm.visuals.end_effector,
                                 T_root_goal, seed)
        except ViewerError as exc:
            self._ik_in_flight = False
            self._say_goal("unreachable", f"goal: {exc}")
            return
        self.ik_requests += 1
        self.link.call("compute_ik", request,
                       lambda response, error: self._on_ik(seq, joints, response, error))

    def _on_ik(self, seq: int, joints: list[str], response: Any, error: str) -> None:
        with self._lock:
            self._ik_in_flight = False
            stale = seq != self._goal_seq
        if stale:
            return  # a named state was picked since: the marker no longer sets the goal
        if response is None:
            self._set_unreachable(f"goal: no IK answer: {error}")
            return
        try:
            solution = ik_solution(response, joints)
        except ViewerError as exc:
            self._set_unreachable(f"goal: {exc}")
            return
        if solution is None:
            code = int(response.error_code.val)
            self._set_unreachable(
                f"goal: **unreachable**: no collision-free IK solution "
                f"({error_name(self.store, code)})")
            return
        with self._lock:
            self.goal = GoalState(self.states.arm_group, solution, "marker")
            self._draw_goal = True
        self._say_goal("reachable", "goal: **reachable**, the ghost shows the IK solution")

    def _set_unreachable(self, text: str) -> None:
        with self._lock:
            self.goal = None
            self._draw_goal = True
        self._say_goal("unreachable", text)

    def group_joints(self) -> list[str]:
        """Return the arm group's moving joints (those of its named states, else the sliders)."""
        for state in self.states.states:
            if state.group == self.states.arm_group:
                return [j for j in state.positions if j in self.tree.joint_names]
        return [j.name for j in self.arm.arm_joints()]

    # -- Plan, Execute, Plan & Execute, Stop --------------------------------------------------
    def _start(self, what: str) -> bool:
        if self._run is not None:
            self._say(f"{what}: {self._run.action} is still running; Stop it first")
            return False
        return True

    def plan(self) -> None:
        """Ask move_group for a plan to the goal (plan_only) and preview it."""
        self._move("plan", plan_only=True)

    def plan_and_execute(self) -> None:
        """Ask move_group to plan to the goal and execute the plan in one goal."""
        self._move("plan & execute", plan_only=False)

    def _move(self, what: str, plan_only: bool) -> None:
        goal = self.goal
        if goal is None:
            self._say(f"{what}: no goal; pick a named state or drag the marker to a reachable"
                      " pose")
            return
        if not self._start(what):
            return
        try:
            message = move_group_goal(self.store, goal.group, goal.positions, self.settings(),
                                      plan_only)
        except ViewerError as exc:
            self._say(f"{what}: {exc}")
            return
        # The run is registered before the status says so: whoever sees the status sees it
        # running.
        run = self._run = GoalRun(self.link.move_action)
        self._say(f"{what}: planning to {goal.source}…")
        self.link.send(self.link.move, message, run,
                       lambda result, error: self._on_moved(run, what, result, error))

    def _finished(self, run: GoalRun) -> None:
        with self._lock:
            if self._run is run:
                self._run = None

    def _on_moved(self, run: GoalRun, what: str, result: Any, error: str) -> None:
        # The answer is shown before the panel is free: whoever sees it free sees the answer.
        try:
            if result is None:
                self._say(f"{what}: {error}")
                return
            code = int(result.error_code.val)
            trajectory = result.planned_trajectory
            if code == SUCCESS and what != "plan":
                self._clear_preview()  # executed: the arm itself now shows where the plan ends
            elif code == SUCCESS or len(trajectory.joint_trajectory.points):
                self._set_preview(trajectory, keep_plan=code == SUCCESS)
            self._say(plan_summary(self.store, code, float(result.planning_time),
                                   trajectory.joint_trajectory, what))
        finally:
            self._finished(run)

    def execute(self) -> None:
        """Run the last plan through `<ns>/execute_trajectory`."""
        if not self._start("execute"):
            return
        if self.planned is None:
            self._say("execute: there is no plan to execute; Plan first")
            return
        try:
            message = execute_goal(self.store, self.planned)
        except ViewerError as exc:
            self._say(f"execute: {exc}")
            return
        run = self._run = GoalRun(self.link.execute_action)
        self._say("execute: running the plan…")
        self.link.send(self.link.execute, message, run,
                       lambda result, error: self._on_executed(run, result, error))

    def _on_executed(self, run: GoalRun, result: Any, error: str) -> None:
        try:
            if result is None:
                self._say(f"execute: {error}")
                return
            code = int(result.error_code.val)
            if code == SUCCESS:
                self._clear_preview()
            self._say(f"execute: {error_name(self.store, code)} ({code})")
        finally:
            self._finished(run)

    def stop(self) -> None:
        """Cancel the goal running on move_action or execute_trajectory."""
        run = self._run
        if run is None:
            self._say("stop: nothing is running")
            return
        if run.cancel_asked:
            # Asked before and no answer since: the server is gone; free the panel.
            self._finished(run)
            self._say(f"stop: {run.action} never answered the cancel; the panel is free")
            return
        run.cancel()
        self._say(f"stop: cancel asked of {run.action}")

    @property
    def running(self) -> bool:
        """Return whether a goal of this panel is in flight."""
        return self._run is not None

    # -- previews -----------------------------------------------------------------------------
    def _set_preview(self, robot_trajectory: Any, keep_plan: bool) -> None:
        try:
            path = path_from_trajectory(robot_trajectory)
        except ViewerError as exc:
            self._say(f"preview: {exc}")
            return
        with self._lock:
            if keep_plan:
                self.planned = robot_trajectory
            self.preview = path
            self._preview_started = time.monotonic()

    def _clear_preview(self) -> None:
        with self._lock:
            self.preview = None
            self._hide_preview = True

    def _on_display(self, msg: Any) -> None:
        try:
            path = path_from_display(msg)
        except ViewerError as exc:
            self.node.get_logger().warning(f"{self.link.name('display_planned_path')}: {exc}")
            return
        with self._lock:
            self.preview = path
            self._preview_started = time.monotonic()

    # -- scene objects ------------------------------------------------------------------------
    def refresh_objects(self) -> None:
        """Ask get_planning_scene for the world objects' geometry (drawn when it answers)."""
        self.link.call("get_planning_scene", geometry_request(self.store), self._on_scene_answer)

    def _on_scene_answer(self, response: Any, error: str) -> None:
        if response is None:
            self.objects_md.content = f"*{error}*"
            return
        self._take_objects(response.scene)

    def _on_monitored_scene(self, msg: Any) -> None:
        if not msg.is_diff:
            self._take_objects(msg)
        elif len(msg.world.collision_objects):
            # A diff names what changed; the full geometry comes from one question.
            self.refresh_objects()

    def _take_objects(self, planning_scene: Any) -> None:
        objects = scene_objects(planning_scene)
        with self._lock:
            self.objects = objects
            self._objects_dirty = True
        if not objects:
            self.objects_md.content = "*no collision objects*"
            return
        rows = ["| object | frame | shapes |", "|---|---|---|"]
        for obj in objects:
            kinds = ", ".join(s.kind for s in obj.shapes) or "none drawn"
            if obj.skipped:
                kinds += f" (+{obj.skipped} not drawn)"
            rows.append(f"| {obj.object_id} | {obj.frame or PLANNING_FRAME} | {kinds} |")
        self.objects_md.content = "\n".join(rows)

    def add_box(self) -> None:
        """Add a box of the panel's size at its position to the arm's planning scene."""
        self._boxes_made += 1
        object_id = f"viewer_box_{self._token}_{self._boxes_made}"
        try:
            box = box_object(self.store, object_id, tuple(self.box_size.value),
                             tuple(self.box_position.value), PLANNING_FRAME)
        except ViewerError as exc:
            self._say(f"add box: {exc}")
            return

        def done(response: Any, error: str) -> None:
            if response is None or not response.success:
                self._say(f"add box: {error or 'apply_planning_scene refused it'}")
                return
            self.added_boxes.append(object_id)
            self._say(f"add box: {object_id} is in the planning scene")
            self.refresh_objects()

        self.link.call("apply_planning_scene", apply_request(self.store, [box]), done)

    def remove_boxes(self) -> None:
        """Remove every box this panel added from the arm's planning scene."""
        ids = list(self.added_boxes)
        if not ids:
            self._say("remove boxes: this panel added none")
            return

        def done(response: Any, error: str) -> None:
            if response is None or not response.success:
                self._say(f"remove boxes: {error or 'apply_planning_scene refused it'}")
                return
            self.added_boxes = [b for b in self.added_boxes if b not in ids]
            self._say(f"remove boxes: removed {', '.join(ids)}")
            self.refresh_objects()

        removals = [remove_object(self.store, i, PLANNING_FRAME) for i in ids]
        self.link.call("apply_planning_scene", apply_request(self.store, removals), done)

    def _draw_objects(self) -> None:
        with self._lock:
            if not self._objects_dirty:
                return
            self._objects_dirty = False
            objects = list(self.objects)
        scene = self.arm.server.scene
        wanted = {o.object_id: o for o in objects}
        for object_id in list(self._drawn_objects):
            signature, handles = self._drawn_objects[object_id]
            obj = wanted.get(object_id)
            if obj is None or obj.signature() != signature:
                for handle in handles:
                    handle.remove()
                del self._drawn_objects[object_id]
        for object_id, obj in wanted.items():
            if object_id in self._drawn_objects:
                continue
            parent = self._object_parent(obj.frame)
            if parent is None:
                continue  # a frame this arm does not have: listed in the table, not drawn
            safe = re.sub(r"[^A-Za-z0-9_-]", "_", object_id)
            handles = [h for i, shape in enumerate(obj.shapes)
                       if (h := add_shape(scene, f"{parent}/object_{safe}_{i}", shape))
                       is not None]
            self._drawn_objects[object_id] = (obj.signature(), handles)

    def _object_parent(self, frame: str) -> str | None:
        if frame in ("", PLANNING_FRAME, self.arm.visuals.root):
            return f"{self.robot_path}/scene_objects"
        if frame in self.arm.visuals.links:
            return f"{self.robot_path}/{frame}"  # a link frame: the object rides on the link
        return None

    # -- SRDF and planners (graph threads) ----------------------------------------------------
    def _on_semantic(self, text: str, source: str) -> None:
        try:
            states = named_states(text, source)
        except ViewerError as exc:
            self.node.get_logger().warning(str(exc))
            return
        self.states = states
        self.named_dropdown.options = [NO_CHOICE, *states.labels()]

    def _on_planners(self, response: Any, error: str) -> None:
        if response is None:
            self.node.get_logger().warning(f"planners not listed: {error}")
            return
        self.planner_dropdown.options = planner_ids(response, self.states.arm_group)

    # -- the viewer's loop --------------------------------------------------------------------
    def tick(self, T_world_root: Matrix) -> None:
        """Send a pending IK request, play the preview, draw the goal and the scene objects."""
        now = time.monotonic()
        self.T_world_root = T_world_root
        self._send_ik(now)
        with self._lock:
            draw_goal, self._draw_goal = self._draw_goal, False
            goal, preview, started = self.goal, self.preview, self._preview_started
            status, marker = self.goal_status, self._marker_world
            hide_preview, self._hide_preview = self._hide_preview, False
        if hide_preview and preview is None:
            self.preview_ghost.hide()
            draw_goal = True  # the goal ghost stood aside for the preview: back it comes
        if draw_goal:
            self._show_goal(goal, status, marker)
        if preview is not None and now - self._preview_drawn >= PREVIEW_PERIOD_S:
            if not self.preview_ghost.visible:
                self.goal_ghost.hide()  # the preview ends at the goal: one ghost there, not two
            self._preview_drawn = now
            self.preview_ghost.show(preview.looped(now - started))
        self._draw_objects()

    def _show_goal(self, goal: GoalState | None, status: str, marker: Matrix | None) -> None:
        if goal is not None and goal.group == self.states.arm_group:
            self.goal_ghost.show(goal.positions)
        else:
            self.goal_ghost.hide()
        if status in ("reachable", "unreachable") and marker is not None:
            self.goal_ball.position = tuple(float(v) for v in marker[:3, 3])
            self.goal_ball.color = REACHABLE_RGB if status == "reachable" else UNREACHABLE_RGB
            self.goal_ball.visible = True
        else:
            self.goal_ball.visible = False

    def remove(self) -> None:
        """Take the panel, its ghosts and drawings off the page, and leave the graph."""
        self.folder.remove()
        self.goal_ghost.remove()
        self.preview_ghost.remove()
        self.goal_ball.remove()
        for _signature, handles in self._drawn_objects.values():
            for handle in handles:
                handle.remove()
        self.link.close()

