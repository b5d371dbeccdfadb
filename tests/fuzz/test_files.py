"""Parameter files and markup launch files under hostile edits: one clear error, never a crash.

`param_files` raises ParamFileError, the launch front-ends InvalidFrontendLaunchFileError (its
subclasses are also the built-in errors ROS 2 raises); either names the file and, where the
parser knows it, the line. The inputs are hypothesis text and mutations of the shipped files.
"""

from __future__ import annotations

import re
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Any

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ar4sim.graph.param_files import ParamFileError, load_params_file, parse_params_yaml
from ar4sim.launch.errors import InvalidFrontendLaunchFileError
from ar4sim.launch.frontend.parser import Parser
from ar4sim.launch.frontend.xml_loader import XmlParser, load_xml
from ar4sim.launch.frontend.yaml_loader import YamlParser, load_yaml

REPO = Path(__file__).resolve().parents[2]
SHARE = REPO / "src" / "ar4sim" / "share"
PARAM_FILES = [
    SHARE / "annin_ar4_driver" / "config" / "controllers.yaml",
    SHARE / "annin_ar4_moveit_config" / "config" / "controllers.yaml",
    SHARE / "annin_ar4_moveit_config" / "config" / "joint_limits.yaml",
]
XML_FILES = [
    SHARE / "annin_ar4_multi_arm" / "launch" / "gazebo.launch.xml",
    REPO / "docs" / "examples" / "launch_features" / "features.launch.xml",
]
YAML_FILES = [REPO / "docs" / "examples" / "launch_features" / "features.launch.yaml"]
PARAM_TEXTS = [p.read_text() for p in PARAM_FILES]
XML_TEXTS = [p.read_text() for p in XML_FILES]
YAML_TEXTS = [p.read_text() for p in YAML_FILES]

FUZZ = settings(max_examples=120, deadline=None, derandomize=True,
                suppress_health_check=[HealthCheck.too_slow])  # fmt: skip

# Pieces that markup, YAML and the substitution grammar give meaning to.
TOKENS = ["<", ">", "/>", "</", '"', "'", "$(", ")", "$(var", "$(var nope)", "$(eval", "&",
          "&amp;", "&#0;", "\n", ":", ": ", "- ", "[", "]", "{", "}", "!!str", "!!binary", "*a",
          "&a", "\t", "\x00", "\x07", "\ufeff", "é", "ros__parameters", "if=", "name=",
          "<node", "<arg", "<include", "<let", "<group", "value=", "default=", "1e999", "0x",
          "~", "null", "\\", "%", "/**", "? ", "---", "...", "#"]  # fmt: skip
ATTRS = ["name", "value", "default", "if", "unless", "pkg", "exec", "args", "output",
         "namespace", "file", "from", "to", "cmd", "respawn", "respawn_delay",
         "respawn_max_retries", "sigterm_timeout", "sigkill_timeout", "launch-prefix",
         "ros_args", "description", "emulate_tty", "shell", "message", "bogus", "name-sep",
         "value-sep", "type", "on_exit", "period"]  # fmt: skip
VALUES = ["", " ", "$(", "$(var", "$(var nope", "$(var a b c)", "$(eval)", "$(eval '1/0')",
          "$(find-pkg-share)", "$(find-pkg-share nope_pkg)", "$(env)", "$(unknown x)",
          "$(command)", "$(if)", "$(if a)", "$(not-equals a)", "$(anon)", "$(file-content)",
          "\\", "'", "true", "false", "maybe", "-1", "1e999", "nan", "screen", "both", "é",
          "x:=y", "//", "~/x", "1.5.5", "0x10", "shutdown", "a,b", "list_of_int"]  # fmt: skip
TAGS = ["node", "arg", "let", "include", "group", "param", "remap", "executable", "log",
        "set_env", "unset_env", "push_ros_namespace", "pop_ros_namespace", "set_parameter",
        "set_remap", "timer", "choice", "env", "bogus", "node_container", "composable_node",
        "launch", "shutdown", "keep", "set_parameters_from_file"]  # fmt: skip
