"""SDF worlds and models, loaded into a MuJoCo MjSpec.

Covers what Gazebo worlds for arms use: `<physics>` (step size, real-time factor), `<gravity>`,
lights, `<scene>`/`<gui>` camera, ground planes, static and dynamic models made of boxes,
cylinders, spheres, capsules, ellipsoids, planes and meshes, joints between links, and
`<include>` of models by `model://`, `package://`, `file://` or relative URI, and camera
sensors of links (see `cameras`). Names follow Gazebo's scoping: the body of link `l` in model
`m` is `m::l`, the MuJoCo camera of its sensor `s` is `m::l::s`.
"""

from __future__ import annotations

import math
import os
import xml.etree.ElementTree as ET
import xml.parsers.expat
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ar4sim.sim.cameras import CameraSensor, add_camera, mujoco_camera_quat, parse_sensor
from ar4sim.sim.errors import WorldFileError
from ar4sim.sim.pose import Pose

if TYPE_CHECKING:
    import mujoco

# Where `model://name` is looked up, in order (Gazebo Sim, Ignition, Gazebo classic).
RESOURCE_PATH_VARIABLES = ("GZ_SIM_RESOURCE_PATH", "IGN_GAZEBO_RESOURCE_PATH", "GAZEBO_MODEL_PATH")
MESH_SUFFIXES = (".stl", ".obj", ".msh")
GEOMETRIES = ("box", "cylinder", "sphere", "capsule", "ellipsoid", "plane", "mesh")
JOINT_TYPES = ("revolute", "continuous", "prismatic", "fixed", "ball")
# World children that change nothing in a MuJoCo world; others are reported as warnings.
_IGNORED_WORLD_CHILDREN = frozenset(
    {"plugin", "magnetic_field", "atmosphere", "spherical_coordinates", "audio", "wind",
     "population", "road", "state", "frame", "actor"}
)
_DEFAULT_GRAVITY = (0.0, 0.0, -9.8)
# Models every Gazebo installation offers without a file; named as Fuel names them too.
_BUILTIN_MODELS: dict[str, str] = {
    "ground_plane": """<sdf version="1.6"><model name="ground_plane"><static>true</static>
      <link name="link"><collision name="collision"><geometry><plane><normal>0 0 1</normal>
      <size>100 100</size></plane></geometry></collision><visual name="visual"><geometry><plane>
      <normal>0 0 1</normal><size>100 100</size></plane></geometry><material>
      <diffuse>0.8 0.8 0.8 1</diffuse></material></visual></link></model></sdf>""",
    "sun": """<sdf version="1.6"><light type="directional" name="sun">
      <cast_shadows>true</cast_shadows><pose>0 0 10 0 0 0</pose><diffuse>0.8 0.8 0.8 1</diffuse>
      <specular>0.2 0.2 0.2 1</specular><direction>-0.5 0.1 -0.9</direction></light></sdf>""",
}


@dataclass(frozen=True)
class ModelInfo:
    """A model in the world: its name, whether it is static, and how to find its pose.

    The model's pose is the pose of body `canonical_body` composed with `T_canonical_model`
    (the model frame seen from its canonical link).
    """

    name: str
    static: bool
    canonical_body: str
    T_canonical_model: Pose
    bodies: tuple[str, ...]
    joint_prefix: str = ""
    """Put in front of a joint's own name to get its MuJoCo name."""
    cameras: tuple[CameraSensor, ...] = ()
    """The model's camera sensors, placed as MuJoCo cameras on its bodies."""


@dataclass
class SdfWorld:
    """A world file loaded into an MjSpec, with the settings MuJoCo has no field for."""

    name: str
    spec: mujoco.MjSpec
    step_size_s: float = 0.001
    real_time_factor: float = 1.0
    gravity: tuple[float, float, float] = _DEFAULT_GRAVITY
    models: list[ModelInfo] = field(default_factory=list)
    background_rgba: tuple[float, float, float, float] = (0.7, 0.7, 0.7, 1.0)
    source: str = "<string>"
    warnings: list[str] = field(default_factory=list)


def resource_paths(environ: Mapping[str, str] | None = None) -> list[Path]:
    """Return the folders searched for `model://` URIs, from the Gazebo environment variables."""
    env = os.environ if environ is None else environ
    found: list[Path] = []
    for var in RESOURCE_PATH_VARIABLES:
        found.extend(Path(p) for p in env.get(var, "").split(os.pathsep) if p)
    return found


