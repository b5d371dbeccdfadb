"""Motion planning of one arm beside the other, through its move_group, as a user asks for it.

The shipped `annin_ar4_multi_arm gazebo.launch.py` and then `moveit.launch.py` (a move_group
per arm), each a launch of its own on a graph of the bench's own (a free loopback port, a
random ROS domain), the world at its own real-time factor. The bench is the client, in another
process. First it poses /right through /right/move_action so that its forearm reaches across
towards /left: direct joint-space paths of /left that swing towards +x pass through it. Where
/left serves apply_planning_scene, a box goes on the table between the arms (else `"box":
false`: planning sees the two arms only).

Goals (random, from `seed`): joint goals uniform within the URDF limits, kept only where a
local PlanningScene of /left with /right where it stands finds them collision-free; pose goals
(the tip's pose, a 1 mm sphere and 0.01 rad about each axis) from FK of such states. Each goes
to /left/move_action with `plan_only: true`, one at a time. Per plan: the planning_time the
move_group reports (`plan_ms_*`) and the client's round trip beside it (`round_trip_ms_*`);
`path_length_ratio` is the planned path's joint-space length over the straight distance from
start to goal, median. `ik_ms_p50`: /left/compute_ik for each pose goal (round trip, seeded
at home, avoiding collisions). Then a few joint goals are planned AND executed
(`plan_only: false`) while a thread polls the world's scene service and runs mj_collision on
a local copy of its model: `collisions_on_execution` counts the executions during which any
body of one arm touched a body of the other (the box lives in /left's planning scene only,
not in the world, so it cannot be touched there);
`contact_samples` the polls that saw such a contact, of `scene_polls`.

BENCH_PLANNING_SCALE (default 1) scales the goal counts (200 joint, 100 pose, 20 executed);
BENCH_PLANNING_SEED (default 12) picks the goals. Prints one JSON line.
"""

from __future__ import annotations

import json
import math
import os
import random
import statistics
import tempfile
import threading
import time
from collections.abc import Sequence
from typing import Any

import numpy as np

from ar4sim.description.srdf import parse_srdf
from ar4sim.description.urdf import parse_urdf
from ar4sim.description.xacro import process_xacro
from ar4sim.graph import ActionClient, Context, MultiThreadedExecutor, Node
from ar4sim.packages.index import get_package_share_directory
from ar4sim.planning.kinematics import GroupKinematics
from ar4sim.planning.scene import PlanningScene
from ar4sim.sim.pose import Pose
from startup import isolate_graph  # siblings; `python bench/planning.py` puts bench/ first
from system_rig import Launch

SCALE = float(os.environ.get("BENCH_PLANNING_SCALE", "1"))
SEED = int(os.environ.get("BENCH_PLANNING_SEED", "12"))
JOINT_GOALS = max(1, round(200 * SCALE))
POSE_GOALS = max(1, round(100 * SCALE))
EXECUTED = max(1, round(20 * SCALE))
GROUP = "ar_manipulator"
JOINTS = [f"joint_{i}" for i in range(1, 7)]
HOME = [0.0] * 6
# /right turned to face /left (joint_1 +90°), shoulder forward and elbow back: a low, long
# reach over the table towards the other arm, across the middle between the two bases.
RIGHT_POSE = [math.pi / 2, 0.9, -1.0, 0.0, 0.0, 0.0]
RIGHT_IN_LEFT = Pose((1.0, 0.0, 0.0))
"""/right's base in /left's frame: the launch spawns them at x = -0.5 and +0.5."""
BOX_SIZE = (0.08, 0.3, 0.2)
BOX_AT = Pose((0.5, 0.25, 0.1))
"""The box, in /left's frame: on the table between the bases, beside /right's reach."""
STRAIGHT_CHECKS = 40
"""States checked along each straight start-goal move for `straight_path_blocked`."""
POLL_PERIOD_S = 0.005
"""Pause between scene polls during executions, so that polling does not load the world."""
READY_LINE = "You can start planning now!"
SUCCESS = 1
READY_TIMEOUT_S = 90.0


