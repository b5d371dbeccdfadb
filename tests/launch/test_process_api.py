"""The ROS 2 process API: ExecuteLocal/Executable, process events and handlers, launch.logging."""

from __future__ import annotations

import io
import logging
import signal
import sys
import textwrap
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

from ar4sim.launch.actions import (
    EmitEvent,
    ExecuteLocal,
    ExecuteProcess,
    LogInfo,
    RegisterEventHandler,
    SetLaunchConfiguration,
)
from ar4sim.launch.descriptions import Executable
from ar4sim.launch.event_handlers import (
    OnExecutionComplete,
    OnIncludeLaunchDescription,
    OnProcessExit,
    OnProcessIO,
    OnProcessStart,
    OnShutdown,
    event_named,
)
from ar4sim.launch.events import IncludeLaunchDescription, matches_action
from ar4sim.launch.events.process import (
    ProcessExited,
    ProcessIO,
    ShutdownProcess,
    SignalProcess,
    matches_name,
)
from ar4sim.launch.launch_context import LaunchContext
from ar4sim.launch.launch_description import LaunchDescription

Runner = Callable[..., tuple[int, str]]


def python(code: str, **kwargs: Any) -> ExecuteProcess:
    return ExecuteProcess(cmd=[sys.executable, "-c", code], **kwargs)


def exit_codes() -> tuple[list[int], Callable[[ProcessExited, Any], None]]:
    codes: list[int] = []

    def record(event: ProcessExited, context: Any) -> None:
        codes.append(event.returncode)

    return codes, record


# -- handlers: construction and matching -----------------------------------------------------
def test_handlers_refuse_a_target_that_is_neither_action_nor_callable() -> None:
    with pytest.raises(TypeError, match="target_action must be a 'ExecuteLocal'"):
        OnProcessExit(target_action="talker", on_exit=LogInfo(msg="x"))
    with pytest.raises(TypeError, match="target_action must be a 'Action'"):
        OnExecutionComplete(target_action="not-an-action", on_completion=lambda *a: None)
    with pytest.raises(TypeError, match="LaunchDescriptionEntity"):
        OnExecutionComplete(on_completion="not-a-callable-nor-an-action-iterable")
    with pytest.raises(TypeError, match="on_stdout"):
        OnProcessIO(on_stdout="print")  # type: ignore[arg-type]


def test_handler_matches_its_action_by_identity_or_by_predicate() -> None:
    ours, other = python("pass"), python("pass")

    def exited(action: Any) -> ProcessExited:
        return ProcessExited(
            action=action, name="p-1", cmd=["p"], cwd=None, env=None, pid=7, returncode=0
        )

    by_identity = OnProcessExit(target_action=ours, on_exit=LogInfo(msg="x"))
    assert by_identity.matches(exited(ours)) and not by_identity.matches(exited(other))
    by_predicate = OnProcessExit(target_action=lambda a: a is other, on_exit=LogInfo(msg="x"))
    assert by_predicate.matches(exited(other)) and not by_predicate.matches(exited(ours))
    assert not by_identity.matches(
        ProcessIO(action=ours, name="p-1", cmd=["p"], cwd=None, env=None, pid=7, text=b"", fd=1)
    )
    assert event_named("launch.events.process.ProcessExited")(exited(ours))


def test_fixed_response_comes_back_as_given_and_once_unregisters() -> None:
    context = LaunchContext()
    action = LogInfo(msg="bye")
    handler = OnShutdown(on_shutdown=action, handle_once=True)
    context.register_event_handler(handler)
    from ar4sim.launch.events import Shutdown

    assert handler.handle(Shutdown(), context) is action
    assert context.locals.event.reason == "reason not given"
    assert handler not in context.event_handlers


# -- handlers in a running launch ------------------------------------------------------------
def test_a_function_may_answer_with_one_action(run_launch: Runner) -> None:
    proc = python("pass", name="quick")
    code, out = run_launch(
        RegisterEventHandler(
            OnProcessExit(
                target_action=proc,
                on_exit=lambda event, context: LogInfo(msg=f"{event.process_name} done"),
            )
        ),
        proc,
    )
    assert code == 0
    assert "quick-1 done" in out


def test_execution_complete_and_include_events(run_launch: Runner) -> None:
    proc = python("pass")
    code, out = run_launch(
        RegisterEventHandler(
            OnExecutionComplete(target_action=proc, on_completion=[LogInfo(msg="complete")])
        ),
        RegisterEventHandler(OnIncludeLaunchDescription()),
        EmitEvent(event=IncludeLaunchDescription(LaunchDescription([LogInfo(msg="included")]))),
        proc,
    )
    assert code == 0
    assert "included" in out
    assert "complete" in out


