"""Camera sensors as Gazebo describes them (`<sensor type="camera">`, `type="depth_camera"`).

This module reads and checks a sensor block, from an SDF link or a URDF `<gazebo reference=…>`
block, into a CameraSensor, and places it in an MjSpec as a MuJoCo camera on the link's body.
Rendering and publishing are `camera_server`'s.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING, Any, Protocol

import numpy as np

from ar4sim.sim.errors import WorldFileError
from ar4sim.sim.pose import Pose, quat_from_matrix

if TYPE_CHECKING:
    import mujoco

    from ar4sim.description.urdf import UrdfModel

CAMERA = "camera"
DEPTH_CAMERA = "depth_camera"
SENSOR_TYPES = (CAMERA, DEPTH_CAMERA)
#: Gazebo's pixel formats and the sensor_msgs/Image encodings they are published in.
FORMATS: dict[str, dict[str, str]] = {
    CAMERA: {"R8G8B8": "rgb8", "B8G8R8": "bgr8", "L8": "mono8"},
    DEPTH_CAMERA: {"R_FLOAT32": "32FC1", "FLOAT32": "32FC1"},
}
DEFAULT_FORMAT = {CAMERA: "R8G8B8", DEPTH_CAMERA: "R_FLOAT32"}
# SDFormat's defaults, but for the rate: SDF's 0 ("every step") would render 1000 times a
# simulated second; a camera that names no rate gets a usual video rate instead.
DEFAULT_WIDTH, DEFAULT_HEIGHT = 320, 240
DEFAULT_HFOV_RAD = 1.047
DEFAULT_NEAR_M, DEFAULT_FAR_M = 0.1, 100.0
DEFAULT_RATE_HZ = 30.0
MAX_SIDE_PX = 8192
MAX_RATE_HZ = 1000.0
INFO_NAME = "camera_info"
# Columns: MuJoCo's camera axes (x right, y up, z backwards) in Gazebo's (x forward, z up).
_GAZEBO_TO_MUJOCO = np.array([[0.0, 0.0, -1.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])


class CameraError(WorldFileError):
    """A camera sensor block that cannot be used: it names the file, line, sensor and range."""


class SensorElement(Protocol):
    """What is read of an XML element: ElementTree's and the description's both offer it."""

    tag: str

    @property
    def text(self) -> str | None:
        """Return the element's text."""
        ...

    def get(self, key: str, /) -> str | None:
        """Return an attribute, None where absent."""
        ...

    # Children are elements of the same kind; Any keeps the two kinds of element apart.
    def find(self, path: str, /) -> Any:
        """Return the first child named `path`, None where there is none."""
        ...

    def findall(self, path: str, /) -> Any:
        """Return the children named `path`."""
        ...


Locate = Callable[[SensorElement], tuple[str, int]]
"""Returns the (file, line) an element came from."""


@dataclass(frozen=True)
class CameraSensor:
    """One camera: what it sees (size, field of view, clip planes), how often, and where to.

    `T_link_camera` is the camera's pose in its link's frame, Gazebo's way (it looks along
    +x, z up). `body` and `camera` are the MuJoCo body and camera names once it is placed.
    """

    name: str
    kind: str
    width: int
    height: int
    hfov_rad: float
    near_m: float
    far_m: float
    update_rate_hz: float
    topic: str
    info_topic: str
    frame_id: str
    encoding: str
    always_on: bool = True
    T_link_camera: Pose = field(default_factory=Pose)
    body: str = ""
    camera: str = ""
    source: str = "<string>"
    line: int = 0

    @property
    def period_ns(self) -> int:
        """Return the time between two images (ns of simulated time)."""
        return max(1, round(1e9 / self.update_rate_hz))

    @property
    def fovy_deg(self) -> float:
        """Return the vertical field of view (degrees) that square pixels give `hfov_rad`."""
        return math.degrees(2 * math.atan(math.tan(self.hfov_rad / 2) * self.height / self.width))

    def intrinsics(self) -> tuple[float, float, float, float]:
        """Return (fx, fy, cx, cy) in pixels: a pinhole of `hfov_rad` across `width`.

        The principal point is the picture's centre with pixel centres at whole numbers (ROS's
        convention), which is where an OpenGL projection puts the optical axis.
        """
        fx = self.width / (2 * math.tan(self.hfov_rad / 2))
        return fx, fx, (self.width - 1) / 2, (self.height - 1) / 2

    def placed(self, body: str, camera: str) -> CameraSensor:
        """Return this sensor placed on MuJoCo body `body` as MuJoCo camera `camera`."""
        return replace(self, body=body, camera=camera)


def info_topic_of(image_topic: str) -> str:
    """Return the CameraInfo topic beside an image topic: `/a/image_raw` → `/a/camera_info`."""
    head, _, _ = image_topic.rpartition("/")
    return f"{head}/{INFO_NAME}"


