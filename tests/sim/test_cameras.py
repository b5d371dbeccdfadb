"""Camera sensors: SDF and URDF blocks read and checked, drawn by MuJoCo, published on the graph."""

from __future__ import annotations

import math
import threading
import time
from collections.abc import Callable, Iterator
from typing import Any

import numpy as np
import pytest

from ar4sim.graph import Context, Node, SingleThreadedExecutor
from ar4sim.sim.camera_server import CameraServer, depth_from_buffer, image_pixels
from ar4sim.sim.cameras import CameraError, info_topic_of
from ar4sim.sim.errors import SpawnError
from ar4sim.sim.pose import Pose
from ar4sim.sim.sdf import parse_world
from ar4sim.sim.world import World

# A camera 1.5 m in front of a red wall, looking at it along +x; a depth camera beside it.
WORLD = """<sdf version="1.9"><world name="cams">
  <physics type="ignored"><max_step_size>0.001</max_step_size></physics>
  <gravity>0 0 0</gravity>
  <light type="directional" name="sun"><direction>0.3 0.2 -1</direction></light>
  <model name="wall"><static>true</static><pose>2 0 1 0 0 0</pose><link name="link">
    <visual name="v"><geometry><box><size>1 4 4</size></box></geometry>
      <material><diffuse>0.9 0.05 0.05 1</diffuse></material></visual></link></model>
  <model name="rig"><static>true</static><pose>0 0 1 0 0 0</pose><link name="link">
    <sensor name="eye" type="camera">
      <camera><horizontal_fov>1.2</horizontal_fov>
        <image><width>64</width><height>48</height><format>R8G8B8</format></image>
        <clip><near>0.05</near><far>20</far></clip></camera>
      <update_rate>50</update_rate>
      <topic>rig/eye/image_raw</topic>
      <gz_frame_id>eye_optical</gz_frame_id>
    </sensor>
    <sensor name="range" type="depth_camera">
      <pose>0 0.2 0 0 0 0</pose>
      <camera><horizontal_fov>0.8</horizontal_fov>
        <image><width>32</width><height>24</height></image>
        <clip><near>0.1</near><far>10</far></clip></camera>
      <update_rate>25</update_rate><topic>/rig/depth/image_raw</topic>
    </sensor>
    <sensor name="imu" type="imu"/>
  </link></model>
</world></sdf>"""


def _world_with(sensor: str) -> str:
    return f"""<sdf version="1.9"><world name="w"><model name="m"><static>true</static>
      <link name="l">{sensor}</link></model></world></sdf>"""


def test_sdf_sensors_become_mujoco_cameras() -> None:
    sdf = parse_world(WORLD, source="cams.world")
    rig = next(m for m in sdf.models if m.name == "rig")
    eye, depth = rig.cameras
    assert (eye.name, eye.kind, eye.width, eye.height) == ("eye", "camera", 64, 48)
    assert eye.topic == "/rig/eye/image_raw" and eye.info_topic == "/rig/eye/camera_info"
    assert eye.frame_id == "eye_optical" and eye.encoding == "rgb8"
    assert eye.period_ns == 20_000_000 and eye.camera == "rig::link::eye"
    # Default frame: Gazebo's scoped sensor name; depth in metres.
    assert depth.frame_id == "rig::link::range" and depth.encoding == "32FC1"
    assert any("type=\"imu\"" in w and "not simulated" in w for w in sdf.warnings)
    fx, fy, cx, cy = eye.intrinsics()
    assert fx == pytest.approx(32 / math.tan(0.6)) and fy == fx
    assert (cx, cy) == (31.5, 23.5)
    world = World(sdf)
    import mujoco

    cam = mujoco.mj_name2id(world.model, mujoco.mjtObj.mjOBJ_CAMERA, "rig::link::eye")
    # MuJoCo's camera looks along its -z: that is Gazebo's +x, the world's +x here.
    forward = -world.data.cam_xmat[cam].reshape(3, 3)[:, 2]
    assert forward == pytest.approx([1.0, 0.0, 0.0], abs=1e-9)
    assert world.model.cam_fovy[cam] == pytest.approx(eye.fovy_deg)
    assert eye.fovy_deg == pytest.approx(math.degrees(2 * math.atan(math.tan(0.6) * 0.75)))


