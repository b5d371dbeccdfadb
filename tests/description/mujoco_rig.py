"""Two-arm MuJoCo worlds built from the AR4 description, the way the simulated world builds them."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass

import mujoco

from ar4sim.description.mjspec import RobotInSpec, attach_robot
from ar4sim.packages.index import get_package_share_directory

from .ar4_files import gazebo_urdf, srdf


@dataclass(frozen=True)
class At:
    """A pose: position (m) and quaternion (w x y z)."""

    position: tuple[float, float, float]
    quaternion: tuple[float, float, float, float] = (1.0, 0.0, 0.0, 0.0)


def empty_world_gravity_z() -> float:
    """Return the z gravity (m/s²) of the shipped empty.world."""
    path = get_package_share_directory("annin_ar4_gazebo") / "worlds" / "empty.world"
    text = ET.parse(path).getroot().findtext("world/gravity")
    assert text is not None, f"{path} has no <gravity>"
    return float(text.split()[2])


def world_spec(gravity_z: float) -> mujoco.MjSpec:
    """Return an empty world with a 1 ms step, like empty.world but with the gravity given."""
    spec = mujoco.MjSpec()
    spec.option.timestep = 0.001
    spec.option.gravity = [0.0, 0.0, gravity_z]
    return spec


def two_arms(
    gravity_z: float = 0.0, model: str = "mk3"
) -> tuple[mujoco.MjSpec, mujoco.MjModel, mujoco.MjData, RobotInSpec, RobotInSpec]:
    """Return a world with /left at x = -0.5 and /right at x = +0.5, compiled."""
    spec = world_spec(gravity_z)
    left = attach_robot(spec, gazebo_urdf(model, "/left"), "left/", At((-0.5, 0.0, 0.0)),
                        srdf(model))
    right = attach_robot(spec, gazebo_urdf(model, "/right"), "right/", At((0.5, 0.0, 0.0)),
                         srdf(model))
    m = spec.compile()
    return spec, m, mujoco.MjData(m), left, right


def set_joint(m: mujoco.MjModel, d: mujoco.MjData, joint: str, value: float) -> None:
    """Put joint `joint` and its actuator's command (and slewed set-point) at `value`."""
    d.joint(joint).qpos = value
    actuator = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_ACTUATOR, joint)
    if actuator >= 0:
        d.ctrl[m.actuator_ctrladr[actuator]] = value
        if m.actuator_actnum[actuator]:
            d.act[m.actuator_actadr[actuator]] = value
