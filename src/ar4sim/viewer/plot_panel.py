"""Each arm's "plots" folder: commanded against measured joint positions over the last seconds.

The data are the trajectory controller's `<ns>/<controller>/controller_state`
(control_msgs/msg/JointTrajectoryControllerState: `reference` is what the controller is told to
follow, `feedback` what the joints measure, `error` their difference), whoever commands it: a
planned trajectory, servo's stream, the viewer's own sliders. One chart shows a chosen joint's
commanded and measured position, one every joint's error. Arms are found by their
controller_state topics; the charts follow the controller's stamps (sim time).

Threads: the subscription's callback (the viewer's executor) only appends to a bounded history;
a node timer sends the charts `PLOT_HZ` times a second, and only while a page is open.
"""

from __future__ import annotations

import collections
import threading
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from ar4sim.viewer.errors import ViewerError

if TYPE_CHECKING:
    from ar4sim.graph import Node

CONTROLLER_STATE_TYPE = "control_msgs/msg/JointTrajectoryControllerState"
CONTROLLER_STATE_SUFFIX = "/controller_state"
PLOT_HZ = 4.0
WINDOW_S = 10.0
MAX_POINTS = 400
"""Most points a chart line gets: a 100 Hz controller's 10 s are thinned to this."""
HISTORY_LIMIT = 20_000
"""Samples kept at most whatever their stamps (a controller far faster than expected)."""
SUBSCRIPTION_DEPTH = 100
"""States queued for the viewer's executor: a second of a 100 Hz controller while it is busy."""
COMMANDED_COLOUR = "#1f77b4"
MEASURED_COLOUR = "#ff7f0e"
ERROR_COLOURS = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2",
                 "#7f7f7f")


@dataclass(frozen=True)
class Sample:
    """One controller_state: its stamp (s) and the positions of each joint, in radians/metres."""

    t_s: float
    reference: tuple[float, ...]
    feedback: tuple[float, ...]
    error: tuple[float, ...]


@dataclass(frozen=True)
class Window:
    """What a chart shows: times relative to the newest sample (s, <= 0) and one row per value."""

    t_s: np.ndarray
    commanded: np.ndarray
    measured: np.ndarray
    errors: np.ndarray
    """(joints, points)."""


