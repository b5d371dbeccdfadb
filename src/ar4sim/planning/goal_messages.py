"""The goal constraints a move_group client sends, as values to fill moveit_msgs/Constraints.

What MoveGroupInterface (and pymoveit2) put in a goal: each joint held within 1e-4 rad, or the
tip link's origin within a 1 mm sphere and its orientation within 0.001 rad about each axis,
every constraint of weight 1. The CLI, the viewer's planning panel and the gamepad's reset all
build their goals here. Plain data in and out: nothing heavy is imported.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

JOINT_TOLERANCE_RAD = 1e-4
POSE_POSITION_TOLERANCE_M = 0.001
POSE_ORIENTATION_TOLERANCE_RAD = 0.001
SPHERE = 2  # shape_msgs/msg/SolidPrimitive SPHERE


def joint_constraints(positions: Mapping[str, float]) -> dict[str, Any]:
    """Return Constraints values holding each joint at its position."""
    return {"joint_constraints": [
        {"joint_name": name, "position": float(value), "tolerance_above": JOINT_TOLERANCE_RAD,
         "tolerance_below": JOINT_TOLERANCE_RAD, "weight": 1.0}
        for name, value in positions.items()]}


def pose_constraints(pose: Sequence[float], link: str, frame: str) -> dict[str, Any]:
    """Return Constraints values for `link` at `pose` (x y z qx qy qz qw) in `frame`."""
    x, y, z, qx, qy, qz, qw = (float(v) for v in pose)
    header = {"frame_id": frame}
    return {
        "position_constraints": [{
            "header": header, "link_name": link,
            "constraint_region": {
                "primitives": [{"type": SPHERE, "dimensions": [POSE_POSITION_TOLERANCE_M]}],
                "primitive_poses": [{"position": {"x": x, "y": y, "z": z},
                                     "orientation": {"w": 1.0}}],
            },
            "weight": 1.0,
        }],
        "orientation_constraints": [{
            "header": header, "link_name": link,
            "orientation": {"x": qx, "y": qy, "z": qz, "w": qw},
            "absolute_x_axis_tolerance": POSE_ORIENTATION_TOLERANCE_RAD,
            "absolute_y_axis_tolerance": POSE_ORIENTATION_TOLERANCE_RAD,
            "absolute_z_axis_tolerance": POSE_ORIENTATION_TOLERANCE_RAD,
            "weight": 1.0,
        }],
    }
