"""Event handlers answering real OS processes started by ExecuteProcess."""

import sys
from collections.abc import Callable

from ar4sim.launch.actions import (
    ExecuteProcess,
    LogInfo,
    RegisterEventHandler,
    Shutdown,
    TimerAction,
)
from ar4sim.launch.event_handlers import OnProcessExit, OnProcessIO, OnProcessStart, OnShutdown
from ar4sim.launch.events import ProcessExited, ProcessIO

Runner = Callable[..., tuple[int, str]]


def python(code: str, **kwargs: object) -> ExecuteProcess:
    return ExecuteProcess(cmd=[sys.executable, "-c", code], **kwargs)  # type: ignore[arg-type]


def test_on_process_start_and_exit(run_launch: Runner) -> None:
    proc = python("print('hi')", name="worker", output="screen")
    code, out = run_launch(
        RegisterEventHandler(OnProcessStart(target_action=proc, on_start=LogInfo(msg="saw start"))),
        RegisterEventHandler(
            OnProcessExit(
                target_action=proc,
                on_exit=lambda event, context: [LogInfo(msg=f"saw exit {event.returncode}")],
            )
        ),
        proc,
    )
    assert code == 0
    assert out.index("saw start") < out.index("saw exit 0")
    assert "[worker-1] hi" in out
    assert "process started with pid" in out and "process has finished cleanly" in out


def test_on_process_exit_reports_exit_code(run_launch: Runner) -> None:
    proc = python("import sys; sys.exit(4)")
    seen: list[int] = []

    def record(event: ProcessExited, context: object) -> None:
        seen.append(event.returncode)

    code, out = run_launch(
        RegisterEventHandler(OnProcessExit(target_action=proc, on_exit=record)), proc
    )
    assert code == 0  # a process's failure alone does not fail the launch
    assert seen == [4]
    assert "process has died" in out and "exit code 4" in out


def test_on_process_io_gets_each_line(run_launch: Runner) -> None:
    proc = python("import sys; print('out-line'); sys.stderr.write('err-line\\n')", output="log")
    lines: list[tuple[str, bytes]] = []

    def out(event: ProcessIO) -> None:
        lines.append(("out", event.text))

    def err(event: ProcessIO) -> None:
        lines.append(("err", event.text))

    code, screen = run_launch(
        RegisterEventHandler(OnProcessIO(target_action=proc, on_stdout=out, on_stderr=err)), proc
    )
    assert code == 0
    assert sorted(lines) == [("err", b"err-line\n"), ("out", b"out-line\n")]
    assert "out-line" not in screen  # output='log': only in launch.log


def test_on_exit_shutdown_stops_everything_with_reason(run_launch: Runner) -> None:
    sleeper = python("import time; time.sleep(30)", name="sleeper")
    code, out = run_launch(
        sleeper, python("import sys; sys.exit(2)", name="critical", on_exit=[Shutdown()])
    )
    assert code == 0  # a Shutdown ends a launch with 0, as in ROS 2
    assert "process critical-2 exited with code 2" in out
    assert "[sleeper-1]: sending signal 'SIGINT'" in out


def test_shutdown_escalates_to_sigterm_for_a_process_ignoring_sigint(run_launch: Runner) -> None:
    stubborn = python(
        "import signal, time; signal.signal(signal.SIGINT, signal.SIG_IGN);"
        " print('up', flush=True); time.sleep(30)",
        name="stubborn",
        output="screen",
    )
    code, out = run_launch(
        stubborn,
        TimerAction(period=0.5, actions=[Shutdown(reason="test over")]),
        timeouts_s=0.3,
    )
    assert code == 0  # a Shutdown ends a launch with 0, as in ROS 2
    assert "sending signal 'SIGINT'" in out and "sending signal 'SIGTERM'" in out
    assert "exit code -15" in out


def test_respawn_restarts_after_delay(run_launch: Runner, tmp_path: object) -> None:
    proc = python(
        "print('run', flush=True)",
        name="flaky",
        respawn=True,
        respawn_delay=0.1,
        respawn_max_retries=2,
        output="screen",
    )
    code, out = run_launch(proc)
    assert code == 0
    assert out.count("[flaky-1] run") == 3
    assert out.count("respawning") == 2


def test_on_shutdown_handler_gets_reason(run_launch: Runner) -> None:
    code, out = run_launch(
        RegisterEventHandler(
            OnShutdown(on_shutdown=lambda event, ctx: [LogInfo(msg=f"bye: {event.reason}")])
        ),
        Shutdown(reason="planned"),
    )
    assert code == 0 and "bye: planned" in out  # a Shutdown ends a launch with 0, as in ROS 2