@pytest.mark.parametrize(("block", "expected"), [
    ("<camera><horizontal_fov>4</horizontal_fov></camera>",
     "sensor 'c': <horizontal_fov> (horizontal field of view) must be in (0, 3.14159] rad, "
     "got '4'"),
    ("<camera><image><width>0</width></image></camera>",
     "<width> must be a whole number of pixels in 1..8192, got '0'"),
    ("<camera><image><format>YUV</format></image></camera>",
     "<format> 'YUV' is not one a camera gives; valid: R8G8B8, B8G8R8, L8"),
    ("<camera><clip><near>2</near><far>1</far></clip></camera>",
     "<far> (1 m) must be beyond <near> (2 m)"),
    ("<camera/><update_rate>-5</update_rate>",
     "<update_rate> (images per second of simulated time) must be in (0, 1000] Hz, got '-5'"),
    ("<camera/><topic>bad topic</topic>", "<topic> 'bad topic' is not a valid topic name"),
    ("", "needs a <camera> block"),
])
def test_bad_sensor_values_name_file_sensor_and_range(block: str, expected: str) -> None:
    with pytest.raises(CameraError) as caught:
        parse_world(_world_with(f'<sensor name="c" type="camera">{block}</sensor>'),
                    source="bad.world")
    assert expected in str(caught.value)
    assert str(caught.value).startswith("bad.world:")


def test_info_topic_is_the_image_topics_sibling() -> None:
    assert info_topic_of("/left/wrist_camera/image_raw") == "/left/wrist_camera/camera_info"
    assert info_topic_of("/image") == "/camera_info"


URDF = """<robot name="r"><link name="world"/>
  <link name="base"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0"
    ixz="0" iyz="0"/></inertial></link>
  <joint name="fix" type="fixed"><parent link="world"/><child link="base"/></joint>
  <gazebo reference="{ref}"><sensor name="wrist" type="camera"><pose>0 0 0.1 0 1.5707963 0</pose>
    <camera><horizontal_fov>1.0</horizontal_fov></camera><topic>/r/wrist/image_raw</topic>
  </sensor></gazebo></robot>"""


def test_urdf_gazebo_sensor_rides_on_its_link() -> None:
    world = World(parse_world(_world_with("")))
    info = world.spawn_urdf("/r_arm", URDF.format(ref="base"), Pose((0.5, 0.0, 0.0)))
    (wrist,) = info.cameras
    assert (wrist.camera, wrist.body, wrist.frame_id) == ("r_arm/wrist", "r_arm/base", "base")
    assert (wrist.width, wrist.height, wrist.update_rate_hz) == (320, 240, 30.0)
    import mujoco

    cam = mujoco.mj_name2id(world.model, mujoco.mjtObj.mjOBJ_CAMERA, "r_arm/wrist")
    assert world.data.cam_xpos[cam] == pytest.approx([0.5, 0.0, 0.1])
    # Pitched by +90°: Gazebo's +x turns to the world's -z, looking down.
    assert -world.data.cam_xmat[cam].reshape(3, 3)[:, 2] == pytest.approx([0, 0, -1], abs=1e-6)
    with pytest.raises(SpawnError) as caught:
        world.spawn_urdf("/other", URDF.format(ref="nope"), Pose())
    assert ("sensor 'wrist': its <gazebo> block needs reference=\"LINK\" naming a link of "
            "robot 'r', found 'nope'") in str(caught.value)
    assert "/other" not in {m.name for m in world.models}


def test_depth_buffer_reads_metres() -> None:
    near, far = 0.1, 10.0
    z = np.array([[0.1, 1.0, 5.0]])
    # OpenGL's depth of a point z m away, then back.
    buffer = (far * (z - near) / (z * (far - near))).astype(np.float32)
    metres = depth_from_buffer(np.concatenate([buffer, [[1.0, 1.0, 1.0]]]).astype(np.float32),
                               near, far)
    assert metres[0] == pytest.approx(z[0], rel=1e-4)
    assert np.isinf(metres[1]).all()
    grey, step = image_pixels(np.full((2, 3, 3), [255, 0, 0], np.uint8), "mono8")
    assert step == 3 and grey.tolist() == [76] * 6


