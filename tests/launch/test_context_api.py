"""The launch context and service, descriptions and sources, and the actions that act on them.

What ROS 2's `launch` lets a launch file observe: events queued before a run, locals and scopes,
a service shut down from another thread or run twice, included files' required arguments, and
the environment actions (also in their XML forms).
"""

import asyncio
import io
import os
import threading
from collections.abc import Callable
from pathlib import Path

import pytest

from ar4sim.launch.actions import (
    AppendEnvironmentVariable,
    DeclareLaunchArgument,
    GroupAction,
    IncludeLaunchDescription,
    LogInfo,
    OpaqueCoroutine,
    OpaqueFunction,
    RegisterEventHandler,
    ResetEnvironment,
    SetEnvironmentVariable,
    SetLaunchConfiguration,
    Shutdown,
    TimerAction,
    UnregisterEventHandler,
)
from ar4sim.launch.conditions import IfCondition
from ar4sim.launch.errors import InvalidLaunchFileError
from ar4sim.launch.event import Event
from ar4sim.launch.event_handler import EventHandler
from ar4sim.launch.event_handlers import OnShutdown
from ar4sim.launch.events import ExecutionComplete
from ar4sim.launch.execution.runtime import RunOptions
from ar4sim.launch.launch_context import LaunchContext
from ar4sim.launch.launch_description import LaunchDescription
from ar4sim.launch.launch_description_sources import (
    InvalidPythonLaunchFileError,
    LaunchDescriptionSource,
    PythonLaunchDescriptionSource,
    get_launch_description_from_python_launch_file,
)
from ar4sim.launch.launch_description_sources.frontend_launch_file_utilities import (
    parse_frontend_text,
)
from ar4sim.launch.launch_service import LaunchService
from ar4sim.launch.substitutions import EnvironmentVariable, LaunchConfiguration

Runner = Callable[..., tuple[int, str]]


class Ping(Event):
    """A custom event a test emits."""

    name = "test.Ping"


def xml(body: str) -> LaunchDescription:
    return parse_frontend_text(f"<launch>\n{body}\n</launch>", "xml", "inline.xml")


def service_for(tmp_path: Path) -> tuple[LaunchService, io.StringIO]:
    screen = io.StringIO()
    service = LaunchService(screen=screen, log_dir=tmp_path / "log", options=RunOptions())
    return service, screen


# -- the context -------------------------------------------------------------------------------
def test_locals_are_scoped_read_only_and_globals_survive_pops() -> None:
    context = LaunchContext()
    context.extend_globals({"g": "global", "x": "from globals"})
    context.extend_locals({"x": "outer"})
    context._push_locals()
    context.extend_locals({"x": "inner", "y": "only inner"})
    assert (context.locals.x, context.locals.y, context.locals.g) == (
        "inner",
        "only inner",
        "global",
    )
    context._pop_locals()
    assert context.get_locals_as_dict() == {"g": "global", "x": "outer"}
    with pytest.raises(
        AttributeError, match="does not contain attribute 'y'.*it contains: \\[g, x\\]"
    ):
        _ = context.locals.y
    with pytest.raises(AttributeError, match="locals are read-only"):
        context.locals.x = "set by hand"
    with pytest.raises(RuntimeError, match="popped more often than pushed"):
        context._pop_locals()


def test_scopes_of_configurations_and_environment_restore_on_pop() -> None:
    context = LaunchContext(environment={"KEEP": "1"})
    context.launch_configurations["a"] = "outer"
    context._push_launch_configurations()
    context._push_environment()
    context.launch_configurations["a"] = "inner"
    context.environment["NEW"] = "2"
    context._pop_environment()
    context._pop_launch_configurations()
    assert context.launch_configurations == {"a": "outer"}
    assert context.environment == {"KEEP": "1"}
    with pytest.raises(RuntimeError, match="PopLaunchConfigurations needs an earlier Push"):
        context._pop_launch_configurations()
    with pytest.raises(RuntimeError, match="PopEnvironment needs an earlier PushEnvironment"):
        context._pop_environment()


