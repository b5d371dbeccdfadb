"""The ROS 2 launch API of substitutions, conditions and utilities, as a launch file sees it."""

import asyncio
import signal
import warnings
from collections.abc import Callable
from pathlib import Path

import pytest

from ar4sim.launch.condition import Condition
from ar4sim.launch.conditions import (
    IfCondition,
    InvalidConditionExpressionError,
    LaunchConfigurationNotEquals,
    evaluate_condition_expression,
)
from ar4sim.launch.errors import InvalidFrontendLaunchFileError, SubstitutionFailure
from ar4sim.launch.launch_context import LaunchContext
from ar4sim.launch.launch_description_entity import LaunchDescriptionEntity
from ar4sim.launch.launch_description_sources.frontend_launch_file_utilities import (
    parse_frontend_text,
)
from ar4sim.launch.substitutions import (
    AllSubstitution,
    AnySubstitution,
    EqualsSubstitution,
    FileContent,
    IfElseSubstitution,
    LaunchConfiguration,
    LocalSubstitution,
    NotEqualsSubstitution,
    NotSubstitution,
    PythonExpression,
    TextSubstitution,
)
from ar4sim.launch.utilities import (
    AsyncSafeSignalManager,
    ensure_argument_type,
    normalize_to_list_of_substitutions,
    visit_all_entities_and_collect_futures,
)
from ar4sim.launch.utilities.type_utils import (
    coerce_to_type,
    get_typed_value,
    normalize_typed_substitution,
    perform_typed_substitution,
)

Runner = Callable[..., tuple[int, str]]


def xml(body: str):  # type: ignore[no-untyped-def]
    return parse_frontend_text(f"<launch>\n{body}\n</launch>", "xml", "inline.xml")


@pytest.fixture
def context() -> LaunchContext:
    ctx = LaunchContext(environment={})
    ctx.launch_configurations.update({"mode": "sim", "flag": "on", "count": "3"})
    return ctx


def test_new_substitutions_in_xml(run_launch: Runner, tmp_path: Path) -> None:
    notes = tmp_path / "notes.txt"
    notes.write_text("from a file", encoding="utf-8")
    description = xml(
        f"""
        <arg name="mode" default="sim"/>
        <log message="if=$(if $(equals $(var mode) sim) simulated real)"/>
        <log message="else=$(if $(equals $(var mode) hw) simulated real)"/>
        <log message="ne=$(not-equals $(var mode) hw) ne2=$(not-equals 1.0 1)"/>
        <log message="file=$(file-content {notes})"/>
        <log message="all=$(all true 1 on) all2=$(all true false)"/>
        <log message="any=$(any false 0 yes) any2=$(any off 0)"/>
        <log message="ev=$(eval 'ceil(sys.maxsize / sys.maxsize)' 'sys, math')"/>
        """
    )
    code, out = run_launch(description)
    assert code == 0, out
    assert "if=simulated" in out and "else=real" in out
    assert "ne=true ne2=false" in out
    assert "file=from a file" in out
    assert "all=true all2=false" in out
    assert "any=true any2=false" in out
    assert "ev=1" in out


def test_if_in_yaml_and_a_bad_condition_fails_the_launch(run_launch: Runner) -> None:
    description = parse_frontend_text(
        "launch:\n- log: {message: 'pick=$(if $(var flag) yes-branch)'}\n",
        "yaml",
        "inline.yaml",
    )
    code, out = run_launch(description, arguments=[("flag", "true")])
    assert code == 0 and "pick=yes-branch" in out, out
    code, out = run_launch(description, arguments=[("flag", "perhaps")])
    assert code != 0
    assert "'perhaps' is not a boolean" in out


def test_markup_arity_errors_name_the_substitution() -> None:
    with pytest.raises(InvalidFrontendLaunchFileError, match=r"\$\(if\) takes a condition"):
        xml('<log message="$(if true)"/>')
    with pytest.raises(InvalidFrontendLaunchFileError, match=r"\$\(file-content\) takes"):
        xml('<log message="$(file-content a b)"/>')
    with pytest.raises(InvalidFrontendLaunchFileError, match=r"\$\(not-equals\) takes"):
        xml('<log message="$(not-equals a)"/>')


def test_if_else_chooses_and_evaluates_only_its_branch(context: LaunchContext) -> None:
    unset = LaunchConfiguration("never_set")  # would fail if it were evaluated
    assert IfElseSubstitution(LaunchConfiguration("flag"), "a", unset).perform(context) == "a"
    assert IfElseSubstitution("0", if_value="a").perform(context) == ""
    assert IfElseSubstitution("off", else_value="b").perform(context) == "b"
    with pytest.raises(RuntimeError, match="if_value or an else_value"):
        IfElseSubstitution("true")
    with pytest.raises(SubstitutionFailure, match="'maybe' is not a boolean"):
        IfElseSubstitution("maybe", "a", "b").perform(context)