class JointHistory:
    """The last `window_s` seconds of one controller's states (thread-safe)."""

    def __init__(self, window_s: float = WINDOW_S, max_points: int = MAX_POINTS) -> None:
        if not window_s > 0.0:
            raise ViewerError(f"plot window must be > 0 s, got {window_s}")
        if max_points < 2:
            raise ViewerError(f"a chart needs at least 2 points, got max_points={max_points}")
        self.window_s = window_s
        self.max_points = max_points
        self.joint_names: tuple[str, ...] = ()
        self._samples: collections.deque[Sample] = collections.deque(maxlen=HISTORY_LIMIT)
        self._lock = threading.Lock()
        self.version = 0
        """Counts the samples taken: a chart is sent again only when it changed."""

    def add(self, joint_names: tuple[str, ...], sample: Sample) -> None:
        """Take one sample; a new joint list, or time going back (a reset world), starts afresh."""
        with self._lock:
            restart = joint_names != self.joint_names or (
                self._samples and sample.t_s < self._samples[-1].t_s)
            if restart:
                self._samples.clear()
                self.joint_names = joint_names
            self._samples.append(sample)
            while self._samples and self._samples[0].t_s < sample.t_s - self.window_s:
                self._samples.popleft()
            self.version += 1

    def add_message(self, msg: Any) -> None:
        """Take a JointTrajectoryControllerState (its positions; missing ones read as NaN)."""
        names = tuple(msg.joint_names)
        count = len(names)

        def row(values: Any) -> tuple[float, ...]:
            taken = [float(v) for v in values][:count]
            return tuple(taken + [float("nan")] * (count - len(taken)))

        t_s = float(msg.header.stamp.sec) + float(msg.header.stamp.nanosec) * 1e-9
        self.add(names, Sample(t_s, row(msg.reference.positions), row(msg.feedback.positions),
                               row(msg.error.positions)))

    def joint_index(self, joint: str) -> int:
        """Return the index of `joint`, or raise ViewerError listing the joints there are."""
        try:
            return self.joint_names.index(joint)
        except ValueError:
            raise ViewerError(f"no joint '{joint}' in the controller's state; joints: "
                              + (", ".join(self.joint_names) or "(none yet)")) from None

    def window(self, joint: str) -> Window | None:
        """Return the chart data of `joint` (None before any sample), thinned to max_points."""
        with self._lock:
            samples = list(self._samples)
        if not samples:
            return None
        index = self.joint_index(joint)
        step = max(1, -(-len(samples) // self.max_points))  # ceil: at most max_points
        kept = samples[::-1][::step][::-1]  # the newest sample always in
        newest = kept[-1].t_s
        return Window(
            t_s=np.array([s.t_s - newest for s in kept]),
            commanded=np.array([s.reference[index] for s in kept]),
            measured=np.array([s.feedback[index] for s in kept]),
            errors=np.array([[s.error[j] for s in kept] for j in range(len(self.joint_names))]),
        )


def controller_state_topics(node: Node) -> dict[str, str]:
    """Return namespace → controller_state topic of each trajectory controller on the graph.

    The first found per namespace is taken (one arm, one trajectory controller).
    """
    found: dict[str, str] = {}
    for topic, types in sorted(node.context.graph.topics().items()):
        if CONTROLLER_STATE_TYPE not in types or not topic.endswith(CONTROLLER_STATE_SUFFIX):
            continue
        controller_ns = topic[: -len(CONTROLLER_STATE_SUFFIX)]
        namespace = controller_ns.rsplit("/", 1)[0]
        found.setdefault(namespace, topic)
    return found


class ArmPlots:
    """The "plots" folder of one arm: a joint chooser, two charts, and their history."""

    def __init__(self, server: Any, node: Node, namespace: str, topic: str) -> None:
        self.server = server
        self.namespace = namespace
        self.topic = topic
        self.history = JointHistory()
        self.label = namespace.strip("/") or "robot"
        self._sent_version = -1
        self._sent_joint = ""
        self.charts: tuple[Any, Any] | None = None
        gui = server.gui
        self.folder = gui.add_folder(f"plots: {self.label}", expand_by_default=False)
        with self.folder:
            self.note = gui.add_markdown(f"*waiting for {topic}*")
            self.joint = gui.add_dropdown("joint", options=("(none yet)",))
        self.subscription = node.create_subscription(CONTROLLER_STATE_TYPE, topic,
                                                     self.history.add_message,
                                                     SUBSCRIPTION_DEPTH)

    def _make_charts(self) -> None:
        import viser.uplot as uplot

        gui = self.server.gui
        names = self.history.joint_names
        empty = (np.zeros(2), np.zeros(2))
        x_scale: dict[str, uplot.Scale] = {"x": {"time": False}}
        with self.folder:
            self.joint.options = names
            self.joint.value = names[0]
            commanded = gui.add_uplot(
                (*empty, np.zeros(2)),
                ({"label": "t (s)"},
                 {"label": "commanded", "stroke": COMMANDED_COLOUR, "width": 2},
                 {"label": "measured", "stroke": MEASURED_COLOUR, "width": 2}),
                title="position (rad or m)", scales=x_scale, aspect=1.6)
            errors = gui.add_uplot(
                (np.zeros(2), *[np.zeros(2) for _ in names]),
                ({"label": "t (s)"},
                 *[{"label": name, "stroke": ERROR_COLOURS[i % len(ERROR_COLOURS)]}
                   for i, name in enumerate(names)]),
                title="error: commanded - measured", scales=x_scale, aspect=1.6)
        self.charts = (commanded, errors)
        self.note.content = (f"last {self.history.window_s:g} s of `{self.topic}`: "
                             "reference (commanded) against feedback (measured)")

    def tick(self) -> bool:
        """Send the charts if something changed; return whether they were sent."""
        history = self.history
        if not history.joint_names:
            return False
        if self.charts is None or tuple(self.joint.options) != history.joint_names:
            if self.charts is not None:
                for chart in self.charts:
                    chart.remove()
            self._make_charts()
        joint = str(self.joint.value)
        version = history.version
        if version == self._sent_version and joint == self._sent_joint:
            return False
        window = history.window(joint)
        if window is None or self.charts is None:
            return False
        commanded, errors = self.charts
        with self.server.atomic():
            commanded.data = (window.t_s, window.commanded, window.measured)
            errors.data = (window.t_s, *window.errors)
        self._sent_version, self._sent_joint = version, joint
        return True

    def remove(self) -> None:
        """Take the folder off the page and stop listening."""
        self.subscription.node.destroy_subscription(self.subscription)
        self.folder.remove()


class PlotPanels:
    """Every arm's plots folder, found and refreshed by a timer of the viewer's node."""

    def __init__(self, server: Any, node: Node, rate_hz: float = PLOT_HZ) -> None:
        if not 0.0 < rate_hz <= 30.0:
            raise ViewerError(f"plot rate must be in (0, 30] updates per second, got {rate_hz}")
        self.server = server
        self.node = node
        self.arms: dict[str, ArmPlots] = {}
        self.sends = 0
        self._lock = threading.Lock()  # the timer's thread and a tool's may both tick
        self._timer = node.create_timer(1.0 / rate_hz, self.tick)

    def discover(self) -> list[str]:
        """Give each namespace with a new trajectory controller its folder; return them."""
        new = []
        for namespace, topic in controller_state_topics(self.node).items():
            if namespace not in self.arms:
                self.arms[namespace] = ArmPlots(self.server, self.node, namespace, topic)
                new.append(namespace)
        return new

    def tick(self, watched_only: bool = True) -> None:
        """Find new arms, then send the charts that changed (while a page is open)."""
        with self._lock:
            self.discover()
            if watched_only and not self.server.get_clients():
                return
            for arm in list(self.arms.values()):
                self.sends += int(arm.tick())

    def arm(self, namespace: str) -> ArmPlots:
        """Return the plots of `namespace`, or raise ViewerError listing the arms plotted."""
        try:
            return self.arms[namespace]
        except KeyError:
            raise ViewerError(f"no plots for '{namespace}'; plotted: "
                              + (", ".join(self.arms) or "(none)")) from None

    def close(self) -> None:
        """Stop the timer and take the folders off the page."""
        self.node.destroy_timer(self._timer)
        with self._lock:
            for arm in self.arms.values():
                arm.remove()
            self.arms.clear()
