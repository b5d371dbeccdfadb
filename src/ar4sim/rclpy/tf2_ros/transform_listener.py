"""TransformListener: fills a Buffer from `/tf` and `/tf_static`, as tf2_ros's does.

The topics are absolute, so a namespaced node still hears the root tree; a robot whose tree lives
in its namespace is reached the ROS 2 way, with remaps `/tf:=tf` and `/tf_static:=tf_static`
(`--ros-args -r ...`, or a launch file's remappings).
"""

from __future__ import annotations

import threading
from typing import Any

from ..callback_groups import ReentrantCallbackGroup
from ..executors import ExternalShutdownException, SingleThreadedExecutor
from ..qos import DurabilityPolicy, HistoryPolicy, QoSProfile
from ..rosidl import interface_class
from .buffer import Buffer

TF_MESSAGE = "tf2_msgs/msg/TFMessage"
DEFAULT_AUTHORITY = "default_authority"


class TransformListener:
    """Subscribes `/tf` (100 deep) and `/tf_static` (100 deep, transient local) into `buffer`.

    With `spin_thread`, the node is spun by an executor of its own in a thread of its own.
    """

    def __init__(
        self,
        buffer: Buffer,
        node: Any,
        *,
        spin_thread: bool = False,
        qos: QoSProfile | int | None = None,
        static_qos: QoSProfile | int | None = None,
    ) -> None:
        self.buffer = buffer
        self.node = node
        # Reentrant, so that a callback of the node's own group may wait on the buffer while
        # these callbacks fill it.
        self.group = ReentrantCallbackGroup()
        if qos is None:
            qos = QoSProfile(depth=100, durability=DurabilityPolicy.VOLATILE,
                             history=HistoryPolicy.KEEP_LAST)
        if static_qos is None:
            static_qos = QoSProfile(depth=100, durability=DurabilityPolicy.TRANSIENT_LOCAL,
                                    history=HistoryPolicy.KEEP_LAST)
        tf_message = interface_class(TF_MESSAGE)
        self.tf_sub = node.create_subscription(
            tf_message, "/tf", self.callback, qos, callback_group=self.group)
        self.tf_static_sub = node.create_subscription(
            tf_message, "/tf_static", self.static_callback, static_qos,
            callback_group=self.group)
        self.executor: SingleThreadedExecutor | None = None
        self.dedicated_listener_thread: threading.Thread | None = None
        if spin_thread:
            # On the node's context, which need not be the default one.
            executor = SingleThreadedExecutor(context=node.context)
            self.executor = executor

            def run() -> None:
                executor.add_node(node)
                try:
                    executor.spin()
                except ExternalShutdownException:
                    pass  # the context shut down: the listener's work is over
                finally:
                    executor.remove_node(node)

            self.dedicated_listener_thread = threading.Thread(target=run, daemon=True)
            self.dedicated_listener_thread.start()

    def __del__(self) -> None:
        try:
            self._stop_thread()
            self.unregister()
        except Exception:  # the node or the interpreter may be gone already
            pass

    def _stop_thread(self) -> None:
        executor, thread = self.executor, self.dedicated_listener_thread
        self.executor = self.dedicated_listener_thread = None
        if executor is not None:
            executor.shutdown()
        if thread is not None and thread is not threading.current_thread():
            thread.join()

    def unregister(self) -> None:
        """Destroy both subscriptions (and stop the listener's own thread, where it has one)."""
        self._stop_thread()
        self.node.destroy_subscription(self.tf_sub)
        self.node.destroy_subscription(self.tf_static_sub)

    def callback(self, data: Any) -> None:
        """Store every transform of a `/tf` message."""
        for transform in data.transforms:
            self.buffer.set_transform(transform, DEFAULT_AUTHORITY)

    def static_callback(self, data: Any) -> None:
        """Store every transform of a `/tf_static` message."""
        for transform in data.transforms:
            self.buffer.set_transform_static(transform, DEFAULT_AUTHORITY)