def test_all_any_and_not_read_yaml_booleans(context: LaunchContext) -> None:
    assert AllSubstitution().perform(context) == "true"
    assert AnySubstitution().perform(context) == "false"
    assert AllSubstitution(LaunchConfiguration("flag"), "Yes", "1").perform(context) == "true"
    assert AnySubstitution("false", "OFF", "0").perform(context) == "false"
    assert NotSubstitution("no").perform(context) == "true"
    with pytest.raises(SubstitutionFailure, match="operand 2: 'tRuE' is not a boolean"):
        AllSubstitution("true", "tRuE").perform(context)


def test_equals_compares_values_not_spellings(context: LaunchContext) -> None:
    def same(left: object, right: object) -> str:
        forward = EqualsSubstitution(left, right).perform(context)
        assert EqualsSubstitution(right, left).perform(context) == forward
        assert NotEqualsSubstitution(left, right).perform(context) != forward
        return forward

    assert same(None, "") == "true"
    assert same(True, "1") == "true" and same("true", "1") == "true"
    assert same(False, "10") == "false"
    assert same(10, 10 + 1e-10) == "true" and same(10, 10.1) == "false"
    assert same("nan", "nan") == "false" and same("-inf", float("-inf")) == "true"
    assert same(LaunchConfiguration("count"), 3.0) == "true"
    assert same("wow", 0) == "false"
    assert NotEqualsSubstitution("a", "b").describe() == "NotEquals('a', 'b')"


def test_file_content(tmp_path: Path, context: LaunchContext) -> None:
    path = tmp_path / "x.urdf"
    path.write_text("<robot/>\n", encoding="utf-8")
    assert FileContent(str(path)).perform(context) == "<robot/>\n"
    with pytest.raises(SubstitutionFailure, match="File not found: .*missing.txt"):
        FileContent(str(tmp_path / "missing.txt")).perform(context)


def test_python_expression_errors_keep_their_type(context: LaunchContext) -> None:
    with pytest.raises(NameError) as caught:
        PythonExpression("sys.maxsize > 0").perform(context)
    assert isinstance(caught.value, SubstitutionFailure)
    assert "sys.maxsize" in str(caught.value)
    assert PythonExpression(["sys.maxsize > 0"], ["sys", "math"]).perform(context) == "True"
    assert PythonExpression("ceil(1.2)").describe() == "PythonExpr('ceil(1.2)', ['math'])"
    with pytest.raises(NameError):
        PythonExpression("ceil(1.2)", []).perform(context)
    with pytest.raises(SubstitutionFailure, match="cannot import module 'no_such_mod_x'"):
        PythonExpression("1", ["no_such_mod_x"]).perform(context)


def test_local_substitution_reads_context_locals(context: LaunchContext) -> None:
    context.extend_locals({"answer": {"value": 42}})
    assert LocalSubstitution("answer['value']").perform(context) == "42"
    assert LocalSubstitution("answer", "the answer").describe() == "LocalVar('the answer')"
    with pytest.raises(SubstitutionFailure, match="local 'question' is not set"):
        LocalSubstitution("question").perform(context)


def test_conditions(context: LaunchContext) -> None:
    assert Condition().evaluate(context) is False
    assert Condition(predicate=lambda ctx: True).evaluate(context) is True
    expression = [TextSubstitution(text="typo")]
    with pytest.raises(InvalidConditionExpressionError, match="'typo' is not a boolean") as err:
        evaluate_condition_expression(context, expression)
    assert isinstance(err.value, ValueError)  # as ROS 2's is
    with pytest.raises(InvalidConditionExpressionError, match="IfCondition: '' is not"):
        IfCondition("").evaluate(context)
    with pytest.warns(UserWarning, match="deprecated"):
        not_sim = LaunchConfigurationNotEquals("mode", "sim")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        assert not not_sim.evaluate(context)
        assert LaunchConfigurationNotEquals("mode", None).evaluate(context)
        assert not LaunchConfigurationNotEquals("unset", None).evaluate(context)


