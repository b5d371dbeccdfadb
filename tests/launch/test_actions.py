"""Actions visited by a real LaunchService; what they did is read back from the screen text."""

import sys
from collections.abc import Callable

import pytest

from ar4sim.launch.actions import (
    DeclareLaunchArgument,
    EmitEvent,
    ExecuteProcess,
    GroupAction,
    IncludeLaunchDescription,
    LogInfo,
    OpaqueFunction,
    RegisterEventHandler,
    SetEnvironmentVariable,
    SetLaunchConfiguration,
    Shutdown,
    TimerAction,
)
from ar4sim.launch.conditions import IfCondition, UnlessCondition
from ar4sim.launch.event_handlers import OnShutdown
from ar4sim.launch.events import Shutdown as ShutdownEvent
from ar4sim.launch.launch_context import LaunchContext
from ar4sim.launch.launch_description import LaunchDescription
from ar4sim.launch.substitutions import EnvironmentVariable, LaunchConfiguration

Runner = Callable[..., tuple[int, str]]


def log_config(name: str) -> OpaqueFunction:
    """Log `name=<value or unset>` as the action runs."""

    def show(context: LaunchContext) -> list[LogInfo]:
        value = context.launch_configurations.get(name, "<unset>")
        return [LogInfo(msg=f"{name}={value}")]

    return OpaqueFunction(function=show)


def test_declare_argument_sets_default_and_keeps_given(run_launch: Runner) -> None:
    code, out = run_launch(
        DeclareLaunchArgument("a", default_value="one"),
        DeclareLaunchArgument("b", default_value="two"),
        log_config("a"),
        log_config("b"),
        arguments=[("b", "given")],
    )
    assert code == 0
    assert "a=one" in out and "b=given" in out


def test_declare_argument_choices_and_required(run_launch: Runner) -> None:
    code, out = run_launch(
        DeclareLaunchArgument("ar_model", default_value="mk3", choices=["mk1", "mk2", "mk3"]),
        arguments=[("ar_model", "mk4")],
    )
    assert code == 1
    assert "mk4" in out and "mk1, mk2, mk3" in out
    code, out = run_launch(DeclareLaunchArgument("needed"), LogInfo(msg="never"))
    assert code == 1
    assert "Required launch argument 'needed'" in out and "never" not in out


def test_declare_argument_description_names_choices() -> None:
    arg = DeclareLaunchArgument("m", default_value="x", choices=["x", "y"], description="Model")
    assert arg.description == "Model. Valid choices are: ['x', 'y']"
    with pytest.raises(ValueError, match="empty list of choices"):
        DeclareLaunchArgument("m", choices=[])


def test_set_launch_configuration_and_conditions(run_launch: Runner) -> None:
    code, out = run_launch(
        SetLaunchConfiguration("flag", "false"),
        LogInfo(msg="if-ran", condition=IfCondition(LaunchConfiguration("flag"))),
        LogInfo(msg="unless-ran", condition=UnlessCondition(LaunchConfiguration("flag"))),
    )
    assert code == 0
    assert "unless-ran" in out and "if-ran" not in out


def test_scoped_group_does_not_leak(run_launch: Runner) -> None:
    code, out = run_launch(
        SetLaunchConfiguration("x", "outer"),
        GroupAction([SetLaunchConfiguration("x", "inner"), log_config("x")]),
        log_config("x"),
        GroupAction([SetLaunchConfiguration("x", "leaked")], scoped=False),
        log_config("x"),
    )
    assert code == 0
    assert out.index("x=inner") < out.index("x=outer") < out.index("x=leaked")


def test_group_without_forwarding_sees_only_kept(run_launch: Runner) -> None:
    code, out = run_launch(
        SetLaunchConfiguration("x", "outer"),
        GroupAction(
            [log_config("x"), log_config("kept")],
            forwarding=False,
            launch_configurations={"kept": "k"},
        ),
    )
    assert code == 0
    assert "x=<unset>" in out and "kept=k" in out


