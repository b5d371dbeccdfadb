"""The world's scene service: what another process needs to draw the running world.

`/world/<name>/scene` (ar4sim_msgs/srv/GetWorldScene) answers with the compiled model as MJB
bytes (only when the caller's generation is out of date, since a model with two arms is a few
hundred kB) and the joint state, so that `ar4sim snapshot` and `record-video` render locally
exactly what the world holds, meshes, lights and cameras included.
"""

from __future__ import annotations

import threading
from typing import TYPE_CHECKING, Any

from ar4sim.sim.world import NS_PER_S

if TYPE_CHECKING:
    from ar4sim.graph import Node, Service
    from ar4sim.sim.world import World

SCENE_TYPE = "ar4sim_msgs/srv/GetWorldScene"


def scene_service(world_name: str) -> str:
    """Return the name of a world's scene service."""
    return f"/world/{world_name}/scene"


def model_bytes(model: Any) -> bytes:
    """Return a compiled MuJoCo model as MJB bytes."""
    import mujoco
    import numpy as np

    buffer = np.zeros(mujoco.mj_sizeModel(model), dtype=np.uint8)
    mujoco.mj_saveModel(model, None, buffer)
    return buffer.tobytes()


def model_from_bytes(data: bytes) -> Any:
    """Return the MuJoCo model of MJB bytes."""
    import mujoco

    return mujoco.MjModel.from_binary_path("world.mjb", {"world.mjb": bytes(data)})


class SceneService:
    """Serves `world`'s scene on `node`; the MJB is made once per model generation."""

    def __init__(self, node: Node, world: World) -> None:
        self.world = world
        self._lock = threading.Lock()
        self._cached: tuple[int, bytes] | None = None
        self.service: Service = node.create_service(
            SCENE_TYPE, scene_service(world.name), self._on_request
        )

    def _mjb(self, generation: int, model: Any) -> bytes:
        with self._lock:
            if self._cached is None or self._cached[0] != generation:
                self._cached = (generation, model_bytes(model))
            return self._cached[1]

    def _on_request(self, request: Any, response: Any) -> Any:
        world = self.world
        with world.lock:
            generation = world.generation + 1
            model, data = world.model, world.data
            qpos = data.qpos.copy()
            mocap_pos = data.mocap_pos.ravel().copy()
            mocap_quat = data.mocap_quat.ravel().copy()
            time_ns = world.time_ns
        response.world = world.name
        response.generation = generation
        if int(request.known_generation) != generation:
            response.model_mjb = self._mjb(generation, model)
        response.qpos = qpos
        response.mocap_pos = mocap_pos
        response.mocap_quat = mocap_quat
        response.sim_time.sec, response.sim_time.nanosec = divmod(time_ns, NS_PER_S)
        return response


def serve_scene(node: Node, world: World) -> SceneService:
    """Offer `world`'s scene service on `node` (the world server's node); return it."""
    return SceneService(node, world)
