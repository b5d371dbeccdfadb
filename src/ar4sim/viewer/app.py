"""The web viewer: a viser page showing every robot of the graph, live, in one world frame.

Four threads: the executor (graph callbacks), viser's server, the viewer's own loop, which
finds robots, draws new descriptions and sends changed link poses `rate_hz` times a second, and
the world loop, which draws the world's other models from its scene service `WORLD_RATE_HZ`
times a second (the service call may block; the pose loop never waits for it). While no page is
open, both loops run twice a second.
"""

from __future__ import annotations

import threading
import time
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from ar4sim.viewer.access import TokenGate, is_loopback_only, resolve_token
from ar4sim.viewer.arm_commands import ArmCommands
from ar4sim.viewer.arm_panel import ArmPanel
from ar4sim.viewer.demo_motion import DemoMotion
from ar4sim.viewer.errors import ViewerError
from ar4sim.viewer.graph_feed import GraphFeed, RobotFeed, model_for
from ar4sim.viewer.robot_visuals import RobotVisuals, robot_visuals
from ar4sim.viewer.scene import RobotDrawing, pose_of
from ar4sim.viewer.teleop import KeyboardSeat
from ar4sim.viewer.tf_buffer import Matrix
from ar4sim.viewer.world_models import WorldModelsDrawing

if TYPE_CHECKING:
    from ar4sim.graph import Context

NODE_NAME = "rviz2"
DISCOVER_PERIOD_S = 0.5
CONTROLLERS_PERIOD_S = 1.0
MODEL_AXES_LENGTH_M = 0.1
WORLD_RATE_HZ = 5.0
# The loops' period while no page is open (s).
UNWATCHED_PERIOD_S = 0.5


@dataclass(frozen=True)
class ViewerOptions:
    """How the page is served: address, port (next free one if taken), loop rate, first look.

    `demo_motion` sends every arm a short scripted wave once its trajectory controller is up.
    `token` is what a page must show when `host` is not loopback (default: `AR4SIM_VIEWER_TOKEN`,
    else a fresh one each start); on loopback no token is asked.
    """

    host: str = "127.0.0.1"
    port: int = 8080
    rate_hz: float = 60.0
    show_grid: bool = True
    show_axes: bool = False
    camera_position: tuple[float, float, float] = (0.0, -1.9, 1.1)
    camera_look_at: tuple[float, float, float] = (0.0, 0.0, 0.3)
    demo_motion: bool = False
    token: str | None = None

    def __post_init__(self) -> None:
        if not 1 <= self.port <= 65535:
            raise ViewerError(f"port {self.port} is not in 1..65535")
        if not 1.0 <= self.rate_hz <= 1000.0:
            raise ViewerError(f"rate_hz {self.rate_hz} is not in 1..1000 updates per second")


@dataclass
class _Robot:
    feed: RobotFeed
    visuals: RobotVisuals
    drawing: RobotDrawing
    panel: ArmPanel
    version: int


@dataclass
class LoopStats:
    """What the loop has done: ticks, ticks that sent something, link poses sent."""

    ticks: int = 0
    busy_ticks: int = 0
    poses_sent: int = 0