def test_include_arguments_stay_set_after_it_unless_grouped(run_launch: Runner) -> None:
    # As in ROS 2 Jazzy: an include opens no scope; a GroupAction (scoped by default) does.
    inner = LaunchDescription(
        [DeclareLaunchArgument("who", default_value="nobody"), log_config("who")]
    )
    code, out = run_launch(
        GroupAction([IncludeLaunchDescription(inner, launch_arguments=[("who", "left")])]),
        log_config("who"),
        IncludeLaunchDescription(inner, launch_arguments=[("who", "right")]),
        log_config("who"),
    )
    assert code == 0
    assert out.count("who=left") == 1 and "who=<unset>" in out
    assert out.count("who=right") == 2, out


def test_set_environment_variable_reaches_processes_not_this_process(run_launch: Runner) -> None:
    code, out = run_launch(
        SetEnvironmentVariable("AR4SIM_TEST_VAR", "hello"),
        LogInfo(msg=["env=", EnvironmentVariable("AR4SIM_TEST_VAR")]),
        ExecuteProcess(
            cmd=[sys.executable, "-c", "import os; print('child', os.environ['AR4SIM_TEST_VAR'])"],
            output="screen",
        ),
    )
    assert code == 0
    assert "env=hello" in out and "child hello" in out
    import os

    assert "AR4SIM_TEST_VAR" not in os.environ


def test_opaque_function_returns_entities(run_launch: Runner) -> None:
    def make(context: LaunchContext, word: str) -> list[LogInfo]:
        return [LogInfo(msg=f"made {word}")]

    code, out = run_launch(OpaqueFunction(function=make, args=["it"]))
    assert code == 0 and "made it" in out


def test_timer_action_fires_after_period(run_launch: Runner) -> None:
    code, out = run_launch(
        TimerAction(period=0.2, actions=[LogInfo(msg="fired")]), LogInfo(msg="first")
    )
    assert code == 0
    assert out.index("first") < out.index("fired")


def test_shutdown_action_stops_with_reason_and_code_0(run_launch: Runner) -> None:
    code, out = run_launch(
        RegisterEventHandler(OnShutdown(on_shutdown=[LogInfo(msg="on-shutdown ran")])),
        Shutdown(reason="enough"),
        TimerAction(period=5.0, actions=[LogInfo(msg="too late")]),
    )
    assert code == 0  # a Shutdown ends a launch with 0, as in ROS 2
    assert "enough" in out and "on-shutdown ran" in out and "too late" not in out


def test_emit_event(run_launch: Runner) -> None:
    code, out = run_launch(EmitEvent(event=ShutdownEvent(reason="emitted")))
    assert code == 0 and "emitted" in out  # a Shutdown ends a launch with 0, as in ROS 2


def test_error_in_an_action_fails_the_launch(run_launch: Runner) -> None:
    code, out = run_launch(LogInfo(msg=LaunchConfiguration("missing")), LogInfo(msg="after"))
    assert code == 1
    assert "'missing' does not exist" in out


def test_append_and_unset_environment_and_unset_configuration(run_launch: Runner) -> None:
    import os

    from ar4sim.launch.actions import (
        AppendEnvironmentVariable,
        UnsetEnvironmentVariable,
        UnsetLaunchConfiguration,
    )

    code, out = run_launch(
        SetEnvironmentVariable("AR4SIM_PATHS", "a"),
        AppendEnvironmentVariable("AR4SIM_PATHS", "b"),
        AppendEnvironmentVariable("AR4SIM_PATHS", "z", prepend=True),
        LogInfo(msg=["paths=", EnvironmentVariable("AR4SIM_PATHS")]),
        UnsetEnvironmentVariable("AR4SIM_PATHS"),
        LogInfo(msg=["after=", EnvironmentVariable("AR4SIM_PATHS", default_value="gone")]),
        SetLaunchConfiguration("c", "1"),
        UnsetLaunchConfiguration("c"),
        log_config("c"),
    )
    assert code == 0, out
    assert f"paths=z{os.pathsep}a{os.pathsep}b" in out and "after=gone" in out
    assert "c=<unset>" in out