def test_events_wait_in_the_queue_and_unknown_handlers_cannot_be_unregistered() -> None:
    context = LaunchContext()
    assert context.asyncio_loop is None
    context.emit_event_sync(Ping())
    asyncio.run(context.emit_event(Ping()))
    assert context._event_queue.qsize() == 2
    handler = EventHandler(matcher=lambda event: isinstance(event, Ping))
    assert not context.would_handle_event(Ping())
    context.register_event_handler(handler)
    assert context.would_handle_event(Ping())
    context.unregister_event_handler(handler)
    with pytest.raises(ValueError, match="it is not registered"):
        context.unregister_event_handler(handler)


# -- the service -------------------------------------------------------------------------------
def test_service_runs_queued_events_shuts_down_from_a_thread_and_runs_again(
    tmp_path: Path,
) -> None:
    service, screen = service_for(tmp_path)
    seen: list[str] = []
    handler = EventHandler(
        matcher=lambda event: isinstance(event, Ping),
        entities=OpaqueFunction(function=lambda context: seen.append(context.locals.event.name)),
    )
    service.include_launch_description(LaunchDescription([RegisterEventHandler(handler)]))
    service.emit_event(Ping())  # before the run: waits for it
    assert service.shutdown() is None  # nothing runs yet: nothing to do

    def from_another_thread() -> None:
        for _ in range(200):
            if len(seen) == 1:
                break
            threading.Event().wait(0.01)
        service.emit_event(Ping())
        for _ in range(200):
            if len(seen) == 2:
                break
            threading.Event().wait(0.01)
        service.shutdown()

    helper = threading.Thread(target=from_another_thread)
    helper.start()
    code = service.run(shutdown_when_idle=False)
    helper.join()
    assert code == 0, screen.getvalue()
    assert seen == ["test.Ping", "test.Ping"]
    assert service.event_loop is None and service.context.asyncio_loop is None

    service.emit_event(Ping())
    assert service.run() == 0  # the handler is still registered; the run ends when idle
    assert seen == ["test.Ping"] * 3


class Pong(Event):
    """A second custom event."""

    name = "test.Pong"


def test_what_a_handler_adds_to_the_locals_ends_with_its_answer(run_launch: Runner) -> None:
    seen: list[tuple[str, object]] = []

    def on_ping(context: LaunchContext) -> None:
        context.extend_locals({"marker": "from ping"})
        seen.append((context.locals.event.name, context.locals.marker))
        context.emit_event_sync(Pong())

    def on_pong(context: LaunchContext) -> None:
        seen.append((context.locals.event.name, context.get_locals_as_dict().get("marker")))

    code, out = run_launch(
        RegisterEventHandler(
            EventHandler(
                matcher=lambda event: isinstance(event, Ping),
                entities=OpaqueFunction(function=on_ping),
            )
        ),
        RegisterEventHandler(
            EventHandler(
                matcher=lambda event: isinstance(event, Pong),
                entities=OpaqueFunction(function=on_pong),
            )
        ),
        OpaqueFunction(function=lambda context: context.emit_event_sync(Ping())),
    )
    assert code == 0, out
    assert seen == [("test.Ping", "from ping"), ("test.Pong", None)]


def test_execution_complete_follows_an_action_and_its_future(run_launch: Runner) -> None:
    timer = TimerAction(period=0.1, actions=[LogInfo(msg="timer fired")])
    code, out = run_launch(
        RegisterEventHandler(
            EventHandler(
                matcher=lambda e: isinstance(e, ExecutionComplete) and e.action is timer,
                entities=LogInfo(msg="timer complete"),
            )
        ),
        timer,
    )
    assert code == 0, out
    assert out.index("timer fired") < out.index("timer complete")