def descriptions() -> tuple[str, str]:
    """Return the URDF and SRDF text moveit.launch.py hands each move_group (its defaults)."""
    share = get_package_share_directory
    urdf = process_xacro(share("annin_ar4_description") / "urdf" / "ar.urdf.xacro",
                         {"ar_model": "mk3", "tf_prefix": "", "include_gripper": "True"})
    srdf = process_xacro(share("annin_ar4_moveit_config") / "srdf" / "ar.srdf.xacro",
                         {"name": "mk3", "tf_prefix": "", "include_gripper": "True"})
    return urdf, srdf


def local_scene(urdf: str, srdf: str, right: Sequence[float]) -> PlanningScene:
    """Return /left's scene in its own frame with /right standing at `right`."""
    scene = PlanningScene(urdf, srdf, GROUP)
    scene.add_robot("right_arm", urdf, RIGHT_IN_LEFT, dict(zip(JOINTS, right, strict=True)))
    return scene


def sample_goals(scene: PlanningScene, count: int, rng: random.Random) -> tuple[list[list[float]],
                                                                                  int]:
    """Return `count` collision-free joint states, uniform within the bounds, and the draws."""
    goals: list[list[float]] = []
    draws = 0
    while len(goals) < count:
        draws += 1
        q = [rng.uniform(b.lower, b.upper) for b in scene.bounds]
        if scene.is_state_valid(q).valid:
            goals.append(q)
    return goals, draws


def tip_pose(kinematics: GroupKinematics, q: Sequence[float]) -> tuple[list[float], list[float]]:
    """Return the tip's position and quaternion (x y z w) at `q`, in /left's frame."""
    import mujoco

    t = kinematics.link_pose(q)
    wxyz = np.zeros(4)
    mujoco.mju_mat2Quat(wxyz, np.ascontiguousarray(t[:3, :3]).ravel())
    return [float(v) for v in t[:3, 3]], [float(wxyz[1]), float(wxyz[2]), float(wxyz[3]),
                                          float(wxyz[0])]


def percentile(values: Sequence[float], fraction: float) -> float:
    """Return the `fraction` quantile of `values` (nearest rank)."""
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, max(0, math.ceil(fraction * len(ordered)) - 1))]


