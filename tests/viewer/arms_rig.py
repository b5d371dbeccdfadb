"""Two AR4 arms on a graph without the simulator: the real xacro output on a real
robot_state_publisher per namespace, joint states from a stand-in controller that moves the
joints linearly to each follow_joint_trajectory goal, list_controllers, and the world's model
poses, the way the running system offers them.
"""

from __future__ import annotations

import threading
import time
from functools import lru_cache
from pathlib import Path
from typing import Any

import yaml

from ar4sim.description.xacro import process_xacro
from ar4sim.graph import Context, MultiThreadedExecutor, Node, ReentrantCallbackGroup
from ar4sim.graph.action import ActionServer
from ar4sim.nodes.robot_state_publisher.node import RobotStatePublisher
from ar4sim.packages.index import get_package_share_directory

ARM_JOINTS = [f"joint_{i}" for i in range(1, 7)]
GRIPPER_JOINT = "gripper_jaw1_joint"
X_POS = {"/left": -0.5, "/right": 0.5}
WORLD = "default"


@lru_cache(maxsize=4)
def ar4_urdf(namespace: str) -> str:
    """Return ar_gazebo.urdf.xacro expanded as the seed's launch file expands it."""
    path = get_package_share_directory("annin_ar4_description") / "urdf" / "ar_gazebo.urdf.xacro"
    return process_xacro(path, {"ar_model": "mk3", "namespace": namespace,
                                "simulation_controllers": "controllers.yaml"})


class StandInArm:
    """One arm: robot_state_publisher (real) fed by a stand-in controller's joint states."""

    def __init__(self, context: Context, namespace: str, folder: Path,
                 rate_hz: float = 100.0) -> None:
        self.namespace = namespace
        self.store = context.store
        params = folder / f"rsp_{namespace.strip('/')}.yaml"
        params.write_text(yaml.safe_dump({"/**": {"ros__parameters": {
            "robot_description": ar4_urdf(namespace), "publish_frequency": rate_hz}}}))
        self.rsp = RobotStatePublisher(context, [
            "--ros-args", "-r", f"__ns:={namespace}", "-r", "/tf:=tf", "-r",
            "/tf_static:=tf_static", "--params-file", str(params)])
        self.node = Node(context, "controller_manager", namespace=namespace)
        self._lock = threading.RLock()
        self.q = {name: 0.0 for name in (*ARM_JOINTS, GRIPPER_JOINT)}
        self._start = dict(self.q)
        self._target = dict(self.q)
        self._t0 = 0.0
        self._duration = 0.0
        self.goals: list[dict[str, float]] = []
        self.trajectories: list[list[tuple[list[float], float]]] = []
        self.gripper_goals: list[float] = []
        self.joint_pub = self.node.create_publisher("sensor_msgs/msg/JointState",
                                                    "joint_states", 10)
        group = ReentrantCallbackGroup()
        self.servers = [
            ActionServer(self.node, "control_msgs/action/FollowJointTrajectory",
                         "joint_trajectory_controller/follow_joint_trajectory",
                         self._on_trajectory, callback_group=group),
            ActionServer(self.node, "control_msgs/action/GripperCommand",
                         "gripper_controller/gripper_cmd", self._on_gripper,
                         callback_group=group),
        ]
        self.node.create_service("controller_manager_msgs/srv/ListControllers",
                                 "controller_manager/list_controllers", self._on_list)
        self.period_s = 1.0 / rate_hz

    # -- the stand-in controller -------------------------------------------------------------
    def _on_trajectory(self, handle: Any) -> Any:
        trajectory = handle.request.trajectory
        point = trajectory.points[-1]
        duration = point.time_from_start.sec + point.time_from_start.nanosec * 1e-9
        with self._lock:
            self._start = self.positions()
            self._target = dict(self._start)
            self._target.update(zip(trajectory.joint_names, point.positions, strict=True))
            self._t0, self._duration = time.monotonic(), duration
            self.goals.append(dict(zip(trajectory.joint_names, point.positions, strict=True)))
            self.trajectories.append([
                ([float(v) for v in p.positions],
                 p.time_from_start.sec + p.time_from_start.nanosec * 1e-9)
                for p in trajectory.points])
        handle.succeed()
        return self.store.new("control_msgs/action/FollowJointTrajectory_Result", error_code=0)

    def _on_gripper(self, handle: Any) -> Any:
        position = float(handle.request.command.position)
        with self._lock:
            self.gripper_goals.append(position)
            self.q[GRIPPER_JOINT] = position
        handle.succeed()
        return self.store.new("control_msgs/action/GripperCommand_Result", position=position,
                              reached_goal=True)

    def _on_list(self, _request: Any, response: Any) -> Any:
        store = self.store

        def row(name: str, kind: str, joints: list[str]) -> Any:
            return store.new("controller_manager_msgs/msg/ControllerState", name=name,
                             state="active", type=kind,
                             claimed_interfaces=[f"{j}/position" for j in joints])

        response.controller = [
            row("joint_state_broadcaster", "joint_state_broadcaster/JointStateBroadcaster", []),
            row("joint_trajectory_controller",
                "joint_trajectory_controller/JointTrajectoryController", ARM_JOINTS),
            row("gripper_controller", "position_controllers/GripperActionController",
                [GRIPPER_JOINT]),
        ]
        return response

    def positions(self) -> dict[str, float]:
        """Return the joints' positions now (moving linearly to the last goal)."""
        with self._lock:
            if self._duration <= 0:
                fraction = 1.0
            else:
                fraction = min(1.0, (time.monotonic() - self._t0) / self._duration)
            for name, goal in self._target.items():
                if name != GRIPPER_JOINT:
                    self.q[name] = self._start[name] + fraction * (goal - self._start[name])
            return dict(self.q)

    def set_positions(self, q: dict[str, float]) -> None:
        """Put joints at `q` at once (a scripted motion)."""
        with self._lock:
            self.q.update(q)
            self._start = dict(self.q)
            self._target = dict(self.q)

    def publish(self, stamp_ns: int) -> None:
        """Publish one joint state."""
        q = self.positions()
        store = self.store
        sec, nanosec = divmod(stamp_ns, 1_000_000_000)
        self.joint_pub.publish(store.new(
            "sensor_msgs/msg/JointState",
            header=store.new("std_msgs/msg/Header",
                             stamp=store.new("builtin_interfaces/msg/Time", sec=sec,
                                             nanosec=nanosec)),
            name=list(q), position=[float(v) for v in q.values()],
            velocity=[0.0] * len(q), effort=[0.0] * len(q),
        ))