def test_timer_not_cancelled_by_shutdown_still_fires(run_launch: Runner) -> None:
    reasons: list[str] = []
    code, out = run_launch(
        RegisterEventHandler(OnShutdown(on_shutdown=lambda event, _: reasons.append(event.reason))),
        TimerAction(period=0.05, actions=[Shutdown(reason="first")]),
        TimerAction(period=0.3, actions=[Shutdown(reason="second")], cancel_on_shutdown=False),
        TimerAction(period=0.3, actions=[LogInfo(msg="cancelled one fired")]),
    )
    assert reasons == ["first", "second"], out
    assert "cancelled one fired" not in out


def test_opaque_coroutine_is_awaited_and_a_shutdown_cancels_it(run_launch: Runner) -> None:
    happened: list[str] = []

    async def slow(context: LaunchContext, text: str) -> None:
        await asyncio.sleep(0.1)
        happened.append(f"{text} done, shut down: {context.is_shutdown}")

    async def endless() -> None:
        try:
            await asyncio.sleep(30)
        finally:
            happened.append("endless cancelled")

    code, out = run_launch(OpaqueCoroutine(coroutine=slow, args=["coroutine"]))
    assert code == 0, out
    assert happened == ["coroutine done, shut down: False"]  # the idle shutdown waited for it
    code, out = run_launch(
        OpaqueCoroutine(coroutine=endless, ignore_context=True),
        TimerAction(period=0.1, actions=[Shutdown(reason="stop")]),
    )
    assert happened[1:] == ["endless cancelled"], out
    with pytest.raises(TypeError, match="expected a coroutine function"):
        OpaqueCoroutine(coroutine=lambda context: None)


# -- descriptions and sources ------------------------------------------------------------------
def test_get_launch_arguments_opens_includes_and_marks_conditions(tmp_path: Path) -> None:
    child = tmp_path / "child.launch.py"
    child.write_text(
        "from launch import LaunchDescription\n"
        "from launch.actions import DeclareLaunchArgument\n"
        "def generate_launch_description():\n"
        "    return LaunchDescription([DeclareLaunchArgument('from_child')])\n"
    )
    description = LaunchDescription(
        [
            DeclareLaunchArgument("top", default_value="t"),
            DeclareLaunchArgument("guarded", condition=IfCondition("true")),
            IncludeLaunchDescription(str(child)),
        ]
    )
    found = description.get_launch_arguments_with_include_launch_description_actions()
    assert [(a.name, a._conditionally_included) for a, _ in found] == [
        ("top", False),
        ("guarded", True),
        ("from_child", False),
    ]
    assert found[0][1] is None and isinstance(found[2][1][0], IncludeLaunchDescription)


def test_include_needs_its_required_arguments_passed(run_launch: Runner) -> None:
    inner = LaunchDescription([DeclareLaunchArgument("robot"), LogInfo(msg="inner ran")])
    code, out = run_launch(
        SetLaunchConfiguration("robot", "set in the parent"),
        IncludeLaunchDescription(LaunchDescriptionSource(inner), launch_arguments=[("other", "x")]),
    )
    assert code == 1
    assert "Included launch description missing required argument 'robot'" in out
    assert "given: [other]" in out and "inner ran" not in out
    code, out = run_launch(
        IncludeLaunchDescription(LaunchDescriptionSource(inner), launch_arguments=[("robot", "r")])
    )
    assert code == 0 and "inner ran" in out


def test_deprecated_description_warns_with_its_file(tmp_path: Path, run_launch: Runner) -> None:
    old = tmp_path / "old.launch.py"
    old.write_text(
        "from launch import LaunchDescription\n"
        "from launch.actions import LogInfo\n"
        "def generate_launch_description():\n"
        "    return LaunchDescription([LogInfo(msg='old ran')], deprecated_reason='use new')\n"
    )
    code, out = run_launch(IncludeLaunchDescription(PythonLaunchDescriptionSource(str(old))))
    assert code == 0
    assert f"launch file [{old}] is deprecated: use new" in out and "old ran" in out
    assert LaunchDescription(deprecated_reason="x").deprecated