class Client:
    """The bench's graph node: move_action of each arm, compute_ik, scene services."""

    def __init__(self, context: Context) -> None:
        self.node = Node(context, "planning_bench")
        self.store = context.store
        self.context = context
        self.executor = MultiThreadedExecutor(num_threads=4)
        self.executor.add_node(self.node)
        threading.Thread(target=self.executor.spin, daemon=True).start()
        self.move = {ns: ActionClient(self.node, "moveit_msgs/action/MoveGroup",
                                      f"{ns}/move_action") for ns in ("/left", "/right")}
        self.ik = self.node.create_client("moveit_msgs/srv/GetPositionIK", "/left/compute_ik")

    def wait(self) -> None:
        """Return once both move_actions and compute_ik are served; raise after 30 s each."""
        for ns, client in self.move.items():
            if not client.wait_for_server(30.0):
                raise RuntimeError(f"no {ns}/move_action")
        if not self.ik.wait_for_service(timeout_s=30.0):
            raise RuntimeError("no /left/compute_ik")

    def serves(self, name: str) -> bool:
        """Return whether service `name` is on the graph now."""
        return name in self.context.graph.services()

    def joint_goal(self, q: Sequence[float]) -> Any:
        """Return Constraints holding every joint at `q` within 1e-3 rad."""
        return self.store.new("moveit_msgs/msg/Constraints", joint_constraints=[
            self.store.new("moveit_msgs/msg/JointConstraint", joint_name=j, position=p,
                           tolerance_above=1e-3, tolerance_below=1e-3, weight=1.0)
            for j, p in zip(JOINTS, q, strict=True)])

    def pose_goal(self, link: str, position: Sequence[float], xyzw: Sequence[float]) -> Any:
        """Return Constraints putting `link` within 1 mm and 0.01 rad of a pose in `world`."""
        new = self.store.new
        header = new("std_msgs/msg/Header", frame_id="world")
        sphere = new("shape_msgs/msg/SolidPrimitive", type=2, dimensions=[1e-3])
        centre = new("geometry_msgs/msg/Pose")
        centre.position.x, centre.position.y, centre.position.z = position
        centre.orientation.w = 1.0
        region = new("moveit_msgs/msg/BoundingVolume", primitives=[sphere],
                     primitive_poses=[centre])
        where = new("moveit_msgs/msg/PositionConstraint", header=header, link_name=link,
                    constraint_region=region, weight=1.0)
        turn = new("moveit_msgs/msg/OrientationConstraint", header=header, link_name=link,
                   absolute_x_axis_tolerance=0.01, absolute_y_axis_tolerance=0.01,
                   absolute_z_axis_tolerance=0.01, weight=1.0)
        (turn.orientation.x, turn.orientation.y, turn.orientation.z,
         turn.orientation.w) = xyzw
        return new("moveit_msgs/msg/Constraints", position_constraints=[where],
                   orientation_constraints=[turn])

    def send(self, ns: str, goal: Any, plan_only: bool,
             start: Sequence[float] | None = None) -> tuple[Any, float]:
        """Send one MoveGroup goal (from `start`, else the arm's state); return result, trip s."""
        request = self.store.new(
            "moveit_msgs/msg/MotionPlanRequest", group_name=GROUP, goal_constraints=[goal],
            num_planning_attempts=1, allowed_planning_time=5.0,
            max_velocity_scaling_factor=1.0, max_acceleration_scaling_factor=1.0)
        if start is not None:
            request.start_state = self.store.new(
                "moveit_msgs/msg/RobotState", is_diff=True, joint_state=self.store.new(
                    "sensor_msgs/msg/JointState", name=JOINTS, position=list(start)))
        options = self.store.new("moveit_msgs/msg/PlanningOptions", plan_only=plan_only)
        message = self.store.new("moveit_msgs/action/MoveGroup_Goal", request=request,
                                 planning_options=options)
        sent_at = time.perf_counter()
        response = self.move[ns].send_goal(message, timeout_s=60.0)
        return response.result, time.perf_counter() - sent_at

    def compute_ik(self, position: Sequence[float], xyzw: Sequence[float]) -> tuple[int, float]:
        """Ask /left/compute_ik for the tip at a pose; return the error code and round trip."""
        new = self.store.new
        target = new("geometry_msgs/msg/PoseStamped")
        target.header.frame_id = "world"
        target.pose.position.x, target.pose.position.y, target.pose.position.z = position
        (target.pose.orientation.x, target.pose.orientation.y, target.pose.orientation.z,
         target.pose.orientation.w) = xyzw
        seed = new("moveit_msgs/msg/RobotState", is_diff=True, joint_state=new(
            "sensor_msgs/msg/JointState", name=JOINTS, position=HOME))
        ik_request = new("moveit_msgs/msg/PositionIKRequest", group_name=GROUP,
                         avoid_collisions=True, pose_stamped=target, robot_state=seed)
        ik_request.timeout.sec = 1
        start = time.perf_counter()
        response = self.ik.call(self.ik.new_request(ik_request=ik_request), timeout_s=20.0)
        return int(response.error_code.val), time.perf_counter() - start

    def add_box(self) -> bool:
        """Put the box into /left's planning scene; return whether it was applied."""
        new = self.store.new
        box = new("moveit_msgs/msg/CollisionObject", id="bench_box", operation=0)
        box.header.frame_id = "world"
        box.primitives = [new("shape_msgs/msg/SolidPrimitive", type=1, dimensions=list(BOX_SIZE))]
        pose = new("geometry_msgs/msg/Pose")
        pose.position.x, pose.position.y, pose.position.z = BOX_AT.position
        pose.orientation.w = 1.0
        box.primitive_poses = [pose]
        scene = new("moveit_msgs/msg/PlanningScene", is_diff=True)
        scene.world.collision_objects = [box]
        client = self.node.create_client("moveit_msgs/srv/ApplyPlanningScene",
                                         "/left/apply_planning_scene")
        try:
            if not client.wait_for_service(timeout_s=5.0):
                return False
            return bool(client.call(client.new_request(scene=scene), timeout_s=10.0).success)
        finally:
            self.node.destroy_client(client)

    def close(self) -> None:
        """Stop spinning the bench's node."""
        self.executor.shutdown()


