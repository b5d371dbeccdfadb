"""The other arms of the running world, as this arm's move_group sees them.

The world's scene service (`/world/<name>/scene`) gives the compiled model and the joint state
of every spawned robot: that is the shared world state, read without topic lag. An arm spawned
as model `<m>` has MuJoCo names `<m>/base_link`, `<m>/joint_1`, …; this arm is the model
`<namespace>_arm` (the dual-arm launch's `-name`). Placements are returned in this arm's own
`world` frame (its base_link), which is MoveIt's model frame.
"""

from __future__ import annotations

import threading
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from ar4sim.sim.pose import Pose

if TYPE_CHECKING:
    from ar4sim.graph import Node

BASE_LINK = "base_link"


@dataclass(frozen=True)
class OtherArm:
    """One other arm: its id (the world's model name), placement in this arm's frame, joints."""

    robot_id: str
    placement: Pose
    positions: dict[str, float]


def own_model_name(namespace: str) -> str:
    """Return the world model of the arm in `namespace` (`/left` → `left_arm`)."""
    return f"{namespace.strip('/').replace('/', '_')}_arm"


def _body_pose(model: Any, data: Any, body: int) -> np.ndarray:
    t = np.eye(4)
    t[:3, :3] = np.asarray(data.xmat[body]).reshape(3, 3)
    t[:3, 3] = data.xpos[body]
    return t


def other_arms(model: Any, data: Any, own_model: str, joint_names: Sequence[str]) -> list[OtherArm]:
    """Return every arm of the world except `own_model`, placed in `own_model`'s base frame.

    `data` must hold current kinematics (mj_kinematics after setting qpos). An arm is a model
    with a `<model>/base_link` body; `joint_names` are the joints read for each. Without
    `own_model` in the world the others cannot be placed: the answer is empty.
    """
    import mujoco

    suffix = f"/{BASE_LINK}"
    bases: dict[str, int] = {}
    for body in range(model.nbody):
        name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, body) or ""
        if name.endswith(suffix):
            bases[name[: -len(suffix)]] = body
    if own_model not in bases:
        return []
    t_own_inv = np.linalg.inv(_body_pose(model, data, bases[own_model]))
    arms = []
    for robot_id in sorted(bases):
        if robot_id == own_model:
            continue
        t = t_own_inv @ _body_pose(model, data, bases[robot_id])
        quaternion = np.zeros(4)
        mujoco.mju_mat2Quat(quaternion, np.ascontiguousarray(t[:3, :3]).ravel())
        positions = {}
        for joint in joint_names:
            jid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, f"{robot_id}/{joint}")
            if jid >= 0:
                positions[joint] = float(data.qpos[model.jnt_qposadr[jid]])
        arms.append(OtherArm(robot_id.replace("/", "_"), Pose.from_arrays(t[:3, 3], quaternion),
                             positions))
    return arms


class WorldFeed:
    """Polls the world's scene service and hands each fresh set of other arms to `on_update`.

    The latest set is also kept in `latest` (replaced whole, never mutated), so an execution
    monitor reads it without a lock. Polling runs in its own thread until `stop()`.
    """

    def __init__(
        self,
        node: Node,
        own_model: str,
        joint_names: Sequence[str],
        on_update: Callable[[list[OtherArm]], None],
        *,
        period_s: float = 0.01,
    ) -> None:
        self.node = node
        self.own_model = own_model
        self.joint_names = tuple(joint_names)
        self.on_update = on_update
        self.period_s = period_s
        self.latest: tuple[OtherArm, ...] = ()
        self.updates = 0
        self._world: Any = None
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name="move_group world feed",
                                        daemon=True)

    def start(self) -> None:
        """Start polling."""
        self._thread.start()

    def stop(self) -> None:
        """Stop polling and wait for the thread."""
        self._stop.set()
        if self._thread.is_alive():
            self._thread.join(2.0)

    def _connect(self) -> bool:
        from ar4sim.viewer.errors import ViewerError
        from ar4sim.viewer.remote_world import RemoteWorld, world_names

        names = world_names(self.node.context)
        if len(names) != 1:
            return False
        try:
            self._world = RemoteWorld(self.node, names[0])
        except ViewerError:
            return False
        return True

    def poll_once(self) -> bool:
        """Fetch the world once and publish its other arms; return whether it answered."""
        from ar4sim.viewer.errors import ViewerError

        if self._world is None and not self._connect():
            return False
        try:
            self._world.refresh(timeout_s=1.0)
        except ViewerError as exc:
            self.node.get_logger().debug(f"world scene not available: {exc}")
            return False
        arms = other_arms(self._world.model, self._world.data, self.own_model, self.joint_names)
        self.latest = tuple(arms)
        self.updates += 1
        self.on_update(arms)
        return True

    def _run(self) -> None:
        while not self._stop.is_set():
            answered = self.poll_once()
            # A world not (yet) there is looked for again at a calmer pace.
            self._stop.wait(self.period_s if answered else 0.5)