# -- on the graph: one world, its camera server and a probe for the rest of the module --------
class Rig:
    def __init__(self) -> None:
        self.context = Context()
        self.world = World(parse_world(WORLD, source="cams.world"))
        self.node = Node(self.context, "cams_world")
        self.cameras = CameraServer(self.node, self.world)
        for info in self.world.models:
            self.cameras.add(info.name, info.cameras)
        self.probe = Node(self.context, "probe")
        self.executor = SingleThreadedExecutor()
        self.executor.add_node(self.probe)

    def spin_until(self, done: Callable[[], bool], timeout_s: float = 10.0) -> bool:
        deadline = time.monotonic() + timeout_s
        while not done() and time.monotonic() < deadline:
            self.executor.spin_once(timeout_s=0.02)
        return done()

    def close(self) -> None:
        self.cameras.close()
        self.executor.shutdown()
        self.context.close()


@pytest.fixture(scope="module")
def rig() -> Iterator[Rig]:
    r = Rig()
    yield r
    r.close()


def test_cameras_cost_nothing_without_subscribers(rig: Rig) -> None:
    status = rig.world.step(200)
    assert status.ok and rig.cameras.stats.rendered == 0 and rig.cameras.stats.infos == 0


def test_images_and_depth_published_in_sim_time(rig: Rig) -> None:
    got: dict[str, list[Any]] = {"eye": [], "info": [], "depth": []}
    subs = [
        rig.probe.create_subscription("sensor_msgs/msg/Image", "/rig/eye/image_raw",
                                      got["eye"].append, 10),
        rig.probe.create_subscription("sensor_msgs/msg/CameraInfo", "/rig/eye/camera_info",
                                      got["info"].append, 10),
        rig.probe.create_subscription("sensor_msgs/msg/Image", "/rig/depth/image_raw",
                                      got["depth"].append, 10),
    ]
    stop = threading.Event()

    def step_slowly() -> None:
        # Slow enough for the render thread to draw every picture.
        while not stop.is_set():
            rig.world.step(10)
            time.sleep(0.01)

    stepper = threading.Thread(target=step_slowly, daemon=True)
    stepper.start()
    try:
        assert rig.spin_until(lambda: len(got["eye"]) >= 3 and len(got["depth"]) >= 2)
    finally:
        stop.set()
        stepper.join(timeout=5)
    image, info, depth = got["eye"][-1], got["info"][-1], got["depth"][-1]
    assert (image.width, image.height, image.encoding, image.step) == (64, 48, "rgb8", 192)
    assert image.header.frame_id == "eye_optical"
    stamps = [m.header.stamp.sec * 10**9 + m.header.stamp.nanosec for m in got["eye"]]
    # At 50 Hz of simulated time: on (or the step after) each 20 ms.
    assert all(s % 20_000_000 < 1_000_001 for s in stamps) and stamps == sorted(stamps)
    pixels = np.asarray(image.data, dtype=np.uint8).reshape(48, 64, 3)
    red, green, blue = (int(v) for v in pixels[24, 32])
    assert red > 100 and red > 3 * green and red > 3 * blue, pixels[24, 32]
    assert info.k[0] == pytest.approx(32 / math.tan(0.6)) and info.distortion_model == "plumb_bob"
    assert list(info.d) == [0.0] * 5 and info.p[2] == pytest.approx(31.5)
    metres = np.frombuffer(bytes(depth.data), dtype="<f4").reshape(24, 32)
    assert depth.encoding == "32FC1" and depth.step == 128
    # The wall's face is 1.5 m ahead along the optical axis, everywhere in this narrow view.
    assert metres[12, 16] == pytest.approx(1.5, abs=0.01)
    assert np.allclose(metres, 1.5, atol=0.02)
    for sub in subs:
        rig.probe.destroy_subscription(sub)


