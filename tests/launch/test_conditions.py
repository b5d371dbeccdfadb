import pytest

from ar4sim.launch.conditions import IfCondition, LaunchConfigurationEquals, UnlessCondition
from ar4sim.launch.errors import InvalidConditionExpressionError
from ar4sim.launch.launch_context import LaunchContext
from ar4sim.launch.substitutions import LaunchConfiguration


def make_context(**configs: str) -> LaunchContext:
    ctx = LaunchContext(environment={})
    ctx.launch_configurations.update(configs)
    return ctx


@pytest.mark.parametrize(
    ("text", "expected"),
    [("true", True), ("True", True), ("1", True), ("false", False), ("0", False)],
)
def test_if_and_unless_read_boolean_words(text: str, expected: bool) -> None:
    ctx = make_context(flag=text)
    assert IfCondition(LaunchConfiguration("flag")).evaluate(ctx) is expected
    assert UnlessCondition(LaunchConfiguration("flag")).evaluate(ctx) is (not expected)


def test_if_condition_rejects_other_words() -> None:
    with pytest.raises(InvalidConditionExpressionError, match="'yes' is not a boolean.*true"):
        IfCondition("yes").evaluate(make_context())


def test_launch_configuration_equals() -> None:
    ctx = make_context(ar_model="mk2")
    assert LaunchConfigurationEquals("ar_model", "mk2").evaluate(ctx)
    assert not LaunchConfigurationEquals("ar_model", "mk3").evaluate(ctx)
    assert LaunchConfigurationEquals("unset", None).evaluate(ctx)
    assert not LaunchConfigurationEquals("ar_model", None).evaluate(ctx)
