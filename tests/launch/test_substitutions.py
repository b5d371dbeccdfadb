import os
import sys
from pathlib import Path

import pytest

from ar4sim.launch.errors import SubstitutionFailure
from ar4sim.launch.launch_context import LaunchContext
from ar4sim.launch.launch_ros.substitutions import FindPackagePrefix, FindPackageShare
from ar4sim.launch.substitutions import (
    AndSubstitution,
    AnonName,
    Command,
    EnvironmentVariable,
    EqualsSubstitution,
    FindExecutable,
    LaunchConfiguration,
    NotSubstitution,
    OrSubstitution,
    PathJoinSubstitution,
    PythonExpression,
    TextSubstitution,
    ThisLaunchFile,
    ThisLaunchFileDir,
)
from ar4sim.packages.index import builtin_prefix


@pytest.fixture
def context() -> LaunchContext:
    ctx = LaunchContext(environment={"PATH": os.environ.get("PATH", ""), "HOME_X": "/h"})
    ctx.launch_configurations.update({"ar_model": "mk3", "flag": "true", "off": "0"})
    return ctx


def test_text_substitution(context: LaunchContext) -> None:
    assert TextSubstitution(text="abc").perform(context) == "abc"
    assert TextSubstitution(text="abc").describe() == "'abc'"
    with pytest.raises(TypeError):
        TextSubstitution(text=3)  # type: ignore[arg-type]


def test_launch_configuration_value_default_and_missing(context: LaunchContext) -> None:
    assert LaunchConfiguration("ar_model").perform(context) == "mk3"
    assert LaunchConfiguration("nope", default="d").perform(context) == "d"
    with pytest.raises(SubstitutionFailure, match="'nope' does not exist.*ar_model"):
        LaunchConfiguration("nope").perform(context)


def test_path_join(context: LaunchContext) -> None:
    joined = PathJoinSubstitution(["a", LaunchConfiguration("ar_model"), "c.yaml"])
    assert joined.perform(context) == os.path.join("a", "mk3", "c.yaml")
    assert (joined / "d").perform(context) == os.path.join("a", "mk3", "c.yaml", "d")


def test_command_output_failure_and_stderr(context: LaunchContext) -> None:
    py = sys.executable
    assert Command([py, " -c 'print(42)'"]).perform(context) == "42\n"
    with pytest.raises(SubstitutionFailure, match=r"exit code 3(.|\n)*boom"):
        Command(f"{py} -c 'import sys; sys.stderr.write(\"boom\"); sys.exit(3)'").perform(context)
    noisy = f"{py} -c 'import sys; sys.stderr.write(\"warn\"); print(1)'"
    with pytest.raises(SubstitutionFailure, match="wrote to stderr"):
        Command(noisy).perform(context)
    assert Command(noisy, on_stderr="ignore").perform(context) == "1\n"
    assert Command(noisy, on_stderr="capture").perform(context) == "1\nwarn"
    with pytest.raises(SubstitutionFailure, match="command not found"):
        Command("no-such-program-xyz").perform(context)


def test_find_executable(context: LaunchContext) -> None:
    found = FindExecutable(name="xacro").perform(context)
    assert os.path.basename(found) == "xacro" and os.access(found, os.X_OK)
    with pytest.raises(SubstitutionFailure, match="not found on PATH"):
        FindExecutable(name="no-such-program-xyz").perform(context)


def test_environment_variable(context: LaunchContext) -> None:
    assert EnvironmentVariable("HOME_X").perform(context) == "/h"
    assert EnvironmentVariable("UNSET_X", default_value="z").perform(context) == "z"
    with pytest.raises(SubstitutionFailure, match="UNSET_X"):
        EnvironmentVariable("UNSET_X").perform(context)


def test_python_expression(context: LaunchContext) -> None:
    assert (
        PythonExpression(["'", LaunchConfiguration("ar_model"), "' == 'mk3'"]).perform(context)
        == "True"
    )
    assert PythonExpression("floor(2.5) + pi * 0").perform(context) == "2.0"
    with pytest.raises(SubstitutionFailure, match="1/0"):
        PythonExpression("1/0").perform(context)


def test_this_launch_file_and_dir(context: LaunchContext, tmp_path: Path) -> None:
    with pytest.raises(SubstitutionFailure):
        ThisLaunchFile().perform(context)
    path = tmp_path / "x.launch.py"
    context.extend_locals(
        {"current_launch_file_path": str(path), "current_launch_file_directory": str(tmp_path)}
    )
    assert ThisLaunchFile().perform(context) == str(path)
    assert ThisLaunchFileDir().perform(context) == str(tmp_path)


def test_anon_name_is_stable_within_a_launch(context: LaunchContext) -> None:
    first = AnonName("talker").perform(context)
    assert first.startswith("talker_") and first != "talker_"
    assert AnonName("talker").perform(context) == first
    assert AnonName("other").perform(context) != first


def test_boolean_substitutions(context: LaunchContext) -> None:
    assert EqualsSubstitution(LaunchConfiguration("ar_model"), "mk3").perform(context) == "true"
    assert EqualsSubstitution("1.0", "1").perform(context) == "true"
    assert EqualsSubstitution("True", "true").perform(context) == "true"
    assert EqualsSubstitution("mk2", "mk3").perform(context) == "false"
    assert NotSubstitution(LaunchConfiguration("flag")).perform(context) == "false"
    assert AndSubstitution("true", LaunchConfiguration("off")).perform(context) == "false"
    assert OrSubstitution("false", LaunchConfiguration("flag")).perform(context) == "true"
    with pytest.raises(SubstitutionFailure, match="not a boolean"):
        NotSubstitution("maybe").perform(context)


def test_find_package_share_and_prefix(context: LaunchContext) -> None:
    share = FindPackageShare("annin_ar4_multi_arm").perform(context)
    assert Path(share) == builtin_prefix() / "share" / "annin_ar4_multi_arm"
    assert Path(FindPackagePrefix("ros_gz_sim").perform(context)) == builtin_prefix()
    with pytest.raises(SubstitutionFailure, match="no_such_pkg"):
        FindPackageShare("no_such_pkg").perform(context)


def test_user_subclass_of_substitution(context: LaunchContext) -> None:
    from ar4sim.launch.substitution import Substitution

    class Upper(Substitution):
        def __init__(self, inner: Substitution) -> None:
            super().__init__()
            self.inner = inner

        def perform(self, context: LaunchContext) -> str:
            return self.inner.perform(context).upper()

    assert Upper(LaunchConfiguration("ar_model")).perform(context) == "MK3"


def test_command_finds_programs_beside_the_interpreter() -> None:
    # As in an unactivated virtual environment: its scripts are not on PATH.
    ctx = LaunchContext(environment={"PATH": "/nonexistent"})
    name = os.path.basename(sys.executable)
    assert Command(f"{name} -c 'print(7)'").perform(ctx) == "7\n"
