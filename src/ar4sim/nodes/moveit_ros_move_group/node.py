"""The `move_group` node: MoveIt's planning, kinematics and execution interfaces for one arm.

Run per arm namespace (`__ns:=/left`). It reads its parameters as moveit.launch.py passes them
(robot_description, robot_description_semantic, robot_description_kinematics.*,
robot_description_planning.*, ompl.*, trajectory_execution.*, moveit_simple_controller_manager.*),
its arm's `joint_states`, and every other arm of the running world straight from the world's
scene service, so that plans of this arm avoid the other arms at their current state.

The other arms live in the scene as robots (`PlanningScene.add_robot`), never as world
collision objects: no client operation on collision objects (REMOVE with an empty id, a full
scene, `planning_scene_world`) can touch them.

Offered (relative names): actions `move_action`, `execute_trajectory`; services
`plan_kinematic_path`, `compute_ik`, `compute_fk`, `compute_cartesian_path`,
`check_state_validity`, `query_planner_interface`, `get_planner_params`, `set_planner_params`,
`clear_octomap`, `get_planning_scene`, `apply_planning_scene`; topics `display_planned_path`
(after every successful plan and every non-empty Cartesian path), `monitored_planning_scene`;
subscriptions `joint_states`, `trajectory_execution_event`, `collision_object`,
`attached_collision_object`, `planning_scene`, `planning_scene_world` (scene_interface.py).
Plan-only failures answer FAILURE (99999) as upstream, or the pipeline's own code with
parameter `report_specific_error_codes`.
"""

from __future__ import annotations

import logging
import threading
import time
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from ar4sim.nodes.moveit_ros_move_group.conversions import (
    ConversionError,
    cartesian_request_from_msg,
    joint_positions,
    matrix_pose_msg,
    merged_state,
    plan_request_from_msg,
    pose_from_msg,
    robot_state_msg,
    robot_trajectory_msg,
    trajectory_points,
)
from ar4sim.nodes.moveit_ros_move_group.error_codes import ErrorCode, error_code_msg
from ar4sim.nodes.moveit_ros_move_group.execution import ArmExecutor, PathWatch, Trajectory
from ar4sim.nodes.moveit_ros_move_group.parameters import (
    MoveGroupConfigError,
    MoveGroupParameters,
    read_parameters,
)
from ar4sim.nodes.moveit_ros_move_group.scene_interface import (
    SceneHooks,
    SceneInterface,
    publish_hz,
)
from ar4sim.nodes.moveit_ros_move_group.world_feed import (
    SceneWorld,
    WorldFeed,
    WorldView,
    own_model_name,
)
from ar4sim.planning.cartesian import CartesianPlanner
from ar4sim.planning.errors import PlanningError
from ar4sim.planning.pipeline import MotionPlanner, PlanResult
from ar4sim.planning.planner_config import PlannerConfigError

if TYPE_CHECKING:
    from ar4sim.graph import Context, ServerGoalHandle
    from ar4sim.nodes.registry import RunContext

NODE_NAME = "move_group"
GROUP = "ar_manipulator"
MOVE_GROUP = "moveit_msgs/action/MoveGroup"
EXECUTE_TRAJECTORY = "moveit_msgs/action/ExecuteTrajectory"
STATE_WAIT_S = 1.0
FIRST_WORLD_WAIT_S = 5.0
PATH_RESOLUTION_RAD = 0.05
# Replanning after an environment change; MoveIt's default when `replan_attempts` ≤ 0.
DEFAULT_REPLAN_ATTEMPTS = 5
RETRY_ON = (ErrorCode.PLANNING_FAILED, ErrorCode.INVALID_MOTION_PLAN,
            ErrorCode.UNABLE_TO_AQUIRE_SENSOR_DATA)
# The world object id MoveIt keeps an octomap under (PlanningScene::OCTOMAP_NS).
OCTOMAP_ID = "<octomap>"
COLLISION_OBJECT_REMOVE = 1


class MoveGroupError(Exception):
    """move_group cannot start: its parameters or descriptions cannot plan."""