def test_typed_values_follow_yaml_rules(context: LaunchContext) -> None:
    assert coerce_to_type("1") == 1 and coerce_to_type("1.") == 1.0
    assert coerce_to_type("off") is False and coerce_to_type("'off'") == "off"
    assert coerce_to_type("[a, b]", list[str]) == ["a", "b"]
    assert coerce_to_type("1", bool) is True and coerce_to_type("1", float) == 1.0
    assert get_typed_value(["1", "2"], list[int]) == [1, 2]
    with pytest.raises(ValueError, match="cannot read '1000.5' as int"):
        coerce_to_type("1000.5", int)
    with pytest.raises(ValueError, match="Unrecognized data type"):
        coerce_to_type("x", bytes)  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="scalar type"):
        get_typed_value(["1"], int)

    normalized = normalize_typed_substitution(["a", [LaunchConfiguration("mode")]], list[str])
    assert perform_typed_substitution(context, normalized, list[str]) == ["a", "sim"]
    count = normalize_typed_substitution(LaunchConfiguration("count"), int)
    assert perform_typed_substitution(context, count, int) == 3
    assert perform_typed_substitution(context, count, None) == 3
    with pytest.raises(ValueError):
        perform_typed_substitution(context, count, list[int])
    with pytest.raises(TypeError, match="is a list of str, not of"):
        normalize_typed_substitution(["a", "b"], list[int])
    with pytest.raises(TypeError, match="mixes types"):
        normalize_typed_substitution(["a", 2], None)


def test_normalize_and_ensure_argument_type_errors() -> None:
    with pytest.raises(TypeError, match="each item to be text or a Substitution.*list"):
        normalize_to_list_of_substitutions(["a", ["b"]])  # type: ignore[list-item]
    with pytest.raises(TypeError, match="got NoneType"):
        normalize_to_list_of_substitutions(None)  # type: ignore[arg-type]
    ensure_argument_type(3, [str, int], "count")
    with pytest.raises(TypeError, match="'MyAction' expected 'count' to be one of .*str"):
        ensure_argument_type(3.5, [str, int], "count", "MyAction")


def test_visit_all_entities_collects_futures_depth_first(context: LaunchContext) -> None:
    loop = asyncio.new_event_loop()
    try:

        class Waits(LaunchDescriptionEntity):
            def __init__(self, children: list[LaunchDescriptionEntity]) -> None:
                self.children = children
                self.future: asyncio.Future[None] = loop.create_future()

            def visit(self, context: LaunchContext) -> list[LaunchDescriptionEntity]:
                return self.children

            def get_asyncio_future(self) -> asyncio.Future[None]:
                return self.future

        leaf = Waits([])
        root = Waits([LaunchDescriptionEntity(), Waits([leaf])])
        found = visit_all_entities_and_collect_futures(root, context)
        inner = root.children[1]
        assert [entity for entity, _ in found] == [root, inner, leaf]
        assert [future for _, future in found] == [root.future, inner.future, leaf.future]
    finally:
        loop.close()


def test_async_safe_signal_manager_delivers_in_the_loop() -> None:
    loop = asyncio.new_event_loop()
    previous = signal.signal(signal.SIGUSR1, lambda *args: None)
    wakeup_fd = signal.set_wakeup_fd(-1)
    signal.set_wakeup_fd(wakeup_fd)
    try:
        manager = AsyncSafeSignalManager(loop)
        got: asyncio.Future[int] = loop.create_future()
        assert manager.handle(signal.SIGUSR1, got.set_result) is None
        with pytest.raises(ValueError, match="callable"):
            manager.handle(signal.SIGUSR2, "not callable")  # type: ignore[arg-type]
        with manager:
            loop.call_soon(signal.raise_signal, signal.SIGUSR1)
            loop.run_until_complete(asyncio.wait_for(got, timeout=5.0))
            assert got.result() == signal.SIGUSR1
            # an inner manager handles its own signals and passes them on to the outer one
            again: asyncio.Future[int] = loop.create_future()
            inner_got: asyncio.Future[int] = loop.create_future()
            manager.handle(signal.SIGUSR1, again.set_result)
            inner = AsyncSafeSignalManager(loop)
            inner.handle(signal.SIGUSR1, inner_got.set_result)
            with inner:
                loop.call_soon(signal.raise_signal, signal.SIGUSR1)
                loop.run_until_complete(asyncio.wait_for(asyncio.gather(again, inner_got), 5.0))
        # outside the context nothing is delivered any more
        late: asyncio.Future[int] = loop.create_future()
        manager.handle(signal.SIGUSR1, late.set_result)
        loop.call_soon(signal.raise_signal, signal.SIGUSR1)
        loop.run_until_complete(asyncio.sleep(0.2))
        assert not late.done()
        assert signal.set_wakeup_fd(wakeup_fd) == wakeup_fd  # the fd is back to what it was
    finally:
        signal.signal(signal.SIGUSR1, previous)
        loop.close()
