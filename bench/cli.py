"""Start-up of one CLI call against a running system, as a user meets it in a second terminal.

The shipped `ar4sim launch annin_ar4_multi_arm gazebo.launch.py` runs on a graph of its own (a
free loopback port, a random ROS domain) until its `ready:` line. Then `python -m ar4sim topic
echo /clock --once` runs as a new process, timed from its start to its exit (wall time): once
with an empty message-store cache (cold_s: the call that builds the store from the interface
files and writes the cache), then RUNS times (5) with the cache that call wrote. Bytecode is
kept, as an installed ar4sim has it (in a folder of the bench's own, even where the environment
sets PYTHONDONTWRITEBYTECODE), and a first untimed call with the cache off compiles it. Prints one
JSON line: echo_once_s (median of the cached runs), runs_s, cold_s, goal_s (0.3).
"""

from __future__ import annotations

import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from startup import isolate_graph  # siblings, as in rtf.py
from system_rig import Launch

RUNS = int(os.environ.get("BENCH_RUNS", "5"))
GOAL_S = 0.3
READY_TIMEOUT_S = 90.0
CALL_TIMEOUT_S = 30.0
ECHO = [sys.executable, "-m", "ar4sim", "topic", "echo", "/clock", "--once"]
LAUNCH = ["annin_ar4_multi_arm", "gazebo.launch.py"]


def timed_call(env: dict[str, str]) -> float:
    """Run the echo once; return its wall time in seconds (it must print a /clock message)."""
    start = time.perf_counter()
    done = subprocess.run(ECHO, env=env, stdin=subprocess.DEVNULL, capture_output=True,
                          text=True, timeout=CALL_TIMEOUT_S)
    took = time.perf_counter() - start
    if done.returncode != 0 or "clock:" not in done.stdout:
        raise RuntimeError(f"echo failed (exit {done.returncode}): {done.stderr.strip()}")
    return took


def main() -> None:
    isolate_graph()
    with tempfile.TemporaryDirectory(prefix="ar4sim-cli-bench-") as work:
        folder = Path(work)
        env = dict(os.environ, AR4SIM_LOG_DIR=str(folder / "log"),
                   PYTHONPYCACHEPREFIX=str(folder / "pycache"))
        env.pop("PYTHONDONTWRITEBYTECODE", None)
        uncached = dict(env, AR4SIM_CACHE_DIR="off")
        cached = dict(env, AR4SIM_CACHE_DIR=str(folder / "cache"))
        with Launch(LAUNCH, real_time_factor=None, env=uncached) as launch:
            launch.wait_ready(READY_TIMEOUT_S)
            timed_call(uncached)  # compiles the bytecode the launch did not
            cold = timed_call(cached)
            runs = [timed_call(cached) for _ in range(RUNS)]
    print(json.dumps({"echo_once_s": round(statistics.median(runs), 3),
                      "runs_s": [round(r, 3) for r in runs], "cold_s": round(cold, 3),
                      "goal_s": GOAL_S}))


if __name__ == "__main__":
    main()