def trajectory_of(result: Any) -> list[list[float]]:
    """Return the planned positions of JOINTS, point by point."""
    trajectory = result.planned_trajectory.joint_trajectory
    order = [list(trajectory.joint_names).index(j) for j in JOINTS]
    return [[float(p.positions[i]) for i in order] for p in trajectory.points]


def path_ratio(points: list[list[float]]) -> float | None:
    """Return the path's joint-space length over its straight distance (None: no distance)."""
    a = np.asarray(points)
    straight = float(np.linalg.norm(a[-1] - a[0]))
    if straight < 1e-3:
        return None
    return float(np.sum(np.linalg.norm(np.diff(a, axis=0), axis=1))) / straight


class ContactWatch:
    """Polls the world's scene and counts contacts between bodies of different models."""

    def __init__(self, node: Any, models: Sequence[str]) -> None:
        from ar4sim.viewer.remote_world import RemoteWorld

        self.world = RemoteWorld(node, "default")
        self.models = tuple(models)
        self.polls = self.samples = 0
        self.pairs: set[tuple[str, str]] = set()
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None

    def _model_of(self, model: Any, geom: int) -> str:
        import mujoco

        body = int(model.geom_bodyid[geom])
        name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, body) or ""
        return name.split("/", 1)[0]

    def poll(self) -> int:
        """Fetch the world once; return how many contacts join two watched models."""
        import mujoco

        self.world.refresh(timeout_s=2.0)
        model, data = self.world.model, self.world.data
        mujoco.mj_fwdPosition(model, data)  # kinematics and mj_collision on the local copy
        found = 0
        for contact in data.contact[: data.ncon]:
            a, b = self._model_of(model, contact.geom1), self._model_of(model, contact.geom2)
            if a != b and a in self.models and b in self.models:
                found += 1
                self.pairs.add((min(a, b), max(a, b)))
        return found

    def _run(self) -> None:
        while not self._stop.is_set():
            self.polls += 1
            if self.poll():
                self.samples += 1
            self._stop.wait(POLL_PERIOD_S)

    def __enter__(self) -> ContactWatch:
        self._stop.clear()
        self._thread = threading.Thread(target=self._run, daemon=True)
        self._thread.start()
        return self

    def __exit__(self, *_exc: object) -> None:
        self._stop.set()
        if self._thread is not None:
            self._thread.join(5.0)


def wait_for_move_groups(launch: Launch, count: int) -> None:
    """Wait until `count` move_groups printed that planning may start."""
    deadline = time.monotonic() + READY_TIMEOUT_S
    while sum(READY_LINE in line for line in list(launch.output.lines)) < count:
        if time.monotonic() > deadline or launch.proc.poll() is not None:
            raise RuntimeError("move_groups not ready:\n" + "".join(launch.output.lines[-40:]))
        time.sleep(0.1)


