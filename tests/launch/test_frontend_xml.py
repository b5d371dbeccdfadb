"""The XML front-end: every tag, the substitution syntax, the seed's dialect, and its errors."""

import sys
from collections.abc import Callable
from pathlib import Path

import pytest

from ar4sim.launch.errors import InvalidFrontendLaunchFileError
from ar4sim.launch.launch_description_sources.frontend_launch_file_utilities import (
    parse_frontend_text,
)

Runner = Callable[..., tuple[int, str]]


def xml(body: str):  # type: ignore[no-untyped-def]
    return parse_frontend_text(f"<launch>\n{body}\n</launch>", "xml", "inline.xml")


def test_arg_let_log_and_substitutions(run_launch: Runner, tmp_path: Path) -> None:
    description = xml(
        """
        <arg name="ar_model" default="mk3" description="Model of AR4">
            <choice value="mk1"/><choice value="mk3"/>
        </arg>
        <let name="shout" value="$(eval '&quot;$(var ar_model)&quot;.upper()')"/>
        <log message="model=$(var ar_model) shout=$(var shout)"/>
        <log message="pkg=$(find-pkg-share ros_gz_sim)"/>
        <log message="env=$(env AR4SIM_XML_UNSET fallback)"/>
        <log message="cmd=$(command '$(find-exec python3) -c &quot;print(6*7)&quot;')"/>
        <log message="anon=$(anon node)|$(anon node)"/>
        <log message="eq=$(equals $(var ar_model) mk3) not=$(not true) and=$(and true false)"/>
        <log message="shown" if="$(var flag)"/>
        <log message="hidden" unless="$(var flag)"/>
        """
    )
    code, out = run_launch(description, arguments=[("flag", "true")])
    assert code == 0, out
    assert "model=mk3 shout=MK3" in out
    assert "pkg=" in out and out.split("pkg=")[1].split("\n")[0].endswith("share/ros_gz_sim")
    assert "env=fallback" in out
    assert "cmd=42" in out
    anon = out.split("anon=")[1].split("\n")[0].split("|")
    assert anon[0] == anon[1] and anon[0].startswith("node_")
    assert "eq=true not=false and=false" in out
    assert "shown" in out and "hidden" not in out


def test_arg_choices_from_choice_and_seed_allowed_values() -> None:
    description = xml(
        """
        <arg name="a" default="x"><choice value="x"/><choice value="y"/></arg>
        <arg name="b" default="mk3"><allowed_values>mk1 mk2 mk3</allowed_values></arg>
        """
    )
    a, b = description.get_launch_arguments()
    assert a.choices == ["x", "y"]
    assert b.choices == ["mk1", "mk2", "mk3"]


def test_group_scoping_namespace_and_keep(run_launch: Runner) -> None:
    description = xml(
        """
        <let name="x" value="outer"/>
        <group ns="/left">
            <let name="x" value="inner"/>
            <log message="in group x=$(var x)"/>
        </group>
        <group forwarding="false"><keep name="k" value="kept"/>
            <log message="kept=$(var k) x=$(var x no-x)"/>
        </group>
        <group scoped="false"><let name="x" value="leaked"/></group>
        <log message="after x=$(var x)"/>
        """
    )
    code, out = run_launch(description)
    assert code == 0, out
    assert "in group x=inner" in out and "kept=kept x=no-x" in out and "after x=leaked" in out


def test_include_with_args_and_dirname(run_launch: Runner, tmp_path: Path) -> None:
    inner = tmp_path / "inner.launch.xml"
    inner.write_text(
        '<launch><arg name="who" default="nobody"/>'
        '<log message="who=$(var who) dir=$(dirname) file=$(filename)"/></launch>'
    )
    description = xml(
        f'<group><include file="{inner}"><arg name="who" value="left"/></include></group>'
        '<log message="outside the group who=$(var who unset)"/>'
        f'<include file="{inner}"><arg name="who" value="right"/></include>'
        '<log message="after the include who=$(var who unset)"/>'
    )
    code, out = run_launch(description)
    assert code == 0, out
    assert f"who=left dir={tmp_path} file={inner}" in out
    # As in ROS 2: a group keeps its include's arguments in; a bare include lets them out.
    assert "outside the group who=unset" in out
    assert "after the include who=right" in out


def test_include_of_missing_file_names_it(run_launch: Runner, tmp_path: Path) -> None:
    missing = tmp_path / "absent.launch.py"
    code, out = run_launch(xml(f'<include file="{missing}"/>'))
    assert code == 1
    assert f"launch file not found: {missing}" in out


def test_executable_set_env_timer_and_shutdown(run_launch: Runner) -> None:
    description = xml(
        f"""
        <set_env name="AR4SIM_XML_VAR" value="from-xml"/>
        <executable
            cmd="{sys.executable} -c 'import os; print(os.environ[&quot;AR4SIM_XML_VAR&quot;])'"
                    name="show" output="screen"/>
        <timer period="0.3"><shutdown reason="timer done"/></timer>
        """
    )
    code, out = run_launch(description)
    assert code == 0  # a Shutdown ends a launch with 0, as in ROS 2
    assert "[show-1] from-xml" in out and "timer done" in out


