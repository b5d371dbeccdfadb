"""The world's own models on the page (everything but the robots drawn from their descriptions).

Their shapes come from the world's scene service: a body frame per moving or fixed body, its
geoms as children, posed from the world's state a few times a second. Planes are left to the
page's grid; geoms in MuJoCo's hidden groups (3 and up) are collision copies and not drawn.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

import numpy as np

from ar4sim.viewer.scene import pose_of, rgb255

VISIBLE_GROUPS = 3


def _quat_matrix(position: Any, quaternion: Any) -> np.ndarray:
    from ar4sim.sim.pose import quat_to_matrix

    T = np.eye(4)
    T[:3, :3] = quat_to_matrix(np.asarray(quaternion, dtype=float))
    T[:3, 3] = position
    return T


def _add_geom(scene: Any, name: str, model: Any, geom: int) -> Any:
    import mujoco

    kind = int(model.geom_type[geom])
    size = model.geom_size[geom]
    material = int(model.geom_matid[geom])
    rgba = model.mat_rgba[material] if material >= 0 else model.geom_rgba[geom]
    wxyz, position = pose_of(_quat_matrix(model.geom_pos[geom], model.geom_quat[geom]))
    common = {"wxyz": wxyz, "position": position, "color": rgb255(tuple(rgba)),
              "opacity": None if rgba[3] >= 1.0 else float(rgba[3])}
    if kind == mujoco.mjtGeom.mjGEOM_BOX:
        return scene.add_box(name, dimensions=tuple(2.0 * size), **common)
    if kind == mujoco.mjtGeom.mjGEOM_SPHERE:
        return scene.add_icosphere(name, radius=float(size[0]), **common)
    if kind in (mujoco.mjtGeom.mjGEOM_CYLINDER, mujoco.mjtGeom.mjGEOM_CAPSULE):
        return scene.add_cylinder(name, radius=float(size[0]), height=2.0 * float(size[1]),
                                  **common)
    if kind == mujoco.mjtGeom.mjGEOM_ELLIPSOID:
        return scene.add_icosphere(name, radius=1.0, scale=tuple(float(v) for v in size),
                                   **common)
    if kind == mujoco.mjtGeom.mjGEOM_MESH:
        mesh = int(model.geom_dataid[geom])
        v0, nv = int(model.mesh_vertadr[mesh]), int(model.mesh_vertnum[mesh])
        f0, nf = int(model.mesh_faceadr[mesh]), int(model.mesh_facenum[mesh])
        return scene.add_mesh_simple(name, vertices=model.mesh_vert[v0:v0 + nv].astype(np.float32),
                                     faces=model.mesh_face[f0:f0 + nf].astype(np.uint32),
                                     **common)
    return None  # planes (the grid stands for them) and height fields


class WorldModelsDrawing:
    """The shapes of the world's models other than the robots, under `/world_models`."""

    def __init__(self, scene: Any) -> None:
        self.scene = scene
        self.generation = 0
        self.bodies: dict[int, Any] = {}
        self.names: dict[int, str] = {}

    def rebuild(self, model: Any, generation: int, robot_models: Iterable[str]) -> None:
        """Draw anew the bodies of `model` that belong to none of `robot_models`."""
        import mujoco

        for frame in self.bodies.values():
            frame.remove()
        self.bodies, self.names, self.generation = {}, {}, generation
        # A spawned robot's MuJoCo names are `<model>/<link>` (see World.spawn_urdf).
        prefixes = tuple(name.strip("/") + "/" for name in robot_models)
        for geom in range(model.ngeom):
            if int(model.geom_group[geom]) >= VISIBLE_GROUPS:
                continue
            if int(model.geom_type[geom]) == mujoco.mjtGeom.mjGEOM_PLANE:
                continue
            body = int(model.geom_bodyid[geom])
            name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, body) or f"body_{body}"
            if name.startswith(prefixes):
                continue
            if body not in self.bodies:
                self.bodies[body] = self.scene.add_frame(f"/world_models/{_key(name)}_{body}",
                                                         show_axes=False)
                self.names[body] = name
            _add_geom(self.scene, f"/world_models/{_key(name)}_{body}/geom_{geom}", model, geom)

    def update(self, data: Any) -> int:
        """Pose every drawn body from the world's state; return how many moved."""
        moved = 0
        for body, frame in self.bodies.items():
            wxyz, position = pose_of(_quat_matrix(data.xpos[body], data.xquat[body]))
            if tuple(frame.position) != position or tuple(frame.wxyz) != wxyz:
                frame.wxyz, frame.position = wxyz, position
                moved += 1
        return moved


def _key(name: str) -> str:
    return "".join(c if c.isalnum() or c in "_-" else "_" for c in name)
