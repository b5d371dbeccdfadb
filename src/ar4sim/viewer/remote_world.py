"""A local copy of a running world, kept current through its scene service, to draw it here."""

from __future__ import annotations

import re
from typing import TYPE_CHECKING, Any

from ar4sim.viewer.errors import ViewerError

if TYPE_CHECKING:
    from ar4sim.graph import Context, Node

SCENE_SERVICE = re.compile(r"^/world/([^/]+)/scene$")


def world_names(context: Context) -> list[str]:
    """Return the names of the worlds whose scene service is on the graph."""
    names = []
    for service in context.graph.services():
        match = SCENE_SERVICE.match(service)
        if match:
            names.append(match.group(1))
    return sorted(names)


def choose_world(context: Context, name: str | None) -> str:
    """Return the world to draw of those running now: `name`, else the only one.

    Raise ViewerError where `name` is not running or, without a name, where none or several
    are (waiting for a world to appear is the caller's: `cli.snapshot.world_to_draw`).
    """
    names = world_names(context)
    if name is not None and name in names:
        return name
    if name is None and len(names) == 1:
        return names[0]
    if name is None and len(names) > 1:
        raise ViewerError("several worlds are running (" + ", ".join(names)
                          + "); choose one with --world")
    wanted = f"world '{name}'" if name else "running world"
    raise ViewerError(f"found no {wanted} (worlds offering /world/<name>/scene: "
                      f"{', '.join(names) or 'none'})")


class RemoteWorld:
    """The model and state of the running world `name`, fetched through `node`."""

    def __init__(self, node: Node, name: str) -> None:
        from ar4sim.sim.scene_service import SCENE_TYPE, scene_service

        self.name = name
        self.client = node.create_client(SCENE_TYPE, scene_service(name))
        self.model: Any = None
        self.data: Any = None
        self.generation = 0
        self.sim_time_ns = 0

    def refresh(self, timeout_s: float = 10.0) -> bool:
        """Fetch the world's state (and model, if rebuilt); return whether the model changed."""
        import mujoco

        from ar4sim.graph import GraphError
        from ar4sim.sim.scene_service import model_from_bytes

        request = self.client.new_request(known_generation=self.generation)
        try:
            response = self.client.call(request, timeout_s=timeout_s)
        except GraphError as exc:
            raise ViewerError(f"world '{self.name}' did not answer its scene service: {exc}") \
                from exc
        changed = False
        if int(response.generation) != self.generation or self.model is None:
            if len(response.model_mjb) == 0:
                raise ViewerError(f"world '{self.name}' sent no model for generation "
                                  f"{int(response.generation)}")
            self.model = model_from_bytes(bytes(response.model_mjb))
            self.data = mujoco.MjData(self.model)
            self.generation = int(response.generation)
            changed = True
        data = self.data
        if len(response.qpos) != data.qpos.size:
            raise ViewerError(f"world '{self.name}' sent {len(response.qpos)} joint positions for "
                              f"a model with {data.qpos.size}")
        data.qpos[:] = response.qpos
        if data.mocap_pos.size and len(response.mocap_pos) == data.mocap_pos.size:
            data.mocap_pos[:] = response.mocap_pos.reshape(data.mocap_pos.shape)
            data.mocap_quat[:] = response.mocap_quat.reshape(data.mocap_quat.shape)
        self.sim_time_ns = response.sim_time.sec * 1_000_000_000 + response.sim_time.nanosec
        mujoco.mj_kinematics(self.model, data)
        mujoco.mj_camlight(self.model, data)
        return changed
