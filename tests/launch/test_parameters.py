"""Parameter descriptions: typed values and parameter files with substitutions."""

from pathlib import Path

import pytest
import yaml

from ar4sim.launch.errors import LaunchError
from ar4sim.launch.launch_context import LaunchContext
from ar4sim.launch.launch_ros.parameter_descriptions import ParameterFile, ParameterValue
from ar4sim.launch.launch_ros.parameters import evaluate_parameter_dict
from ar4sim.launch.substitutions import Command, LaunchConfiguration


@pytest.fixture
def context() -> LaunchContext:
    ctx = LaunchContext()
    ctx.launch_configurations.update({"prefix": "left_", "rate": "50", "flag": "true"})
    return ctx


def test_parameter_values_are_typed_like_launch_ros(context: LaunchContext) -> None:
    params = evaluate_parameter_dict(
        context,
        {
            "rate": LaunchConfiguration("rate"),
            "flag": [LaunchConfiguration("flag")],
            "name": ["joint_", LaunchConfiguration("prefix")],
            "plain": 1.5,
            "names": ["a", "b"],
            "nested": {"inner": LaunchConfiguration("rate")},
            "urdf": Command('echo \'<robot name="r"><link name="a:b"/></robot>\''),
        },
    )
    assert params["rate"] == 50 and params["flag"] is True
    assert params["name"] == "joint_left_" and params["plain"] == 1.5
    assert params["names"] == ["a", "b"] and params["nested"] == {"inner": 50}
    assert params["urdf"].startswith("<robot") and isinstance(params["urdf"], str)


def test_parameter_value_with_explicit_type(context: LaunchContext) -> None:
    assert ParameterValue(LaunchConfiguration("rate"), value_type=str).evaluate(context) == "50"
    assert ParameterValue(LaunchConfiguration("rate"), value_type=float).evaluate(context) == 50.0
    assert ParameterValue("TRUE", value_type=bool).evaluate(context) is True
    with pytest.raises(LaunchError, match="not a int"):
        ParameterValue("abc", value_type=int).evaluate(context)
    with pytest.raises(LaunchError, match="value_type"):
        ParameterValue("x", value_type=list)


def test_parameter_file_with_and_without_substitutions(
    context: LaunchContext, tmp_path: Path
) -> None:
    source = tmp_path / "controllers.yaml"
    source.write_text("cm:\n  ros__parameters:\n    joints: [$(var prefix)joint_1]\n")
    assert ParameterFile(source).evaluate(context) == str(source)
    copy = ParameterFile(source, allow_substs=True).evaluate(context)
    assert copy != str(source)
    assert yaml.safe_load(Path(copy).read_text()) == {
        "cm": {"ros__parameters": {"joints": ["left_joint_1"]}}
    }
    with pytest.raises(LaunchError, match="cannot read parameters file"):
        ParameterFile(tmp_path / "absent.yaml", allow_substs=True).evaluate(context)
