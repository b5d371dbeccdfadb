"""The real xacro on the AR4 files: in this process and as its own process, and its errors."""

from __future__ import annotations

from pathlib import Path

import pytest

from ar4sim.description.errors import DescriptionFileError, XacroError
from ar4sim.description.urdf import parse_urdf
from ar4sim.description.xacro import process_xacro, run_xacro, xacro_command

from .ar4_files import description_file

SIM_ARGS = {"ar_model": "mk3", "namespace": "/left", "simulation_controllers": "/tmp/c.yaml"}


def test_library_call_and_program_print_the_same_urdf() -> None:
    path = description_file("ar_gazebo.urdf.xacro")
    in_process = process_xacro(path, SIM_ARGS)
    as_program = run_xacro(path, SIM_ARGS)
    assert in_process == as_program
    assert parse_urdf(as_program).name == "mk3"


def test_command_is_the_xacro_program_with_arguments() -> None:
    argv = xacro_command("/some/file.xacro", {"ar_model": "mk1", "tf_prefix": ""})
    assert Path(argv[0]).name == "xacro"
    assert argv[1:] == ["/some/file.xacro", "ar_model:=mk1", "tf_prefix:="]


@pytest.mark.parametrize("run", [process_xacro, run_xacro])
def test_unknown_model_names_the_valid_ones(run: object) -> None:
    with pytest.raises(XacroError) as caught:
        run(description_file("ar_gazebo.urdf.xacro"), {"ar_model": "mk4"})  # type: ignore[operator]
    assert "unknown ar_model 'mk4' (valid models: mk1, mk2, mk3)" in str(caught.value)


@pytest.mark.parametrize("run", [process_xacro, run_xacro])
@pytest.mark.parametrize("name", ["ar.urdf.xacro", "ar_gazebo.urdf.xacro"])
def test_ar_model_has_no_default(run: object, name: str) -> None:
    with pytest.raises(XacroError) as caught:
        run(description_file(name), {})  # type: ignore[operator]
    assert "xacro argument 'ar_model' is required" in str(caught.value)
    assert "ar_model:=VALUE" in str(caught.value)


def test_missing_file(tmp_path: Path) -> None:
    with pytest.raises(DescriptionFileError, match=r"missing\.xacro: xacro file not found"):
        process_xacro(tmp_path / "missing.xacro")
    with pytest.raises(DescriptionFileError):
        run_xacro(tmp_path / "missing.xacro")


def test_malformed_xacro_names_file_and_line(tmp_path: Path) -> None:
    bad = tmp_path / "bad.urdf.xacro"
    bad.write_text('<robot xmlns:xacro="http://www.ros.org/wiki/xacro" name="r">\n'
                   '  <link name="a">\n</robot>\n')
    with pytest.raises(Exception) as caught:
        process_xacro(bad)
    assert "bad.urdf.xacro:3" in str(caught.value)
    assert "not well-formed" in str(caught.value)
    with pytest.raises(XacroError, match="bad.urdf.xacro"):
        run_xacro(bad)


def test_malformed_yaml_config_is_reported(tmp_path: Path) -> None:
    (tmp_path / "bad.yaml").write_text("joint_limits: [unclosed\n")
    doc = tmp_path / "uses_yaml.xacro"
    doc.write_text(
        '<robot xmlns:xacro="http://www.ros.org/wiki/xacro" name="r">\n'
        f'  <xacro:property name="c" value="${{xacro.load_yaml(\'{tmp_path}/bad.yaml\')}}"/>\n'
        '  <link name="${c}"/>\n</robot>\n'
    )
    with pytest.raises(XacroError, match=r"flow sequence\n  in \".*bad\.yaml\", line 1"):
        process_xacro(doc)


def test_degrees_tag_of_the_model_config() -> None:
    import math

    import xacro

    config = xacro.load_yaml(
        str(description_file("ar.urdf.xacro").parent.parent / "config" / "mk3.yaml")
    )
    assert config["joint_limits"]["joint_4"]["max"] == 180 * (math.pi / 180.0)
    assert config["l6_length"] == 0.041
    assert config["mesh_set"] == "ar4_mk3"


def test_find_of_an_unknown_package_names_it(tmp_path: Path) -> None:
    doc = tmp_path / "finds.xacro"
    doc.write_text('<robot xmlns:xacro="http://www.ros.org/wiki/xacro" name="r">\n'
                   '  <xacro:include filename="$(find annin_ar9_description)/urdf/x.xacro"/>\n'
                   '</robot>\n')
    for run in (process_xacro, run_xacro):
        with pytest.raises(XacroError, match="package 'annin_ar9_description' not found"):
            run(doc)