def test_node_tags_build_the_launch_ros_command_line(tmp_path: Path) -> None:
    from ar4sim.launch.execution.runtime import LaunchRuntime
    from ar4sim.launch.launch_context import LaunchContext

    description = xml(
        """
        <push_ros_namespace namespace="arms"/>
        <set_remap from="/clock" to="/sim_clock"/>
        <set_parameter name="use_sim_time" value="true"/>
        <node pkg="ar4sim_testing" exec="echo" name="talker" namespace="left" args="a b"
              ros_args="--log-level debug" output="screen" respawn="true" respawn_delay="0.5">
            <param name="rate" value="10"/>
            <param name="group"><param name="inner" value="x"/></param>
            <remap from="/tf" to="tf"/>
            <env name="E" value="1"/>
        </node>
        """
    )
    context = LaunchContext()
    context.runtime = LaunchRuntime(log_dir=tmp_path)
    entities = description.entities
    for action in entities[:3]:
        action.visit(context)
    node = entities[3]
    cmd = node.perform_command(context)  # type: ignore[attr-defined]
    assert cmd[:4] == ["echo", "a", "b", "--ros-args"]
    assert cmd[4:6] == ["--log-level", "debug"]
    text = " ".join(cmd)
    assert "-r __node:=talker" in text and "-r __ns:=/arms/left" in text
    assert text.index("-r /clock:=/sim_clock") < text.index("-r /tf:=tf")
    import yaml

    files = [cmd[i + 1] for i, word in enumerate(cmd) if word == "--params-file"]
    loaded = [yaml.safe_load(Path(f).read_text()) for f in files]
    assert loaded[0] == {"/**": {"ros__parameters": {"use_sim_time": True}}}
    assert loaded[1] == {"/arms/left/talker": {"ros__parameters": {"rate": 10}}}
    assert loaded[2] == {"/arms/left/talker": {"ros__parameters": {"group": {"inner": "x"}}}}
    context.runtime.close()


def test_unknown_attribute_names_file_and_line() -> None:
    with pytest.raises(InvalidFrontendLaunchFileError) as info:
        xml('<log message="hi"/>\n<node pkg="a" exec="b" colour="red"/>')
    message = str(info.value)
    assert "inline.xml:3" in message and "'colour'" in message and "pkg" in message


def test_unknown_tag_and_child_name_file_and_line() -> None:
    with pytest.raises(InvalidFrontendLaunchFileError, match=r"inline.xml:2: unknown tag <lanch>"):
        xml("<lanch/>")
    with pytest.raises(InvalidFrontendLaunchFileError, match=r"inline.xml:3: <prm> is not valid"):
        xml('<node pkg="a" exec="b">\n<prm name="x" value="1"/></node>')


def test_unknown_substitution_and_unclosed() -> None:
    with pytest.raises(InvalidFrontendLaunchFileError, match=r"unknown substitution '\$\(vr\)'"):
        xml('<log message="$(vr x)"/>')
    with pytest.raises(InvalidFrontendLaunchFileError, match="never closed"):
        xml('<log message="$(var x"/>')


def test_seed_node_arg_children_become_named_args(run_launch: Runner) -> None:
    import json

    description = xml(
        """
        <let name="who" value="world"/>
        <node pkg="ar4sim_testing" exec="echo" name="e" output="screen">
            <arg name="greeting" value="hello $(var who)"/>
            <arg name="count" value="2"/>
        </node>
        <timer period="0.3"><shutdown reason="seen"/></timer>
        """
    )
    code, out = run_launch(description)
    assert code == 0, out  # a Shutdown ends a launch with 0, as in ROS 2
    line = next(x for x in out.splitlines() if "] echo {" in x)
    seen = json.loads(line.split("echo ", 1)[1])
    assert seen["named"] == {"greeting": "hello world", "count": "2"}
    assert seen["argv"] == ["--ros-args", "-r", "__node:=e"]


def test_seed_node_unknown_named_arg_names_node_file_and_line(run_launch: Runner) -> None:
    description = xml(
        """
        <node pkg="ar4sim_testing" exec="echo" name="e">
            <arg name="colour" value="red"/>
        </node>
        """
    )
    code, out = run_launch(description)
    assert code == 1
    assert "inline.xml:4" in out and "node 'e'" in out and "colour" in out
    assert "accepts: greeting, count" in out


def test_malformed_xml_names_line() -> None:
    with pytest.raises(InvalidFrontendLaunchFileError, match=r"inline.xml:3: not well-formed"):
        parse_frontend_text("<launch>\n<log message='a'/>\n<log", "xml", "inline.xml")


def test_arguments_split_like_a_shell() -> None:
    from ar4sim.launch.frontend.parser import Parser
    from ar4sim.launch.launch_context import LaunchContext
    from ar4sim.launch.utilities.perform_substitutions import perform_substitutions
    from ar4sim.launch.utilities.split_arguments import split_arguments

    subs = Parser().parse_substitution("a  $(var v)b 'c d' \"\" -x='1 2'")
    ctx = LaunchContext()
    ctx.launch_configurations["v"] = "V W"
    args = [perform_substitutions(ctx, arg) for arg in split_arguments(subs)]
    assert args == ["a", "V Wb", "c d", "", "-x=1 2"]
