"""Does the dual-arm system hold steady over a long run: memory, threads and speed.

The shipped `ar4sim launch annin_ar4_multi_arm gazebo.launch.py` at AR4SIM_RTF=0, started as a
user starts it, on a graph of its own (a free loopback port, a random ROS domain); both arms kept
moving by `arm_client.py` in its own process; a recorder in a third process (`ar4sim bag record`
of the topics a user records of it: both arms' joint_states and tf, and /clock). For `--minutes`
(default 30) of wall time the bench reads the launch process's /proc/<pid>/status (VmRSS,
Threads) every 10 s, from the moment the recorder says `Recording...`, and takes /clock against
wall time from a node of its own.

The first window (one minute, or half the run when it is shorter than two) is warm-up: caches,
type makers, the recorder's first chunk. Growth is measured from its end to the run's end:
`flat` when memory and threads grew by at most 5 %; `rtf_steady` when the last window's RTF is
within 10 % of the first window's. Prints one JSON line: minutes, window_minutes, rss_mb_start
(at the start), rss_mb_minute_1 (at the end of the warm-up), rss_mb_end, the same for threads,
rss_growth, threads_growth, rtf_first_minute, rtf_last_minute, rtf_per_minute, bag_mb,
bag_messages, goals_done, samples ([seconds, rss MiB, threads] each), flat, rtf_steady. Not part
of `make test`: at its default length it takes half an hour.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from ar4sim.recording.bag import BagReader
from startup import isolate_graph  # siblings; `python bench/soak.py` puts bench/ first
from system_rig import ArmClient, ClockSample, ClockWatch, Launch, LineWatch, stop, watched_clock

SAMPLE_S = 10.0
WARM_UP_MINUTES = 1.0
GROWTH_MAX = 0.05
RTF_DRIFT_MAX = 0.10
READY_TIMEOUT_S = 90.0
TOPICS = ["/left/joint_states", "/right/joint_states", "/left/tf", "/right/tf", "/clock"]


def positive_minutes(text: str) -> float:
    """Parse `--minutes`: a finite number of minutes above zero."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number of minutes") from None
    if not math.isfinite(value) or value <= 0:
        raise argparse.ArgumentTypeError(f"{text!r}: minutes must be a finite number above 0")
    return value


def process_status(pid: int) -> tuple[float, int]:
    """Return the resident memory (MiB, VmRSS) and thread count of process `pid`."""
    fields = {}
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        key, _, value = line.partition(":")
        fields[key] = value.split()
    return int(fields["VmRSS"][0]) / 1024.0, int(fields["Threads"][0])


