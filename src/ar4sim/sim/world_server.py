"""The world server node: Gazebo's place in the graph.

It owns a World and the thread that steps it, and offers (for world `<name>`):

- `/clock` (rosgraph_msgs/msg/Clock): the simulated time, every step (at most once per
  millisecond of wall time, so an unpaced world does not flood the graph), and every 0.1 s of
  wall time while the world is paused;
- `/world/<name>/pose/info` (tf2_msgs/msg/TFMessage): every model's pose in the world frame
  (`<name>` → model name), at `pose_publish_rate_hz` of simulated time (and no faster in wall
  time);
- `/world/<name>/control` (ros_gz_interfaces/srv/ControlWorld): `pause` true/false pauses or
  runs; `step` or `multi_step` N pauses and steps 1 or N steps; `reset.all`, `reset.model_only`
  or `reset.time_only` resets; `run_to_sim_time` runs until that time, then pauses;
- `/world/<name>/create` (ros_gz_interfaces/srv/SpawnEntity): adds the URDF or SDF in `sdf`
  (or the file `sdf_filename`) as `name` at `pose` (in the frame of model `relative_to`, or
  the world's);
- `/world/<name>/remove` (ros_gz_interfaces/srv/DeleteEntity): takes the model `entity.name`
  out (with its controller manager);
- `/world/<name>/set_pose` (ros_gz_interfaces/srv/SetEntityPose): puts the model
  `entity.name` at `pose` (a free model comes to rest there);
- parameter `real_time_factor` (double, ≥ 0; 0 = as fast as possible), dynamic;
- each camera sensor's `sensor_msgs/msg/Image` and `CameraInfo` (see `camera_server`), for the
  world file's models and spawned ones alike.

A spawned robot whose URDF carries the gz_ros2_control plugin gets a controller manager in the
plugin's namespace (see `ros2_control_plugin`), built by `make_manager` (the executable passes
one that gives it its ROS interface); `on_robot` is told of each.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ar4sim.graph.qos import HistoryPolicy, QoSProfile
from ar4sim.sim.camera_server import serve_cameras
from ar4sim.sim.errors import SimError
from ar4sim.sim.pose import Pose
from ar4sim.sim.ros2_control_plugin import (
    MakeManager,
    RobotControl,
    attach_controller_manager,
    detach_controller_manager,
    find_plugin,
)
from ar4sim.sim.scene_service import serve_scene
from ar4sim.sim.sdf import ModelInfo
from ar4sim.sim.world import NS_PER_S, HookStage, StepStatus, World

if TYPE_CHECKING:
    from ar4sim.graph import Context

NODE_NAME = "gz_server"
CLOCK_TOPIC = "/clock"
# Wall time between two /clock messages at least (s): enough for any sim-time node.
SPAWN_QOS = QoSProfile(history=HistoryPolicy.KEEP_ALL)
"""Gazebo answers every spawn request: many arms starting at once must not push one out."""
_MIN_CLOCK_WALL_PERIOD_S = 0.001
# While paused, /clock repeats at this wall period (s).
_IDLE_CLOCK_PERIOD_S = 0.1
_NEVER_NS = 1 << 62
"""A due time no run of steps reaches."""

OnRobot = Callable[[RobotControl], Any]


def control_service(world_name: str) -> str:
    """Return the name of a world's control service."""
    return f"/world/{world_name}/control"


def create_service(world_name: str) -> str:
    """Return the name of a world's spawn service."""
    return f"/world/{world_name}/create"


def remove_service(world_name: str) -> str:
    """Return the name of a world's service that takes models out."""
    return f"/world/{world_name}/remove"


def set_pose_service(world_name: str) -> str:
    """Return the name of a world's service that moves models."""
    return f"/world/{world_name}/set_pose"


def pose_topic(world_name: str) -> str:
    """Return the name of a world's pose topic."""
    return f"/world/{world_name}/pose/info"