def measure(client: Client, launch: Launch) -> dict[str, Any]:
    rng = random.Random(SEED)
    urdf, srdf = descriptions()
    kinematics = GroupKinematics(parse_urdf(urdf), parse_srdf(srdf), GROUP)
    # Pose /right first, then draw goals against where it really stands.
    posed, _ = client.send("/right", client.joint_goal(RIGHT_POSE), plan_only=False)
    if posed.error_code.val != SUCCESS:
        raise RuntimeError(f"/right could not be posed: {posed.error_code.val}")
    right = trajectory_of(posed)[-1]
    box = client.serves("/left/apply_planning_scene") and client.add_box()
    scene = local_scene(urdf, srdf, right)
    if box:
        from ar4sim.planning.objects import CollisionObject, Shape

        scene.add_object(CollisionObject("bench_box", (Shape.box(*BOX_SIZE),), BOX_AT), "world")
    joint_goals, draws = sample_goals(scene, JOINT_GOALS, rng)
    pose_states, _ = sample_goals(scene, POSE_GOALS, rng)
    poses = [tip_pose(kinematics, q) for q in pose_states]

    plan_ms: list[float] = []
    trip_ms: list[float] = []
    ratios: list[float] = []
    solved = blocked = 0
    codes: dict[str, int] = {}

    def plan(goal: Any, start: Sequence[float], target: Sequence[float]) -> None:
        nonlocal solved, blocked
        # A straight joint-space move there, as the local scene sees it: does /right block it?
        a, b = np.asarray(start), np.asarray(target)
        blocked += not all(scene.is_state_valid(list(a + t * (b - a))).valid
                           for t in np.linspace(0.0, 1.0, STRAIGHT_CHECKS))
        result, trip = client.send("/left", goal, plan_only=True, start=start)
        code = int(result.error_code.val)
        codes[str(code)] = codes.get(str(code), 0) + 1
        if code != SUCCESS:
            return
        solved += 1
        plan_ms.append(float(result.planning_time) * 1e3)
        trip_ms.append(trip * 1e3)
        ratio = path_ratio(trajectory_of(result))
        if ratio is not None:
            ratios.append(ratio)

    # Each plan starts where the previous goal was (a random start), not at home: random
    # pairs of states are what crosses /right's reach.
    previous = list(HOME)
    for q in joint_goals:
        plan(client.joint_goal(q), previous, q)
        previous = q
    for q, (position, xyzw) in zip(pose_states, poses, strict=True):
        plan(client.pose_goal(kinematics.tip_link, position, xyzw), previous, q)
        previous = q
    ik_ms: list[float] = []
    ik_found = 0
    for position, xyzw in poses:
        code, trip = client.compute_ik(position, xyzw)
        ik_ms.append(trip * 1e3)
        ik_found += code == SUCCESS

    watch = ContactWatch(client.node, ["left_arm", "right_arm", "bench_box"])
    watch.poll()  # the model once, before the clock matters
    touched = executed_ok = 0
    with watch:
        for q in joint_goals[:EXECUTED]:
            before = watch.samples
            result, _ = client.send("/left", client.joint_goal(q), plan_only=False)
            executed_ok += int(result.error_code.val) == SUCCESS
            touched += watch.samples > before
    total = len(joint_goals) + len(poses)
    return {
        "solved_fraction": round(solved / total, 4),
        "plan_ms_p50": round(statistics.median(plan_ms), 1),
        "plan_ms_p95": round(percentile(plan_ms, 0.95), 1),
        "round_trip_ms_p50": round(statistics.median(trip_ms), 1),
        "round_trip_ms_p95": round(percentile(trip_ms, 0.95), 1),
        "ik_ms_p50": round(statistics.median(ik_ms), 1),
        "ik_found_fraction": round(ik_found / len(poses), 4),
        "path_length_ratio": round(statistics.median(ratios), 3),
        "collisions_on_execution": touched,
        "executed": EXECUTED, "executed_ok": executed_ok,
        "contact_samples": watch.samples, "scene_polls": watch.polls,
        "contact_pairs": sorted("-".join(p) for p in watch.pairs),
        "straight_path_blocked": blocked,
        "goals": {"joint": len(joint_goals), "pose": len(poses)},
        "valid_draw_fraction": round(len(joint_goals) / draws, 3),
        "error_codes": codes, "seed": SEED, "box": bool(box),
        "right_pose": [round(v, 3) for v in right],
    }


def main() -> None:
    isolate_graph()
    logs = tempfile.TemporaryDirectory(prefix="ar4sim-planning-bench-")
    os.environ["AR4SIM_LOG_DIR"] = logs.name
    context = Context()
    client = Client(context)
    try:
        # The world at its own real-time factor: executions last what they would for a user,
        # and the contact polls see each of them at many points.
        with Launch(["annin_ar4_multi_arm", "gazebo.launch.py"], real_time_factor=None) as world:
            world.wait_ready(READY_TIMEOUT_S)
            with Launch(["annin_ar4_multi_arm", "moveit.launch.py"],
                        real_time_factor=None) as moveit:
                wait_for_move_groups(moveit, 2)
                client.wait()
                result = measure(client, moveit)
    finally:
        client.close()
        context.close()
        logs.cleanup()
    print(json.dumps(result))


if __name__ == "__main__":
    main()
