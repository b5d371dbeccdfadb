"""The URDF's kinematics against the AR4 facts, computed here independently from the table."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ar4sim.description.kinematics import KinematicTree
from ar4sim.description.urdf import parse_urdf

from .ar4_files import MODELS, expand, gazebo_urdf

PI = math.pi
L6 = {"mk1": 0.03625, "mk2": 0.03625, "mk3": 0.041}
LIMITS_DEG = {
    "mk1": [(-170, 170), (-42, 90), (-89, 52), (-165, 165), (-105, 105), (-155, 155)],
    "mk2": [(-170, 170), (-42, 90), (-89, 52), (-165, 165), (-105, 105), (-155, 155)],
    "mk3": [(-170, 170), (-42, 90), (-89, 52), (-180, 180), (-105, 105), (-180, 180)],
}


def rot(axis: str, angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    if axis == "x":
        return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
    if axis == "y":
        return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def frame(xyz: tuple[float, float, float], rpy: tuple[float, float, float]) -> np.ndarray:
    t = np.eye(4)
    t[:3, :3] = rot("z", rpy[2]) @ rot("y", rpy[1]) @ rot("x", rpy[0])
    t[:3, 3] = xyz
    return t


def turn(axis: tuple[float, float, float], q: float) -> np.ndarray:
    # Rotation about a signed coordinate axis, written without the code under test.
    t = np.eye(4)
    index = int(np.argmax(np.abs(axis)))
    t[:3, :3] = rot("xyz"[index], q * float(np.sign(axis[index])))
    return t


def slide(axis: tuple[float, float, float], d: float) -> np.ndarray:
    t = np.eye(4)
    t[:3, 3] = np.array(axis) * d
    return t


def facts_chain(model: str, q: list[float], jaw: float) -> dict[str, np.ndarray]:
    """Return every link pose in base_link from the facts table."""
    table = [
        ("link_1", (0, 0, 0), (PI, 0, 0), (0, 0, 1)),
        ("link_2", (0, 0.0642, -0.16977), (1.5708, 0, -1.5708), (0, 0, -1)),
        ("link_3", (0, -0.305, 0.007), (0, 0, 3.1416), (0, 0, -1)),
        ("link_4", (0, 0, 0), (1.5708, 0, -1.5708), (0, 0, -1)),
        ("link_5", (0, 0, -0.22263), (PI, 0, -1.5708), (1, 0, 0)),
        ("link_6", (0, 0, L6[model]), (0, 0, 3.1416), (0, 0, 1)),
    ]
    poses = {"base_link": np.eye(4)}
    t = np.eye(4)
    for (name, xyz, rpy, axis), value in zip(table, q, strict=True):
        t = t @ frame(xyz, rpy) @ turn(axis, value)
        poses[name] = t
    poses["ee_link"] = t @ frame((0, 0, 0), (0, 0, 0))
    gripper = poses["ee_link"] @ frame((0, 0, 0), (-1.5708, 0, 0))
    poses["gripper_base_link"] = gripper
    poses["gripper_jaw1_link"] = gripper @ frame((0, -0.036, 0), (0, 0, 0)) @ slide((-1, 0, 0), jaw)
    poses["gripper_jaw2_link"] = gripper @ frame((0, -0.036, 0), (0, -PI, 0)) @ slide(
        (-1, 0, 0), jaw
    )
    return poses


@pytest.mark.parametrize("model", MODELS)
def test_forward_kinematics_matches_the_facts(model: str) -> None:
    urdf = parse_urdf(gazebo_urdf(model))
    tree = KinematicTree(urdf)
    rng = np.random.default_rng(4)
    for _ in range(25):
        q = [rng.uniform(math.radians(lo), math.radians(hi)) for lo, hi in LIMITS_DEG[model]]
        jaw = rng.uniform(0.0, 0.014)
        values = {f"joint_{i + 1}": v for i, v in enumerate(q)} | {"gripper_jaw1_joint": jaw}
        got = tree.forward(values)
        expected = facts_chain(model, q, jaw)
        # The URDF root is `world`; base_joint is the identity here.
        assert np.allclose(got["base_link"], np.eye(4), atol=1e-15)
        for link, pose in expected.items():
            err = np.abs(got[link][:3, 3] - pose[:3, 3]).max()
            assert err < 1e-9, f"{model} {link}: position off by {err} m"
            assert np.abs(got[link][:3, :3] - pose[:3, :3]).max() < 1e-9, f"{model} {link}"


@pytest.mark.parametrize("model", MODELS)
def test_limits_are_the_facts_exactly(model: str) -> None:
    urdf = parse_urdf(gazebo_urdf(model))
    for i, (lo, hi) in enumerate(LIMITS_DEG[model]):
        limit = urdf.joints[f"joint_{i + 1}"].limit
        assert limit is not None
        assert limit.lower == lo * (math.pi / 180.0)
        assert limit.upper == hi * (math.pi / 180.0)
        assert limit.velocity == 1.0472
        assert limit.effort == -1
    jaw1, jaw2 = urdf.joints["gripper_jaw1_joint"], urdf.joints["gripper_jaw2_joint"]
    assert jaw1.limit is not None and jaw2.limit is not None
    assert (jaw1.limit.lower, jaw1.limit.upper, jaw1.limit.velocity) == (0.0, 0.014, 1.0)
    assert (jaw1.limit.effort, jaw2.limit.effort) == (-1.0, 1000.0)
    assert jaw2.mimic is not None
    assert (jaw2.mimic.joint, jaw2.mimic.multiplier, jaw2.mimic.offset) == (
        "gripper_jaw1_joint", 1.0, 0.0
    )


def test_jacobian_matches_finite_differences() -> None:
    tree = KinematicTree(parse_urdf(gazebo_urdf("mk2")))
    q = {f"joint_{i + 1}": 0.2 * (i + 1) - 0.5 for i in range(6)} | {"gripper_jaw1_joint": 0.01}
    for link in ("ee_link", "gripper_jaw2_link"):
        jac = tree.jacobian(link, q)
        base = tree.link_pose(link, q)
        eps = 1e-7
        for column, name in enumerate(tree.joint_names):
            moved = dict(q)
            moved[name] += eps
            pose = tree.link_pose(link, moved)
            linear = (pose[:3, 3] - base[:3, 3]) / eps
            skew = (pose[:3, :3] - base[:3, :3]) @ base[:3, :3].T / eps
            angular = np.array([skew[2, 1], skew[0, 2], skew[1, 0]])
            assert np.allclose(jac[:3, column], linear, atol=1e-5), (link, name)
            assert np.allclose(jac[3:, column], angular, atol=1e-5), (link, name)


def test_the_mimic_jaw_is_computed_not_given() -> None:
    tree = KinematicTree(parse_urdf(expand("ar.urdf.xacro", (("ar_model", "mk3"),))))
    assert "gripper_jaw2_joint" not in tree.joint_names
    values = tree.joint_values({"gripper_jaw1_joint": 0.01})
    assert values["gripper_jaw2_joint"] == 0.01
    poses = tree.forward({"gripper_jaw1_joint": 0.01})
    gap = np.linalg.norm(poses["gripper_jaw1_link"][:3, 3] - poses["gripper_jaw2_link"][:3, 3])
    assert gap == pytest.approx(0.02, abs=1e-9)