class Viewer:
    """The viewer on `context`'s graph, serving its page until `close`."""

    def __init__(self, context: Context, options: ViewerOptions | None = None,
                 cli_args: list[str] | None = None) -> None:
        import viser

        from ar4sim.graph import Node, SingleThreadedExecutor

        self.options = options or ViewerOptions()
        # Beyond loopback, no page without the token: the page drives arms.
        self.gate = (None if is_loopback_only(self.options.host)
                     else TokenGate(resolve_token(self.options.token)))
        self.node = Node(context, NODE_NAME, cli_args=cli_args)
        self.logger = self.node.get_logger()
        self.feed = GraphFeed(self.node)

        def serve() -> viser.ViserServer:
            return viser.ViserServer(host=self.options.host, port=self.options.port,
                                     label="ar4sim", verbose=False)

        try:
            self.server = serve() if self.gate is None else self.gate.start(
                serve, port_of=lambda s: s.get_port(), stop=lambda s: s.stop())
        except ViewerError:
            self.node.destroy_node()
            raise
        except OSError as exc:
            self.node.destroy_node()
            raise ViewerError(
                f"cannot serve the page on {self.options.host}:{self.options.port}: {exc}"
            ) from exc
        self.stats = LoopStats()
        self.demo = DemoMotion() if self.options.demo_motion else None
        self._robots: dict[str, _Robot] = {}
        self._models: dict[str, Any] = {}
        self.keyboard = KeyboardSeat()  # which arm's teleop folder the page's jog keys drive
        self._setup_scene()
        from ar4sim.viewer.plot_panel import PlotPanels

        self.plots = PlotPanels(self.server, self.node)  # each arm's joint charts, a few Hz
        from ar4sim.viewer.dataset_panel import DatasetPanel

        self.dataset = DatasetPanel(self.server.gui, self.node)  # `dataset record`'s episodes
        self.world_models = WorldModelsDrawing(self.server.scene)
        self._executor = SingleThreadedExecutor()
        self._executor.add_node(self.node)
        self._stop = threading.Event()
        self._threads = [
            threading.Thread(target=self._executor.spin, name="rviz2 executor", daemon=True),
            threading.Thread(target=self._loop, name="rviz2 loop", daemon=True),
            threading.Thread(target=self._world_loop, name="rviz2 world", daemon=True),
        ]
        for thread in self._threads:
            thread.start()

    # -- page -----------------------------------------------------------------------------------
    @property
    def url(self) -> str:
        """Return the page's address, with its token where one is needed."""
        host = self.options.host
        shown = "127.0.0.1" if host in ("0.0.0.0", "") else host
        query = "" if self.gate is None else self.gate.query
        return f"http://{shown}:{self.server.get_port()}/{query}"

    def _setup_scene(self) -> None:
        scene, gui = self.server.scene, self.server.gui
        scene.set_up_direction("+z")
        self.server.initial_camera.position = self.options.camera_position
        self.server.initial_camera.look_at = self.options.camera_look_at
        self.grid = scene.add_grid("/grid", width=4.0, height=4.0, cell_size=0.1,
                                   section_size=1.0, visible=self.options.show_grid)
        self.world_axes = scene.add_frame("/world_axes", axes_length=0.25, axes_radius=0.005,
                                          visible=self.options.show_axes)
        with gui.add_folder("scene"):
            self.grid_box = gui.add_checkbox("grid", initial_value=self.options.show_grid)
            self.axes_box = gui.add_checkbox("frame axes", initial_value=self.options.show_axes)
        self.grid_box.on_update(lambda _e: setattr(self.grid, "visible", self.grid_box.value))
        self.axes_box.on_update(lambda _e: self._set_axes(bool(self.axes_box.value)))

    def _set_axes(self, show: bool) -> None:
        self.world_axes.visible = show
        for robot in self._robots.values():
            robot.drawing.set_axes(show)
        for frame in self._models.values():
            frame.show_axes = show

    # -- loop --------------------------------------------------------------------------------------
    def _loop(self) -> None:
        period = 1.0 / self.options.rate_hz
        next_discover = next_controllers = 0.0
        next_tick = time.monotonic()
        last_error = ""
        while not self._stop.is_set():
            now = time.monotonic()
            try:
                if now >= next_discover:
                    next_discover = now + DISCOVER_PERIOD_S
                    self.feed.discover()
                if now >= next_controllers:
                    next_controllers = now + CONTROLLERS_PERIOD_S
                    if self.demo is not None:
                        self.demo.new_pages(len(self.server.get_clients()))
                    self.feed.refresh_controllers()
                    for robot in self._robots.values():
                        robot.panel.refresh_controllers()
                    self._find_move_groups()
                    self._find_servos()
                self.tick()
                last_error = ""
            except Exception as exc:  # noqa: BLE001 - the page must outlive one bad update
                text = f"viewer update failed: {type(exc).__name__}: {exc}"
                if text != last_error:  # said once, not 60 times a second
                    self.logger.error(text)
                    last_error = text
            # Nobody watching: a slow pace keeps the page's state current for the next visitor
            # without spending a launch's interpreter time 60 times a second on it.
            next_tick += period if self.server.get_clients() else max(period, UNWATCHED_PERIOD_S)
            self._stop.wait(max(0.0, next_tick - time.monotonic()))
            if time.monotonic() - next_tick > 1.0:
                next_tick = time.monotonic()  # fell far behind: do not try to catch up

    def tick(self) -> int:
        """Draw new robots, place models and links; return how many poses were sent."""
        sent = 0
        # One batch per tick, so the browser never shows half an update.
        with self.server.atomic():
            poses = self.feed.model_poses()
            for index, feed in enumerate(self.feed.robots()):
                robot = self._robots.get(feed.namespace)
                stale = robot is None or robot.version != feed.description_version
                if feed.description and stale:
                    robot = self._draw(feed, robot)
                if robot is None:
                    continue
                model = model_for(feed.namespace, list(poses))
                T_world_root = poses[model] if model is not None else np.eye(4)
                sent += int(robot.drawing.set_root_pose(T_world_root))
                links = {link: feed.tf.lookup(robot.visuals.root, link)
                         for link in robot.visuals.links}
                sent += robot.drawing.set_link_poses(links)
                T_root_ee = links.get(robot.visuals.end_effector)
                robot.panel.tick(None if T_root_ee is None else T_world_root @ T_root_ee)
                if robot.panel.planning is not None:
                    robot.panel.planning.tick(T_world_root)
                if self.demo is not None:
                    self.demo.tick(index, robot.panel.commands, feed.controllers)
            sent += self._place_models(poses)
        self.stats.ticks += 1
        self.stats.busy_ticks += int(sent > 0)
        self.stats.poses_sent += sent
        return sent

    def _world_loop(self) -> None:
        from ar4sim.viewer.remote_world import RemoteWorld, world_names

        remote: RemoteWorld | None = None
        drawn_for: tuple[int, tuple[str, ...]] = (0, ())
        last_error = ""
        while not self._stop.wait(1.0 / WORLD_RATE_HZ if self.server.get_clients()
                                  else UNWATCHED_PERIOD_S):
            names = world_names(self.node.context)
            if not names:
                continue
            if remote is None or remote.name not in names:
                remote = RemoteWorld(self.node, names[0])
            try:
                remote.refresh(timeout_s=2.0)
                robots = tuple(sorted(m for m in (model_for(ns, list(self.feed.model_poses()))
                                                  for ns in list(self._robots)) if m))
                with self.server.atomic():
                    if (remote.generation, robots) != drawn_for:
                        self.world_models.rebuild(remote.model, remote.generation, robots)
                        drawn_for = (remote.generation, robots)
                    self.world_models.update(remote.data)
                last_error = ""
            except Exception as exc:  # noqa: BLE001 - the world may come and go; the page stays
                text = f"world '{remote.name}': {type(exc).__name__}: {exc}"
                if text != last_error:
                    self.logger.warning(text)
                    last_error = text

    def _draw(self, feed: RobotFeed, old: _Robot | None) -> _Robot | None:
        try:
            visuals = robot_visuals(feed.description, f"{feed.namespace}/robot_description")
        except ViewerError as exc:
            self.logger.error(str(exc))
            return old
        if old is not None:
            # The panel first: its ghosts and objects live under the drawing's frame.
            old.panel.remove()
            old.drawing.remove()
        drawing = RobotDrawing(self.server.scene, feed.label, visuals,
                               bool(self.axes_box.value))
        panel = ArmPanel(self.server, self.node, feed, visuals,
                         ArmCommands(self.node, feed.namespace))
        robot = _Robot(feed, visuals, drawing, panel, feed.description_version)
        self._robots[feed.namespace] = robot
        self.logger.info(f"drawing robot '{visuals.name}' of {feed.namespace or '/'}")
        return robot

    def _find_move_groups(self) -> None:
        """Give each arm whose `<ns>/move_action` is served a planning panel."""
        from ar4sim.viewer.planning_client import has_move_group

        for robot in list(self._robots.values()):
            if robot.panel.planning is None and has_move_group(self.node, robot.feed.namespace):
                with self.server.atomic():
                    robot.panel.attach_planning(self.node, robot.drawing.path)
                self.logger.info(f"planning panel for the move_group of {robot.feed.namespace}")

    def _find_servos(self) -> None:
        """Give each arm whose `<ns>/servo_node` serves switch_command_type a teleop panel."""
        from ar4sim.viewer.teleop_panel import has_servo

        for robot in list(self._robots.values()):
            if robot.panel.teleop is None and has_servo(self.node, robot.feed.namespace):
                with self.server.atomic():
                    robot.panel.attach_teleop(self.node, self.keyboard)
                self.logger.info(f"teleop panel for the servo_node of {robot.feed.namespace}")

    def _place_models(self, poses: dict[str, Matrix]) -> int:
        """Mark each world model that holds no drawn robot with labelled axes at its pose."""
        robot_models = {model_for(ns, list(poses)) for ns in self._robots}
        sent = 0
        for name, T in poses.items():
            if name in robot_models:
                continue
            frame = self._models.get(name)
            if frame is None:
                frame = self.server.scene.add_frame(
                    f"/models/{name.replace('/', '_')}", axes_length=MODEL_AXES_LENGTH_M,
                    axes_radius=0.004, show_axes=bool(self.axes_box.value),
                )
                self.server.scene.add_label(f"/models/{name.replace('/', '_')}/label", name)
                self._models[name] = frame
            wxyz, position = pose_of(T)
            if tuple(frame.position) != position or tuple(frame.wxyz) != wxyz:
                frame.wxyz, frame.position = wxyz, position
                sent += 1
        return sent

    # -- access for tests, tools and the planner -------------------------------------------------
    def robot_labels(self) -> list[str]:
        """Return the labels of the robots drawn."""
        return [r.feed.label for r in self._robots.values()]

    def panel(self, namespace: str) -> ArmPanel:
        """Return the panel of the arm of `namespace`; raise ViewerError listing those there are."""
        robot = self._robots.get(namespace)
        if robot is None:
            raise ViewerError(f"no arm of namespace '{namespace}' is drawn; drawn: "
                              + (", ".join(self._robots) or "(none)"))
        return robot.panel

    def close(self) -> None:
        """Stop the loop, the executor and the page."""
        self._stop.set()
        self._executor.shutdown()
        for thread in self._threads:
            thread.join(timeout=5.0)
        self.server.stop()
        self.node.destroy_node()