def test_signal_and_shutdown_process_events_reach_only_the_matching_process(
    run_launch: Runner,
) -> None:
    term = python("import time; time.sleep(30)", name="term")
    stop = python("import time; time.sleep(30)", name="stop")
    codes, record = exit_codes()
    code, out = run_launch(
        RegisterEventHandler(OnProcessExit(on_exit=record)),
        RegisterEventHandler(
            OnProcessStart(
                target_action=term,
                on_start=EmitEvent(
                    event=SignalProcess(
                        signal_number=signal.SIGTERM, process_matcher=matches_action(term)
                    )
                ),
            )
        ),
        RegisterEventHandler(
            OnProcessStart(
                target_action=stop,
                on_start=EmitEvent(event=ShutdownProcess(process_matcher=matches_name("stop-2"))),
            )
        ),
        term,
        stop,
    )
    assert code == 0
    assert sorted(codes) == sorted([-signal.SIGTERM, -signal.SIGINT])
    assert "[term-1]: sending signal 'SIGTERM'" in out
    assert "[stop-2]: sending signal 'SIGINT'" in out
    with pytest.raises(TypeError, match="signal_number"):
        SignalProcess(signal_number=15, process_matcher=matches_action(term))  # type: ignore[arg-type]


def test_sigterm_timeout_comes_from_the_launch_configuration(run_launch: Runner) -> None:
    from ar4sim.launch.events import Shutdown as ShutdownEvent

    stubborn = python(
        "import signal, time; signal.signal(signal.SIGINT, signal.SIG_IGN); print('armed', "
        "flush=True); time.sleep(30)",
        name="stubborn",
    )
    codes, record = exit_codes()
    started = time.monotonic()
    code, out = run_launch(
        SetLaunchConfiguration("sigterm_timeout", "0.3"),
        RegisterEventHandler(OnProcessExit(on_exit=record)),
        RegisterEventHandler(
            OnProcessIO(
                target_action=stubborn,
                on_stdout=lambda event: EmitEvent(
                    event=ShutdownEvent(reason="test", due_to_sigint=True)
                ),
            )
        ),
        stubborn,
        timeouts_s=20.0,  # were the configuration ignored, SIGTERM would come after 20 s
    )
    assert time.monotonic() - started < 10.0
    assert code == 0
    assert codes == [-signal.SIGTERM]
    # As in ROS 2, an interactive Shutdown due to SIGINT assumes the terminal already sent it.
    assert "sending signal 'SIGINT'" not in out and "sending signal 'SIGTERM'" in out


def test_process_stdin_events_are_written_to_the_process(run_launch: Runner) -> None:
    from ar4sim.launch.events.process import ProcessStdin

    echo = python("print('got ' + input())", name="reader", output="screen")

    def feed(event: Any, context: Any) -> EmitEvent:
        return EmitEvent(
            event=ProcessStdin(
                text=b"hello\n",
                action=event.action,
                name=event.process_name,
                cmd=event.cmd,
                cwd=event.cwd,
                env=event.env,
                pid=event.pid,
            )
        )

    code, out = run_launch(
        RegisterEventHandler(OnProcessStart(target_action=echo, on_start=feed)), echo
    )
    assert code == 0
    assert "[reader-1] got hello" in out


# -- ExecuteLocal and Executable -------------------------------------------------------------
def test_execute_local_runs_an_executable_with_its_environment(run_launch: Runner) -> None:
    action = ExecuteLocal(
        process_description=Executable(
            cmd=[sys.executable, "-c", "import os; print('v=' + os.environ['ONLY'])"],
            name="envy",
            env={"ONLY": "this", "PATH": "/usr/bin:/bin"},
        ),
        output="screen",
        cached_output=True,
    )
    code, out = run_launch(action)
    assert code == 0
    assert "[envy-1] v=this" in out
    assert action.process_details is not None
    assert set(action.process_details["env"]) == {"ONLY", "PATH"}
    assert action.get_stdout() == "v=this\n"
    assert action.return_code == 0
    with pytest.raises(TypeError, match="Executable"):
        ExecuteLocal(process_description=[sys.executable])  # type: ignore[arg-type]


def test_output_mapping_and_own_logs(run_launch: Runner, tmp_path: Path) -> None:
    code, out = run_launch(
        python(
            "import sys; print('to-out'); sys.stderr.write('to-err\\n')",
            name="split",
            output={"stdout": "screen", "stderr": {"log", "own_log"}},
        )
    )
    assert code == 0
    assert "[split-1] to-out" in out and "to-err" not in out
    launch_log = (tmp_path / "log" / "launch.log").read_text()
    assert "[split-1] to-err" in launch_log
    assert (tmp_path / "log" / "split-1-stderr.log").read_text() == "to-err\n"
    with pytest.raises(ValueError, match="valid places: screen, log, own_log"):
        python("pass", output={"stdout": "printer"})
    code, out = run_launch(python("pass", output="nowhere"))
    assert code == 1 and "output='nowhere' is not valid" in out