_LOCATION = re.compile(r":(\d+):")


def _check_located(message: str, source: str, text: str) -> None:
    """Assert that an error message names `source` first and, if a line, one of `text`'s."""
    assert message.startswith(source), message
    match = _LOCATION.match(message[len(source) :])
    if match is not None:
        assert 1 <= int(match.group(1)) <= text.count("\n") + 2, message


@st.composite
def text_mutations(draw: st.DrawFn, texts: list[str]) -> str:
    """Return one of `texts` with a few spans deleted, duplicated, cut or tokens inserted."""
    chars = list(draw(st.sampled_from(texts)))
    for _ in range(draw(st.integers(1, 4))):
        at = draw(st.integers(0, len(chars)))
        how = draw(st.sampled_from(["delete", "insert", "text", "copy", "cut"]))
        if how == "delete":
            del chars[at : at + draw(st.integers(1, 30))]
        elif how == "insert":
            chars[at:at] = list(draw(st.sampled_from(TOKENS)))
        elif how == "text":
            chars[at:at] = list(draw(st.text(max_size=8)))
        elif how == "copy":
            start = draw(st.integers(0, len(chars)))
            chars[at:at] = chars[start : start + 40]
        else:
            chars = chars[:at]
    return "".join(chars)


@st.composite
def xml_mutations(draw: st.DrawFn) -> str:
    """Return a shipped launch XML, still well-formed, with elements and attributes spoilt."""
    text = draw(st.sampled_from(XML_TEXTS))
    root = ET.fromstring(text.split("?>", 1)[-1])
    elements = list(root.iter())
    for _ in range(draw(st.integers(1, 4))):
        element = draw(st.sampled_from(elements))
        how = draw(st.sampled_from(["set", "drop", "child", "rename", "text"]))
        if how == "set":
            element.set(draw(st.sampled_from(ATTRS)), draw(st.sampled_from(VALUES)))
        elif how == "drop" and element.attrib:
            del element.attrib[draw(st.sampled_from(sorted(element.attrib)))]
        elif how == "child":
            child = ET.SubElement(element, draw(st.sampled_from(TAGS)))
            for name in draw(st.lists(st.sampled_from(ATTRS), max_size=3)):
                child.set(name, draw(st.sampled_from(VALUES)))
        elif how == "rename":
            element.tag = draw(st.sampled_from(TAGS))
        else:
            element.text = draw(st.sampled_from(VALUES))
    return ET.tostring(root, encoding="unicode")


YAML_LEAVES = st.one_of(st.sampled_from(VALUES), st.integers(-5, 2**70), st.floats(),
                        st.booleans(), st.none(), st.text(max_size=6))  # fmt: skip
YAML_TREES = st.recursive(
    YAML_LEAVES,
    lambda inner: st.one_of(
        st.lists(inner, max_size=3),
        st.dictionaries(st.sampled_from(ATTRS + TAGS + ["ros__parameters", "/**", "a.b", ""]),
                        inner, max_size=3),  # fmt: skip
    ),
    max_leaves=8,
)


def _graft(tree: Any, draw: st.DrawFn) -> Any:
    """Return `tree` (a loaded YAML file) with subtrees replaced by hypothesis trees."""
    if isinstance(tree, dict) and tree:
        key = draw(st.sampled_from(sorted(tree, key=str)))
        if draw(st.booleans()):
            tree[key] = draw(YAML_TREES)
        else:
            tree[key] = _graft(tree[key], draw)
    elif isinstance(tree, list) and tree:
        i = draw(st.integers(0, len(tree) - 1))
        tree[i] = draw(YAML_TREES) if draw(st.booleans()) else _graft(tree[i], draw)
    else:
        return draw(YAML_TREES)
    return tree


