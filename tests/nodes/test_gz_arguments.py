"""Arguments of gz_server, create and parameter_bridge, as the seed's launch files give them."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from ar4sim.nodes.catalog import default_registry
from ar4sim.nodes.ros_gz_bridge.parameter_bridge import (
    BridgeSpec,
    BridgeSpecError,
    parse_spec,
    specs_from,
    why_not_served,
)
from ar4sim.nodes.ros_gz_sim.create import CreateError, parse_arguments
from ar4sim.nodes.ros_gz_sim.gz_server import GzArgsError, parse_gz_args, resolve_world


def test_gz_args_of_the_seed() -> None:
    options = parse_gz_args(["-r", "-v", "4", "/some/empty.world", "--ros-args", "-r",
                             "__node:=x"])
    assert options.run and options.verbosity == 4
    assert options.world_file == "/some/empty.world"
    paused = parse_gz_args(["world.sdf"])
    assert not paused.run and paused.world_file == "world.sdf"


def test_a_physics_engine_is_taken_and_named() -> None:
    # The one-arm upstream launch asks for Bullet; the world steps with MuJoCo all the same.
    options = parse_gz_args(["-r", "-v", "4", "--physics-engine",
                             "gz-physics-bullet-featherstone-plugin", "empty.world"])
    assert options.physics_engine == "gz-physics-bullet-featherstone-plugin"
    assert options.world_file == "empty.world" and options.run


@pytest.mark.parametrize(("argv", "message"), [
    (["-g"], "GUI only"),
    (["-v", "9"], "invalid choice"),
    (["--bogus"], "unrecognized arguments: --bogus"),
    (["a.world", "b.world"], "unrecognized arguments: b.world"),
])
def test_bad_gz_args_say_what_is_wrong(argv: list[str], message: str) -> None:
    with pytest.raises(GzArgsError, match=message):
        parse_gz_args(argv)


def test_world_file_is_found_on_the_resource_path(tmp_path: Path) -> None:
    (tmp_path / "mine.sdf").write_text("<sdf/>")
    assert resolve_world("mine.sdf", {"GZ_SIM_RESOURCE_PATH": str(tmp_path)}) == (
        tmp_path / "mine.sdf")
    assert resolve_world("empty.sdf", {}) is None  # the built-in empty world
    with pytest.raises(GzArgsError, match="world file 'nowhere.sdf' not found"):
        resolve_world("nowhere.sdf", {})


def test_create_arguments_from_argv_and_from_xml_named_args() -> None:
    py = parse_arguments(["-name", "/left_arm", "-topic", "/left/robot_description", "-x",
                          "-0.5", "-y", "0", "-z", "0", "--ros-args", "-r", "__ns:=/left"])
    assert py.name == "/left_arm" and py.topic == "/left/robot_description"
    assert py.xyz == (-0.5, 0.0, 0.0) and py.rpy == (0.0, 0.0, 0.0)
    xml = parse_arguments([], {"name": "/right_arm", "topic": "/right/robot_description",
                               "x": "0.5", "y": "0", "z": "0", "Y": "1.5707963"})
    assert xml.xyz == (0.5, 0.0, 0.0) and math.isclose(xml.rpy[2], 1.5707963)
    with pytest.raises(CreateError, match="exactly one model source"):
        parse_arguments(["-name", "a"])
    with pytest.raises(CreateError, match="exactly one model source: .*-topic, -file"):
        parse_arguments(["-topic", "t", "-file", "f"])
    with pytest.raises(CreateError, match="no argument 'colour'; valid: name, topic"):
        parse_arguments([], {"colour": "red"})
    with pytest.raises(CreateError, match="argument -x: invalid float value"):
        parse_arguments(["-string", "<robot/>", "-x", "left"])


def test_bridge_spec_of_the_seed_is_served() -> None:
    spec = parse_spec("/clock@rosgraph_msgs/msg/Clock[ignition.msgs.Clock")
    assert spec == BridgeSpec("/clock", "rosgraph_msgs/msg/Clock", "ignition.msgs.Clock", "[")
    assert spec.gz_base_type == "Clock"
    assert why_not_served(spec) is None
    assert why_not_served(parse_spec("/clock@rosgraph_msgs/msg/Clock@gz.msgs.Clock")) is None


def test_bridge_names_what_it_cannot_serve() -> None:
    camera = parse_spec("/camera@sensor_msgs/msg/Image[gz.msgs.Image")
    assert "no gz.msgs.Image topic" in (why_not_served(camera) or "")
    other = parse_spec("/sim_clock@rosgraph_msgs/msg/Clock[gz.msgs.Clock")
    assert "on '/clock', not '/sim_clock'" in (why_not_served(other) or "")
    reverse = parse_spec("/clock@rosgraph_msgs/msg/Clock]gz.msgs.Clock")
    assert "cannot be sent" in (why_not_served(reverse) or "")
    for bad in ("/clock", "/clock@Clock[gz.msgs.Clock", "/clock@rosgraph_msgs/msg/Clock"):
        with pytest.raises(BridgeSpecError):
            parse_spec(bad)
    assert specs_from([], {"arguments": "/a@x/msg/A[gz.msgs.A /b@y/msg/B]gz.msgs.B"}) == [
        "/a@x/msg/A[gz.msgs.A", "/b@y/msg/B]gz.msgs.B"]


def test_catalog_lists_the_executables_with_the_seeds_named_args() -> None:
    registry = default_registry()
    create = registry.get("ros_gz_sim", "create")
    for name in ("name", "topic", "x", "y", "z", "R", "P", "Y", "file", "string"):
        assert name in create.named_args
    assert registry.get("ros_gz_bridge", "parameter_bridge").named_args == ("arguments",)
    for package, exe in (("ros_gz_sim", "gz_server"),
                         ("robot_state_publisher", "robot_state_publisher")):
        assert callable(registry.get(package, exe).load())