def sample_times(total_s: float, window_s: float) -> list[float]:
    """Return the offsets to sample at: every SAMPLE_S, and each window's edges and the end."""
    ticks = {0.0, window_s, total_s - window_s, total_s}
    ticks.update(k * SAMPLE_S for k in range(int(total_s // SAMPLE_S) + 1))
    # Every minute's end too, so that each minute's RTF has its own edges.
    ticks.update(k * 60.0 for k in range(int(total_s // 60.0) + 1))
    return sorted(t for t in ticks if 0.0 <= t <= total_s)


def rtf_between(a: ClockSample, b: ClockSample) -> float:
    """Return the simulated over the wall seconds from /clock sample `a` to `b`."""
    wall_s = b[0] - a[0]
    if wall_s <= 0:
        raise RuntimeError("no /clock message arrived between two samples: is the world running?")
    return (b[1] - a[1]) / 1e9 / wall_s


def growth(before: float, after: float) -> float:
    """Return the relative change from `before` to `after` (0.05: 5 % more)."""
    return (after - before) / before


class Recorder:
    """`ar4sim bag record TOPICS -o BAG` as a child; ready once it prints `Recording...`."""

    def __init__(self, bag: Path) -> None:
        self.bag = bag
        self.proc = subprocess.Popen(
            [sys.executable, "-m", "ar4sim", "bag", "record", *TOPICS, "-o", str(bag)],
            env={**os.environ, "PYTHONUNBUFFERED": "1"}, stdin=subprocess.DEVNULL,
            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        self.output = LineWatch(self.proc)

    def wait_ready(self, timeout_s: float) -> None:
        """Return once the recorder has subscribed; raise after `timeout_s`."""
        self.output.wait_for("Recording...", timeout_s)

    def finish(self) -> None:
        """Stop it as Ctrl-C would; raise if it did not end cleanly (the bag would be cut)."""
        stop(self.proc)
        if self.proc.returncode != 0:
            raise RuntimeError(f"the recorder exited with {self.proc.returncode}:\n"
                               + "".join(self.output.lines[-20:]))


def alive(**procs: subprocess.Popen[Any]) -> None:
    """Raise naming any process that has ended: a soak that lost a part measures nothing."""
    ended = {name: proc.returncode for name, proc in procs.items() if proc.poll() is not None}
    if ended:
        raise RuntimeError(f"ended during the soak (exit codes): {ended}")


def soak(clock: ClockWatch, minutes: float, work: Path) -> dict[str, Any]:
    """Run the system for `minutes` with client and recorder; return the measurements."""
    total_s = minutes * 60.0
    window_s = min(WARM_UP_MINUTES, minutes / 2) * 60.0
    samples: list[list[float]] = []
    clocks: dict[float, ClockSample] = {}
    recorder = None
    with Launch(["annin_ar4_multi_arm", "gazebo.launch.py"]) as launch:
        launch.wait_ready(READY_TIMEOUT_S)
        with ArmClient(["/left", "/right"], states=[], tf=[]) as client:
            client.wait_ready(READY_TIMEOUT_S)
            recorder = Recorder(work / "bag")
            try:
                recorder.wait_ready(60)
                start = time.monotonic()
                for tick in sample_times(total_s, window_s):
                    time.sleep(max(0.0, start + tick - time.monotonic()))
                    alive(launch=launch.proc, client=client.proc, recorder=recorder.proc)
                    rss, threads = process_status(launch.proc.pid)
                    samples.append([tick, round(rss, 1), threads])
                    clock.take()  # only the latest matters; dropped so the bench stays small
                    if clock.latest is None:
                        raise RuntimeError("no /clock message yet: is the world running?")
                    clocks[tick] = clock.latest
                recorder.finish()
            finally:
                if recorder.proc.poll() is None:
                    stop(recorder.proc)
            report = client.finish()
    reader = BagReader(work / "bag")
    empty = [t.name for t in reader.metadata.topics if t.message_count == 0]
    missing = sorted(set(TOPICS) - {t.name for t in reader.metadata.topics})
    if empty or missing:
        raise RuntimeError(f"the bag lacks messages of {missing + empty}")

    status = {tick: (rss, threads) for tick, rss, threads in samples}
    first, warm, last = status[0.0], status[window_s], status[total_s]
    minute_edges = [t for t in clocks if t % 60.0 == 0.0] + ([total_s] if total_s % 60 else [])
    rss_growth = growth(warm[0], last[0])
    threads_growth = growth(warm[1], last[1])
    rtf_first = rtf_between(clocks[0.0], clocks[window_s])
    rtf_last = rtf_between(clocks[total_s - window_s], clocks[total_s])
    return {
        "minutes": minutes, "window_minutes": round(window_s / 60.0, 3),
        "rss_mb_start": first[0], "rss_mb_minute_1": warm[0], "rss_mb_end": last[0],
        "threads_start": first[1], "threads_minute_1": warm[1], "threads_end": last[1],
        "rss_growth": round(rss_growth, 4), "threads_growth": round(threads_growth, 4),
        "rtf_first_minute": round(rtf_first, 2), "rtf_last_minute": round(rtf_last, 2),
        "rtf_per_minute": [round(rtf_between(clocks[a], clocks[b]), 2)
                           for a, b in zip(minute_edges, minute_edges[1:], strict=False)],
        "bag_mb": round(reader.size_bytes / 2**20, 2),
        "bag_messages": reader.metadata.message_count,
        "goals_done": report["goals_done"],
        "samples": [[round(tick, 1), rss, threads] for tick, rss, threads in samples],
        "flat": rss_growth <= GROWTH_MAX and threads_growth <= GROWTH_MAX,
        "rtf_steady": abs(rtf_last / rtf_first - 1.0) <= RTF_DRIFT_MAX,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n", 1)[0])
    parser.add_argument("--minutes", type=positive_minutes, default=30.0,
                        help="wall minutes to run, measured from the recorder's start (30)")
    args = parser.parse_args()
    isolate_graph()
    with tempfile.TemporaryDirectory(prefix="ar4sim-soak-bench-") as folder:
        os.environ["AR4SIM_LOG_DIR"] = str(Path(folder) / "log")
        with watched_clock("soak_bench") as clock:
            result = soak(clock, args.minutes, Path(folder))
    print(json.dumps(result))


if __name__ == "__main__":
    main()
