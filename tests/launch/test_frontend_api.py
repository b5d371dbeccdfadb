"""The front-end's public API as ROS 2 has it: Parser.load, Entity, expose_*, parse_substitution.

Markup is inline; what is built is run in a LaunchService or evaluated in a LaunchContext.
"""

from __future__ import annotations

import io
import os
import re
import warnings
from collections.abc import Callable
from pathlib import Path
from typing import Any, List  # noqa: UP035 - ROS 2's own spelling of list types
from unittest.mock import patch

import pytest

from ar4sim.launch.action import Action
from ar4sim.launch.actions.log_info import LogInfo
from ar4sim.launch.errors import InvalidFrontendLaunchFileError, InvalidLaunchFileError
from ar4sim.launch.frontend import Entity, Parser, expose_action, expose_substitution
from ar4sim.launch.frontend.expose import substitution_parse_methods
from ar4sim.launch.frontend.parse_substitution import (
    parse_if_substitutions,
    parse_substitution,
    replace_escaped_characters,
)
from ar4sim.launch.frontend.type_utils import check_is_list_entity, get_data_type_from_identifier
from ar4sim.launch.launch_context import LaunchContext
from ar4sim.launch.launch_description_entity import LaunchDescriptionEntity
from ar4sim.launch.substitution import Substitution
from ar4sim.launch.substitutions.text_substitution import TextSubstitution
from ar4sim.launch.utilities.perform_substitutions import perform_substitutions

Runner = Callable[..., tuple[int, str]]


class Shout(Substitution):
    """Test substitution: its argument, upper-cased."""

    def __init__(self, text: list[Substitution]) -> None:
        super().__init__()
        self.text = text

    def perform(self, context: LaunchContext) -> str:
        return perform_substitutions(context, self.text).upper()


@expose_substitution("ar4sim-test-shout")
def parse_shout(data: list[list[Substitution]]) -> tuple[type, dict[str, Any]]:
    # Upstream's form: a parse function returning (class, kwargs).
    if len(data) != 1:
        raise ValueError("$(ar4sim-test-shout) takes one argument")
    return Shout, {"text": data[0]}


