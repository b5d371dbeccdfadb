"""The YAML front-end: the same tags as XML, child lists, nested children, and its errors."""

from collections.abc import Callable
from pathlib import Path

import pytest

from ar4sim.launch.errors import InvalidFrontendLaunchFileError
from ar4sim.launch.launch_description_sources.frontend_launch_file_utilities import (
    parse_frontend_text,
)

Runner = Callable[..., tuple[int, str]]


def yaml_launch(text: str):  # type: ignore[no-untyped-def]
    return parse_frontend_text(text, "yaml", "inline.yaml")


def test_args_lets_groups_and_logs(run_launch: Runner) -> None:
    description = yaml_launch(
        """
launch:
- arg:
    name: ar_model
    default: mk3
    description: Model of AR4
    choice: [{value: mk1}, {value: mk2}, {value: mk3}]
- let: {name: x, value: outer}
- group:
    children:
    - push_ros_namespace: {namespace: left}
    - let: {name: x, value: inner}
    - log: {message: "in group x=$(var x) model=$(var ar_model)"}
- log: {message: "after x=$(var x)"}
- log: {message: "only if", if: "$(equals $(var ar_model) mk2)"}
"""
    )
    (arg,) = description.get_launch_arguments()
    assert arg.choices == ["mk1", "mk2", "mk3"]
    code, out = run_launch(description)
    assert code == 0, out
    assert "in group x=inner model=mk3" in out and "after x=outer" in out
    assert "only if" not in out


def test_include_with_arg_list(run_launch: Runner, tmp_path: Path) -> None:
    inner = tmp_path / "inner.launch.yaml"
    inner.write_text("launch:\n- log: {message: 'who=$(var who)'}\n")
    description = yaml_launch(
        f"""
launch:
- include:
    file: {inner}
    arg:
    - {{name: who, value: right}}
"""
    )
    code, out = run_launch(description)
    assert code == 0, out
    assert "who=right" in out


def test_node_with_typed_params_and_remaps(tmp_path: Path) -> None:
    import yaml

    from ar4sim.launch.execution.runtime import LaunchRuntime
    from ar4sim.launch.launch_context import LaunchContext

    description = yaml_launch(
        """
launch:
- node:
    pkg: ar4sim_testing
    exec: idle
    name: sleeper
    namespace: /right
    param:
    - {name: rate, value: 2.5}
    - {name: enabled, value: true}
    - {name: names, value: [a, b]}
    remap:
    - {from: /tf, to: tf}
"""
    )
    context = LaunchContext()
    context.runtime = LaunchRuntime(log_dir=tmp_path)
    cmd = description.entities[0].perform_command(context)  # type: ignore[attr-defined]
    assert "__ns:=/right" in cmd and "__node:=sleeper" in cmd and "/tf:=tf" in cmd
    params = yaml.safe_load(Path(cmd[cmd.index("--params-file") + 1]).read_text())
    assert params == {"/right/sleeper": {"ros__parameters": {"rate": 2.5}}}
    files = [cmd[i + 1] for i, w in enumerate(cmd) if w == "--params-file"]
    merged = {}
    for f in files:
        merged.update(yaml.safe_load(Path(f).read_text())["/right/sleeper"]["ros__parameters"])
    assert merged == {"rate": 2.5, "enabled": True, "names": ["a", "b"]}
    context.runtime.close()


def test_unknown_attribute_names_file_and_line() -> None:
    with pytest.raises(InvalidFrontendLaunchFileError) as info:
        yaml_launch("launch:\n- log:\n    message: hi\n    colour: red\n")
    assert "inline.yaml:4" in str(info.value) and "'colour'" in str(info.value)


def test_unknown_tag_and_bad_shape() -> None:
    with pytest.raises(InvalidFrontendLaunchFileError, match=r"inline.yaml:2: unknown tag <lg>"):
        yaml_launch("launch:\n- lg: {message: hi}\n")
    with pytest.raises(InvalidFrontendLaunchFileError, match="one mapping"):
        yaml_launch("- log: {message: hi}\n")
    with pytest.raises(InvalidFrontendLaunchFileError, match="inline.yaml:2: <prm> is not valid"):
        yaml_launch("launch:\n- node: {pkg: a, exec: b, prm: [{name: x, value: 1}]}\n")


def test_executable_set_env_timer_and_shutdown(run_launch: Runner) -> None:
    import sys

    description = yaml_launch(
        f"""
launch:
- set_env: {{name: AR4SIM_YAML_VAR, value: from-yaml}}
- set_remap: {{from: /a, to: /b}}
- set_parameter: {{name: p, value: 1}}
- executable:
    cmd: "{sys.executable} -c 'import os; print(os.environ[\\"AR4SIM_YAML_VAR\\"])'"
    name: show
    output: screen
- timer:
    period: 0.3
    children:
    - shutdown: {{reason: yaml timer}}
"""
    )
    code, out = run_launch(description)
    assert code == 0, out  # a Shutdown ends a launch with 0, as in ROS 2
    assert "[show-1] from-yaml" in out and "yaml timer" in out
