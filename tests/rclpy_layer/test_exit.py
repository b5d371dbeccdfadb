"""A script's end: the process exits without `rclpy.shutdown()`, as with ROS 2's rclpy, unless a
thread of its own still runs."""

from __future__ import annotations

import subprocess
import sys
import textwrap
import time
from pathlib import Path

PUBLISH_AND_END = """
import rclpy
from std_msgs.msg import String
rclpy.init()
node = rclpy.create_node("quick")
node.create_publisher(String, "chatter", 10).publish(String(data="hi"))
node.get_logger().info("published")
"""

SPIN_IN_A_THREAD = """
import threading
import rclpy
rclpy.init()
node = rclpy.create_node("spinner")
node.create_timer(0.05, lambda: print("tick", flush=True))
threading.Thread(target=rclpy.spin, args=(node,)).start()
"""


def _start(tmp_path: Path, source: str) -> subprocess.Popen[str]:
    script = tmp_path / "node.py"
    script.write_text(textwrap.dedent(source))
    return subprocess.Popen([sys.executable, "-m", "ar4sim", "python", str(script)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def test_a_script_that_never_shuts_down_exits(tmp_path: Path) -> None:
    proc = _start(tmp_path, PUBLISH_AND_END)
    try:
        _out, err = proc.communicate(timeout=20)
    finally:
        proc.kill()
    assert proc.returncode == 0, err
    assert "[INFO]" in err and "[quick]: published" in err


def test_a_thread_of_the_script_keeps_it_running(tmp_path: Path) -> None:
    proc = _start(tmp_path, SPIN_IN_A_THREAD)
    try:
        assert proc.stdout is not None
        assert proc.stdout.readline().strip() == "tick"  # the main thread has ended by now
        time.sleep(1.0)
        assert proc.poll() is None, "the process ended while its spinning thread ran"
        assert proc.stdout.readline().strip() == "tick"
    finally:
        proc.terminate()
        proc.wait(timeout=10)
