import textwrap

import pytest

from ar4sim.nodes.controller_manager.service_names import resolve_manager_name
from ar4sim.nodes.controller_manager.spawner import (
    SpawnerError,
    controller_sections,
    parse_arguments,
)


def test_options_of_the_jazzy_spawner():
    args = parse_arguments(
        ["joint_state_broadcaster", "jtc", "-c", "/left/controller_manager", "-p", "a.yaml",
         "--param-file", "b.yaml", "--inactive", "--controller-manager-timeout", "2.5",
         "--activate-as-group", "--unload-on-kill", "--ros-args", "-r", "__ns:=/left"])
    assert args.controller_names == ["joint_state_broadcaster", "jtc"]
    assert args.controller_manager == "/left/controller_manager"
    assert args.param_file == ["a.yaml", "b.yaml"]
    assert args.inactive and args.activate_as_group and args.unload_on_kill
    assert args.controller_manager_timeout == 2.5
    assert args.switch_asap and args.switch_timeout == 5.0


def test_xml_named_args_fill_the_options():
    args = parse_arguments([], {"controller_name": "gripper_controller",
                                "controller_manager": "controller_manager",
                                "params_file": "c.yaml"})
    assert args.controller_names == ["gripper_controller"]
    assert args.param_file == ["c.yaml"]


@pytest.mark.parametrize(
    ("argv", "named", "needle"),
    [
        ([], {}, "name at least one controller"),
        (["x", "--controller-manager-timeout", "soon"], {}, "invalid float value"),
        (["x", "--bogus"], {}, "unrecognized arguments: --bogus"),
        (["x"], {"controler_name": "y"}, "valid: controller_name, controller_manager"),
        (["x", "--switch-timeout", "-1"], {}, "must be ≥ 0"),
    ],
)
def test_bad_arguments_say_what_is_wrong(argv, named, needle):
    with pytest.raises(SpawnerError, match=needle):
        parse_arguments(argv, named)


def test_relative_manager_names_go_under_the_spawner_namespace():
    assert resolve_manager_name("controller_manager", "/left") == "/left/controller_manager"
    assert resolve_manager_name("controller_manager", "/") == "/controller_manager"
    assert resolve_manager_name("/cm", "/left") == "/cm"


def test_param_file_sections_for_a_controller(tmp_path):
    path = tmp_path / "c.yaml"
    path.write_text(textwrap.dedent("""\
        /**/jtc:
          ros__parameters:
            type: joint_trajectory_controller/JointTrajectoryController
            joints: [a]
        /right/gripper:
          ros__parameters:
            joint: j
        """))
    section = controller_sections(str(path), "/left/jtc")
    assert section["type"] == "joint_trajectory_controller/JointTrajectoryController"
    assert controller_sections(str(path), "/left/gripper") is None


def test_unreadable_param_file_is_a_clear_error(tmp_path):
    with pytest.raises(SpawnerError, match="--param-file .*missing.yaml"):
        controller_sections(str(tmp_path / "missing.yaml"), "/jtc")
    bad = tmp_path / "bad.yaml"
    bad.write_text("jtc: [unclosed\n")
    with pytest.raises(SpawnerError, match="not valid YAML"):
        controller_sections(str(bad), "/jtc")