class WorldServer:
    """Runs a World and serves it on the graph (see the module docstring for the names)."""

    def __init__(
        self,
        context: Context,
        world: World,
        cli_args: list[str] | None = None,
        on_robot: OnRobot | None = None,
        make_manager: MakeManager | None = None,
        pose_publish_rate_hz: float = 50.0,
    ) -> None:
        from ar4sim.graph import Node
        from ar4sim.msgs import default_store

        self.world = world
        self.store = default_store()
        self.node = Node(context, NODE_NAME, cli_args=cli_args)
        self.logger = self.node.get_logger()
        self.robots: list[RobotControl] = []
        self._on_robot = on_robot
        self._make_manager = make_manager
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        self._last_clock_wall = 0.0
        self._pose_period_ns = max(1, round(NS_PER_S / pose_publish_rate_hz))
        self._next_pose_ns = 0
        self._last_pose_wall = 0.0
        self._run_until_ns: int | None = None
        name = world.name
        self.clock_pub = self.node.create_publisher("rosgraph_msgs/msg/Clock", CLOCK_TOPIC, 10)
        self.pose_pub = self.node.create_publisher("tf2_msgs/msg/TFMessage", pose_topic(name), 10)
        self.node.create_service(
            "ros_gz_interfaces/srv/ControlWorld", control_service(name), self._on_control
        )
        self.node.create_service(
            "ros_gz_interfaces/srv/SpawnEntity",
            create_service(name),
            self._on_create,
            qos_profile=SPAWN_QOS,
        )
        self.node.create_service(
            "ros_gz_interfaces/srv/DeleteEntity", remove_service(name), self._on_remove
        )
        self.node.create_service(
            "ros_gz_interfaces/srv/SetEntityPose", set_pose_service(name), self._on_set_pose
        )
        # Other processes draw the world from this (ar4sim snapshot, record-video).
        self.scene = serve_scene(self.node, world)
        try:
            self.cameras = serve_cameras(self.node, world)
        except SimError:
            self.node.destroy_node()
            raise
        given = self.node.declare_parameter("real_time_factor", float(world.real_time_factor))
        # `-p real_time_factor:=…` on the command line wins over the world file.
        result = self._on_parameters([given])
        if not result.successful:
            self.node.destroy_node()
            raise SimError(f"parameter real_time_factor: {result.reason}")
        self.node.add_on_set_parameters_callback(self._on_parameters)
        self._publish_hook = world.add_hook(
            HookStage.AFTER_STEP, self._after_step, "world server publishers",
            next_due_ns=self._next_due_ns,
        )
        for warning in world.sdf.warnings:
            self.logger.warning(warning)

    # -- running -----------------------------------------------------------------------------
    def start(self, paused: bool = False) -> None:
        """Start stepping in a thread of its own (paused: wait for a control request)."""
        if paused:
            self.world.pause()
        self._publish_clock(force=True)
        # The batch's sends to other processes leave together at its end (`graph/held_sends`).
        self._thread = threading.Thread(
            target=self.world.run, args=(self._stop, self._report,
                                         self.node.context.held_sends.hold),
            name="world", daemon=True,
        )
        self._thread.start()
        self._idle_thread = threading.Thread(target=self._idle_clock, name="world-clock",
                                             daemon=True)
        self._idle_thread.start()

    def _idle_clock(self) -> None:
        """Repeat /clock while the world stands still, so late subscribers learn the time."""
        while not self._stop.wait(_IDLE_CLOCK_PERIOD_S):
            if time.monotonic() - self._last_clock_wall >= _IDLE_CLOCK_PERIOD_S:
                self._publish_clock(force=True)

    def close(self) -> None:
        """Stop the world thread and the node."""
        self._stop.set()
        if self._thread is not None:
            self._thread.join(timeout=5.0)
            self._idle_thread.join(timeout=5.0)
        self.world.remove_hook(self._publish_hook)
        self.cameras.close()
        for robot in self.robots:
            self.world.remove_hook(robot.hook)
            self.world.remove_hook(robot.reset_hook)
        destroy = getattr(self.node, "destroy_node", None)
        if destroy is not None:
            destroy()

    def _report(self, status: StepStatus) -> None:
        for error in status.errors:
            self.logger.error(error)

    # -- publishing (AFTER_STEP hook, in the world thread) ------------------------------------
    def _next_due_ns(self) -> int:
        """Return when the next pose message (or the end of run_to_sim_time) is due."""
        until = self._run_until_ns
        if not self.pose_pub.has_subscribers:  # no one to tell: no reason to stop the run
            return until if until is not None else _NEVER_NS
        return self._next_pose_ns if until is None else min(self._next_pose_ns, until)

    def _after_step(self, world: World) -> None:
        now_ns = world.time_ns
        self._publish_clock()
        if now_ns >= self._next_pose_ns and self.pose_pub.has_subscribers:
            self._next_pose_ns = now_ns + self._pose_period_ns
            wall = time.monotonic()
            # Unpaced, sim time outruns the wall clock: poses at most at their rate of wall
            # time (one that would come sooner is skipped, not held for the next step).
            if wall - self._last_pose_wall >= self._pose_period_ns / NS_PER_S:
                self._last_pose_wall = wall
                self.pose_pub.publish(self.pose_message())
        if self._run_until_ns is not None and now_ns >= self._run_until_ns:
            self._run_until_ns = None
            world.pause()

    def _publish_clock(self, force: bool = False) -> None:
        wall = time.monotonic()
        if not force and wall - self._last_clock_wall < _MIN_CLOCK_WALL_PERIOD_S:
            return
        self._last_clock_wall = wall
        self.clock_pub.publish(self.clock_message())

    def clock_message(self) -> Any:
        """Return the Clock message of the current simulated time."""
        sec, nanosec = divmod(self.world.time_ns, NS_PER_S)
        stamp = self.store.new("builtin_interfaces/msg/Time", sec=sec, nanosec=nanosec)
        return self.store.new("rosgraph_msgs/msg/Clock", clock=stamp)

    def pose_message(self) -> Any:
        """Return a TFMessage with every model's pose in the world frame."""
        store = self.store
        sec, nanosec = divmod(self.world.time_ns, NS_PER_S)
        stamp = store.new("builtin_interfaces/msg/Time", sec=sec, nanosec=nanosec)
        transforms = []
        for info in self.world.models:
            pose = self.world.model_pose(info.name)
            w, x, y, z = pose.quaternion
            transforms.append(store.new(
                "geometry_msgs/msg/TransformStamped",
                header=store.new("std_msgs/msg/Header", stamp=stamp, frame_id=self.world.name),
                child_frame_id=info.name,
                transform=store.new(
                    "geometry_msgs/msg/Transform",
                    translation=store.new("geometry_msgs/msg/Vector3", x=pose.position[0],
                                          y=pose.position[1], z=pose.position[2]),
                    rotation=store.new("geometry_msgs/msg/Quaternion", x=x, y=y, z=z, w=w),
                ),
            ))
        return store.new("tf2_msgs/msg/TFMessage", transforms=transforms)

    # -- services ------------------------------------------------------------------------------
    def _on_control(self, request: Any, response: Any) -> Any:
        control = request.world_control
        world = self.world
        reset = control.reset
        if reset.all or reset.model_only or reset.time_only:
            try:
                world.reset()
            except SimError as exc:
                self.logger.error(f"reset: {exc}")
                response.success = False
                return response
            self._next_pose_ns = 0
        steps = int(control.multi_step) or (1 if control.step else 0)
        if steps:
            world.pause()
            status = world.step(steps)
            self._report(status)
        elif control.run_to_sim_time.sec or control.run_to_sim_time.nanosec:
            target = control.run_to_sim_time.sec * NS_PER_S + control.run_to_sim_time.nanosec
            self._run_until_ns = target
            world.unpause()
        elif control.pause:
            world.pause()
        else:
            world.unpause()
        response.success = True
        return response

    def _on_create(self, request: Any, response: Any) -> Any:
        factory = request.entity_factory
        try:
            if factory.clone_name:
                raise SimError("cloning (clone_name) is not supported; give sdf or sdf_filename")
            pose = _pose_from_msg(factory.pose)
            if factory.relative_to not in ("", "world"):
                pose = self.world.model_pose(factory.relative_to).compose(pose)
            self.spawn(
                text=factory.sdf,
                file=factory.sdf_filename,
                name=factory.name,
                pose=pose,
                allow_renaming=bool(factory.allow_renaming),
            )
            response.success = True
        except SimError as exc:
            self.logger.error(f"cannot create '{factory.name}': {exc}")
            response.success = False
        return response

    def spawn(
        self, text: str = "", file: str = "", name: str = "", pose: Pose | None = None,
        allow_renaming: bool = False,
    ) -> ModelInfo:
        """Add a URDF or SDF model (text or file) to the world; raise SimError saying why not."""
        if bool(text) == bool(file):
            raise SimError("give exactly one of the model's text (sdf) or file (sdf_filename)")
        source = "<string>"
        if file:
            try:
                text = Path(file).read_text(encoding="utf-8")
            except OSError as exc:
                raise SimError(f"cannot read '{file}': {exc.strerror}") from exc
            source = file
        root = _root_tag(text)
        name = name or _model_name(text, root)
        if allow_renaming:
            name = self._free_name(name)
        where = pose or Pose()
        if root == "robot":
            info = self.world.spawn_urdf(name, text, where)
            self._serve_cameras(info)
            config = find_plugin(text)
            if config is not None:
                robot = attach_controller_manager(
                    self.world, info, text, config, self._make_manager
                )
                self.robots.append(robot)
                if self._on_robot is not None:
                    self._on_robot(robot)
        elif root in ("sdf", "model"):
            info = self.world.spawn_sdf(name, text, where, source=source)
            self._serve_cameras(info)
        else:
            raise SimError(
                f"the model's root element is <{root}>; expected <robot> (URDF) or <sdf>/<model>"
            )
        self.logger.info(f"spawned '{info.name}' at {tuple(round(v, 4) for v in where.position)}")
        return info

    def _serve_cameras(self, info: ModelInfo) -> None:
        """Publish a spawned model's cameras; one whose topic is taken takes the model out."""
        try:
            self.cameras.add(info.name, info.cameras)
        except SimError:
            self.world.remove_model(info.name)
            raise

    def _on_remove(self, request: Any, response: Any) -> Any:
        entity = request.entity
        try:
            self.remove(str(entity.name))
            response.success = True
        except SimError as exc:
            self.logger.error(f"cannot remove '{entity.name}': {exc}")
            response.success = False
        return response

    def _on_set_pose(self, request: Any, response: Any) -> Any:
        name = str(request.entity.name)
        try:
            self.world.set_model_pose(name, _pose_from_msg(request.pose))
            response.success = True
        except SimError as exc:
            self.logger.error(f"cannot move '{name}': {exc}")
            response.success = False
        return response

    def remove(self, name: str) -> None:
        """Take model `name` out of the world, its controller manager with it."""
        for robot in [r for r in self.robots if r.model.name == name]:
            detach_controller_manager(self.world, robot)
            self.robots.remove(robot)
        self.cameras.remove(name)
        self.world.remove_model(name)
        self.logger.info(f"removed '{name}'")

    def _free_name(self, name: str) -> str:
        taken = {m.name for m in self.world.models}
        candidate, index = name, 0
        while candidate in taken:
            index += 1
            candidate = f"{name}_{index}"
        return candidate

    # -- parameters ---------------------------------------------------------------------------
    def _on_parameters(self, parameters: list[Any]) -> Any:
        from ar4sim.graph.parameters import SetResult

        for parameter in parameters:
            if parameter.name != "real_time_factor":
                continue
            value = parameter.value
            if isinstance(value, bool) or not isinstance(value, (int, float)) or value < 0:
                return SetResult(False, "real_time_factor must be a number >= 0 "
                                        "(1 = real time, 0 = as fast as possible)")
            self.world.set_real_time_factor(float(value))
        return SetResult(True)


def _root_tag(text: str) -> str:
    import xml.etree.ElementTree as ET

    try:
        return ET.fromstring(text).tag
    except ET.ParseError as exc:
        raise SimError(f"the model is not well-formed XML: {exc}") from exc


def _model_name(text: str, root: str) -> str:
    import xml.etree.ElementTree as ET

    element = ET.fromstring(text)
    if root == "sdf":
        model = element.find("model")
        element = model if model is not None else element
    name = element.get("name", "")
    if not name:
        raise SimError("the model has no name; give one (-name)")
    return name


def _pose_from_msg(msg: Any) -> Pose:
    p, q = msg.position, msg.orientation
    norm = (q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z) ** 0.5
    quaternion = (1.0, 0.0, 0.0, 0.0) if norm == 0 else (q.w / norm, q.x / norm, q.y / norm,
                                                          q.z / norm)
    return Pose((float(p.x), float(p.y), float(p.z)), quaternion)


