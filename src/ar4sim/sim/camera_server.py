"""The world's cameras on the graph: `sensor_msgs/Image` and `CameraInfo`, rendered by MuJoCo.

Each camera publishes its image on its `topic` and its CameraInfo beside it, stamped in
simulated time, at its `update_rate` of simulated time. The world's stepping thread only takes
a copy of the joint state when a camera is due *and* someone listens (an AFTER_STEP hook that
says when it is next due, so the world still steps in runs); a render thread of its own, with
its own OpenGL contexts, draws the copy and publishes. A camera that nobody listens to costs a
comparison per run of steps. When drawing is slower than the cameras' rate, a camera's newer
picture replaces the one still waiting: the world is never held back, pictures are skipped.
A world that runs faster than real time gets a camera's pictures at most at its rate of wall
time too (a picture due sooner is skipped), as the world server does with poses: an unpaced
world would otherwise spend the machine on pictures no one can take in.
"""

from __future__ import annotations

import copy
import math
import threading
import time
from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from ar4sim.graph.qos import QoSProfile
from ar4sim.sim.cameras import DEPTH_CAMERA, CameraError, CameraSensor, check_unique
from ar4sim.sim.render import OffscreenRenderer, RenderError
from ar4sim.sim.world import NS_PER_S, HookStage, World

if TYPE_CHECKING:
    import mujoco

    from ar4sim.graph import Node, Publisher

#: Images go out reliably, keeping few: a late reader wants the newest picture, not a backlog.
IMAGE_QOS = QoSProfile(depth=2)
#: The shadow map's side (pixels) at most: MuJoCo's default 4096 costs a software renderer
#: some 25 times the rest of a 640×480 picture; 1024 keeps shadows at a small cost.
MAX_SHADOW_PX = 1024
#: Multisampling of the sensors' pictures: none. MuJoCo's default 4× costs a software renderer
#: two to five times the picture (measured, Mesa llvmpipe), for edges a camera blurs anyway.
SENSOR_SAMPLES = 0
_NEVER_NS = 1 << 62


def depth_from_buffer(buffer: NDArray[np.float32], near_m: float, far_m: float
                      ) -> NDArray[np.float32]:
    """Return metres along the optical axis from OpenGL depth-buffer values in [0, 1].

    Nothing drawn (the buffer's 1, the far plane) reads +inf, as REP 117 asks of a point out
    of range.
    """
    d = buffer.astype(np.float64)
    metres = near_m / (1.0 - d * (1.0 - near_m / far_m))
    metres[d >= 1.0] = math.inf
    metres[metres >= far_m * (1 - 1e-6)] = math.inf
    return metres.astype(np.float32)


class SensorRenderer(OffscreenRenderer):
    """Draws one camera sensor's picture (RGB, or depth in metres) with its own clip planes."""

    def __init__(self, model: mujoco.MjModel, sensor: CameraSensor,
                 backend: str | None = None) -> None:
        import mujoco

        super().__init__(model, sensor.width, sensor.height, backend)
        self.sensor = sensor
        self.camera_id = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, sensor.camera)
        if self.camera_id < 0:
            raise RenderError(f"camera sensor '{sensor.name}' has no MuJoCo camera "
                              f"'{sensor.camera}' in the model")
        self._mjv = mujoco.MjvCamera()
        self._mjv.type = mujoco.mjtCamera.mjCAMERA_FIXED
        self._mjv.fixedcamid = self.camera_id
        self.depth = sensor.kind == DEPTH_CAMERA
        if self.depth:
            # Depth sees geometry only: no shadow pass, no sky drawn at some far distance.
            self._scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = 0
            self._scene.flags[mujoco.mjtRndFlag.mjRND_SKYBOX] = 0
            self._depth = np.empty((sensor.height, sensor.width), dtype=np.float32)
        half_height = sensor.near_m * math.tan(math.radians(sensor.fovy_deg) / 2)
        self._frustum = (sensor.near_m, sensor.far_m, half_height)

    def close(self) -> None:
        """Free the OpenGL context; MuJoCo's objects go in it, not in another one current."""
        gl = getattr(self, "_gl", None)
        if gl is not None:
            gl.make_current()
        super().close()

    def render_sensor(self, data: mujoco.MjData) -> NDArray[Any]:
        """Return the sensor's picture of `data`: (h, w, 3) uint8, or (h, w) float32 metres."""
        import mujoco

        self._gl.make_current()
        mujoco.mjv_updateScene(self.model, data, self._option, self._perturb, self._mjv,
                               mujoco.mjtCatBit.mjCAT_ALL, self._scene)
        near, far, half = self._frustum
        # MuJoCo clips every camera at the model's znear/zfar: the sensor's own planes go in.
        for eye in self._scene.camera:
            eye.frustum_near, eye.frustum_far = near, far
            eye.frustum_top, eye.frustum_bottom, eye.frustum_center = half, -half, 0.0
        mujoco.mjr_render(self._viewport, self._scene, self._context)
        if self.depth:
            mujoco.mjr_readPixels(None, self._depth, self._viewport, self._context)
            return np.flipud(depth_from_buffer(self._depth, near, far))
        mujoco.mjr_readPixels(self._pixels, None, self._viewport, self._context)
        return np.flipud(self._pixels).copy()