class SceneWatch(PathWatch):
    """Execution monitoring against the other arms, on a frozen copy of the scene's checker.

    It checks the joints the trajectory moves (the arm's, or the gripper's), as they come from
    the executor: sorted by name. Joints the scene does not plan are left unchecked.
    """

    def __init__(self, move_group: MoveGroup, joint_names: Sequence[str]) -> None:
        self.move_group = move_group
        arm_joints = set(move_group.scene.positions())
        self.group_joints = tuple(j for j in joint_names if j in arm_joints)
        with move_group.scene_lock:
            self.checker = move_group.scene.validity_checker(self.group_joints)
        self._order = sorted(joint_names)
        self._seen = move_group.world.latest
        self._version = move_group.scene_interface.version

    def changed(self) -> bool:
        """Return True when the other arms moved or the scene's geometry changed since last time."""
        version = self.move_group.scene_interface.version
        if version != self._version:
            # Objects came, went or moved: re-check against a fresh copy of the scene.
            with self.move_group.scene_lock:
                self.checker = self.move_group.scene.validity_checker(self.group_joints)
            self._version = version
            return True
        latest = self.move_group.world.latest
        if latest is self._seen:
            return False
        before = {a.robot_id: a.positions for a in self._seen}
        self._seen = latest
        return any(before.get(a.robot_id) != a.positions for a in latest)

    def remaining_valid(self, remaining: Sequence[Sequence[float]]) -> bool:
        """Return whether `remaining` (joints sorted by name) is valid with the arms as they are."""
        from ar4sim.planning.execution import remaining_path_valid

        if not self.group_joints:
            return True
        for arm in self._seen:
            self.checker.set_joint_positions(
                {f"{arm.robot_id}/{k}": v for k, v in arm.positions.items()})
        index = [self._order.index(j) for j in self.group_joints]
        rows = [[row[i] for i in index] for row in remaining]
        return bool(remaining_path_valid(self.checker, rows, PATH_RESOLUTION_RAD))


