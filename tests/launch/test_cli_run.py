"""`ar4sim run PACKAGE EXECUTABLE`, as `ros2 run` runs one executable."""

import json
import signal
import subprocess
import sys
import time


def test_run_hands_over_arguments_and_stops_on_sigint() -> None:
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "ar4sim",
            "run",
            "--named-arg",
            "greeting:=hi",
            "ar4sim_testing",
            "echo",
            "x",
            "--ros-args",
            "-r",
            "__node:=e",
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    assert proc.stdout is not None
    line = proc.stdout.readline()
    assert line.startswith("echo "), line
    seen = json.loads(line[len("echo ") :])
    assert seen == {"argv": ["x", "--ros-args", "-r", "__node:=e"], "named": {"greeting": "hi"}}
    time.sleep(0.1)
    proc.send_signal(signal.SIGINT)
    proc.communicate(timeout=10)
    assert proc.returncode == 0


def test_run_exit_code_and_unknown_executable() -> None:
    done = subprocess.run(
        [sys.executable, "-m", "ar4sim", "run", "ar4sim_testing", "echo", "--exit", "5"],
        capture_output=True,
        text=True,
        timeout=30,
        check=False,
    )
    assert done.returncode == 5
    done = subprocess.run(
        [sys.executable, "-m", "ar4sim", "run", "ar4sim_testing", "nope"],
        capture_output=True,
        text=True,
        timeout=30,
        check=False,
    )
    assert done.returncode == 1 and "it offers: echo, idle, stubborn" in done.stderr
    done = subprocess.run(
        [
            sys.executable,
            "-m",
            "ar4sim",
            "run",
            "--named-arg",
            "colour:=red",
            "ar4sim_testing",
            "echo",
        ],
        capture_output=True,
        text=True,
        timeout=30,
        check=False,
    )
    assert done.returncode == 1 and "accepts: greeting, count" in done.stderr


def test_a_bad_parameter_file_is_one_line_naming_file_and_line(tmp_path) -> None:
    bad = tmp_path / "talker.yaml"
    bad.write_text("talker:\n  ros__parameters: [1\n")
    done = subprocess.run(
        [sys.executable, "-m", "ar4sim", "run", "demo_nodes", "talker", "--ros-args",
         "--params-file", str(bad)], capture_output=True, text=True, timeout=30)
    assert done.returncode == 1
    assert done.stderr.startswith(f"ar4sim run: ROS argument '--params-file {bad}': {bad}:"), \
        done.stderr
    assert "not valid YAML" in done.stderr and "Traceback" not in done.stderr