@st.composite
def yaml_mutations(draw: st.DrawFn, texts: list[str]) -> str:
    """Return one of `texts`, loaded, with parts replaced by other YAML, written back."""
    tree = yaml.safe_load(draw(st.sampled_from(texts)))
    for _ in range(draw(st.integers(1, 3))):
        tree = _graft(tree, draw)
    return yaml.safe_dump(tree, allow_unicode=True)


# -- parameter files -----------------------------------------------------------------------


def _parse_params(text: str) -> None:
    try:
        parse_params_yaml(text, "bad.yaml")
    except ParamFileError as exc:
        assert exc.source == "bad.yaml" and exc.problem
        assert exc.line is None or 1 <= exc.line <= text.count("\n") + 2, exc
        _check_located(str(exc), "bad.yaml", text)


def test_the_shipped_parameter_files_parse() -> None:
    for path in PARAM_FILES:
        assert load_params_file(path), path


@FUZZ
@given(text=st.text(max_size=200))
def test_random_text_as_a_parameter_file(text: str) -> None:
    _parse_params(text)


@FUZZ
@given(text=text_mutations(PARAM_TEXTS))
def test_edited_parameter_files(text: str) -> None:
    _parse_params(text)


@FUZZ
@given(text=yaml_mutations(PARAM_TEXTS))
def test_restructured_parameter_files(text: str) -> None:
    _parse_params(text)


@pytest.mark.parametrize(
    ("text", "line", "problem"),
    [
        ("talker:\n  ros__parameters:\n    x: \x00\n", 3, "control character U+0000"),
        ("talker:\n  ros__parameters:\n    x: 1\n    y: \x07\n", 4, "control character U+0007"),
        ("talker:\n  ros__parameters:\n    x: [1, a]\n", 3, "sequence should be of same type"),
        ("talker:\n  ros__parameters:\n    x: &a 1\n    y: *a\n", 4, "aliases are not supported"),
        ("talker:\n  ros__parameters: [1]\n", 2, "must be a mapping"),
    ],
)
def test_parameter_file_errors_name_the_line(text: str, line: int, problem: str) -> None:
    with pytest.raises(ParamFileError) as caught:
        parse_params_yaml(text, "bad.yaml")
    assert caught.value.line == line and problem in caught.value.problem, caught.value


def test_a_parameter_file_that_is_not_utf8_names_the_line(tmp_path: Path) -> None:
    path = tmp_path / "latin1.yaml"
    path.write_bytes("talker:\n  ros__parameters:\n    name: 'Ünter'\n".encode("latin-1"))
    with pytest.raises(ParamFileError, match=r"latin1\.yaml:3: not UTF-8 text: byte 0xdc"):
        load_params_file(path)


# -- launch files --------------------------------------------------------------------------


def _parse_launch(text: str, source: str) -> None:
    try:
        if source.endswith(".xml"):
            XmlParser().parse_description(load_xml(text, source))
        else:
            YamlParser().parse_description(load_yaml(text, source))
    except InvalidFrontendLaunchFileError as exc:
        _check_located(str(exc), source, text)


def test_the_shipped_launch_files_parse() -> None:
    for text in XML_TEXTS:
        assert XmlParser().parse_description(load_xml(text, "ok.launch.xml")).entities
    for text in YAML_TEXTS:
        assert YamlParser().parse_description(load_yaml(text, "ok.launch.yaml")).entities


@FUZZ
@given(text=text_mutations(XML_TEXTS))
def test_edited_launch_xml(text: str) -> None:
    _parse_launch(text, "bad.launch.xml")


@FUZZ
@given(text=xml_mutations())
def test_spoilt_elements_of_launch_xml(text: str) -> None:
    _parse_launch(text, "bad.launch.xml")


@FUZZ
@given(text=text_mutations(YAML_TEXTS))
def test_edited_launch_yaml(text: str) -> None:
    _parse_launch(text, "bad.launch.yaml")


