"""What cameras cost: pictures per wall second at 640×480, and the world's RTF with a camera on.

The world is the shipped dual-arm one (`annin_ar4_multi_arm/worlds/dual_arm.world`, its scene
camera at 640×480, 30 Hz) with both arms spawned with their wrist cameras (640×480, 30 Hz) and
controller managers, in this process on a graph of its own.

- `render_fps_one`, `render_fps_two`: pictures per wall second that the sensor renderers draw
  back to back (the scene camera; the scene and the left wrist camera taking turns), read back
  and all: what the render thread can do at most.
- `rtf_no_subscriber`, `rtf_subscriber`: the world's real-time factor at AR4SIM_RTF=0 (run by
  its server's own loop), in rounds that take turns without and with a subscriber of
  /scene_camera/image_raw in this process, medians of ROUNDS each; `rtf_cost` is 1 - their
  ratio. `images_per_wall_s`: the subscriber's pictures per wall second in its rounds, and
  `images_skipped` how many the render thread had to drop because the world outran it.

Prints one JSON line.
"""

from __future__ import annotations

import json
import os
import statistics
import threading
import time
from typing import Any

import mujoco

import rtf  # siblings; `python bench/camera.py` puts bench/ first
from ar4sim.graph import Context, MultiThreadedExecutor, Node
from ar4sim.sim.camera_server import SensorRenderer, render_model
from ar4sim.sim.world import World
from ar4sim.sim.world_server import WorldServer
from startup import isolate_graph

ROUNDS = int(os.environ.get("BENCH_ROUNDS", "5"))
WINDOW_S = float(os.environ.get("BENCH_WINDOW_S", "2"))
RENDER_S = float(os.environ.get("BENCH_RENDER_S", "3"))
SCENE_TOPIC = "/scene_camera/image_raw"


def build_world() -> World:
    # The shipped dual-arm world (its scene camera) with a wrist camera per arm.
    world, _ = rtf.build_world(("annin_ar4_multi_arm", "dual_arm.world"), {"wrist_camera": "true"})
    return world


def render_rate(world: World, names: list[str]) -> float:
    """Return pictures per wall second that renderers of the cameras `names` draw in turns."""
    sensors = {c.camera: c for m in world.models for c in m.cameras}
    model = render_model(world.model)
    data = mujoco.MjData(model)
    data.qpos[:] = world.data.qpos
    mujoco.mj_forward(model, data)
    renderers = [SensorRenderer(model, sensors[n]) for n in names]
    try:
        for renderer in renderers:
            renderer.render_sensor(data)  # the first picture uploads meshes and textures
        frames, start = 0, time.perf_counter()
        while time.perf_counter() - start < RENDER_S:
            for renderer in renderers:
                renderer.render_sensor(data)
                frames += 1
        return frames / (time.perf_counter() - start)
    finally:
        for renderer in renderers:
            renderer.close()


def window_rtf(world: World) -> float:
    """Run the world unpaced for WINDOW_S of wall time; return simulated / wall seconds."""
    stop = threading.Event()
    timer = threading.Timer(WINDOW_S, stop.set)
    start_ns, start = world.time_ns, time.perf_counter()
    timer.start()
    world.run(stop)
    return (world.time_ns - start_ns) / 1e9 / (time.perf_counter() - start)


def main() -> None:
    isolate_graph()
    world = build_world()
    scene = "scene_camera::link::scene_camera"
    one = render_rate(world, [scene])
    two = render_rate(world, [scene, "left_arm/wrist_camera"])
    context = Context()
    # The server serves every camera of the world's models, the arms' spawned ones too.
    server = WorldServer(context, world)
    probe = Node(context, "camera_bench")
    executor = MultiThreadedExecutor(num_threads=2)
    executor.add_node(probe)
    threading.Thread(target=executor.spin, daemon=True).start()
    received = [0]

    def count(_: Any) -> None:
        received[0] += 1

    without: list[float] = []
    with_sub: list[float] = []
    rates: list[float] = []
    try:
        for _ in range(ROUNDS):
            without.append(window_rtf(world))
            sub = probe.create_subscription("sensor_msgs/msg/Image", SCENE_TOPIC, count, 2)
            time.sleep(0.2)  # the subscription is seen
            before, start = received[0], time.perf_counter()
            with_sub.append(window_rtf(world))
            time.sleep(0.1)  # the last picture in flight arrives
            rates.append((received[0] - before) / (time.perf_counter() - start))
            probe.destroy_subscription(sub)
            time.sleep(0.2)
    finally:
        stats = server.cameras.stats
        server.close()
        executor.shutdown()
        context.close()
    off, on = statistics.median(without), statistics.median(with_sub)
    print(json.dumps({
        "render_fps_one": round(one, 1), "render_fps_two": round(two, 1),
        "rtf_no_subscriber": round(off, 2), "rtf_subscriber": round(on, 2),
        "rtf_cost": round(1 - on / off, 3),
        "images_per_wall_s": round(statistics.median(rates), 1),
        "images_rendered": stats.rendered, "images_skipped": stats.skipped,
        "size": "640x480", "rate_hz": 30, "rounds": ROUNDS, "window_s": WINDOW_S,
        "renderer": os.environ.get("MUJOCO_GL", "egl"),
    }))


if __name__ == "__main__":
    main()