def load_world(path: str | Path, search_paths: Sequence[Path] | None = None) -> SdfWorld:
    """Load the SDF world file at `path` into a new MjSpec; raise WorldFileError where it fails."""
    file = Path(path)
    try:
        text = file.read_text(encoding="utf-8")
    except OSError as exc:
        raise WorldFileError(f"cannot read the world file: {exc.strerror}", str(file)) from exc
    return parse_world(text, source=str(file), base_dir=file.parent, search_paths=search_paths)


def parse_world(
    text: str,
    source: str = "<string>",
    base_dir: Path | None = None,
    search_paths: Sequence[Path] | None = None,
) -> SdfWorld:
    """Build an SdfWorld from SDF text whose root holds one `<world>`."""
    import mujoco

    loader = _Loader(base_dir or Path.cwd(), search_paths)
    root = loader.parse(text, source)
    world_el = root.find("world") if root.tag == "sdf" else None
    if world_el is None:
        raise loader.error(root, "expected <sdf> holding a <world> element")
    spec = mujoco.MjSpec()
    name = world_el.get("name", "default")
    spec.modelname = name
    spec.compiler.degree = False  # SDF angles are radians
    # Gazebo's physics integrates contacts softly; MuJoCo's defaults suit arms best.
    world = SdfWorld(name=name, spec=spec, source=source)
    loader.load_world(world, world_el)
    world.warnings.extend(loader.warnings)
    return world


def add_model(
    spec: mujoco.MjSpec,
    text: str,
    source: str = "<string>",
    name: str | None = None,
    pose: Pose | None = None,
    base_dir: Path | None = None,
    search_paths: Sequence[Path] | None = None,
) -> ModelInfo:
    """Add the `<model>` of SDF text to `spec`, renamed to `name` and placed at `pose` if given."""
    loader = _Loader(base_dir or Path.cwd(), search_paths)
    root = loader.parse(text, source)
    model_el = root if root.tag == "model" else root.find("model")
    if model_el is None:
        raise loader.error(root, "expected an SDF <model> (at the root or inside <sdf>)")
    return loader.add_model(spec, model_el, name=name, pose=pose)


