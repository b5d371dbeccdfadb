"""A camera that frames every model of a world: a three-quarter view of their bounding box.

A world file's GUI camera is placed for Gazebo's resizable window, not for a picture of fixed
size; this camera is placed from what the world holds and from the picture's field of view.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from ar4sim.sim.pose import Pose, Vector
from ar4sim.sim.render import RenderError

if TYPE_CHECKING:
    import mujoco

#: The view's heading (rad, from +x towards +y, as `--pose`'s yaw): looking towards -x and +y,
#: from the front right, 45° off the world files' GUI cameras, which look along +y.
VIEW_YAW_RAD = 0.75 * math.pi
#: The view's tilt (rad, positive looks down, as `--pose`'s pitch): the GUI camera's.
VIEW_PITCH_RAD = 0.5
#: The share of the picture's width (and of its height) kept clear at each side.
MARGIN = 0.06
#: The smallest box framed (m a side): a single small body is still seen from a distance.
MIN_SIZE_M = 0.1

# The eight corners of a unit box, as signs.
_CORNERS = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], dtype=float)


def visible_box(model: mujoco.MjModel, data: mujoco.MjData,
                geomgroup: Sequence[int] = (1, 1, 1, 0, 0, 0)) -> tuple[Vector, Vector]:
    """Return the world-frame bounding box (lower and upper corner, m) of the geoms drawn.

    Drawn means in a group that `geomgroup` shows (MuJoCo's default shows 0-2, not the collision
    geoms); planes are left out, since a ground plane is drawn as far as the eye goes. With
    nothing left, the box is the model's own extent around its centre.
    """
    import mujoco

    shown = np.array([bool(geomgroup[g]) if 0 <= g < len(geomgroup) else False
                      for g in model.geom_group], dtype=bool)
    keep = np.nonzero(shown & (model.geom_type != mujoco.mjtGeom.mjGEOM_PLANE))[0]
    if keep.size == 0:
        centre = np.array(model.stat.center, dtype=float)
        half = np.full(3, max(float(model.stat.extent), MIN_SIZE_M) / 2)
        return centre - half, centre + half
    # geom_aabb: each geom's box in its own frame, as centre (3) and half sizes (3).
    aabb = model.geom_aabb[keep]
    local = aabb[:, None, :3] + aabb[:, None, 3:] * _CORNERS[None]
    rotations = data.geom_xmat[keep].reshape(-1, 3, 3)
    world = np.einsum("gij,gkj->gki", rotations, local) + data.geom_xpos[keep][:, None, :]
    points = world.reshape(-1, 3)
    return points.min(axis=0), points.max(axis=0)


def fit_camera(lower: Vector, upper: Vector, fovy_deg: float, aspect: float,
               yaw_rad: float = VIEW_YAW_RAD, pitch_rad: float = VIEW_PITCH_RAD,
               margin: float = MARGIN) -> Pose:
    """Return the camera pose (Gazebo's: it looks along +x, z up) that frames the box.

    The camera is turned by `yaw_rad` and `pitch_rad`, its vertical field of view is
    `fovy_deg` and its picture `aspect` (width / height) wide; it stands where the box's
    projection is centred and fills the picture but for `margin` of it at each side, exactly on
    one axis, with more room on the other.
    """
    if not 0.0 <= margin < 0.5:
        raise RenderError(f"a framing margin must be in [0, 0.5), got {margin}")
    lower, upper = np.asarray(lower, dtype=float), np.asarray(upper, dtype=float)
    centre = (lower + upper) / 2
    half = np.maximum((upper - lower) / 2, MIN_SIZE_M / 2)
    corners = centre + half * _CORNERS
    orientation = Pose.from_xyz_rpy(0.0, 0.0, 0.0, 0.0, pitch_rad, yaw_rad)
    R = orientation.rotation()
    forward, right, up = R[:, 0], -R[:, 1], R[:, 2]
    depth = corners @ forward
    tan_v = math.tan(math.radians(fovy_deg) / 2) * (1 - 2 * margin)
    tan_h = tan_v * aspect
    across_h, across_v = corners @ right, corners @ up
    # The farther of the two depths at which the box fills the picture on one axis keeps it
    # inside on both.
    camera_depth = min(_filling_depth(across_h, depth, tan_h),
                       _filling_depth(across_v, depth, tan_v))
    distance = depth - camera_depth
    position = (_centred(across_h, distance) * right + _centred(across_v, distance) * up
                + camera_depth * forward)
    return Pose.from_arrays(position, np.array(orientation.quaternion))


def _filling_depth(across: Vector, depth: Vector, tan: float) -> float:
    """Return the camera's depth at which points fill its view across, both sides touching."""
    # A point is inside both side planes when |across - c| <= tan (depth - c_depth); each plane
    # touching its outermost point fixes (c, c_depth), and the two add up to c_depth.
    low = float(np.min(across + tan * depth))
    high = float(np.min(tan * depth - across))
    return (low + high) / (2 * tan)


def _centred(across: Vector, distance: Vector) -> float:
    """Return the camera's offset across at which the points' projections are centred."""
    # The projections' extremes add up to zero there; their sum falls as the offset grows, so
    # halving the interval between the points' own extremes finds it.
    low, high = float(np.min(across)), float(np.max(across))
    for _ in range(60):
        middle = (low + high) / 2
        seen = (across - middle) / distance
        if float(np.max(seen) + np.min(seen)) > 0:
            low = middle
        else:
            high = middle
    return (low + high) / 2