class ArmsRig:
    """Both arms and the world's model poses, published from a thread until `close`."""

    def __init__(self, context: Context, folder: Path, rate_hz: float = 100.0,
                 motion: bool = False) -> None:
        self.context = context
        self.arms = {ns: StandInArm(context, ns, folder, rate_hz) for ns in X_POS}
        self.world = Node(context, "gz_server")
        self.pose_pub = self.world.create_publisher("tf2_msgs/msg/TFMessage",
                                                    f"/world/{WORLD}/pose/info", 10)
        self.executor = MultiThreadedExecutor(num_threads=4)
        for arm in self.arms.values():
            self.executor.add_node(arm.rsp.node)
            self.executor.add_node(arm.node)
        self.executor.add_node(self.world)
        self.rate_hz = rate_hz
        self.motion = motion
        self._stop = threading.Event()
        self._threads = [threading.Thread(target=self.executor.spin, daemon=True),
                         threading.Thread(target=self._publish_loop, daemon=True)]
        for thread in self._threads:
            thread.start()

    def _pose_message(self) -> Any:
        store = self.context.store
        transforms = []
        for ns, x in X_POS.items():
            transforms.append(store.new(
                "geometry_msgs/msg/TransformStamped",
                header=store.new("std_msgs/msg/Header", frame_id=WORLD),
                child_frame_id=f"{ns}_arm",
                transform=store.new(
                    "geometry_msgs/msg/Transform",
                    translation=store.new("geometry_msgs/msg/Vector3", x=x, y=0.0, z=0.0),
                    rotation=store.new("geometry_msgs/msg/Quaternion", w=1.0),
                )))
        return store.new("tf2_msgs/msg/TFMessage", transforms=transforms)

    def _publish_loop(self) -> None:
        import math

        period = 1.0 / self.rate_hz
        t0 = time.monotonic()
        next_pose = 0.0
        while not self._stop.is_set():
            now = time.monotonic()
            stamp_ns = time.time_ns()
            if self.motion:
                for index, arm in enumerate(self.arms.values()):
                    phase = (now - t0) * 2.0 + index * math.pi
                    arm.set_positions({"joint_1": 0.6 * math.sin(phase),
                                       "joint_2": 0.3 * math.sin(phase * 0.7)})
            for arm in self.arms.values():
                arm.publish(stamp_ns)
            if now >= next_pose:
                next_pose = now + 0.1
                self.pose_pub.publish(self._pose_message())
            self._stop.wait(max(0.0, period - (time.monotonic() - now)))

    def close(self) -> None:
        """Stop publishing and the nodes."""
        self._stop.set()
        self.executor.shutdown()
        for thread in self._threads:
            thread.join(timeout=5)
        for arm in self.arms.values():
            arm.rsp.node.destroy_node()
            arm.node.destroy_node()
        self.world.destroy_node()
