"""Update rate the browser sees from the viewer with two moving arms, and the viewer's CPU cost.

Two AR4 arms (the real xacro output on real robot_state_publishers, joints swept by a script at
100 Hz, publish_frequency 100) on a graph of their own (free loopback port, random ROS domain);
the viewer runs as its own process (`ar4sim run rviz2 rviz2`, 60 updates/s); headless chromium
loads the page, and the WebSocket frames its page receives are counted over the DevTools
protocol for WINDOW_S seconds, while the viewer process's CPU time is read from /proc. Also the
offscreen renderer's frames per second on the two-arm world (what snapshot and record-video
use). Prints one JSON line: browser_updates_per_s (goal >= 30), viewer_cpu_percent (of one
core), ws_kib_per_s, offscreen_fps_640x480, offscreen_fps_1280x720. Needs chromium.
"""

from __future__ import annotations

import json
import os
import random
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "tests"))
WINDOW_S = 5.0


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port: int = s.getsockname()[1]
        return port


def _cpu_s(pid: int) -> float:
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def _offscreen_fps() -> dict[str, float]:
    from ar4sim.packages.index import get_package_share_directory
    from ar4sim.sim.pose import Pose
    from ar4sim.sim.render import OffscreenRenderer
    from ar4sim.sim.world import World
    from viewer.arms_rig import ar4_urdf

    world = World.from_file(
        get_package_share_directory("annin_ar4_gazebo") / "worlds" / "empty.world", environ={}
    )
    for name, x in (("/left_arm", -0.5), ("/right_arm", 0.5)):
        world.spawn_urdf(name, ar4_urdf(name[:-4]), Pose((x, 0.0, 0.0)))
    out = {}
    for width, height in ((640, 480), (1280, 720)):
        with OffscreenRenderer(world.model, width, height) as renderer:
            renderer.render(world.data)
            frames, start = 20, time.perf_counter()
            for _ in range(frames):
                renderer.render(world.data)
            out[f"offscreen_fps_{width}x{height}"] = round(
                frames / (time.perf_counter() - start), 1)
    return out


def main() -> None:
    os.environ["ROS_DOMAIN_ID"] = str(random.randint(201, 230))
    os.environ["AR4SIM_ROUTER"] = f"tcp/127.0.0.1:{_free_port()}"
    from ar4sim.graph import Context
    from viewer.arms_rig import ArmsRig  # the tests' two-arm graph
    from viewer.browser import Browser, find_chromium

    chromium = find_chromium()
    if chromium is None:
        print(json.dumps({"bench": "viewer", "error": "chromium not installed"}))
        return
    port = _free_port()
    context = Context()
    rig = ArmsRig(context, Path(tempfile.mkdtemp()), rate_hz=100.0, motion=True)
    viewer = subprocess.Popen(
        [sys.executable, "-m", "ar4sim", "run", "rviz2", "rviz2", "--port", str(port)],
        stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True, cwd=REPO,
    )
    browser = None
    try:
        assert viewer.stdout is not None
        while "the viewer is at" not in viewer.stdout.readline():
            pass
        browser = Browser(chromium)
        # The page's WebSocket lives in a worker: attach to it and watch its network.
        browser.send("Target.setAutoAttach", autoAttach=True, waitForDebuggerOnStart=False,
                     flatten=True)
        browser.open(f"http://127.0.0.1:{port}/")
        sessions: set[str] = set()
        frames: list[tuple[float, int]] = []
        deadline = time.monotonic() + 30
        start = end = 0.0
        cpu_start = 0.0
        while True:
            now = time.monotonic()
            if not start and now > deadline:
                raise RuntimeError("the page never received pose updates")
            events, browser.events = browser.events, []
            for event in events:
                method = event.get("method")
                if method == "Target.attachedToTarget":
                    session = event["params"]["sessionId"]
                    if session not in sessions:
                        sessions.add(session)
                        browser.ws.send(json.dumps({"id": 10_000 + len(sessions),
                                                    "sessionId": session,
                                                    "method": "Network.enable"}))
                elif method == "Network.webSocketFrameReceived":
                    frames.append((now, len(event["params"]["response"]["payloadData"])))
            if not start and len(frames) > 50:
                start, cpu_start, frames = now, _cpu_s(viewer.pid), []
            if start and now - start >= WINDOW_S:
                end = now
                break
            try:
                browser.events.append(json.loads(browser.ws.recv(timeout=0.05)))
            except TimeoutError:
                pass
        cpu = _cpu_s(viewer.pid) - cpu_start
        elapsed = end - start
        print(json.dumps({
            "bench": "viewer",
            "arms": 2,
            "window_s": round(elapsed, 2),
            "browser_updates_per_s": round(len(frames) / elapsed, 1),
            "viewer_cpu_percent": round(100.0 * cpu / elapsed, 1),
            # DevTools gives binary frames in base64: 4 characters per 3 bytes.
            "ws_kib_per_s": round(sum(size for _, size in frames) * 0.75 / 1024 / elapsed, 1),
            "viewer_rate_hz": 60,
            **_offscreen_fps(),
            "cores": os.cpu_count(),
            "load_1min": round(os.getloadavg()[0], 1),
        }))
    finally:
        if browser is not None:
            browser.close()
        viewer.terminate()
        viewer.wait(timeout=15)
        rig.close()
        context.close()


if __name__ == "__main__":
    main()