@FUZZ
@given(text=yaml_mutations(YAML_TEXTS))
def test_restructured_launch_yaml(text: str) -> None:
    _parse_launch(text, "bad.launch.yaml")


@FUZZ
@given(text=st.text(max_size=120))
def test_random_text_as_launch_files(text: str) -> None:
    _parse_launch(text, "bad.launch.xml")
    _parse_launch(text, "bad.launch.yaml")


def test_a_parse_that_trips_over_a_value_names_the_element() -> None:
    # execute_process compares the timeout with 0.0, but XML hands "false" over as text: the
    # front-end turns the TypeError into its own error, at the element, still a TypeError.
    text = '<launch>\n  <executable cmd="ls" sigterm_timeout="false"/>\n</launch>\n'
    with pytest.raises(InvalidFrontendLaunchFileError, match=r"^t\.launch\.xml:2: <executable>"):
        XmlParser().parse_description(load_xml(text, "t.launch.xml"))
    with pytest.raises(TypeError):
        XmlParser().parse_description(load_xml(text, "t.launch.xml"))


def test_a_launch_file_that_is_not_utf8_names_the_line(tmp_path: Path) -> None:
    path = tmp_path / "latin1.launch.xml"
    path.write_bytes('<launch>\n  <log message="Ünter"/>\n</launch>\n'.encode("latin-1"))
    with pytest.raises(InvalidFrontendLaunchFileError,
                       match=r"latin1\.launch\.xml:2: not UTF-8 text: byte 0xdc"):  # fmt: skip
        Parser.load(path)


def test_a_broken_file_gets_its_own_front_ends_error_alone(tmp_path: Path) -> None:
    path = tmp_path / "broken.launch.xml"
    path.write_text('<launch>\n  <node pkg="demo_nodes" exec="talker"\n</launch>\n')
    with pytest.raises(InvalidFrontendLaunchFileError) as caught:
        Parser.load(path)
    assert str(caught.value) == f"{path}:3: not well-formed XML: not well-formed (invalid token)"


BAD_LAUNCH_FILES = {
    "unknown_attribute.launch.xml": '<launch>\n  <node pkg="demo_nodes" exec="talker" '
                                    'bogus="1"/>\n</launch>\n',
    "not_well_formed.launch.xml": '<launch>\n  <node pkg="demo_nodes" exec="talker"\n</launch>\n',
    "not_utf8.launch.xml": b'<launch>\n  <log message="\xff"/>\n</launch>\n',
    "open_substitution.launch.xml": '<launch>\n  <log message="$(var nope"/>\n</launch>\n',
    "timeout_as_text.launch.xml": '<launch>\n  <executable cmd="ls" sigterm_timeout="no"/>\n'
                                  "</launch>\n",
    "unknown_tag.launch.yaml": "launch:\n  - nodes: {pkg: demo_nodes, exec: talker}\n",
}  # fmt: skip


def test_ar4sim_launch_prints_one_line_for_a_bad_file(tmp_path: Path) -> None:
    # All at once: each is a Python start-up, and they refuse the file before any graph.
    started = {}
    for name, content in BAD_LAUNCH_FILES.items():
        path = tmp_path / name
        if isinstance(content, bytes):
            path.write_bytes(content)
        else:
            path.write_text(content)
        started[name] = subprocess.Popen(
            [sys.executable, "-m", "ar4sim", "launch", str(path)],
            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
        )  # fmt: skip
    for name, process in started.items():
        out, _ = process.communicate(timeout=60)
        lines = [line for line in out.splitlines() if line.strip()]
        assert process.returncode != 0, (name, out)
        assert "Traceback" not in out, (name, out)
        assert len(lines) == 1, (name, out)
        assert re.match(rf"\[ERROR\] \[launch\]: {re.escape(str(tmp_path / name))}:\d+: ",
                        lines[0]), (name, out)  # fmt: skip
