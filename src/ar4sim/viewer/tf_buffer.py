"""The latest transform of every frame from tf and tf_static, and poses looked up through them."""

from __future__ import annotations

import threading
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ar4sim.sim.pose import quat_to_matrix

Matrix = NDArray[np.float64]


def frame_key(frame_id: str) -> str:
    """Return a frame id without leading slashes (tf2 treats `/a` and `a` alike)."""
    return frame_id.lstrip("/")


def transform_matrix(transform: Any) -> Matrix:
    """Return the 4×4 matrix of a geometry_msgs/Transform."""
    r, t = transform.rotation, transform.translation
    out = np.eye(4)
    out[:3, :3] = quat_to_matrix(np.array([r.w, r.x, r.y, r.z], dtype=float))
    out[:3, 3] = (t.x, t.y, t.z)
    return out


class TfBuffer:
    """Parent and transform of each child frame, the newest received; safe across threads."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._parents: dict[str, tuple[str, Matrix]] = {}
        self.version = 0

    def add_message(self, message: Any) -> None:
        """Take every transform of a tf2_msgs/TFMessage."""
        with self._lock:
            for stamped in message.transforms:
                self._parents[frame_key(stamped.child_frame_id)] = (
                    frame_key(stamped.header.frame_id), transform_matrix(stamped.transform)
                )
            self.version += 1

    def set(self, parent: str, child: str, T_parent_child: Matrix) -> None:
        """Set the transform of `child` in `parent`."""
        with self._lock:
            self._parents[frame_key(child)] = (frame_key(parent), T_parent_child)
            self.version += 1

    def frames(self) -> list[str]:
        """Return every frame that has a parent."""
        with self._lock:
            return list(self._parents)

    def lookup(self, root: str, frame: str) -> Matrix | None:
        """Return the pose of `frame` in `root`, or None where the chain does not reach `root`."""
        root, frame = frame_key(root), frame_key(frame)
        out = np.eye(4)
        seen = 0
        with self._lock:
            while frame != root:
                entry = self._parents.get(frame)
                seen += 1
                if entry is None or seen > len(self._parents):
                    return None
                frame, T_parent_child = entry
                out = T_parent_child @ out
        return out
