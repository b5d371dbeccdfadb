"""robot_state_publisher's transforms match forward kinematics of the AR4 description."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ar4sim.description.kinematics import KinematicTree
from ar4sim.description.urdf import parse_urdf
from ar4sim.description.xacro import process_xacro
from ar4sim.nodes.robot_state_publisher.transforms import (
    JointTransforms,
    PublishRateLimit,
    Transform,
)
from ar4sim.packages.index import get_package_share_directory
from ar4sim.sim.pose import quat_to_matrix


def _ar4_urdf(prefix: str = "") -> str:
    path = get_package_share_directory("annin_ar4_description") / "urdf" / "ar_gazebo.urdf.xacro"
    return process_xacro(path, {"ar_model": "mk3", "tf_prefix": prefix, "namespace": "/left",
                                "simulation_controllers": "controllers.yaml"})


def _matrix(t: Transform) -> np.ndarray:
    x, y, z, w = t.rotation
    m = np.eye(4)
    m[:3, :3] = quat_to_matrix(np.array([w, x, y, z]))
    m[:3, 3] = t.translation
    return m


def _chain(transforms: list[Transform], root: str) -> dict[str, np.ndarray]:
    """Compose parent → child transforms into poses of every frame in `root`."""
    by_child = {t.child: t for t in transforms}
    poses = {root: np.eye(4)}

    def pose(frame: str) -> np.ndarray:
        if frame not in poses:
            t = by_child[frame]
            poses[frame] = pose(t.parent) @ _matrix(t)
        return poses[frame]

    for frame in by_child:
        pose(frame)
    return poses


def test_static_plus_moving_transforms_equal_forward_kinematics() -> None:
    model = parse_urdf(_ar4_urdf())
    transforms = JointTransforms(model)
    tree = KinematicTree(model)
    rng = np.random.default_rng(7)
    for _ in range(5):
        q = {f"joint_{i}": float(rng.uniform(-1.2, 1.2)) for i in range(1, 7)}
        q["gripper_jaw1_joint"] = float(rng.uniform(0, 0.014))
        moving = transforms.moving_transforms(q)
        poses = _chain(transforms.static_transforms() + moving, model.root)
        expected = tree.forward(q)
        for link, T in expected.items():
            np.testing.assert_allclose(poses[link], T, atol=1e-9, err_msg=link)


def test_fixed_joints_are_static_and_mimic_jaw_is_filled_in() -> None:
    model = parse_urdf(_ar4_urdf())
    transforms = JointTransforms(model)
    static = {(t.parent, t.child) for t in transforms.static_transforms()}
    assert ("world", "base_link") in static
    assert ("link_6", "ee_link") in static
    assert ("ee_link", "gripper_base_link") in static
    moving = transforms.moving_transforms({"gripper_jaw1_joint": 0.01})
    assert [(t.parent, t.child) for t in moving] == [
        ("gripper_base_link", "gripper_jaw1_link"), ("gripper_base_link", "gripper_jaw2_link")]
    # An explicit value for the mimic joint wins over its source.
    explicit = transforms.moving_transforms({"gripper_jaw1_joint": 0.01, "gripper_jaw2_joint": 0})
    jaw2 = next(t for t in explicit if t.child == "gripper_jaw2_link")
    assert jaw2.translation == pytest.approx((0.0, -0.036, 0.0))


def test_frame_prefix_goes_in_front_of_both_frame_ids_and_unknown_joints_are_ignored() -> None:
    model = parse_urdf(_ar4_urdf())
    transforms = JointTransforms(model, frame_prefix="left/")
    moving = transforms.moving_transforms({"joint_1": 0.5, "no_such_joint": 1.0,
                                           "joint_2": math.nan})
    assert [(t.parent, t.child) for t in moving] == [("left/base_link", "left/link_1")]
    assert all(t.parent.startswith("left/") for t in transforms.static_transforms())


def test_rate_limit_follows_stamps_not_wall_time() -> None:
    limit = PublishRateLimit(20.0)  # floor(1000/20) = 50 ms
    names = ["joint_1", "joint_2"]
    assert not limit.accept(names, 0)  # zero stamps never publish
    ms = 1_000_000
    assert limit.accept(names, 100 * ms)
    assert not limit.accept(names, 140 * ms)
    assert limit.accept(names, 150 * ms)
    # A 100 Hz stream gives 20 Hz of tf.
    published = sum(limit.accept(names, (200 + 10 * k) * ms) for k in range(100))
    assert published == 20
    assert PublishRateLimit(20.0, ignore_timestamp=True).accept(names, 0)
    # The world was reset: stamps start again near zero and publish again.
    assert limit.accept(names, 60 * ms)
    assert not limit.accept(names, 70 * ms)
    limit.clear()
    assert limit.accept(names, 70 * ms)