def render_model(model: mujoco.MjModel) -> mujoco.MjModel:
    """Return a copy of a world's model to draw sensors from (smaller shadow map, no MSAA)."""
    own = copy.copy(model)
    own.vis.quality.shadowsize = min(int(own.vis.quality.shadowsize), MAX_SHADOW_PX)
    own.vis.quality.offsamples = SENSOR_SAMPLES
    return own


def image_pixels(picture: NDArray[Any], encoding: str) -> tuple[NDArray[np.uint8], int]:
    """Return a picture's bytes in `encoding` (rgb8, bgr8, mono8, 32FC1) and its row step."""
    if encoding == "32FC1":
        pixels = np.ascontiguousarray(picture, dtype="<f4")
        return pixels.view(np.uint8).reshape(-1), pixels.shape[1] * 4
    if encoding == "bgr8":
        picture = picture[:, :, ::-1]
    elif encoding == "mono8":
        # ITU-R BT.601 luma, as image converters turn RGB into grey.
        grey = picture.astype(np.float32) @ np.array([0.299, 0.587, 0.114], dtype=np.float32)
        picture = np.clip(np.rint(grey), 0, 255).astype(np.uint8)[:, :, None]
    pixels = np.ascontiguousarray(picture, dtype=np.uint8)
    return pixels.reshape(-1), pixels.shape[1] * pixels.shape[2]


@dataclass
class _State:
    """What a picture is drawn from: the model of its generation and its joint state."""

    generation: int
    model: Any
    time_ns: int
    qpos: NDArray[np.float64]
    mocap_pos: NDArray[np.float64]
    mocap_quat: NDArray[np.float64]


@dataclass
class _Camera:
    sensor: CameraSensor
    model_name: str
    image_pub: Publisher
    info_pub: Publisher
    next_ns: int = 0
    wall_due_s: float = -math.inf
    """The wall time (monotonic s) the next picture is due at, at the camera's rate."""


@dataclass
class CameraStats:
    """What the cameras did: pictures drawn, replaced before being drawn, failures."""

    rendered: int = 0
    skipped: int = 0
    infos: int = 0
    errors: list[str] = field(default_factory=list)