class MoveGroup:
    """move_group of one arm on the graph."""

    def __init__(self, context: Context, cli_args: list[str] | None = None) -> None:
        from ar4sim.graph import MultiThreadedExecutor, Node, ReentrantCallbackGroup

        node = Node(context, NODE_NAME, cli_args=cli_args, allow_undeclared_parameters=True,
                    automatically_declare_parameters_from_overrides=True)
        self.node = node
        self.log = node.get_logger()
        self.store = context.store
        try:
            flat = {n: node.get_parameter(n).value for n in node.parameter_store.names()}
            self.params = read_parameters(flat)
            self._build_planning(self.params, flat)
            scene_hz = publish_hz(flat)
        except (PlanningError, MoveGroupConfigError) as exc:
            node.destroy_node()
            raise MoveGroupError(str(exc)) from exc
        except BaseException:
            node.destroy_node()
            raise
        self.scene_lock = threading.Lock()
        self.kinematics_lock = threading.Lock()
        # set_planner_params reads, changes and swaps the planner configs: one at a time.
        self.planner_params_lock = threading.Lock()
        self._current: dict[str, float] = {}
        self._state_seen = threading.Event()
        self.scene_world = SceneWorld(self.scene, self.urdf, self.log)
        group = ReentrantCallbackGroup()
        node.create_subscription("sensor_msgs/msg/JointState", "joint_states",
                                 self._on_joint_states, 10, callback_group=group)
        node.create_subscription("std_msgs/msg/String", "trajectory_execution_event",
                                 self._on_execution_event, 10, callback_group=group)
        self.display_pub = node.create_publisher(
            "moveit_msgs/msg/DisplayTrajectory", "display_planned_path", 10)
        self.executor_arm = ArmExecutor(node, self.params.controllers,
                                        self._execution_settings(), self.current_positions)
        self._serve(group)
        self.scene_interface = SceneInterface(
            self.scene, self.scene_lock, self.store, self.log,
            SceneHooks(self._known_state, self.scene.set_positions), self.urdf.name)
        self.world = WorldFeed(node, own_model_name(node.get_namespace()),
                               self.scene.group_joints, self._on_world,
                               mesh_dir=self.scene_interface.mesh_dir)
        for pipeline in self.params.unavailable_pipelines:
            self.log.warning(f"planning pipeline '{pipeline}' is configured but not available "
                             f"here; requests for it are refused (plan with 'ompl')")
        self.scene_interface.offer(node, group, scene_hz)
        self.executor = MultiThreadedExecutor(num_threads=8)
        self.executor.add_node(node)

    # -- construction -------------------------------------------------------------------------

    def _build_planning(self, params: MoveGroupParameters, flat: Mapping[str, Any]) -> None:
        from ar4sim.description.srdf import parse_srdf
        from ar4sim.description.urdf import parse_urdf
        from ar4sim.planning.kinematics import GroupKinematics, IkSettings
        from ar4sim.planning.planner_config import from_parameters
        from ar4sim.planning.scene import PlanningScene
        from ar4sim.planning.time_parameterization import (
            TimeOptimalParameterization,
            TotgSettings,
            motion_limits,
        )

        self.urdf = parse_urdf(params.robot_description, "<robot_description>")
        self.srdf = parse_srdf(params.robot_description_semantic,
                               "<robot_description_semantic>")
        self.scene = PlanningScene(self.urdf, self.srdf, GROUP, joint_limits=params.joint_limits)
        self.kinematics = GroupKinematics(
            self.urdf, self.srdf, GROUP,
            IkSettings.from_parameters(params.kinematics, GROUP, "robot_description_kinematics"))
        timing = TimeOptimalParameterization(
            motion_limits(self.urdf, self.scene.group_joints, params.joint_limits,
                          "robot_description_planning.joint_limits"), TotgSettings())
        self.planners = from_parameters(flat, namespace=params.default_planning_pipeline)
        self.planner = MotionPlanner(self.scene, self.kinematics, timing, self.planners)
        self.cartesian = CartesianPlanner(self.planner, self.kinematics, timing)
        self.joints = tuple(self.scene.positions())
        # Every other group the OMPL config plans (the gripper) gets a planner of its own over
        # the same scene, as RViz's group choice needs.
        self.group_planners: dict[str, MotionPlanner] = {GROUP: self.planner}
        for group in sorted(set(self.planners.groups) & set(self.srdf.groups) - {GROUP}):
            try:
                view = self.scene.group_view(group)
                settings = (IkSettings.from_parameters(params.kinematics, group,
                                                       "robot_description_kinematics")
                            if group in params.kinematics else IkSettings())
                group_timing = TimeOptimalParameterization(
                    motion_limits(self.urdf, view.group_joints, params.joint_limits,
                                  "robot_description_planning.joint_limits"), TotgSettings())
                self.group_planners[group] = MotionPlanner(
                    view, GroupKinematics(self.urdf, self.srdf, group, settings), group_timing,
                    self.planners)
            except PlanningError as exc:
                self.log.warning(f"group '{group}' cannot be planned: {exc}")

    def _execution_settings(self) -> Any:
        from ar4sim.planning.execution import ExecutionSettings

        e = self.params.execution
        return ExecutionSettings(
            allowed_execution_duration_scaling=e.allowed_execution_duration_scaling,
            allowed_goal_duration_margin=e.allowed_goal_duration_margin,
            allowed_start_tolerance=e.allowed_start_tolerance,
            execution_duration_monitoring=e.execution_duration_monitoring)

    def _serve(self, group: Any) -> None:
        from ar4sim.graph import ActionServer, CancelResponse

        node = self.node

        def accept_cancel(_handle: Any) -> CancelResponse:
            return CancelResponse.ACCEPT

        self.move_server = ActionServer(node, MOVE_GROUP, "move_action", self._on_move,
                                        callback_group=group, cancel_callback=accept_cancel)
        self.execute_server = ActionServer(node, EXECUTE_TRAJECTORY, "execute_trajectory",
                                           self._on_execute, callback_group=group,
                                           cancel_callback=accept_cancel)
        services = {
            "plan_kinematic_path": ("moveit_msgs/srv/GetMotionPlan", self._srv_plan),
            "compute_ik": ("moveit_msgs/srv/GetPositionIK", self._srv_ik),
            "compute_fk": ("moveit_msgs/srv/GetPositionFK", self._srv_fk),
            "compute_cartesian_path": ("moveit_msgs/srv/GetCartesianPath",
                                       self._srv_cartesian),
            "check_state_validity": ("moveit_msgs/srv/GetStateValidity", self._srv_validity),
            "query_planner_interface": ("moveit_msgs/srv/QueryPlannerInterfaces",
                                        self._srv_planners),
            "get_planner_params": ("moveit_msgs/srv/GetPlannerParams", self._srv_get_params),
            "set_planner_params": ("moveit_msgs/srv/SetPlannerParams", self._srv_set_params),
            "clear_octomap": ("std_srvs/srv/Empty", self._srv_clear_octomap),
        }
        for name, (srv_type, callback) in services.items():
            if not _known_service(self.store, srv_type):
                # The message store lacks the interface: serve the rest rather than nothing.
                self.log.warning(f"{name} not offered: {srv_type} is not in the message store")
                continue
            node.create_service(srv_type, name, callback, callback_group=group)

    def start(self, first_world_wait_s: float = FIRST_WORLD_WAIT_S) -> None:
        """Take the other arms from the world once (waiting a little for it), then keep polling."""
        deadline = time.monotonic() + first_world_wait_s
        while not self.world.poll_once() and time.monotonic() < deadline:
            time.sleep(0.2)
        if not self.world.found_own_arm:
            self.log.warning(
                f"this arm (model '{self.world.own_model}') is not in a running world; planning "
                "sees no other arm and no world model until it appears")
        elif not self.world.latest:
            self.log.info("no other arm in the world: planning around this arm's own links and "
                          f"{len(self.world.latest_models)} world model links")
        self.world.start()

    def close(self) -> None:
        """Stop polling the world and leave the graph."""
        self.world.stop()
        self.executor.shutdown()
        self.node.destroy_node()
        self.scene_interface.close()

    # -- state --------------------------------------------------------------------------------

    def current_positions(self) -> dict[str, float]:
        """Return the arm's last joint state (every known joint)."""
        return dict(self._current)

    def _wait_for_state(self) -> dict[str, float]:
        if not self._state_seen.wait(STATE_WAIT_S):
            self.log.warning("no joint state received within 1 s; planning from the default state")
            return self.scene.positions()
        return {**self.scene.positions(), **self._current}

    def _on_joint_states(self, msg: Any) -> None:
        try:
            listed = joint_positions(msg)
        except ConversionError as exc:
            self.log.warning(f"joint_states ignored: {exc}")
            return
        known = {k: v for k, v in listed.items() if k in self.joints}
        self._current = {**self._current, **known}
        self._state_seen.set()
        # Planning holds the scene; it plans from its request's start anyway, so skip this one.
        if self.scene_lock.acquire(blocking=False):
            try:
                self.scene.set_positions(known)
            finally:
                self.scene_lock.release()

    def _on_world(self, view: WorldView) -> bool:
        if not self.scene_lock.acquire(blocking=False):
            return False  # planning holds the scene: the next poll, 10 ms later, offers it again
        try:
            if self.scene_world.take(view):
                self.scene_interface.world_models_changed()
        finally:
            self.scene_lock.release()
        return True

    def _on_execution_event(self, msg: Any) -> None:
        if str(msg.data) == "stop":
            self.executor_arm.stop()
        else:
            self.log.warning(f"unknown trajectory_execution_event {str(msg.data)!r}")

    # -- planning -----------------------------------------------------------------------------

    def _plan(self, request: Any, start: Mapping[str, float]) -> PlanResult:
        try:
            plan_request = plan_request_from_msg(request, start)
        except ConversionError as exc:
            return PlanResult(ErrorCode.PLANNING_FAILED, str(exc), (), (), dict(start), 0.0,
                              str(request.planner_id))
        planner = self.group_planners.get(plan_request.group, self.planner)
        with self.scene_lock:
            result = planner.plan(plan_request)
        if result.error_code != ErrorCode.SUCCESS:
            self.log.error(f"planning failed ({result.error_code}): {result.message}")
        else:
            self._publish_display(result)
        return result

    def _publish_display(self, result: PlanResult) -> None:
        store = self.store
        self.display_pub.publish(store.new(
            "moveit_msgs/msg/DisplayTrajectory", model_id=self.urdf.name,
            trajectory=[robot_trajectory_msg(store, result)],
            trajectory_start=robot_state_msg(store, result.start)))

    def _reported(self, result: PlanResult) -> int:
        """Return the code a plan-only answer carries: FAILURE for every failure, as upstream."""
        if result.error_code == ErrorCode.SUCCESS or self.params.report_specific_error_codes:
            return int(result.error_code)
        return int(ErrorCode.FAILURE)

    def _srv_plan(self, request: Any, response: Any) -> Any:
        req = request.motion_plan_request
        base = self._wait_for_state() if req.start_state.is_diff else self._known_state()
        try:
            start = merged_state(base, req.start_state, self.joints)
        except ConversionError as exc:
            start = base
            self.log.warning(f"start_state ignored: {exc}")
        result = self._plan(req, start)
        out = response.motion_plan_response
        out.group_name = str(req.group_name)
        out.planning_time = float(result.planning_time_s)
        out.error_code = error_code_msg(self.store, self._reported(result))
        if result.points:
            out.trajectory_start = robot_state_msg(self.store, result.start)
            out.trajectory = robot_trajectory_msg(self.store, result)
        return response

    def _known_state(self) -> dict[str, float]:
        return {**self.scene.positions(), **self._current}

    # -- move_action --------------------------------------------------------------------------

    def _feedback(self, handle: ServerGoalHandle, state: str) -> None:
        handle.publish_feedback(self.store.new(f"{MOVE_GROUP}_Feedback", state=state))

    def _on_move(self, handle: ServerGoalHandle) -> Any:
        goal = handle.request
        request, options = goal.request, goal.planning_options
        result = self.store.new(f"{MOVE_GROUP}_Result")
        self._feedback(handle, "PLANNING")
        current = self._wait_for_state()
        if options.plan_only or not self.params.allow_trajectory_execution:
            if not options.plan_only:
                self.log.warning("trajectory execution is not allowed: planning only")
            try:
                start = merged_state(current, request.start_state, self.joints)
            except ConversionError as exc:
                self.log.warning(f"start_state ignored: {exc}")
                start = current
            plan = self._plan(request, start)
            code = self._reported(plan)
            result.planning_time = float(plan.planning_time_s)
            self._fill_plan(result, plan)
        else:
            if len(request.start_state.joint_state.name):
                self.log.warning("move_action plans from the current state; start_state ignored")
            code = self._plan_and_execute(handle, request, options, result)
        self._finish(handle, result, code)
        self._feedback(handle, "IDLE")
        return result

    def _finish(self, handle: ServerGoalHandle, result: Any, code: int) -> None:
        """Put `code` in the result and end the goal: succeeded, canceled (if asked) or aborted."""
        result.error_code = error_code_msg(self.store, code)
        if code == ErrorCode.SUCCESS:
            handle.succeed()
        elif code == ErrorCode.PREEMPTED and handle.is_cancel_requested:
            handle.canceled()
        else:
            handle.abort()

    def _fill_plan(self, result: Any, plan: PlanResult) -> None:
        if plan.points:
            result.trajectory_start = robot_state_msg(self.store, plan.start)
            result.planned_trajectory = robot_trajectory_msg(self.store, plan)

    def _plan_and_execute(self, handle: ServerGoalHandle, request: Any, options: Any,
                          result: Any) -> int:
        attempts = 1
        if options.replan:
            attempts = int(options.replan_attempts) if options.replan_attempts > 0 \
                else DEFAULT_REPLAN_ATTEMPTS
        code: int = int(ErrorCode.FAILURE)
        for attempt in range(attempts):
            if handle.is_cancel_requested:
                return int(ErrorCode.PREEMPTED)
            plan = self._plan(request, self._known_state())
            code = int(plan.error_code)
            result.planning_time = float(plan.planning_time_s)
            if handle.is_cancel_requested:
                return int(ErrorCode.PREEMPTED)
            if code != ErrorCode.SUCCESS:
                if code in RETRY_ON and attempt + 1 < attempts:
                    continue
                return code
            self._fill_plan(result, plan)
            self._feedback(handle, "MONITOR")
            code, message = self.executor_arm.execute(
                self._trajectory(plan), lambda: handle.is_cancel_requested,
                SceneWatch(self, plan.joint_names))
            self.log.info(f"execution: {message}")
            if code != ErrorCode.MOTION_PLAN_INVALIDATED_BY_ENVIRONMENT_CHANGE:
                return code
            if attempt + 1 < attempts:
                time.sleep(max(0.0, float(options.replan_delay)))
        return code

    @staticmethod
    def _trajectory(plan: PlanResult) -> Trajectory:
        return Trajectory(tuple(plan.joint_names),
                          tuple(tuple(p.positions) for p in plan.points),
                          tuple(p.time_from_start_s for p in plan.points))

    # -- execute_trajectory -------------------------------------------------------------------

    def _on_execute(self, handle: ServerGoalHandle) -> Any:
        result = self.store.new(f"{EXECUTE_TRAJECTORY}_Result")
        if not self.params.allow_trajectory_execution:
            code, message = int(ErrorCode.CONTROL_FAILED), "trajectory execution is not allowed"
        else:
            try:
                names, rows, times = trajectory_points(handle.request.trajectory.joint_trajectory)
            except ConversionError as exc:
                code, message = int(ErrorCode.CONTROL_FAILED), str(exc)
            else:
                trajectory = Trajectory(names, tuple(tuple(r) for r in rows), tuple(times))
                handle.publish_feedback(
                    self.store.new(f"{EXECUTE_TRAJECTORY}_Feedback", state="MONITOR"))
                code, message = self.executor_arm.execute(
                    trajectory, lambda: handle.is_cancel_requested, SceneWatch(self, names))
        handle.publish_feedback(self.store.new(f"{EXECUTE_TRAJECTORY}_Feedback", state=message))
        self._finish(handle, result, code)
        return result

    # -- kinematics ---------------------------------------------------------------------------

    def _request_state(self, robot_state: Any) -> dict[str, float]:
        try:
            return merged_state(self._known_state(), robot_state, self.joints)
        except ConversionError as exc:
            self.log.warning(f"robot_state ignored: {exc}")
            return self._known_state()

    def _frame_matrix(self, frame: str, q: Sequence[float]) -> np.ndarray | None:
        """Return T_world_frame of `frame` (world or an arm link at `q`), None if unknown."""
        if frame in ("", self.scene.frame):
            return np.eye(4)
        if frame in self.kinematics.links:
            with self.kinematics_lock:
                return np.asarray(self.kinematics.link_pose(q, frame))
        return None

    def _srv_ik(self, request: Any, response: Any) -> Any:
        from ar4sim.planning.kinematics import pose_matrix

        ik = request.ik_request
        state = self._request_state(ik.robot_state)
        response.solution = robot_state_msg(self.store, state)
        if str(ik.group_name) != self.kinematics.group:
            response.error_code = error_code_msg(self.store, ErrorCode.INVALID_GROUP_NAME)
            return response
        poses = list(ik.pose_stamped_vector)
        links = [str(n) for n in ik.ik_link_names]
        pose_stamped = poses[0] if len(poses) == 1 else ik.pose_stamped
        if len(poses) > 1 or (links and len(links) != max(len(poses), 1)):
            response.error_code = error_code_msg(self.store, ErrorCode.INVALID_LINK_NAME)
            return response
        link = str(ik.ik_link_name) or (links[0] if links else self.kinematics.tip_link)
        seed = [state[j] for j in self.scene.group_joints]
        t_frame = self._frame_matrix(str(pose_stamped.header.frame_id), seed)
        if t_frame is None:
            response.error_code = error_code_msg(self.store, ErrorCode.FRAME_TRANSFORM_FAILURE)
            return response
        target = t_frame @ pose_matrix(pose_from_msg(pose_stamped.pose))
        timeout = float(ik.timeout.sec) or None  # MoveIt reads whole seconds only
        validity = None
        if ik.avoid_collisions:
            with self.scene_lock:
                checker = self.scene.validity_checker()

            def validity(q: Sequence[float]) -> bool:
                return bool(checker.check(q).valid)

        with self.kinematics_lock:
            found = self.kinematics.solve_ik(target, link=link, seed=seed, timeout_s=timeout,
                                             validity=validity)
        if not found.found:
            response.error_code = error_code_msg(self.store, ErrorCode.NO_IK_SOLUTION)
            return response
        state.update(zip(self.scene.group_joints, found.positions, strict=True))
        response.solution = robot_state_msg(self.store, state)
        response.error_code = error_code_msg(self.store, ErrorCode.SUCCESS)
        return response

    def _srv_fk(self, request: Any, response: Any) -> Any:
        state = self._request_state(request.robot_state)
        q = [state[j] for j in self.scene.group_joints]
        names = [str(n) for n in request.fk_link_names]
        t_out = self._frame_matrix(str(request.header.frame_id), q)
        frame = str(request.header.frame_id) or self.scene.frame
        code = ErrorCode.SUCCESS if names and t_out is not None else ErrorCode.INVALID_LINK_NAME
        if t_out is None:
            code, t_out, frame = ErrorCode.FRAME_TRANSFORM_FAILURE, np.eye(4), self.scene.frame
        stamp = self.node.get_clock().now().to_msg()
        poses, found = [], []
        for name in names:
            if name not in self.kinematics.links:
                code = ErrorCode.INVALID_LINK_NAME
                continue
            with self.kinematics_lock:
                t = np.linalg.inv(t_out) @ np.asarray(self.kinematics.link_pose(q, name))
            poses.append(self.store.new(
                "geometry_msgs/msg/PoseStamped",
                header=self.store.new("std_msgs/msg/Header", stamp=stamp, frame_id=frame),
                pose=matrix_pose_msg(self.store, t)))
            found.append(name)
        response.pose_stamped = poses
        response.fk_link_names = found
        response.error_code = error_code_msg(self.store, code)
        return response

    def _srv_validity(self, request: Any, response: Any) -> Any:
        state = self._request_state(request.robot_state)
        q = [state[j] for j in self.scene.group_joints]
        with self.scene_lock:
            validity = self.scene.is_state_valid(q)
        contacts = []
        for c in validity.contacts:
            contacts.append(self.store.new(
                "moveit_msgs/msg/ContactInformation",
                header=self.store.new("std_msgs/msg/Header", frame_id=self.scene.frame),
                position=self.store.new("geometry_msgs/msg/Point", x=c.position[0],
                                        y=c.position[1], z=c.position[2]),
                depth=float(c.depth_m), contact_body_1=c.first, contact_body_2=c.second))
        response.valid = bool(validity.valid)
        response.contacts = contacts
        return response

    def _srv_cartesian(self, request: Any, response: Any) -> Any:
        state = self._request_state(request.start_state)
        response.start_state = robot_state_msg(self.store, state)
        try:
            cartesian = cartesian_request_from_msg(request, state)
        except ConversionError as exc:
            self.log.error(f"compute_cartesian_path: {exc}")
            response.error_code = error_code_msg(self.store, ErrorCode.FAILURE)
            return response
        link = cartesian.link or self.kinematics.tip_link
        reference = "link" if cartesian.frame_id == link else "global"
        self.log.info(
            f"Attempting to follow {len(cartesian.waypoints)} waypoints for link '{link}' using "
            f"a step of {cartesian.max_step_m:g} m and jump threshold "
            f"{cartesian.jump_threshold:g} (in {reference} reference frame)")
        if cartesian.jump_threshold > 0.0:
            # Deprecated in Jazzy and ignored by its move_group; the branch-flip guard of
            # planning/cartesian.py stands in for it.
            self.log.warning("jump_threshold is deprecated and not applied")
        with self.scene_lock:
            result = self.cartesian.compute(cartesian)
        response.fraction = float(result.fraction)
        response.error_code = error_code_msg(self.store, result.error_code)
        if not result.success:
            self.log.error(f"compute_cartesian_path failed ({result.error_code}): "
                           f"{result.message}")
            return response
        response.start_state = robot_state_msg(self.store, result.path.start)
        if result.path.points:
            response.solution = robot_trajectory_msg(self.store, result.path)
            self._publish_display(result.path)
        self.log.info(f"Computed Cartesian path with {len(result.path.points)} points "
                      f"(followed {100.0 * result.fraction:g}% of requested trajectory)")
        return response

    def _srv_planners(self, _request: Any, response: Any) -> Any:
        response.planner_interfaces = [self.store.new(
            "moveit_msgs/msg/PlannerInterfaceDescription", name="OMPL",
            pipeline_id=self.params.default_planning_pipeline,
            planner_ids=list(self.planner.planners.planner_ids()))]
        return response

    def _known_pipeline(self, pipeline_id: str) -> bool:
        if pipeline_id in ("", self.params.default_planning_pipeline):
            return True
        self.log.error(f"Pipeline '{pipeline_id}' does not exist; valid: "
                       f"'{self.params.default_planning_pipeline}' (or '')")
        return False

    def _srv_get_params(self, request: Any, response: Any) -> Any:
        if not self._known_pipeline(str(request.pipeline_id)):
            return response  # as MoveIt: empty params
        params = self.planner.planners.planner_params(str(request.planner_config),
                                                      str(request.group))
        keys = sorted(params)  # MoveIt answers from a std::map
        response.params = self.store.new("moveit_msgs/msg/PlannerParams", keys=keys,
                                         values=[params[k] for k in keys])
        return response

    def _srv_set_params(self, request: Any, response: Any) -> Any:
        keys = [str(k) for k in request.params.keys]
        values = [str(v) for v in request.params.values]
        if len(keys) != len(values):
            self.log.error("Number of parameter names does not match the number of parameters "
                           f"({len(keys)} keys, {len(values)} values)")
            return response
        if not self._known_pipeline(str(request.pipeline_id)):
            return response
        config, group = str(request.planner_config), str(request.group)
        with self.planner_params_lock:
            try:
                updated = self.planner.planners.with_planner_params(
                    config, group, dict(zip(keys, values, strict=True)),
                    replace=bool(request.replace))
                for planner in self.group_planners.values():
                    planner.set_planners(updated)
            except PlannerConfigError as exc:
                # A value OMPL cannot take is refused here rather than failing later plans.
                self.log.error(f"{exc}; the config is unchanged")
                return response
            self.planners = updated
        name = f"{group}[{config}]" if group else config
        self.log.info(f"planner config {name} set: "
                      + ", ".join(f"{k}={v}" for k, v in zip(keys, values, strict=True)))
        return response

    def _srv_clear_octomap(self, _request: Any, response: Any) -> Any:
        # No octomap monitor runs here (no sensors); an octomap could only be a world object
        # under MoveIt's reserved id, removed the way MoveIt's clearOctomap removes it.
        with self.scene_lock:
            held = OCTOMAP_ID in self.scene.objects()
        if held:
            self.scene_interface.apply_collision_object(self.store.new(
                "moveit_msgs/msg/CollisionObject", id=OCTOMAP_ID,
                operation=COLLISION_OBJECT_REMOVE))
            self.log.info("octomap cleared")
        else:
            self.log.info("clear_octomap: the planning scene holds no octomap")
        return response


def _known_service(store: Any, srv_type: str) -> bool:
    from ar4sim.msgs.errors import UnknownTypeError

    try:
        store.service(srv_type)
    except UnknownTypeError:
        return False
    return True


def main(run: RunContext) -> int:
    """Run move_group until shutdown; return 1 when it cannot start."""
    from ar4sim.graph import GraphError

    try:
        move_group = MoveGroup(run.graph, cli_args=run.argv)
    except (MoveGroupError, GraphError) as exc:
        logging.getLogger("ar4sim.move_group").error(str(exc))
        return 1
    spin = threading.Thread(target=move_group.executor.spin, name="move_group executor",
                            daemon=True)
    spin.start()
    try:
        move_group.start()
        move_group.log.info("You can start planning now!")
        run.ready.set()
        run.shutdown.wait()
    finally:
        move_group.close()
    return 0