def test_duplicate_topic_is_refused(rig: Rig) -> None:
    sensor = rig.cameras.sensors[0]
    with pytest.raises(CameraError, match="already the topic of sensor 'eye'"):
        rig.cameras.add("copy", [sensor.placed(sensor.body, "copy::eye")])


def test_info_alone_renders_nothing_and_a_fast_world_is_capped_at_the_rate(rig: Rig) -> None:
    infos: list[Any] = []
    sub = rig.probe.create_subscription("sensor_msgs/msg/CameraInfo", "/rig/eye/camera_info",
                                        infos.append, 100)
    rendered, sent = rig.cameras.stats.rendered, rig.cameras.stats.infos
    start = time.monotonic()
    status = rig.world.step(2000)  # 2 s of simulated time (100 pictures due at 50 Hz)
    wall_s = time.monotonic() - start
    assert status.ok
    assert rig.spin_until(lambda: rig.cameras.stats.infos > sent and len(infos) > 0)
    time.sleep(0.2)
    rig.executor.spin_once(timeout_s=0.05)
    published = rig.cameras.stats.infos - sent
    assert rig.cameras.stats.rendered == rendered
    # Faster than real time, a camera still gives at most its rate of wall time (and half a
    # period's head start).
    assert 1 <= published <= wall_s * 50 + 2, (published, wall_s)
    rig.probe.destroy_subscription(sub)


def test_shipped_cameras_scene_and_wrist() -> None:
    from ar4sim.description.xacro import process_xacro
    from ar4sim.packages.index import get_package_share_directory as share

    world = World.from_file(share("annin_ar4_multi_arm") / "worlds" / "dual_arm.world",
                            environ={})
    (scene,) = [c for m in world.models for c in m.cameras]
    assert (scene.topic, scene.info_topic) == ("/scene_camera/image_raw",
                                               "/scene_camera/camera_info")
    assert (scene.width, scene.height, scene.update_rate_hz) == (640, 480, 30.0)
    xacro = share("annin_ar4_description") / "urdf" / "ar_gazebo.urdf.xacro"
    plain = process_xacro(xacro, {"ar_model": "mk3", "namespace": "/left"})
    assert "<sensor" not in plain  # off by default
    urdf = process_xacro(xacro, {"ar_model": "mk3", "namespace": "/left", "wrist_camera": "true"})
    (wrist,) = world.spawn_urdf("/left_arm", urdf, Pose((-0.5, 0.0, 0.0))).cameras
    assert wrist.topic == "/left/wrist_camera/image_raw"
    assert wrist.frame_id == "wrist_camera_optical_frame"
    assert wrist.body == "left_arm/wrist_camera_link"
    import mujoco

    # At the arms' zero pose the flange points along -y, and so does its camera.
    cam = mujoco.mj_name2id(world.model, mujoco.mjtObj.mjOBJ_CAMERA, "left_arm/wrist_camera")
    assert -world.data.cam_xmat[cam].reshape(3, 3)[:, 2] == pytest.approx([0, -1, 0], abs=1e-3)


CAMERA_MODEL = """<sdf version="1.9"><model name="post"><static>true</static><link name="link">
  <sensor name="eye" type="camera"><camera><image><width>16</width><height>12</height></image>
  </camera><topic>/post/image_raw</topic></sensor></link></model></sdf>"""


def test_world_server_serves_spawned_cameras_and_refuses_a_taken_topic(rig: Rig) -> None:
    from ar4sim.sim.errors import SimError
    from ar4sim.sim.world_server import WorldServer

    server = WorldServer(rig.context, World(parse_world(_world_with(""))))
    try:
        server.spawn(text=CAMERA_MODEL, name="post")
        assert [s.camera for s in server.cameras.sensors] == ["post::link::eye"]
        with pytest.raises(SimError, match="topic /post/image_raw is already the topic"):
            server.spawn(text=CAMERA_MODEL, name="post2")
        assert [m.name for m in server.world.models] == ["m", "post"]
        server.remove("post")
        assert server.cameras.sensors == []
    finally:
        server.close()
