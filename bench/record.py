"""What `ar4sim bag record -a` costs the running system, and what it writes.

The shipped `ar4sim launch annin_ar4_multi_arm gazebo.launch.py` at AR4SIM_RTF=0 on a graph of
its own, both arms kept moving by `arm_client.py`; the bench's node measures /clock against wall
time. Windows alternate, round after round, so that a change of machine load (the machine is
shared) hits all alike: the system alone; with a listener (a process that subscribes raw to the
topics below and writes nothing: what any subscriber in another process costs); with a recorder
(`bag record -a`); with a recorder that leaves the camera images out (`-a -x
'image_raw|camera_info'`: subscribing to a camera makes the world render it, a cost of the
cameras, not of the recorder). A window starts once its process prints `Recording...` and a
settling second has passed.

Prints one JSON line: rtf_ratio_recording (median RTF of the -a windows over the median of the
windows alone; goal >= 0.9), rtf_ratio_recording_no_images, rtf_ratio_listener_no_images,
messages_per_s (messages written per wall second, -a), bytes_per_sim_s (bag bytes per simulated
second, -a), the same two without images, and each window's RTF.
"""

from __future__ import annotations

import json
import os
import signal
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from ar4sim.recording.bag import BagReader
from startup import isolate_graph  # siblings; `python bench/record.py` puts bench/ first
from system_rig import ArmClient, ClockWatch, Launch, LineWatch, span, watched_clock

ROUNDS = int(os.environ.get("BENCH_ROUNDS", "3"))
WINDOW_S = float(os.environ.get("BENCH_WINDOW_S", "4"))
SETTLE_S = 1.0
READY_TIMEOUT_S = 90.0
NO_IMAGES = "image_raw|camera_info"
RECORDERS = {"all": ["-a"], "no_images": ["-a", "-x", NO_IMAGES]}
# A process that subscribes as the recorder does (raw, the recorder's QoS rule, the topics of
# `-a -x NO_IMAGES`) and writes nothing: what any process listening to those topics costs the
# system, the share of the slowdown that is not the recorder's own.
LISTENER = f"""
import re, signal, threading
from ar4sim.graph import Context, Node
from ar4sim.recording.bag.qos_yaml import subscription_for
ctx = Context()
node = Node(ctx, "record_bench_listener", start_parameter_services=False)
subscribed, stop = set(), threading.Event()
signal.signal(signal.SIGINT, lambda *_: stop.set())
print("Recording...", flush=True)
while not stop.wait(0.1):
    for name in ctx.graph.topics():
        publishers = ctx.graph.publishers(name)
        if name in subscribed or re.search("{NO_IMAGES}", name) or not publishers:
            continue
        subscribed.add(name)
        node.create_subscription(publishers[0].type_name, name, lambda data: None,
                                 subscription_for([p.qos for p in publishers if p.qos]),
                                 raw=True, direct=True)
ctx.close()
"""


def window_rtf(clock: ClockWatch) -> float:
    """Return the RTF of the next WINDOW_S of wall time, from the /clock samples in it."""
    clock.take()
    time.sleep(WINDOW_S)
    sim_s, wall_s = span(clock.take())
    return sim_s / wall_s


def process_window(clock: ClockWatch, command: list[str]) -> tuple[float, float, float]:
    """Run `command` around one window; return the window's RTF and its wall and sim seconds.

    The command prints `Recording...` when it listens and ends on SIGINT.
    """
    proc = subprocess.Popen(command, env={**os.environ, "PYTHONUNBUFFERED": "1"},
                            stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True)
    output = LineWatch(proc)
    try:
        output.wait_for("Recording...", 60)
        assert clock.latest is not None
        started_wall, started_sim = time.perf_counter(), clock.latest[1]
        time.sleep(SETTLE_S)
        rtf = window_rtf(clock)
        proc.send_signal(signal.SIGINT)
        assert proc.wait(60) == 0, "".join(output.lines[-20:])
        assert clock.latest is not None
        return rtf, time.perf_counter() - started_wall, (clock.latest[1] - started_sim) / 1e9
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait(5)


def recorded_window(clock: ClockWatch, bag: Path, options: list[str]) -> dict[str, Any]:
    """Run one recorder around one window; return the window's RTF and what the bag holds."""
    rtf, wall_s, sim_s = process_window(
        clock, [sys.executable, "-m", "ar4sim", "bag", "record", *options, "-o", str(bag)])
    reader = BagReader(bag)
    return {"rtf": rtf, "messages_per_s": reader.metadata.message_count / wall_s,
            "bytes_per_sim_s": reader.size_bytes / sim_s,
            "topics": len(reader.metadata.topics)}


def main() -> None:
    isolate_graph()
    work = tempfile.TemporaryDirectory(prefix="ar4sim-record-bench-")
    os.environ["AR4SIM_LOG_DIR"] = work.name
    alone: list[float] = []
    listening: list[float] = []
    runs: dict[str, list[dict[str, Any]]] = {name: [] for name in RECORDERS}
    try:
        with watched_clock("record_bench") as clock, \
                Launch(["annin_ar4_multi_arm", "gazebo.launch.py"]) as launch:
            launch.wait_ready(READY_TIMEOUT_S)
            with ArmClient(["/left", "/right"], states=[], tf=[]) as client:
                client.wait_ready(READY_TIMEOUT_S)
                for k in range(ROUNDS):
                    alone.append(window_rtf(clock))
                    listening.append(process_window(clock, [sys.executable, "-c", LISTENER])[0])
                    for name, options in RECORDERS.items():
                        bag = Path(work.name) / f"{name}_{k}"
                        runs[name].append(recorded_window(clock, bag, options))
                alone.append(window_rtf(clock))
                client.finish()
    finally:
        work.cleanup()
    base = statistics.median(alone)

    def median(name: str, key: str) -> float:
        return statistics.median(run[key] for run in runs[name])

    result = {
        "rtf_ratio_recording": round(median("all", "rtf") / base, 3),
        "rtf_ratio_recording_no_images": round(median("no_images", "rtf") / base, 3),
        "rtf_ratio_listener_no_images": round(statistics.median(listening) / base, 3),
        "messages_per_s": round(median("all", "messages_per_s")),
        "bytes_per_sim_s": round(median("all", "bytes_per_sim_s")),
        "messages_per_s_no_images": round(median("no_images", "messages_per_s")),
        "bytes_per_sim_s_no_images": round(median("no_images", "bytes_per_sim_s")),
        "topics": runs["all"][0]["topics"],
        "rtf_alone": [round(r, 2) for r in alone],
        "rtf_recording": [round(run["rtf"], 2) for run in runs["all"]],
        "rtf_recording_no_images": [round(run["rtf"], 2) for run in runs["no_images"]],
        "rtf_listener_no_images": [round(r, 2) for r in listening],
    }
    print(json.dumps(result))


if __name__ == "__main__":
    main()