class _Loader:
    """One load: parsed documents, where each element came from, and the warnings met."""

    def __init__(self, base_dir: Path, search_paths: Sequence[Path] | None) -> None:
        self._base_dirs: dict[int, Path] = {}
        self._where: dict[int, tuple[str, int]] = {}
        self._roots: list[ET.Element] = []  # keeps elements alive so their ids stay unique
        self._base_dir = base_dir
        self._search = list(search_paths) if search_paths is not None else resource_paths()
        self.warnings: list[str] = []

    # -- documents ---------------------------------------------------------------------------
    def parse(self, text: str, source: str, base_dir: Path | None = None) -> ET.Element:
        """Parse XML text, remembering the file and line of every element."""
        builder = ET.TreeBuilder()
        parser = xml.parsers.expat.ParserCreate()
        lines: list[tuple[ET.Element, int]] = []

        def start(tag: str, attrs: dict[str, str]) -> None:
            lines.append((builder.start(tag, attrs), parser.CurrentLineNumber))

        parser.StartElementHandler = start
        parser.EndElementHandler = builder.end
        parser.CharacterDataHandler = builder.data
        parser.buffer_text = True
        try:
            parser.Parse(text, True)
        except xml.parsers.expat.ExpatError as exc:
            reason = xml.parsers.expat.ErrorString(exc.code)
            raise WorldFileError(
                f"not well-formed XML: {reason} (column {exc.offset + 1})", source, exc.lineno
            ) from exc
        root = builder.close()
        self._roots.append(root)
        folder = base_dir or self._base_dir
        for elem, line in lines:
            self._where[id(elem)] = (source, line)
            self._base_dirs[id(elem)] = folder
        return root

    def error(self, elem: ET.Element, message: str) -> WorldFileError:
        """Return a WorldFileError pointing at `elem`."""
        source, line = self._where.get(id(elem), ("<string>", 0))
        return WorldFileError(message, source, line)

    def locate(self, elem: object) -> tuple[str, int]:
        """Return the (file, line) `elem` came from."""
        return self._where.get(id(elem), ("<string>", 0))

    def warn(self, elem: ET.Element, message: str) -> None:
        """Record a warning pointing at `elem`."""
        source, line = self._where.get(id(elem), ("<string>", 0))
        self.warnings.append(f"{source}:{line}: {message}")

    # -- values ------------------------------------------------------------------------------
    def floats(self, elem: ET.Element, count: int) -> list[float]:
        """Return the `count` numbers of an element's text."""
        parts = (elem.text or "").split()
        try:
            values = [float(p) for p in parts]
        except ValueError:
            values = []
        if len(values) != count or not all(math.isfinite(v) for v in values):
            raise self.error(
                elem,
                f"<{elem.tag}> needs {count} finite numbers, got '{(elem.text or '').strip()}'",
            )
        return values

    def number(self, parent: ET.Element, tag: str, default: float) -> float:
        """Return the number in child `tag` of `parent`, or `default` where it is absent."""
        child = parent.find(tag)
        return default if child is None else self.floats(child, 1)[0]

    def flag(self, parent: ET.Element, tag: str, default: bool) -> bool:
        """Return the boolean in child `tag` (true/false/1/0), or `default`."""
        child = parent.find(tag)
        if child is None:
            return default
        text = (child.text or "").strip().lower()
        if text in ("true", "1"):
            return True
        if text in ("false", "0"):
            return False
        raise self.error(child, f"<{tag}> must be true, false, 1 or 0, got '{text}'")

    def pose(self, parent: ET.Element) -> Pose:
        """Return the `<pose>` child of `parent` (x y z roll pitch yaw), identity where absent."""
        child = parent.find("pose")
        if child is None:
            return Pose()
        relative_to = child.get("relative_to", "")
        if relative_to not in ("", "world", "__model__"):
            self.warn(child, f"pose relative_to='{relative_to}' is read as the default frame")
        parts = (child.text or "").split()
        if child.get("rotation_format") == "quat_xyzw" and len(parts) == 7:
            v = self.floats(child, 7)
            return Pose.from_arrays(np.array(v[:3]), np.array([v[6], v[3], v[4], v[5]]))
        if len(parts) == 3:
            v = self.floats(child, 3) + [0.0, 0.0, 0.0]
        else:
            v = self.floats(child, 6)
        if child.get("degrees", "").strip().lower() in ("true", "1"):
            v[3:] = [math.radians(a) for a in v[3:]]
        return Pose.from_xyz_rpy(*v)

    def rgba(self, elem: ET.Element) -> list[float]:
        """Return a colour given as 3 or 4 numbers (alpha 1 where absent)."""
        parts = (elem.text or "").split()
        values = self.floats(elem, 3 if len(parts) == 3 else 4)
        return values + [1.0] if len(values) == 3 else values

    # -- world ---------------------------------------------------------------------------------
    def load_world(self, world: SdfWorld, world_el: ET.Element) -> None:
        """Fill `world` from a `<world>` element."""
        physics = [p for p in world_el.findall("physics")]
        chosen = next((p for p in physics if p.get("default") in ("true", "1")), None)
        if chosen is None and physics:
            chosen = physics[0]
        gravity = world_el.find("gravity")
        if chosen is not None:
            world.step_size_s = self.number(chosen, "max_step_size", world.step_size_s)
            if world.step_size_s <= 0:
                raise self.error(chosen, "<max_step_size> must be > 0 seconds")
            world.real_time_factor = self.number(chosen, "real_time_factor", 1.0)
            if world.real_time_factor < 0:
                raise self.error(
                    chosen, "<real_time_factor> must be >= 0 (0 = as fast as possible)"
                )
            if gravity is None:
                gravity = chosen.find("gravity")  # SDF 1.4/1.5 kept it under <physics>
        if gravity is not None:
            g = self.floats(gravity, 3)
            world.gravity = (g[0], g[1], g[2])
        world.spec.option.timestep = world.step_size_s
        world.spec.option.gravity = list(world.gravity)
        scene = world_el.find("scene")
        if scene is not None and scene.find("background") is not None:
            bg = self.rgba(scene.find("background"))  # type: ignore[arg-type]
            world.background_rgba = (bg[0], bg[1], bg[2], bg[3])
        # MuJoCo draws what no geom covers from the skybox: a flat one in the scene's colour.
        import mujoco

        rgb = list(world.background_rgba[:3])
        world.spec.add_texture(
            name="sdf_background",
            type=mujoco.mjtTexture.mjTEXTURE_SKYBOX,
            builtin=mujoco.mjtBuiltin.mjBUILTIN_FLAT,
            rgb1=rgb,
            rgb2=rgb,
            width=8,
            height=8,
        )
        names: set[str] = set()
        for child in world_el:
            if child.tag in ("physics", "gravity", "scene"):
                continue
            if child.tag == "light":
                self.add_light(world.spec, child)
            elif child.tag == "model":
                world.models.append(self.add_model(world.spec, child, taken=names))
            elif child.tag == "include":
                info = self.include(world.spec, child, taken=names)
                if info is not None:
                    world.models.append(info)
            elif child.tag == "gui":
                self.add_gui_camera(world.spec, child)
            elif child.tag not in _IGNORED_WORLD_CHILDREN:
                self.warn(child, f"<{child.tag}> in <world> is not simulated; it was skipped")

    def add_light(self, spec: mujoco.MjSpec, light_el: ET.Element) -> None:
        """Add a `<light>` to the world body."""
        import mujoco

        kinds = {
            "directional": mujoco.mjtLightType.mjLIGHT_DIRECTIONAL,
            "point": mujoco.mjtLightType.mjLIGHT_POINT,
            "spot": mujoco.mjtLightType.mjLIGHT_SPOT,
        }
        kind = light_el.get("type", "point")
        if kind not in kinds:
            raise self.error(
                light_el, f"light type '{kind}' is not one of: {', '.join(sorted(kinds))}"
            )
        pose = self.pose(light_el)
        light = spec.worldbody.add_light(name=light_el.get("name", ""))
        light.type = kinds[kind]
        light.pos = list(pose.position)
        direction = np.array([0.0, 0.0, -1.0])
        dir_el = light_el.find("direction")
        if dir_el is not None:
            direction = np.array(self.floats(dir_el, 3))
        direction = pose.rotation() @ direction
        norm = float(np.linalg.norm(direction))
        if norm == 0.0:
            raise self.error(light_el, "light <direction> must not be the zero vector")
        light.dir = list(direction / norm)
        light.castshadow = self.flag(light_el, "cast_shadows", False)
        diffuse = light_el.find("diffuse")
        if diffuse is not None:
            light.diffuse = self.rgba(diffuse)[:3]
        specular = light_el.find("specular")
        if specular is not None:
            light.specular = self.rgba(specular)[:3]

    def add_gui_camera(self, spec: mujoco.MjSpec, gui_el: ET.Element) -> None:
        """Add the GUI's user camera as camera `gui` (Gazebo looks along +x, MuJoCo along -z)."""
        camera_el = gui_el.find("camera")
        if camera_el is None or camera_el.find("pose") is None:
            return
        pose = self.pose(camera_el)
        spec.worldbody.add_camera(name="gui", pos=list(pose.position),
                                  quat=mujoco_camera_quat(pose))

    # -- includes -------------------------------------------------------------------------------
    def include(
        self, spec: mujoco.MjSpec, include_el: ET.Element, taken: set[str]
    ) -> ModelInfo | None:
        """Add what an `<include>` names: a model (returned) or a light."""
        uri_el = include_el.find("uri")
        if uri_el is None or not (uri_el.text or "").strip():
            raise self.error(include_el, "<include> needs a <uri>")
        uri = (uri_el.text or "").strip()
        text, source, folder = self.resolve_model(uri_el, uri)
        root = self.parse(text, source, folder)
        light_el = root.find("light")
        model_el = root if root.tag == "model" else root.find("model")
        if model_el is None:
            if light_el is not None:
                if include_el.find("pose") is not None:
                    pose_el = include_el.find("pose")
                    old = light_el.find("pose")
                    if old is not None:
                        light_el.remove(old)
                    light_el.append(pose_el)  # type: ignore[arg-type]
                self.add_light(spec, light_el)
                return None
            raise self.error(uri_el, f"'{uri}' holds neither a <model> nor a <light>")
        name_el = include_el.find("name")
        name = (name_el.text or "").strip() if name_el is not None else None
        pose = self.pose(include_el) if include_el.find("pose") is not None else None
        static = (
            self.flag(include_el, "static", False)
            if include_el.find("static") is not None
            else None
        )
        return self.add_model(spec, model_el, name=name, pose=pose, static=static, taken=taken)

    def resolve_model(self, elem: ET.Element, uri: str) -> tuple[str, str, Path]:
        """Return (text, source, folder) of the model an include URI names."""
        if uri.startswith(("http://", "https://")):
            # Fuel URLs end in the model's name ("…/models/Ground Plane").
            key = uri.rstrip("/").rsplit("/", 1)[-1].strip().lower().replace(" ", "_")
            if key in _BUILTIN_MODELS:
                return _BUILTIN_MODELS[key], f"<builtin {key}>", self._base_dir
            raise self.error(
                elem,
                f"cannot fetch '{uri}': models are not downloaded; the built-in ones are "
                f"{', '.join(sorted(_BUILTIN_MODELS))}, others go in a folder on "
                f"{RESOURCE_PATH_VARIABLES[0]}",
            )
        if uri.startswith("model://"):
            name = uri[len("model://"):].split("/", 1)[0]
            for folder in self._search:
                if (folder / name).is_dir():
                    return self.read_model_dir(elem, folder / name)
            if name in _BUILTIN_MODELS:
                return _BUILTIN_MODELS[name], f"<builtin {name}>", self._base_dir
            searched = ", ".join(str(p) for p in self._search) or "(none set)"
            raise self.error(
                elem,
                f"model '{name}' not found in {RESOURCE_PATH_VARIABLES[0]} folders ({searched}); "
                f"built-in models: {', '.join(sorted(_BUILTIN_MODELS))}",
            )
        path = self.resolve_file(elem, uri)
        if path.is_dir():
            return self.read_model_dir(elem, path)
        try:
            return path.read_text(encoding="utf-8"), str(path), path.parent
        except OSError as exc:
            raise self.error(elem, f"cannot read '{path}': {exc.strerror}") from exc

    def read_model_dir(self, elem: ET.Element, folder: Path) -> tuple[str, str, Path]:
        """Return the SDF of a model folder: the file model.config names, else model.sdf."""
        candidates: list[Path] = []
        config = folder / "model.config"
        if config.is_file():
            try:
                config_root = ET.parse(config).getroot()
                candidates = [folder / (s.text or "").strip() for s in config_root.iter("sdf")]
            except ET.ParseError as exc:
                raise WorldFileError(f"model.config does not parse: {exc}", str(config)) from exc
        candidates.append(folder / "model.sdf")
        for candidate in candidates:
            if candidate.is_file():
                return candidate.read_text(encoding="utf-8"), str(candidate), folder
        raise self.error(
            elem, f"model folder '{folder}' has no model.sdf (nor a file its model.config names)"
        )

    def resolve_file(self, elem: ET.Element, uri: str) -> Path:
        """Return the path a `file://`, `package://` or relative URI names."""
        if uri.startswith("file://"):
            return Path(uri[len("file://"):])
        if uri.startswith("package://"):
            from ar4sim.packages.index import PackageNotFoundError, get_package_share_directory

            package, _, rest = uri[len("package://"):].partition("/")
            try:
                return get_package_share_directory(package) / rest
            except PackageNotFoundError as exc:
                raise self.error(elem, str(exc)) from exc
        if uri.startswith("model://"):
            name, _, rest = uri[len("model://"):].partition("/")
            for folder in self._search:
                if (folder / name).is_dir():
                    return folder / name / rest
            raise self.error(
                elem, f"model '{name}' of '{uri}' not found on {RESOURCE_PATH_VARIABLES[0]}"
            )
        path = Path(uri)
        return path if path.is_absolute() else self._base_dirs.get(id(elem), self._base_dir) / path

    # -- models -------------------------------------------------------------------------------
    def add_model(
        self,
        spec: mujoco.MjSpec,
        model_el: ET.Element,
        name: str | None = None,
        pose: Pose | None = None,
        static: bool | None = None,
        taken: set[str] | None = None,
    ) -> ModelInfo:
        """Add a `<model>` to `spec`: one body per link, joints between them, free otherwise."""
        model_name = name or model_el.get("name", "")
        if not model_name:
            raise self.error(model_el, "<model> needs a name attribute")
        existing = {b.name for b in spec.bodies}
        if (taken is not None and model_name in taken) or f"{model_name}::" in {
            n[: len(model_name) + 2] for n in existing
        }:
            raise self.error(model_el, f"a model named '{model_name}' is already in the world")
        if taken is not None:
            taken.add(model_name)
        is_static = self.flag(model_el, "static", False) if static is None else static
        T_world_model = pose if pose is not None else self.pose(model_el)
        links = model_el.findall("link")
        if not links:
            raise self.error(model_el, f"model '{model_name}' has no <link>")
        link_poses: dict[str, Pose] = {}
        link_els: dict[str, ET.Element] = {}
        for link_el in links:
            link_name = link_el.get("name", "")
            if not link_name or link_name in link_els:
                raise self.error(link_el, "every <link> needs a name, unique in its model")
            link_els[link_name] = link_el
            link_poses[link_name] = self.pose(link_el)
        # Joint tree: child link → (joint element, parent link or "world").
        parent_of: dict[str, tuple[ET.Element, str]] = {}
        for joint_el in model_el.findall("joint"):
            kind = joint_el.get("type", "")
            if kind not in JOINT_TYPES:
                raise self.error(
                    joint_el, f"joint type '{kind}' is not one of: {', '.join(JOINT_TYPES)}"
                )
            parent_el, child_el = joint_el.find("parent"), joint_el.find("child")
            if parent_el is None or child_el is None:
                raise self.error(joint_el, "<joint> needs <parent> and <child>")
            parent = (parent_el.text or "").strip().split("::")[-1]
            child = (child_el.text or "").strip().split("::")[-1]
            if child not in link_els:
                raise self.error(child_el, f"child '{child}' is not a link of '{model_name}'")
            if parent != "world" and parent not in link_els:
                raise self.error(parent_el, f"parent '{parent}' is not a link of '{model_name}'")
            if child in parent_of:
                raise self.error(joint_el, f"link '{child}' is the child of two joints")
            parent_of[child] = (joint_el, parent)
        bodies: dict[str, mujoco.MjsBody] = {}

        def build(link: str, trail: tuple[str, ...]) -> mujoco.MjsBody:
            if link in bodies:
                return bodies[link]
            if link in trail:
                raise self.error(
                    link_els[link], f"joints of '{model_name}' form a loop at '{link}'"
                )
            joint = parent_of.get(link)
            T_model_link = link_poses[link]
            if joint is None or joint[1] == "world":
                parent_body = spec.worldbody
                T_parent_link = T_world_model.compose(T_model_link)
            else:
                parent_body = build(joint[1], trail + (link,))
                T_parent_link = link_poses[joint[1]].inverse().compose(T_model_link)
            body = parent_body.add_body(
                name=f"{model_name}::{link}",
                pos=list(T_parent_link.position),
                quat=list(T_parent_link.quaternion),
            )
            bodies[link] = body
            self.fill_link(spec, body, link_els[link], f"{model_name}::{link}", is_static)
            if is_static:
                return body
            if joint is None:
                body.add_freejoint(name=f"{model_name}::{link}::free")
            else:
                self.add_joint(body, joint[0], model_name, T_model_link)
            return body

        for link_name in link_els:
            build(link_name, ())
        cameras = tuple(
            camera for link_name, link_el in link_els.items()
            for camera in self.sensors(bodies[link_name], link_el, f"{model_name}::{link_name}")
        )
        if not self.flag(model_el, "self_collide", False):
            # SDF's default: the links of one model do not collide with each other.
            names = [f"{model_name}::{n}" for n in link_els]
            for i, first_body in enumerate(names):
                for second_body in names[i + 1:]:
                    spec.add_exclude(bodyname1=first_body, bodyname2=second_body)
        for nested in model_el:
            if nested.tag in ("model", "include"):
                self.warn(nested, f"<{nested.tag}> inside model '{model_name}' (a nested model) "
                          "is not simulated; it was skipped")
        first = links[0].get("name", "")
        return ModelInfo(
            name=model_name,
            static=is_static,
            canonical_body=f"{model_name}::{first}",
            T_canonical_model=link_poses[first].inverse(),
            bodies=tuple(f"{model_name}::{n}" for n in link_els),
            joint_prefix=f"{model_name}::",
            cameras=cameras,
        )

    def sensors(self, body: mujoco.MjsBody, link_el: ET.Element, scope: str
                ) -> list[CameraSensor]:
        """Add a link's camera sensors to its body; warn of sensors of other types."""
        found: list[CameraSensor] = []
        for sensor_el in link_el.findall("sensor"):
            sensor = parse_sensor(sensor_el, self.locate, f"{scope}::{sensor_el.get('name', '')}")
            if sensor is None:
                self.warn(sensor_el, f"<sensor type=\"{sensor_el.get('type', '')}\"> of link "
                          f"'{scope}' is not simulated (cameras and depth cameras are); skipped")
                continue
            found.append(add_camera(body, sensor, f"{scope}::{sensor.name}"))
        return found

    def add_joint(
        self, body: mujoco.MjsBody, joint_el: ET.Element, model_name: str, T_model_link: Pose
    ) -> None:
        """Add the MuJoCo joint of an SDF `<joint>` to the child link's body."""
        import mujoco

        kind = joint_el.get("type", "")
        if kind == "fixed":
            return
        name = f"{model_name}::{joint_el.get('name', '')}"
        T_link_joint = self.pose(joint_el)
        if kind == "ball":
            body.add_joint(
                name=name, type=mujoco.mjtJoint.mjJNT_BALL, pos=list(T_link_joint.position)
            )
            return
        axis = np.array([0.0, 0.0, 1.0])
        axis_el = joint_el.find("axis")
        lower, upper = -math.inf, math.inf
        if axis_el is not None:
            xyz_el = axis_el.find("xyz")
            if xyz_el is not None:
                axis = np.array(self.floats(xyz_el, 3))
                in_model = self.flag(axis_el, "use_parent_model_frame", False) or (
                    xyz_el.get("expressed_in") == "__model__"
                )
                axis = (
                    T_model_link.rotation().T @ axis
                    if in_model
                    else T_link_joint.rotation() @ axis
                )
            limit_el = axis_el.find("limit")
            if limit_el is not None and kind != "continuous":
                lower = self.number(limit_el, "lower", -math.inf)
                upper = self.number(limit_el, "upper", math.inf)
        if float(np.linalg.norm(axis)) == 0.0:
            raise self.error(joint_el, "joint <axis><xyz> must not be the zero vector")
        joint = body.add_joint(
            name=name,
            type=(
                mujoco.mjtJoint.mjJNT_SLIDE if kind == "prismatic" else mujoco.mjtJoint.mjJNT_HINGE
            ),
            pos=list(T_link_joint.position),
            axis=list(axis / np.linalg.norm(axis)),
        )
        if math.isfinite(lower) and math.isfinite(upper) and lower < upper:
            joint.limited = mujoco.mjtLimited.mjLIMITED_TRUE
            # A spec made elsewhere may still read angles in degrees, MuJoCo's default.
            to_unit = math.degrees if kind != "prismatic" and _reads_degrees(body) else float
            joint.range = [to_unit(lower), to_unit(upper)]

    def fill_link(
        self, spec: mujoco.MjSpec, body: mujoco.MjsBody, link_el: ET.Element, scope: str,
        static: bool,
    ) -> None:
        """Give a link's body its inertia, collision geoms and visual geoms."""
        if not static:
            inertial = link_el.find("inertial")
            mass, com, inertia = 1.0, Pose(), np.eye(3)
            if inertial is not None:
                mass = self.number(inertial, "mass", 1.0)
                com = self.pose(inertial)
                inertia_el = inertial.find("inertia")
                if inertia_el is not None:
                    i = {k: self.number(inertia_el, k, 1.0 if k in ("ixx", "iyy", "izz") else 0.0)
                         for k in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")}
                    inertia = np.array(
                        [[i["ixx"], i["ixy"], i["ixz"]],
                         [i["ixy"], i["iyy"], i["iyz"]],
                         [i["ixz"], i["iyz"], i["izz"]]]
                    )
            if mass <= 0:
                raise self.error(link_el, f"link '{scope}' needs a <mass> > 0 kg")
            # MuJoCo takes the full inertia in the body frame: turn the inertial frame's in.
            rot = com.rotation()
            full = rot @ inertia @ rot.T
            body.explicitinertial = True
            body.mass = mass
            body.ipos = list(com.position)
            body.fullinertia = [
                full[0, 0], full[1, 1], full[2, 2], full[0, 1], full[0, 2], full[1, 2]
            ]
        for kind in ("collision", "visual"):
            for geom_el in link_el.findall(kind):
                self.add_geom(spec, body, geom_el, scope, collision=kind == "collision")

    def add_geom(
        self, spec: mujoco.MjSpec, body: mujoco.MjsBody, geom_el: ET.Element, scope: str,
        collision: bool,
    ) -> None:
        """Add one `<collision>` or `<visual>` as a geom (visuals do not collide and weigh 0)."""
        import mujoco

        geometry = geom_el.find("geometry")
        shape = next(iter(geometry), None) if geometry is not None else None
        if shape is None:
            raise self.error(geom_el, f"<{geom_el.tag}> needs a <geometry> with one of: "
                             + ", ".join(GEOMETRIES))
        pose = self.pose(geom_el)
        name = f"{scope}::{geom_el.get('name', '')}" if geom_el.get("name") else ""
        geom = body.add_geom(name=name, pos=list(pose.position), quat=list(pose.quaternion))
        t = mujoco.mjtGeom
        if shape.tag == "box":
            size_el = shape.find("size")
            if size_el is None:
                raise self.error(shape, "<box> needs a <size> (x y z, m)")
            size = self.floats(size_el, 3)
            geom.type, geom.size = t.mjGEOM_BOX, [s / 2 for s in size]
        elif shape.tag in ("cylinder", "capsule"):
            radius = self.number(shape, "radius", 0.0)
            length = self.number(shape, "length", 0.0)
            geom.type = t.mjGEOM_CYLINDER if shape.tag == "cylinder" else t.mjGEOM_CAPSULE
            geom.size = [radius, length / 2, 0.0]
            size = [radius, length]
        elif shape.tag == "sphere":
            radius = self.number(shape, "radius", 0.0)
            geom.type, geom.size = t.mjGEOM_SPHERE, [radius, 0.0, 0.0]
            size = [radius]
        elif shape.tag == "ellipsoid":
            radii_el = shape.find("radii")
            if radii_el is None:
                raise self.error(shape, "<ellipsoid> needs <radii> (x y z, m)")
            size = self.floats(radii_el, 3)
            geom.type, geom.size = t.mjGEOM_ELLIPSOID, size
        elif shape.tag == "plane":
            normal = np.array([0.0, 0.0, 1.0])
            normal_el, size_el = shape.find("normal"), shape.find("size")
            if normal_el is not None:
                normal = np.array(self.floats(normal_el, 3))
            extent = self.floats(size_el, 2) if size_el is not None else [0.0, 0.0]
            geom.type, geom.size = t.mjGEOM_PLANE, [extent[0] / 2, extent[1] / 2, 1.0]
            geom.quat = list(_quat_z_to(normal, self, shape))
            if pose.quaternion != (1.0, 0.0, 0.0, 0.0):
                geom.quat = list(Pose((0, 0, 0), pose.quaternion).compose(
                    Pose((0, 0, 0), tuple(geom.quat))).quaternion)  # type: ignore[arg-type]
            size = [1.0]
        elif shape.tag == "mesh":
            self.mesh(spec, geom, shape, f"{scope}::{geom_el.get('name', '') or len(spec.meshes)}")
            size = [1.0]
        else:
            raise self.error(
                shape, f"geometry <{shape.tag}> is not one of: {', '.join(GEOMETRIES)}"
            )
        if shape.tag != "plane" and any(s <= 0 for s in size):
            raise self.error(shape, f"<{shape.tag}> sizes must be > 0 m, got {size}")
        if collision:
            geom.group = 3
            friction = geom_el.find("surface/friction/ode/mu")
            if friction is not None:
                geom.friction = [self.floats(friction, 1)[0], 0.005, 0.0001]
        else:
            geom.contype, geom.conaffinity, geom.group = 0, 0, 0
            geom.density = 0.0
            material = geom_el.find("material")
            color = None
            if material is not None:
                color = material.find("diffuse")
                if color is None:
                    color = material.find("ambient")
            if color is not None:
                geom.rgba = self.rgba(color)

    def mesh(
        self, spec: mujoco.MjSpec, geom: mujoco.MjsGeom, shape: ET.Element, name: str
    ) -> None:
        """Point a geom at a mesh file (STL, OBJ or MSH), scaled as `<scale>` says."""
        import mujoco

        uri_el = shape.find("uri")
        if uri_el is None or not (uri_el.text or "").strip():
            raise self.error(shape, "<mesh> needs a <uri>")
        path = self.resolve_file(uri_el, (uri_el.text or "").strip())
        if path.suffix.lower() not in MESH_SUFFIXES:
            raise self.error(
                uri_el, f"mesh '{path.name}' is not a format MuJoCo reads "
                f"({', '.join(MESH_SUFFIXES)}); convert it, e.g. to .stl"
            )
        if not path.is_file():
            raise self.error(uri_el, f"mesh file '{path}' does not exist")
        scale_el = shape.find("scale")
        scale = self.floats(scale_el, 3) if scale_el is not None else [1.0, 1.0, 1.0]
        spec.add_mesh(name=name, file=str(path), scale=scale)
        geom.type = mujoco.mjtGeom.mjGEOM_MESH
        geom.meshname = name


def _reads_degrees(body: mujoco.MjsBody) -> bool:
    """Return whether the spec holding `body` reads angles in degrees."""
    return bool(body.compiler.degree)


def _quat_z_to(normal: np.ndarray, loader: _Loader, elem: ET.Element) -> np.ndarray:
    """Return the quaternion turning +z onto `normal`."""
    norm = float(np.linalg.norm(normal))
    if norm == 0.0:
        raise loader.error(elem, "plane <normal> must not be the zero vector")
    n = normal / norm
    z = np.array([0.0, 0.0, 1.0])
    axis = np.cross(z, n)
    s = float(np.linalg.norm(axis))
    c = float(np.dot(z, n))
    if s < 1e-12:
        return np.array([1.0, 0.0, 0.0, 0.0]) if c > 0 else np.array([0.0, 1.0, 0.0, 0.0])
    angle = math.atan2(s, c)
    axis /= s
    return np.array([math.cos(angle / 2), *(math.sin(angle / 2) * axis)])