def test_python_sources_name_what_is_wrong(tmp_path: Path) -> None:
    module = tmp_path / "not_a_launch_file.py"
    module.write_text("VALUE = 1\n")
    with pytest.raises(InvalidPythonLaunchFileError, match="generate_launch_description"):
        get_launch_description_from_python_launch_file(str(module))
    with pytest.raises(FileNotFoundError, match="launch file not found"):
        PythonLaunchDescriptionSource(str(tmp_path / "missing.py")).get_launch_description(
            LaunchContext()
        )
    with pytest.raises(RuntimeError, match="without a launch description"):
        LaunchDescriptionSource().get_launch_description(LaunchContext())
    source = PythonLaunchDescriptionSource(str(module))
    assert source.try_get_launch_description_without_context() is None
    error = InvalidLaunchFileError(".py", likely_errors=[KeyError("k"), ValueError("v")])
    assert str(error).splitlines() == [
        "Caught multiple exceptions when trying to load file of format [.py]:",
        " - KeyError: 'k'",
        " - ValueError: v",
    ]
    assert isinstance(error.__cause__, KeyError)


# -- actions -----------------------------------------------------------------------------------
def test_declare_argument_refuses_a_plain_default_outside_its_choices() -> None:
    with pytest.raises(RuntimeError, match="'mk4' is not in provided choices"):
        DeclareLaunchArgument("model", default_value="mk4", choices=["mk1", "mk3"])