def mujoco_camera_quat(T_parent_camera: Pose) -> list[float]:
    """Return the MuJoCo camera quaternion of a Gazebo camera pose (MuJoCo looks along -z)."""
    return [float(v) for v in quat_from_matrix(T_parent_camera.rotation() @ _GAZEBO_TO_MUJOCO)]


def add_camera(body: mujoco.MjsBody, sensor: CameraSensor, name: str) -> CameraSensor:
    """Add `sensor` to `body` as MuJoCo camera `name`; return the sensor, placed."""
    pose = sensor.T_link_camera
    body.add_camera(name=name, pos=[float(v) for v in pose.position],
                    quat=mujoco_camera_quat(pose), fovy=sensor.fovy_deg)
    return sensor.placed(body.name, name)


# -- parsing -------------------------------------------------------------------------------
class _Reader:
    """Reads one sensor element; every error names the file, line and sensor."""

    def __init__(self, sensor_el: SensorElement, name: str, locate: Locate) -> None:
        self.sensor_el = sensor_el
        self.name = name
        self.locate = locate

    def error(self, elem: SensorElement, message: str) -> CameraError:
        source, line = self.locate(elem)
        return CameraError(f"sensor '{self.name}': {message}", source, line)

    def text(self, elem: SensorElement) -> str:
        return (elem.text or "").strip()

    def number(self, parent: SensorElement | None, tag: str, default: float, low: float,
               high: float, what: str, unit: str) -> float:
        child = parent.find(tag) if parent is not None else None
        if child is None:
            return default
        raw = self.text(child)
        try:
            value = float(raw)
        except ValueError:
            value = math.nan
        if not (math.isfinite(value) and low < value <= high):
            raise self.error(child, f"<{tag}> ({what}) must be in ({low:g}, {high:g}] {unit}, "
                             f"got '{raw}'")
        return value

    def integer(self, parent: SensorElement | None, tag: str, default: int) -> int:
        child = parent.find(tag) if parent is not None else None
        if child is None:
            return default
        raw = self.text(child)
        if not raw.isdigit() or not 1 <= int(raw) <= MAX_SIDE_PX:
            raise self.error(child, f"<{tag}> must be a whole number of pixels in "
                             f"1..{MAX_SIDE_PX}, got '{raw}'")
        return int(raw)

    def flag(self, tag: str, default: bool) -> bool:
        child = self.sensor_el.find(tag)
        if child is None:
            return default
        raw = self.text(child).lower()
        if raw not in ("true", "false", "1", "0"):
            raise self.error(child, f"<{tag}> must be true, false, 1 or 0, got '{raw}'")
        return raw in ("true", "1")

    def pose(self) -> Pose:
        child = self.sensor_el.find("pose")
        if child is None:
            return Pose()
        raw = self.text(child)
        try:
            values = [float(v) for v in raw.split()]
        except ValueError:
            values = []
        if len(values) not in (3, 6) or not all(math.isfinite(v) for v in values):
            raise self.error(child, f"<pose> needs 6 numbers (x y z m, roll pitch yaw rad), "
                             f"got '{raw}'")
        values += [0.0] * (6 - len(values))
        if (child.get("degrees") or "").strip().lower() in ("true", "1"):
            values[3:] = [math.radians(v) for v in values[3:]]
        return Pose.from_xyz_rpy(*values)

    def topic(self, tag: str, parent: SensorElement, default: str) -> str:
        from ar4sim.graph.names import topic_name_problem

        child = parent.find(tag)
        raw = self.text(child) if child is not None else default
        # Gazebo's topics have no namespace to be relative to: a relative one is absolute.
        topic = raw if raw.startswith("/") else f"/{raw}"
        problem = topic_name_problem(topic)
        if problem is not None or topic.endswith("/"):
            reason = problem[0] if problem is not None else "it must not end in '/'"
            raise self.error(child if child is not None else parent,
                             f"<{tag}> '{raw}' is not a valid topic name: {reason}")
        return topic