@pytest.mark.parametrize(
    ("given", "configured", "expected"),
    [(False, None, 0), (True, None, 1), (True, "false", 0), (False, "true", 1)],
)
def test_emulate_tty_gives_the_process_a_terminal(
    run_launch: Runner, given: bool, configured: str | None, expected: int
) -> None:
    codes, record = exit_codes()
    entities: list[Any] = (
        [] if configured is None else [SetLaunchConfiguration("emulate_tty", configured)]
    )
    proc = python("import sys; print('line'); sys.exit(sys.stdout.isatty())", emulate_tty=given)
    code, out = run_launch(
        *entities, RegisterEventHandler(OnProcessExit(on_exit=record)), proc, timeouts_s=2.0
    )
    assert codes == [expected]
    assert "-1] line" not in out  # output='log' even through a terminal


def test_launch_prefix_configuration_and_its_filter() -> None:
    context = LaunchContext()
    context.launch_configurations["launch-prefix"] = "env PREFIXED=1"
    matching = Executable(cmd=[sys.executable, "-c", "pass"])
    context.launch_configurations["launch-prefix-filter"] = r"python.*"
    matching.prepare(context, None)
    assert matching.final_cmd is not None and matching.final_cmd[:2] == ["env", "PREFIXED=1"]
    context.launch_configurations["launch-prefix-filter"] = "gdb"
    filtered = Executable(cmd=[sys.executable, "-c", "pass"], name="kept")
    filtered.prepare(context, None)
    assert filtered.final_cmd == [sys.executable, "-c", "pass"]
    assert filtered.final_name is not None and filtered.final_name.startswith("kept-")
    own = Executable(cmd=[sys.executable], prefix="nice")
    own.prepare(context, None)  # an own prefix wins whatever the filter says
    assert own.final_cmd == ["nice", sys.executable]
    context.launch_configurations["launch-prefix-filter"] = "("
    with pytest.raises(ValueError, match="not a valid regular expression"):
        Executable(cmd=[sys.executable]).prepare(context, None)


def test_executable_from_xml(run_launch: Runner) -> None:
    from ar4sim.launch.frontend import Parser

    xml = textwrap.dedent(
        f"""\
        <launch>
          <executable cmd="{sys.executable} -c 'print(1)'" name="xml_exe" emulate_tty="true"
                      sigterm_timeout="7.0" sigkill_timeout="4" respawn_max_retries="0"
                      output="screen" on_exit="shutdown">
            <env name="var" value="1"/>
          </executable>
        </launch>
        """
    )
    root, parser = Parser.load(io.StringIO(xml))
    description = parser.parse_description(root)
    action = description.entities[0]
    assert isinstance(action, ExecuteProcess)
    assert action.emulate_tty is True
    assert action.sigterm_timeout is not None and action.sigterm_timeout[0].perform(None) == "7.0"
    assert action.sigkill_timeout is not None and action.sigkill_timeout[0].perform(None) == "4.0"
    assert len(action.get_sub_entities()) == 1
    code, out = run_launch(description)
    assert code == 0  # a Shutdown ends a launch with 0, as in ROS 2
    assert "[xml_exe-1] 1" in out


# -- launch.logging --------------------------------------------------------------------------
def test_launch_logging_routes_process_output(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    import ar4sim.launch.logging as launch_logging

    monkeypatch.delenv("OVERRIDE_LAUNCH_SCREEN_FORMAT", raising=False)
    monkeypatch.delenv("OVERRIDE_LAUNCH_LOG_FORMAT", raising=False)
    launch_logging.reset()
    try:
        launch_logging.launch_config.log_dir = str(tmp_path)
        logger = launch_logging.get_logger("my-proc")
        out_logger, err_logger = launch_logging.get_output_loggers("my-proc", "log")
        logger.info("hello")
        out_logger.info("quiet")
        err_logger.info("loud")
        assert capsys.readouterr().out.splitlines() == ["[INFO] [my-proc]: hello", "loud"]
        launch_logging.launch_config.get_log_file_handler().flush()
        lines = (tmp_path / "launch.log").read_text().splitlines()
        assert [line.split(" ", 1)[1] for line in lines] == [
            "[INFO] [my-proc]: hello",
            "quiet",
            "loud",
        ]
        with pytest.raises(ValueError, match="valid: screen, log, both, own_log, full"):
            launch_logging.get_output_loggers("my-proc", "loudly")
        with (
            pytest.warns(UserWarning, match="already in use"),
            pytest.raises(ValueError, match="is not an existing directory"),
        ):
            launch_logging.launch_config.log_dir = str(tmp_path / "missing")
        monkeypatch.setenv("ROS_LOG_DIR", "~/elsewhere")
        assert launch_logging._get_logging_directory() == str(Path.home() / "elsewhere")
    finally:
        launch_logging.reset()
        logging.getLogger("my-proc").handlers.clear()