def test_environment_actions_reset_append_and_non_forwarding_groups(
    run_launch: Runner, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("AR4SIM_CTX_BASE", "base")
    monkeypatch.delenv("AR4SIM_CTX_ADDED", raising=False)

    def show(tag: str) -> LogInfo:
        return LogInfo(
            msg=[
                f"{tag}: base=",
                EnvironmentVariable("AR4SIM_CTX_BASE", default_value="-"),
                " added=",
                EnvironmentVariable("AR4SIM_CTX_ADDED", default_value="-"),
            ]
        )

    code, out = run_launch(
        AppendEnvironmentVariable("AR4SIM_CTX_BASE", "tail", separator="|"),
        AppendEnvironmentVariable(
            "AR4SIM_CTX_BASE", "head", separator="|", prepend=LaunchConfiguration("front")
        ),
        SetEnvironmentVariable("AR4SIM_CTX_ADDED", "yes"),
        show("changed"),
        GroupAction([show("fresh group")], forwarding=False),
        show("after group"),
        ResetEnvironment(),
        show("reset"),
        arguments=[("front", "true")],
    )
    assert code == 0, out
    assert "changed: base=head|base|tail added=yes" in out
    assert "fresh group: base=base added=-" in out
    assert "after group: base=head|base|tail added=yes" in out
    assert "reset: base=base added=-" in out
    assert os.environ["AR4SIM_CTX_BASE"] == "base"  # only the launch's environment changed


def test_environment_tags_in_xml(run_launch: Runner, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("AR4SIM_CTX_XML", "start")
    code, out = run_launch(
        xml(
            """
            <append_env name="AR4SIM_CTX_XML" value="more" separator=":"/>
            <log message="appended=$(env AR4SIM_CTX_XML)"/>
            <append_env name="AR4SIM_CTX_XML" value="first" prepend="true" separator=":"/>
            <log message="prepended=$(env AR4SIM_CTX_XML)"/>
            <reset_env/>
            <log message="reset=$(env AR4SIM_CTX_XML)"/>
            """
        )
    )
    assert code == 0, out
    assert "appended=start:more" in out and "prepended=first:start:more" in out
    assert "reset=start" in out
    with pytest.raises(Exception, match="reset_env"):
        xml('<reset_env bogus="1"/>')


def test_unregister_event_handler_stops_its_answers(run_launch: Runner) -> None:
    handler = EventHandler(
        matcher=lambda event: isinstance(event, Ping), entities=LogInfo(msg="pong")
    )

    def ping(context: LaunchContext) -> None:
        context.emit_event_sync(Ping())

    code, out = run_launch(
        RegisterEventHandler(handler),
        OpaqueFunction(function=ping),
        TimerAction(
            period=0.05,
            actions=[UnregisterEventHandler(handler), OpaqueFunction(function=ping)],
        ),
    )
    assert code == 0, out
    assert out.count("pong") == 1
    code, out = run_launch(UnregisterEventHandler(handler))
    assert code == 1 and "it is not registered" in out


def test_reset_tag_keeps_only_what_it_names_and_timer_period_types(run_launch: Runner) -> None:
    description = xml(
        """
        <let name="foo" value="FOO"/>
        <let name="bar" value="BAR"/>
        <reset><keep name="bar" value="$(var bar)"/><keep name="baz" value="BAZ"/></reset>
        <log message="foo=$(var foo unset) bar=$(var bar) baz=$(var baz)"/>
        <timer period="$(var delay 0.05)"><log message="timer from substitution"/></timer>
        <timer period="0.05"><log message="timer from number"/></timer>
        """
    )
    timers = [e for e in description.entities if isinstance(e, TimerAction)]
    assert isinstance(timers[0].period, list) and timers[1].period == 0.05
    code, out = run_launch(description)
    assert code == 0, out
    assert "foo=unset bar=BAR baz=BAZ" in out
    assert "timer from substitution" in out and "timer from number" in out
    with pytest.raises(TypeError, match="period must be seconds"):
        TimerAction(period=None, actions=[])  # type: ignore[arg-type]


def test_cli_checks_only_the_arguments_it_can_pass(tmp_path: Path) -> None:
    from ar4sim.cli.launch import check_arguments, format_arguments
    from ar4sim.launch.errors import InvalidLaunchArgumentError

    child = tmp_path / "child.launch.py"
    child.write_text(
        "from launch import LaunchDescription\n"
        "from launch.actions import DeclareLaunchArgument\n"
        "def generate_launch_description():\n"
        "    return LaunchDescription([DeclareLaunchArgument('robot')])\n"
    )
    description = LaunchDescription(
        [
            DeclareLaunchArgument("world"),
            IncludeLaunchDescription(str(child), launch_arguments=[("robot", "arm")]),
        ]
    )
    # `-s` lists the included file's argument too, as `ros2 launch -s` does
    assert "'robot'" in format_arguments(description.get_launch_arguments())
    assert check_arguments(description, [("world", "empty")]) == []
    with pytest.raises(InvalidLaunchArgumentError, match="'world'"):
        check_arguments(description, [])


def test_a_failing_matcher_fails_the_launch_with_its_error(run_launch: Runner) -> None:
    def matcher(event: Event) -> bool:
        raise KeyError("broken matcher")

    code, out = run_launch(
        RegisterEventHandler(EventHandler(matcher=matcher)),
        OpaqueFunction(function=lambda context: context.emit_event_sync(Ping())),
    )
    assert code == 1
    assert "KeyError: 'broken matcher'" in out and "the matcher of an event handler" in out


def test_overlapping_runs_ending_out_of_order_leave_tempfile_a_folder_that_exists() -> None:
    import os
    import tempfile

    from ar4sim.launch.execution.scratch_dir import ScratchDir

    before = tempfile.tempdir
    first = ScratchDir()
    second = ScratchDir()
    first.close()  # the earlier run ends first, its folder goes
    second.close()
    assert tempfile.tempdir == before or tempfile.tempdir is None
    assert os.path.isdir(tempfile.gettempdir())