@expose_action("ar4sim_test_greet")
class Greet(Action):
    """Test action: prints `Hello, <who>` times `count` when it runs."""

    def __init__(self, *, who: list[Substitution], count: int = 1, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        self.who = who
        self.count = count

    @classmethod
    def parse(cls, entity: Entity, parser: Parser) -> tuple[type, dict[str, Any]]:
        count = entity.get_attr("count", data_type=int, optional=True, can_be_str=False)
        kwargs: dict[str, Any] = {"who": parser.parse_substitution(entity.get_attr("who"))}
        if count is not None:
            kwargs["count"] = count
        return cls, kwargs

    def execute(self, context: LaunchContext) -> list[LaunchDescriptionEntity]:
        return [LogInfo(msg=f"Hello, {perform_substitutions(context, self.who)}" * self.count)]


def context_with(**configurations: str) -> LaunchContext:
    context = LaunchContext()
    context.launch_configurations.update(configurations)
    return context


def performed(text: str, context: LaunchContext | None = None) -> list[str]:
    return [s.perform(context or LaunchContext()) for s in parse_substitution(text)]


# -- Parser.load and the front-ends --------------------------------------------------------------
XML = '<launch><let name="x" value="1"/><ar4sim_test_greet who="$(var x)"/></launch>'
YAML = "launch:\n- let: {name: x, value: '1'}\n- ar4sim_test_greet: {who: $(var x)}\n"


@pytest.mark.parametrize("text", [XML, YAML], ids=["xml", "yaml"])
def test_load_picks_the_front_end_of_a_stream_and_runs(text: str, run_launch: Runner) -> None:
    root, parser = Parser.load(io.StringIO(text))
    assert root.type_name == "launch" and isinstance(parser, Parser)
    description = parser.parse_description(root)
    code, out = run_launch(*description.entities)
    assert code == 0, out
    assert "Hello, 1" in out


def test_load_by_file_name_and_the_extension_queries(tmp_path: Path) -> None:
    xml_file = tmp_path / "a.launch.xml"
    xml_file.write_text(XML)
    yaml_file = tmp_path / "b.launch.yaml"
    yaml_file.write_text(YAML)
    for path, kind in ((xml_file, "xml"), (yaml_file, "yaml")):
        root, parser = Parser.load(str(path))
        assert type(parser) is Parser.get_parsers_from_filename(path.name)[0]
        assert [a.describe() for a in parser.parse_description(root).entities][0]
        assert kind in Parser.get_available_extensions()
    assert {
        "xml",
        "yaml",
        "yml",
        "launch",
        "launch.xml",
    } <= Parser.get_file_extensions_from_parsers()
    assert Parser.is_filename_valid("x.launch.yml") and not Parser.is_filename_valid("x.py")
    # A `.launch` file may be either: both front-ends claim it, XML is tried first.
    assert len(Parser.get_parsers_from_filename("x.launch")) == 2


def test_load_failure_lists_what_each_front_end_said(tmp_path: Path) -> None:
    with pytest.raises(InvalidFrontendLaunchFileError) as info:
        Parser.load(io.StringIO("<launch><oops</launch>"))
    message = str(info.value)
    assert "not well-formed XML" in message and "launch YAML file is one mapping" in message
    with pytest.raises(FileNotFoundError, match="launch file not found"):
        Parser.load(str(tmp_path / "absent.launch.xml"))


def test_root_must_be_launch_and_deprecated_is_kept() -> None:
    root, parser = Parser.load(io.StringIO('<launch deprecated="use b.launch.xml"/>'))
    assert parser.parse_description(root).deprecated_reason == "use b.launch.xml"
    root, parser = Parser.load(io.StringIO("<lunch/>"))
    with pytest.raises(RuntimeError, match="root element must be <launch>, not <lunch>"):
        parser.parse_description(root)


# -- Entity ---------------------------------------------------------------------------------------
def test_xml_entity_coerces_text_and_splits_lists() -> None:
    root, _ = Parser.load(
        io.StringIO('<root><tag a="1, 2, 3" a-sep=", " b="true" c="2.5" d="$(var x)"/></root>')
    )
    (tag,) = root.children
    assert tag.parent is root and tag.type_name == "tag" and root.parent is None
    assert tag.get_attr("a", data_type=List[int]) == [1, 2, 3]  # noqa: UP006
    assert tag.get_attr("a", data_type=List[str]) == ["1", "2", "3"]  # noqa: UP006
    assert tag.get_attr("b", data_type=bool) is True
    assert tag.get_attr("c", data_type=float) == 2.5
    assert tag.get_attr("d", data_type=bool) == "$(var x)"  # text kept for substitutions
    with pytest.raises(TypeError, match="'d' of <tag> is not a bool"):
        tag.get_attr("d", data_type=bool, can_be_str=False)
    assert tag.get_attr("missing", optional=True) is None
    with pytest.raises(AttributeError, match="<tag> needs the attribute 'missing'"):
        tag.get_attr("missing")
    tag.assert_entity_completely_parsed()


def test_yaml_entity_checks_types_and_reads_nested_lists() -> None:
    root, _ = Parser.load(
        io.StringIO(
            "launch:\n- tag:\n    n: 3\n    s: [a, b]\n    none: []\n"
            "    item:\n    - {k: 1}\n    - {k: 2}\n"
        )
    )
    (tag,) = root.children
    assert tag.get_attr("n", data_type=int) == 3
    assert tag.get_attr("n") == "3"  # a YAML number where text is wanted
    assert tag.get_attr("s", data_type=List[str]) == ["a", "b"]  # noqa: UP006
    with pytest.raises(TypeError, match="'s' of <tag> must be a bool"):
        tag.get_attr("s", data_type=bool)
    items = tag.get_attr("item", data_type=List[Entity])  # noqa: UP006
    assert [i.type_name for i in items] == ["item", "item"] and items[0].parent is tag
    assert [i.get_attr("k", data_type=int) for i in items] == [1, 2]
    assert tag.get_attr("none", data_type=List[Entity]) == []  # noqa: UP006
    tag.assert_entity_completely_parsed()
    assert check_is_list_entity(List[Entity]) and not check_is_list_entity(List[str])  # noqa: UP006
    assert get_data_type_from_identifier("list_of_int") == List[int]  # noqa: UP006
    with pytest.raises(ValueError, match="invalid type identifier 'ints'"):
        get_data_type_from_identifier("ints")


@pytest.mark.parametrize(
    ("text", "names"),
    [
        (
            '<launch><ar4sim_test_greet who="a" colour="red"/></launch>',
            ("colour", "`ar4sim_test_greet`", ":1"),
        ),
        (
            "<launch>\n<ar4sim_test_greet who='a'>\n<hat/></ar4sim_test_greet></launch>",
            ("<hat>", ":3"),
        ),
        ("launch:\n- ar4sim_test_greet:\n    who: a\n    colour: red\n", ("'colour'", ":4")),
        ("launch:\n- ar4sim_test_greet: {who: a, hat: [{size: 1}]}\n", ("<hat>", ":2")),
    ],
    ids=["xml-attribute", "xml-child", "yaml-attribute", "yaml-child"],
)
def test_what_no_parse_read_is_a_value_error_naming_it(text: str, names: tuple[str, ...]) -> None:
    root, parser = Parser.load(io.StringIO(text))
    with pytest.raises(ValueError) as info:
        parser.parse_description(root)
    assert isinstance(info.value, InvalidFrontendLaunchFileError)
    assert all(name in str(info.value) for name in names), str(info.value)
    assert "valid here: count, who" in str(info.value)


def test_user_action_attribute_type_error_and_unknown_tag() -> None:
    root, parser = Parser.load(
        io.StringIO('<launch><ar4sim_test_greet who="a" count="two"/></launch>')
    )
    with pytest.raises(TypeError, match="'count' of <ar4sim_test_greet> is not a int"):
        parser.parse_description(root)
    root, parser = Parser.load(io.StringIO("<launch><ar4sim_test_grete/></launch>"))
    with pytest.raises(RuntimeError, match="unknown tag <ar4sim_test_grete>.*ar4sim_test_greet"):
        parser.parse_description(root)


# -- expose_* -------------------------------------------------------------------------------------
def test_expose_refuses_what_has_no_parse_and_a_second_owner_of_a_name() -> None:
    with pytest.raises(RuntimeError, match="not a callable or a class containing a parse"):
        expose_substitution("ar4sim-test-five")(5)
    with pytest.raises(RuntimeError, match="Did not find a class method called 'parse'"):
        expose_action("ar4sim_test_bare")(type("Bare", (), {}))

    def other_shout(data: list[list[Substitution]]) -> Substitution:
        return TextSubstitution(text="no")

    with pytest.raises(RuntimeError, match=r"Two substitution parsing methods.*ar4sim-test-shout"):
        expose_substitution("ar4sim-test-shout")(other_shout)
    # The same function again (a module run anew) just takes its place.
    expose_substitution("ar4sim-test-shout")(parse_shout)
    assert substitution_parse_methods["ar4sim-test-shout"] is parse_shout


def test_user_action_and_substitution_from_a_python_launch_file_used_by_xml(
    run_launch: Runner, tmp_path: Path
) -> None:
    from ar4sim.launch.actions.include_launch_description import IncludeLaunchDescription
    from ar4sim.launch.launch_description_sources import AnyLaunchDescriptionSource

    (tmp_path / "inner.launch.xml").write_text(
        '<launch><ar4sim_test_wave to="$(ar4sim-test-shout $(var who))"/></launch>'
    )
    (tmp_path / "outer.launch.py").write_text(
        "from launch import LaunchDescription\n"
        "from launch.action import Action\n"
        "from launch.actions import IncludeLaunchDescription, LogInfo\n"
        "from launch.frontend import expose_action\n"
        "from launch.launch_description_sources import XMLLaunchDescriptionSource\n"
        "from launch.utilities import perform_substitutions\n"
        "@expose_action('ar4sim_test_wave')\n"
        "class Wave(Action):\n"
        "    def __init__(self, to, **kwargs):\n"
        "        super().__init__(**kwargs)\n"
        "        self.to = to\n"
        "    @classmethod\n"
        "    def parse(cls, entity, parser):\n"
        "        return cls(to=parser.parse_substitution(entity.get_attr('to')))\n"
        "    def execute(self, context):\n"
        "        return [LogInfo(msg='wave to ' + perform_substitutions(context, self.to))]\n"
        "def generate_launch_description():\n"
        "    here = __file__.rsplit('/', 1)[0]\n"
        "    return LaunchDescription([IncludeLaunchDescription(\n"
        "        XMLLaunchDescriptionSource(here + '/inner.launch.xml'))])\n"
    )
    include = IncludeLaunchDescription(
        AnyLaunchDescriptionSource(str(tmp_path / "outer.launch.py"))
    )
    code, out = run_launch(include, arguments=[("who", "left")])
    assert code == 0, out
    assert "wave to LEFT" in out
    # Run again: the file defines its class anew, under the same name; that is no clash.
    code, out = run_launch(include, arguments=[("who", "right")])
    assert code == 0 and "wave to RIGHT" in out, out


# -- the substitution grammar ---------------------------------------------------------------------
def test_text_outside_substitutions_is_literal_quotes_and_dollars_too() -> None:
    assert performed("") == [""]
    assert performed("'yes'") == ["'yes'"] and performed('"yes"') == ['"yes"']
    assert performed("$0 $1") == ["$0 $1"]
    assert performed("$(ar4sim-test-shout '$0 $1')") == ["$0 $1"]
    assert performed("a_$(ar4sim-test-shout b)_c_$(ar4sim-test-shout d)") == ["a_", "B", "_c_", "D"]


def test_arguments_nest_quote_and_escape() -> None:
    context = context_with(where="x y", DEFAULT="dflt")
    # nested calls in a bare argument, and text after the call kept as is
    assert performed("$(var a/$(ar4sim-test-shout b) fallback) 10)", context) == [
        "fallback",
        " 10)",
    ]
    # a quoted argument holds spaces and calls
    assert performed("$(ar4sim-test-shout 'some $(var where)')", context) == ["SOME X Y"]
    # inside double quotes, a nested call's argument keeps its single quotes
    assert performed("$(ar4sim-test-shout \"a_$(ar4sim-test-shout 'b')\")", context) == ["A_'B'"]
    # and inside single quotes, double quotes are ordinary characters
    assert performed("$(ar4sim-test-shout '$(var DEFAULT)_\"q\"')", context) == ['DFLT_"Q"']
    # a backslash makes the next character literal, in arguments and in text
    assert performed(r"$(ar4sim-test-shout a/\$\(b\\\)) c\$(d)", context) == [r"A/$(B\)", " c$(d)"]
    assert replace_escaped_characters(r"a\$\(b\\") == "a$(b\\"
    # an empty quoted argument is one empty text
    assert performed("$(var nothing '')", context) == [""]


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("$(var x", "'$(var' is never closed"),
        ("$(ar4sim-test-shout 'a)", "quote ' is never closed"),
        ("$(var.x)", "needs a space before its arguments"),
        ("$( var x)", "must be followed by a substitution name"),
        ("$(ar4sim-test-shout f(x))", "'(' in an argument must be quoted"),
        ("$(ar4sim-test-shout a b)", "takes one argument"),
        ("$(ar4sim-test-nope x)", "unknown substitution '$(ar4sim-test-nope)'"),
    ],
)
def test_grammar_errors_say_what_is_wrong(text: str, message: str) -> None:
    with pytest.raises(InvalidFrontendLaunchFileError, match=re.escape(message)):
        parse_substitution(text, "f.xml:3")
    with pytest.raises(InvalidFrontendLaunchFileError, match="^f.xml:3: "):
        parse_substitution(text, "f.xml:3")