class CameraServer:
    """Publishes the pictures of a world's camera sensors on a node (see the module docstring)."""

    def __init__(self, node: Node, world: World, backend: str | None = None) -> None:
        self.node = node
        self.world = world
        self.store = node.context.store
        self.stats = CameraStats()
        self._backend = backend
        self._cameras: tuple[_Camera, ...] = ()
        self._next_due_ns = _NEVER_NS
        self._pending: dict[str, tuple[_Camera, _State, bool, bool]] = {}
        self._wake = threading.Condition()
        self._stop = False
        self._thread: threading.Thread | None = None
        self._hook = world.add_hook(HookStage.AFTER_STEP, self._after_step, "cameras",
                                    next_due_ns=lambda: self._next_due_ns)
        self._reset_hook = world.add_hook(HookStage.RESET, self._after_reset, "cameras reset")

    @property
    def sensors(self) -> list[CameraSensor]:
        """Return the cameras served, in the order they were added."""
        return [c.sensor for c in self._cameras]

    # -- which cameras ---------------------------------------------------------------------
    def add(self, model_name: str, sensors: Iterable[CameraSensor]) -> None:
        """Serve the cameras of model `model_name`; raise CameraError for a topic taken."""
        new = list(sensors)
        if not new:
            return
        check_unique([c.sensor for c in self._cameras] + new)
        cameras = [
            _Camera(s, model_name,
                    self.node.create_publisher("sensor_msgs/msg/Image", s.topic, IMAGE_QOS),
                    self.node.create_publisher("sensor_msgs/msg/CameraInfo", s.info_topic,
                                               IMAGE_QOS),
                    next_ns=self._due_after(self.world.time_ns - 1, s))
            for s in new
        ]
        with self.world.lock:
            self._cameras = (*self._cameras, *cameras)
            self._next_due_ns = min(c.next_ns for c in self._cameras)
        for camera in cameras:
            s = camera.sensor
            self.node.get_logger().info(
                f"camera '{s.name}' {s.width}x{s.height} at {s.update_rate_hz:g} Hz on {s.topic}")
        if self._thread is None:
            self._thread = threading.Thread(target=self._render_loop, name="cameras",
                                            daemon=True)
            self._thread.start()

    def remove(self, model_name: str) -> None:
        """Stop serving the cameras of model `model_name`."""
        with self.world.lock:
            gone = [c for c in self._cameras if c.model_name == model_name]
            self._cameras = tuple(c for c in self._cameras if c.model_name != model_name)
            self._next_due_ns = min((c.next_ns for c in self._cameras), default=_NEVER_NS)
        with self._wake:
            for camera in gone:
                self._pending.pop(camera.sensor.camera, None)
        for camera in gone:
            camera.image_pub.destroy()
            camera.info_pub.destroy()

    @staticmethod
    def _due_after(now_ns: int, sensor: CameraSensor) -> int:
        # Pictures come at whole multiples of the period, as a sensor started at t = 0 takes them.
        period = sensor.period_ns
        return (max(now_ns, -1) // period + 1) * period

    # -- world thread ------------------------------------------------------------------------
    def _after_step(self, world: World) -> None:
        now = world.time_ns
        if now < self._next_due_ns:
            return
        state: _State | None = None
        for camera in self._cameras:
            if now < camera.next_ns:
                continue
            camera.next_ns = self._due_after(now, camera.sensor)
            image = camera.image_pub.has_subscribers
            info = camera.info_pub.has_subscribers
            if not (image or info):
                continue
            # At most the rate in wall time as well; a picture up to half a period early still
            # goes, so that a world at real time, stepping with some jitter, loses none.
            wall, period_s = time.monotonic(), camera.sensor.period_ns / NS_PER_S
            if wall < camera.wall_due_s - period_s / 2:
                self.stats.skipped += 1
                continue
            camera.wall_due_s = max(wall, camera.wall_due_s) + period_s
            if state is None:
                data = world.data
                state = _State(world.generation, world.model, now, data.qpos.copy(),
                               data.mocap_pos.copy(), data.mocap_quat.copy())
            with self._wake:
                if camera.sensor.camera in self._pending:
                    self.stats.skipped += 1
                self._pending[camera.sensor.camera] = (camera, state, image, info)
                self._wake.notify()
        self._next_due_ns = min((c.next_ns for c in self._cameras), default=_NEVER_NS)

    def _after_reset(self, world: World) -> None:
        for camera in self._cameras:
            camera.next_ns = 0
        self._next_due_ns = 0 if self._cameras else _NEVER_NS

    # -- render thread -------------------------------------------------------------------------
    def _render_loop(self) -> None:
        import mujoco

        generation = -1
        model: Any = None
        data: Any = None
        renderers: dict[str, SensorRenderer] = {}
        failed: set[str] = set()
        try:
            while True:
                with self._wake:
                    while not self._pending and not self._stop:
                        self._wake.wait()
                    if self._stop:
                        return
                    work, self._pending = list(self._pending.values()), {}
                for camera, state, image, info in work:
                    if state.generation != generation:
                        # A spawn made a new model: its meshes and cameras need new contexts.
                        for renderer in renderers.values():
                            renderer.close()
                        renderers.clear()
                        failed.clear()
                        generation = state.generation
                        model = render_model(state.model)
                        data = mujoco.MjData(model)
                    stamp = self._stamp(state.time_ns)
                    if info:
                        camera.info_pub.publish(self.camera_info(camera.sensor, stamp))
                        self.stats.infos += 1
                    if not image or camera.sensor.camera in failed:
                        continue
                    data.qpos[:] = state.qpos
                    data.mocap_pos[:] = state.mocap_pos
                    data.mocap_quat[:] = state.mocap_quat
                    mujoco.mj_kinematics(model, data)
                    mujoco.mj_comPos(model, data)
                    mujoco.mj_camlight(model, data)
                    try:
                        if camera.sensor.camera not in renderers:
                            renderers[camera.sensor.camera] = SensorRenderer(
                                model, camera.sensor, self._backend)
                        picture = renderers[camera.sensor.camera].render_sensor(data)
                    except RenderError as exc:
                        # Said once; the world and the other cameras go on.
                        failed.add(camera.sensor.camera)
                        self.stats.errors.append(str(exc))
                        self.node.get_logger().error(
                            f"camera '{camera.sensor.name}' cannot render: {exc}")
                        continue
                    camera.image_pub.publish(self.image(camera.sensor, stamp, picture))
                    self.stats.rendered += 1
        finally:
            for renderer in renderers.values():
                renderer.close()

    # -- messages ---------------------------------------------------------------------------
    def _stamp(self, time_ns: int) -> Any:
        sec, nanosec = divmod(time_ns, NS_PER_S)
        return self.store.new("builtin_interfaces/msg/Time", sec=sec, nanosec=nanosec)

    def image(self, sensor: CameraSensor, stamp: Any, picture: NDArray[Any]) -> Any:
        """Return the sensor_msgs/Image of a picture the sensor took at `stamp`."""
        pixels, step = image_pixels(picture, sensor.encoding)
        return self.store.new(
            "sensor_msgs/msg/Image",
            header=self.store.new("std_msgs/msg/Header", stamp=stamp, frame_id=sensor.frame_id),
            height=sensor.height, width=sensor.width, encoding=sensor.encoding,
            is_bigendian=0, step=step, data=pixels,
        )

    def camera_info(self, sensor: CameraSensor, stamp: Any) -> Any:
        """Return the sensor's CameraInfo: a distortion-free pinhole (plumb_bob, D all 0)."""
        fx, fy, cx, cy = sensor.intrinsics()
        return self.store.new(
            "sensor_msgs/msg/CameraInfo",
            header=self.store.new("std_msgs/msg/Header", stamp=stamp, frame_id=sensor.frame_id),
            height=sensor.height, width=sensor.width, distortion_model="plumb_bob",
            d=np.zeros(5), k=np.array([fx, 0.0, cx, 0.0, fy, cy, 0.0, 0.0, 1.0]),
            r=np.eye(3).reshape(-1),
            p=np.array([fx, 0.0, cx, 0.0, 0.0, fy, cy, 0.0, 0.0, 0.0, 1.0, 0.0]),
        )

    def close(self) -> None:
        """Stop drawing and publishing; free the OpenGL contexts."""
        self.world.remove_hook(self._hook)
        self.world.remove_hook(self._reset_hook)
        with self._wake:
            self._stop = True
            self._wake.notify_all()
        if self._thread is not None:
            self._thread.join(timeout=5.0)


def serve_cameras(node: Node, world: World) -> CameraServer:
    """Serve the cameras of every model already in `world` on `node`; return the server."""
    server = CameraServer(node, world)
    try:
        for info in world.models:
            server.add(info.name, info.cameras)
    except CameraError:
        server.close()
        raise
    return server