def parse_sensor(sensor_el: SensorElement, locate: Locate, default_frame_id: str = ""
                 ) -> CameraSensor | None:
    """Return the camera a `<sensor>` element describes; None for a sensor of another type.

    Raises CameraError (file, line, sensor, the valid range) for a value that cannot be used.
    `default_frame_id` is the frame used where neither `<gz_frame_id>` nor `<frame_id>` is.
    """
    kind = (sensor_el.get("type") or "").strip()
    name = (sensor_el.get("name") or "").strip()
    source, line = locate(sensor_el)
    if kind not in SENSOR_TYPES:
        return None
    if not name:
        raise CameraError(f"a <sensor type=\"{kind}\"> needs a name attribute", source, line)
    read = _Reader(sensor_el, name, locate)
    camera_el = sensor_el.find("camera")
    if camera_el is None:
        raise read.error(sensor_el, "needs a <camera> block (horizontal_fov, image, clip)")
    image_el = camera_el.find("image")
    clip_el = camera_el.find("clip")
    hfov = read.number(camera_el, "horizontal_fov", DEFAULT_HFOV_RAD, 0.0, math.pi - 1e-6,
                       "horizontal field of view", "rad")
    width = read.integer(image_el, "width", DEFAULT_WIDTH)
    height = read.integer(image_el, "height", DEFAULT_HEIGHT)
    format_el = image_el.find("format") if image_el is not None else None
    pixel_format = read.text(format_el) if format_el is not None else DEFAULT_FORMAT[kind]
    encoding = FORMATS[kind].get(pixel_format)
    if encoding is None:
        raise read.error(format_el if format_el is not None else sensor_el,
                         f"<format> '{pixel_format}' is not one a {kind} gives; valid: "
                         + ", ".join(FORMATS[kind]))
    near = read.number(clip_el, "near", DEFAULT_NEAR_M, 0.0, 1e4, "near clip plane", "m")
    far = read.number(clip_el, "far", DEFAULT_FAR_M, 0.0, 1e6, "far clip plane", "m")
    if far <= near:
        where = clip_el if clip_el is not None else sensor_el
        raise read.error(where, f"<far> ({far:g} m) must be beyond <near> ({near:g} m)")
    rate = read.number(sensor_el, "update_rate", DEFAULT_RATE_HZ, 0.0, MAX_RATE_HZ,
                       "images per second of simulated time", "Hz")
    topic = read.topic("topic", sensor_el, f"{name}/image_raw")
    info_default = info_topic_of(topic)
    info_topic = (read.topic("camera_info_topic", camera_el, info_default)
                  if camera_el.find("camera_info_topic") is not None else info_default)
    frame_el = sensor_el.find("gz_frame_id")
    if frame_el is None:
        frame_el = sensor_el.find("frame_id")
    frame_id = read.text(frame_el) if frame_el is not None else (default_frame_id or name)
    return CameraSensor(
        name=name, kind=kind, width=width, height=height, hfov_rad=hfov, near_m=near,
        far_m=far, update_rate_hz=rate, topic=topic, info_topic=info_topic,
        frame_id=frame_id, encoding=encoding, always_on=read.flag("always_on", True),
        T_link_camera=read.pose(), source=source, line=line,
    )


def check_unique(sensors: list[CameraSensor]) -> None:
    """Raise CameraError where two cameras would publish on one topic."""
    seen: dict[str, CameraSensor] = {}
    for sensor in sensors:
        for topic in (sensor.topic, sensor.info_topic):
            other = seen.get(topic)
            if other is not None and other is not sensor:
                raise CameraError(
                    f"sensor '{sensor.name}': topic {topic} is already the topic of sensor "
                    f"'{other.name}' ({other.source}:{other.line}); give each camera its own "
                    "<topic>", sensor.source, sensor.line)
            seen[topic] = sensor


def _locate_description(elem: SensorElement) -> tuple[str, int]:
    # The description's elements carry their file and line.
    return str(getattr(elem, "source", "<string>")), int(getattr(elem, "line", 0))


def urdf_cameras(robot: UrdfModel, bodies: dict[str, str]) -> list[tuple[str, CameraSensor]]:
    """Return the camera sensors of a robot's `<gazebo reference=…>` blocks, with their bodies.

    `bodies` maps the robot's links to the MuJoCo bodies they will be (`robot_names`); the
    check runs before the robot is placed, so that a bad sensor leaves the world as it was.
    A camera's frame is its link unless it names one.
    """
    found: list[tuple[str, CameraSensor]] = []
    for block in robot.gazebo_sensors:
        sensor = parse_sensor(block.element, _locate_description, default_frame_id=block.reference)
        if sensor is None:
            continue
        source, line = _locate_description(block.element)
        if block.reference not in robot.links:
            shown = f"'{block.reference}'" if block.reference else "none"
            raise CameraError(f"sensor '{sensor.name}': its <gazebo> block needs "
                              f"reference=\"LINK\" naming a link of robot '{robot.name}', "
                              f"found {shown}", source, line)
        if block.reference not in bodies:
            raise CameraError(f"sensor '{sensor.name}': link '{block.reference}' has no body "
                              "of its own (it is the world); put the sensor on a link of the "
                              "robot", source, line)
        found.append((bodies[block.reference], sensor))
    check_unique([sensor for _, sensor in found])
    return found


def place_cameras(spec: mujoco.MjSpec, cameras: list[tuple[str, CameraSensor]],
                  camera_prefix: str) -> tuple[CameraSensor, ...]:
    """Add cameras to their bodies of `spec`, each named `camera_prefix` + its sensor name."""
    return tuple(add_camera(spec.body(body), sensor, camera_prefix + sensor.name)
                 for body, sensor in cameras)