def test_parse_if_substitutions_keeps_plain_values() -> None:
    assert parse_if_substitutions(1) == 1 and parse_if_substitutions("asd") == "asd"
    (shout,) = parse_if_substitutions("$(ar4sim-test-shout a)")
    assert isinstance(shout, Shout)
    assert len(parse_if_substitutions("[$(ar4sim-test-shout a), $(ar4sim-test-shout b)]")) == 5
    mixed = parse_if_substitutions(["$(ar4sim-test-shout a)", "b"])
    assert isinstance(mixed[0][0], Shout) and mixed[1] == "b"
    with pytest.raises(ValueError, match="non-uniform list"):
        parse_if_substitutions(["$(ar4sim-test-shout a)", 1, 1.0])


# -- extensions, launch_xml / launch_yaml, description sources ------------------------------------
class RefusingEntryPoint:
    name = "refuses"

    def load(self) -> None:
        raise ValueError("will not load")


def test_broken_extensions_and_parsers_warn(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(Parser, "extensions_loaded", False)
    monkeypatch.setattr(Parser, "frontend_parsers", None)
    groups = {
        "launch.frontend.launch_extension": [RefusingEntryPoint()],
        "launch.frontend.parser": [RefusingEntryPoint()],
    }
    with patch("importlib.metadata.entry_points", return_value=groups):
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            Parser.load_launch_extensions()
            Parser.load_parser_implementations()
    said = [str(w.message) for w in caught]
    assert any("Failed to load the launch extension: refuses" in s for s in said)
    assert any("Failed to load the parser extension: refuses" in s for s in said)
    assert Parser.get_available_extensions() == ["xml", "yaml"]  # the built-in ones remain


def test_launch_xml_and_launch_yaml_packages(run_launch: Runner, tmp_path: Path) -> None:
    from ar4sim.launch.compat_aliases import ros_launch_aliases

    (tmp_path / "a.launch.xml").write_text('<launch><log message="from xml"/></launch>')
    (tmp_path / "b.launch.yaml").write_text("launch:\n- log: {message: from yaml}\n")
    with ros_launch_aliases():
        import launch_xml
        import launch_yaml
        from launch.actions import IncludeLaunchDescription
        from launch_xml.launch_description_sources import XMLLaunchDescriptionSource
        from launch_yaml.launch_description_sources import YAMLLaunchDescriptionSource

        root, parser = launch_xml.Parser.load(io.StringIO("<launch/>"))
        assert isinstance(root, launch_xml.Entity) and isinstance(parser, launch_xml.Parser)
        with pytest.raises(InvalidFrontendLaunchFileError, match="one mapping"):
            launch_yaml.Parser.load(io.StringIO("<launch/>"))
        includes = [
            IncludeLaunchDescription(XMLLaunchDescriptionSource(str(tmp_path / "a.launch.xml"))),
            IncludeLaunchDescription(YAMLLaunchDescriptionSource(str(tmp_path / "b.launch.yaml"))),
        ]
    code, out = run_launch(*includes)
    assert code == 0, out
    assert "from xml" in out and "from yaml" in out


def test_any_launch_file_by_content_when_the_name_does_not_say(
    run_launch: Runner, tmp_path: Path
) -> None:
    from ar4sim.launch.launch_description_sources import (
        get_launch_description_from_any_launch_file,
    )

    odd = tmp_path / "arm.launcher"
    odd.write_text("launch:\n- log: {message: read as yaml}\n")
    code, out = run_launch(*get_launch_description_from_any_launch_file(str(odd)).entities)
    assert code == 0 and "read as yaml" in out, out
    odd.write_text("neither <xml> nor: [yaml\n")
    with pytest.raises(InvalidLaunchFileError) as info:
        get_launch_description_from_any_launch_file(os.fspath(odd))
    assert "known extensions: " in str(info.value) and ".launch.xml" in str(info.value)
    # what the front-ends said comes first, then the Python loader
    assert isinstance(info.value.__cause__, InvalidFrontendLaunchFileError)
    assert "not well-formed XML" in str(info.value)
    assert "Python" in str(info.value).splitlines()[-1]


def test_reset_keeps_only_the_kept_configurations(run_launch: Runner) -> None:
    root, parser = Parser.load(
        io.StringIO(
            "launch:\n- let: {name: a, value: A}\n- let: {name: b, value: B}\n"
            "- reset:\n    keep:\n    - {name: b, value: $(var b)2}\n"
            "- log: {message: 'a=$(var a gone) b=$(var b)'}\n"
        )
    )
    code, out = run_launch(*parser.parse_description(root).entities)
    assert code == 0, out
    assert "a=gone b=B2" in out
