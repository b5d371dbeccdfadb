"""A MuJoCo twin of the real arm, for one question: does this pose make the arm hit itself.

The twin is built from the same URDF as the robot (collision shapes only; it never simulates
dynamics): a pose is written into qpos, `mj_kinematics` places the links and `mj_collision` lists
the touching geoms. Pairs that always touch by construction are excluded once, at build time:
links joined by one moving joint (after merging links welded by fixed joints, as MoveIt's
adjacency does) and the SRDF's disabled pairs. The guard asks it about short joint-space
segments ahead of the arm; one check costs a few microseconds.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ar4sim.control.errors import DescriptionError
from ar4sim.description.mjspec import COLLISION_GROUP, robot_spec
from ar4sim.description.srdf import SemanticModel, parse_srdf
from ar4sim.description.urdf import UrdfModel, parse_urdf

if TYPE_CHECKING:
    import mujoco

AR4_MODELS = ("mk1", "mk2", "mk3")

# A segment is sampled so that no joint moves more than this between two checked poses: the
# thinnest AR4 collision shape (the wrist neck, 18 mm radius) subtends about 0.06 rad at the
# 0.3 m of the upper arm, so half of that cannot step over it.
DEFAULT_MAX_STEP_RAD = 0.03
# A far position target would otherwise cost one check per 0.03 rad: past this many samples the
# step grows instead (a target that far is unusual; the guard re-checks every cycle anyway).
MAX_SAMPLES = 64


@dataclass(frozen=True)
class SelfContact:
    """Two links of the arm in contact, in name order, and how deep they overlap (m, >= 0)."""

    first: str
    second: str
    depth_m: float

    def describe(self) -> str:
        """Return e.g. `link_2/link_4 (4.2 mm)`."""
        return f"{self.first}/{self.second} ({self.depth_m * 1000:.1f} mm)"


@dataclass(frozen=True)
class SegmentHit:
    """The first pose of a segment found in self-collision, and its contacts (deepest first)."""

    positions: tuple[float, ...]
    contacts: tuple[SelfContact, ...]

    @property
    def depth_m(self) -> float:
        """Return the deepest overlap of this pose (m)."""
        return self.contacts[0].depth_m if self.contacts else 0.0


class CollisionTwin:
    """A collision-only MuJoCo copy of one arm; `joints` fixes the order of every position list.

    Joints of the URDF outside `joints` (the gripper jaws) stay at `fixed_positions` (default 0).
    Not thread-safe: it owns one MjData, and the guard that uses it runs in one loop.
    """

    def __init__(
        self,
        robot: UrdfModel | str,
        joints: Sequence[str],
        semantic: SemanticModel | str | None = None,
        fixed_positions: Mapping[str, float] | None = None,
    ) -> None:
        import mujoco

        model = robot if isinstance(robot, UrdfModel) else parse_urdf(robot, "<robot_description>")
        srdf = parse_srdf(semantic, "<robot_description_semantic>") if isinstance(
            semantic, str) else semantic
        moving = {j.name: j for j in model.walk() if j.type != "fixed"}
        unknown = [j for j in joints if j not in moving]
        if unknown or not joints:
            raise DescriptionError(
                f"collision twin: joints {unknown or '(none)'} are not moving joints of robot "
                f"'{model.name}'; valid: {', '.join(moving)}"
            )
        try:
            spec = robot_spec(model, srdf)
        except Exception as exc:  # DescriptionError of the description layer, ValueError of MuJoCo
            raise DescriptionError(f"collision twin: cannot build robot '{model.name}': {exc}") \
                from exc
        spec.modelname = f"{model.name}_twin"
        # The twin's own adjacency list decides which neighbours are ignored, not MuJoCo's
        # parent filter, which misses links welded to their parent by a fixed joint.
        spec.option.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_FILTERPARENT)
        bodies = {body.name for body in spec.bodies if body is not spec.worldbody}
        for first, second in sorted(_adjacent_links(model)):
            if first in bodies and second in bodies:
                spec.add_exclude(bodyname1=first, bodyname2=second)
        for body in spec.bodies:
            for geom in body.geoms:
                if geom.group != COLLISION_GROUP:
                    geom.contype = 0
                    geom.conaffinity = 0
        try:
            self._model: mujoco.MjModel = spec.compile()
        except ValueError as exc:
            raise DescriptionError(f"collision twin: MuJoCo refuses robot '{model.name}': {exc}") \
                from exc
        self._data = mujoco.MjData(self._model)
        self.joints = tuple(joints)
        self.robot_name = model.name
        addresses = [int(self._model.joint(name).qposadr[0]) for name in joints]
        # One slice write where the joints sit side by side in qpos (the usual case) is several
        # times cheaper than a fancy-index write, and this runs inside the 60 Hz cycle.
        contiguous = addresses == list(range(addresses[0], addresses[0] + len(addresses)))
        self._qpos: slice | list[int] = (
            slice(addresses[0], addresses[0] + len(addresses)) if contiguous else addresses)
        self._qpos_array = self._data.qpos
        for name, value in (fixed_positions or {}).items():
            if name not in moving:
                raise DescriptionError(
                    f"collision twin: fixed joint position for unknown joint '{name}'; valid: "
                    f"{', '.join(moving)}"
                )
            self._data.qpos[int(self._model.joint(name).qposadr[0])] = value
        self._mimics = [
            (int(self._model.joint(j.name).qposadr[0]),
             int(self._model.joint(j.mimic.joint).qposadr[0]),
             j.mimic.multiplier, j.mimic.offset)
            for j in moving.values() if j.mimic is not None
        ]
        self._body_names = [self._model.body(b).name for b in range(self._model.nbody)]
        self._kinematics = mujoco.mj_kinematics
        self._collision = mujoco.mj_collision

    @classmethod
    def for_ar4(
        cls, ar_model: str, tf_prefix: str = "", include_gripper: bool = True
    ) -> CollisionTwin:
        """Return the twin of an AR4 `ar_model` as this project's description packages draw it.

        Its joints are `<tf_prefix>joint_1` … `_6`; the jaws stay closed.
        """
        from ar4sim.description.xacro import process_xacro
        from ar4sim.packages.index import get_package_share_directory

        if ar_model not in AR4_MODELS:
            raise DescriptionError(
                f"collision twin: unknown ar_model '{ar_model}'; valid: {', '.join(AR4_MODELS)}")
        gripper = "true" if include_gripper else "false"
        urdf = process_xacro(
            get_package_share_directory("annin_ar4_description") / "urdf" / "ar.urdf.xacro",
            {"ar_model": ar_model, "tf_prefix": tf_prefix, "include_gripper": gripper},
        )
        srdf = process_xacro(
            get_package_share_directory("annin_ar4_moveit_config") / "srdf" / "ar.srdf.xacro",
            {"name": ar_model, "tf_prefix": tf_prefix, "include_gripper": gripper},
        )
        return cls(urdf, [f"{tf_prefix}joint_{i}" for i in range(1, 7)], srdf)

    def contacts(self, positions: Sequence[float]) -> tuple[SelfContact, ...]:
        """Return the arm's self-contacts at `positions` (rad, `joints` order), deepest first."""
        if not self._place(positions):
            return ()
        return self._found()

    def first_hit(
        self,
        start: Sequence[float],
        end: Sequence[float],
        max_step_rad: float = DEFAULT_MAX_STEP_RAD,
    ) -> SegmentHit | None:
        """Return the first colliding pose on the straight segment after `start` up to `end`.

        `start` itself is not checked (the arm is already there); `end` is checked first, as
        the pose a command leads to is the likeliest to collide.
        """
        a = np.asarray(start, dtype=float)
        delta = np.asarray(end, dtype=float) - a
        span = float(np.max(np.abs(delta))) if len(a) else 0.0
        steps = max(1, min(MAX_SAMPLES, math.ceil(span / max_step_rad)))
        fractions = np.arange(1, steps + 1, dtype=float) / steps
        poses = a + np.outer(fractions, delta)
        for k in (steps - 1, *range(steps - 1)):
            if self._place(poses[k]):
                return SegmentHit(tuple(float(v) for v in poses[k]), self._found())
        return None

    def _place(self, positions: Sequence[float]) -> bool:
        """Write `positions`, place the links and return whether any pair touches."""
        qpos = self._qpos_array
        qpos[self._qpos] = positions
        for to, source, gain, offset in self._mimics:
            qpos[to] = gain * qpos[source] + offset
        self._kinematics(self._model, self._data)
        self._collision(self._model, self._data)
        return bool(self._data.ncon > 0)

    def _found(self) -> tuple[SelfContact, ...]:
        model, data = self._model, self._data
        best: dict[tuple[str, str], float] = {}
        for i in range(data.ncon):
            contact = data.contact[i]
            names = sorted((self._body_names[model.geom_bodyid[contact.geom[0]]],
                            self._body_names[model.geom_bodyid[contact.geom[1]]]))
            pair = (names[0], names[1])
            best[pair] = max(best.get(pair, 0.0), max(0.0, -float(contact.dist)))
        found = [SelfContact(a, b, depth) for (a, b), depth in best.items()]
        found.sort(key=lambda c: -c.depth_m)
        return tuple(found)


def _adjacent_links(model: UrdfModel) -> set[tuple[str, str]]:
    """Return the link pairs that touch by construction: one moving joint apart, fixed merged."""
    group: dict[str, str] = {model.root: model.root}
    for joint in model.walk():
        # A link welded to its parent shares the parent's rigid group.
        group[joint.child] = group[joint.parent] if joint.type == "fixed" else joint.child
    members: dict[str, list[str]] = {}
    for link, root in group.items():
        members.setdefault(root, []).append(link)
    pairs: set[tuple[str, str]] = set()

    def add(first: str, second: str) -> None:
        if first != second:
            a, b = sorted((first, second))
            pairs.add((a, b))

    for links in members.values():
        for i, first in enumerate(links):
            for second in links[i + 1:]:
                add(first, second)
    for joint in model.walk():
        if joint.type == "fixed":
            continue
        for first in members[group[joint.parent]]:
            for second in members[group[joint.child]]:
                add(first, second)
    return pairs
