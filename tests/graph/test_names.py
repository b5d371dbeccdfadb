"""Names: rmw/rcl validation rules and messages, expansion, remap rule parsing and matching."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ar4sim.graph.errors import GraphError
from ar4sim.graph.names import (
    InvalidNameError,
    RemapKind,
    RemapRule,
    expand_topic_name,
    fully_qualified_node_name,
    normalize_namespace,
    remap_name,
    remap_namespace,
    remap_node_name,
    resolve_name,
    validate_full_topic_name,
    validate_namespace,
    validate_node_name,
    validate_topic_name,
)


@pytest.mark.parametrize("name", ["talker", "_private", "robot_state_publisher", "a1", "A"])
def test_valid_node_names(name: str) -> None:
    assert validate_node_name(name) == name


@pytest.mark.parametrize(
    ("name", "rule", "index"),
    [
        ("", "node name must not be empty", 0),
        ("my-node", "must not contain characters other than alphanumerics or '_'", 2),
        ("ns/node", "must not contain characters other than alphanumerics or '_'", 2),
        ("1node", "node name must not start with a number", 0),
        ("n" * 256, "node name length should not exceed '255'", 254),
    ],
)
def test_invalid_node_names(name: str, rule: str, index: int) -> None:
    with pytest.raises(InvalidNameError) as caught:
        validate_node_name(name, where="Node('x')")
    assert rule in str(caught.value)
    assert caught.value.index == index
    assert caught.value.kind == "node name"
    assert "in Node('x')" in str(caught.value)
    assert isinstance(caught.value, GraphError)


@pytest.mark.parametrize("namespace", ["/", "/left", "/a/b_c", "/_x/y1"])
def test_valid_namespaces(namespace: str) -> None:
    assert validate_namespace(namespace) == namespace


@pytest.mark.parametrize(
    ("namespace", "rule"),
    [
        ("", "namespace must not be empty"),
        ("left", "namespace must be absolute, it must lead with a '/'"),
        ("/left/", "namespace must not end with a '/', unless only a '/'"),
        ("/a//b", "namespace must not contain repeated '/'"),
        ("/a/1b", "namespace must not have a token that starts with a number"),
        ("/a-b", "namespace must not contain characters other than alphanumerics, '_', or '/'"),
        ("/" + "a" * 246, "namespace length should not exceed '245'"),
    ],
)
def test_invalid_namespaces(namespace: str, rule: str) -> None:
    with pytest.raises(InvalidNameError, match=rule.replace("(", r"\(").replace(")", r"\)")):
        validate_namespace(namespace)


def test_normalize_namespace_like_rcl_node_init() -> None:
    assert normalize_namespace("") == "/"
    assert normalize_namespace("left") == "/left"
    assert normalize_namespace("/right/arm") == "/right/arm"
    with pytest.raises(InvalidNameError, match="repeated"):
        normalize_namespace("a//b")


@pytest.mark.parametrize(
    "name", ["chatter", "~/status", "{node}/cmd", "/abs/x", "~", "a/b_c", "{ns}/x", "_hidden"]
)
def test_valid_names_as_written(name: str) -> None:
    assert validate_topic_name(name) == name


@pytest.mark.parametrize(
    ("name", "rule", "index"),
    [
        ("", "must not be empty string", 0),
        ("1abc", "topic name token must not start with a number", 0),
        ("a/2b", "topic name token must not start with a number", 2),
        ("chatter/", "must not end with a forward slash", 7),
        ("a~b", "must not have tilde '~' unless it is the first character", 1),
        ("~abc", "tilde '~' that is not followed by a forward slash", 1),
        ("a-b", "characters other than alphanumerics, '_', '~', '{', or '}'", 1),
        ("{node", "unmatched (unbalanced) curly braces", 0),
        ("node}", "unmatched (unbalanced) curly braces", 4),
        ("{1x}", "substitution name must not start with a number", 1),
        ("{a/b}", "substitution name must not contain characters other than", 2),
    ],
)
def test_invalid_names_as_written(name: str, rule: str, index: int) -> None:
    with pytest.raises(InvalidNameError) as caught:
        validate_topic_name(name)
    assert rule in caught.value.rule
    assert caught.value.index == index


@pytest.mark.parametrize(
    ("name", "rule"),
    [
        ("/a//b", "topic name must not contain repeated '/'"),
        ("/a/", "topic name must not end with a '/'"),
        ("rel", "topic name must be absolute"),
        ("/a/~b", "characters other than alphanumerics, '_', or '/'"),
        ("/" + "t" * 247, "topic name length should not exceed '247'"),
    ],
)
def test_full_topic_name_rules(name: str, rule: str) -> None:
    with pytest.raises(InvalidNameError) as caught:
        validate_full_topic_name(name)
    assert rule in caught.value.rule


def test_full_service_name_says_service() -> None:
    with pytest.raises(InvalidNameError, match="invalid service name '/a//b'"):
        validate_full_topic_name("/a//b", kind="service")


@pytest.mark.parametrize(
    ("name", "node", "namespace", "expanded"),
    [
        ("chatter", "talker", "/", "/chatter"),
        ("chatter", "talker", "/left", "/left/chatter"),
        ("/clock", "talker", "/left", "/clock"),
        ("~", "talker", "/left", "/left/talker"),
        ("~/status", "talker", "/", "/talker/status"),
        ("~/status", "controller_manager", "/left", "/left/controller_manager/status"),
        ("{node}/cmd", "talker", "/left", "/left/talker/cmd"),
        ("{ns}/cmd", "talker", "/left", "/left/cmd"),
        ("{namespace}/cmd", "talker", "/left", "/left/cmd"),
        ("/{node}", "talker", "/left", "/talker"),
        ("joint_trajectory_controller/joint_trajectory", "jtc", "/right",
         "/right/joint_trajectory_controller/joint_trajectory"),
    ],
)
def test_expand_topic_name(name: str, node: str, namespace: str, expanded: str) -> None:
    assert expand_topic_name(name, node, namespace) == expanded


def test_expand_root_namespace_substitution_gives_double_slash_that_resolve_refuses() -> None:
    assert expand_topic_name("{ns}/x", "n", "/") == "//x"
    with pytest.raises(InvalidNameError, match="repeated '/'"):
        resolve_name("{ns}/x", "n", "/")


def test_expand_custom_and_unknown_substitution() -> None:
    assert expand_topic_name("{robot}/x", "n", "/", {"robot": "ar4"}) == "/ar4/x"
    with pytest.raises(InvalidNameError) as caught:
        expand_topic_name("{robot}/x", "n", "/", where="create_publisher")
    assert "unknown substitution: {robot}" in str(caught.value)
    assert "{node}, {ns}, {namespace}" in str(caught.value)
    assert "create_publisher" in str(caught.value)


def test_expand_checks_node_name_and_namespace() -> None:
    with pytest.raises(InvalidNameError, match="node name must not start with a number"):
        expand_topic_name("x", "1n", "/")
    with pytest.raises(InvalidNameError, match="namespace must be absolute"):
        expand_topic_name("x", "n", "left")


def test_fully_qualified_node_name() -> None:
    assert fully_qualified_node_name("/", "talker") == "/talker"
    assert fully_qualified_node_name("", "talker") == "/talker"
    assert fully_qualified_node_name("/left", "robot_state_publisher") == (
        "/left/robot_state_publisher"
    )


def test_parse_remap_rules() -> None:
    rule = RemapRule.parse("chatter:=/left/chatter")
    assert (rule.kind, rule.match, rule.replacement, rule.node_name) == (
        RemapKind.TOPIC | RemapKind.SERVICE, "chatter", "/left/chatter", None
    )
    rule = RemapRule.parse("talker:~/status:=state")
    assert (rule.node_name, rule.match, rule.replacement) == ("talker", "~/status", "state")
    assert RemapRule.parse("rostopic://a:=b").kind is RemapKind.TOPIC
    assert RemapRule.parse("rosservice://a:=b").kind is RemapKind.SERVICE
    assert RemapRule.parse("__node:=rsp").kind is RemapKind.NODE_NAME
    assert RemapRule.parse("__name:=rsp").replacement == "rsp"
    ns = RemapRule.parse("talker:__ns:=/left/arm")
    assert (ns.kind, ns.replacement, ns.node_name) == (RemapKind.NAMESPACE, "/left/arm", "talker")
    assert RemapRule.parse("__ns:=/").replacement == "/"


@pytest.mark.parametrize(
    ("text", "says", "index"),
    [
        ("chatter", "expected '/' or ':=' after a token in the name to match, found the end", 7),
        ("1a:=b", "expected a name token in the name to match", 0),
        ("a:=", "expected a name token in the replacement name, found the end", 3),
        ("a:=b c", "not a name token", 4),
        ("*:=b", "wildcard '*' is not implemented", 0),
        ("a/**:=b", "wildcard '**' is not implemented", 2),
        ("a:=\\1", "backreference '\\1' is not implemented", 3),
        ("__node:=a/b", "expected the end of the rule after the new node name", 9),
        ("__ns:=left", "expected a fully qualified namespace", 6),
        ("__ns:=/a/1", "not a name token", 9),
        ("a:=~", "not a name token", 3),
    ],
)
def test_malformed_remap_rules(text: str, says: str, index: int) -> None:
    with pytest.raises(InvalidNameError) as caught:
        RemapRule.parse(text)
    assert says in str(caught.value)
    assert caught.value.index == index
    assert caught.value.kind == "remap rule"
    assert f"'{text}'" in str(caught.value)


def test_remap_matches_the_expanded_name_and_first_rule_wins() -> None:
    rules = [RemapRule.parse("chatter:=first"), RemapRule.parse("/left/chatter:=second")]
    assert remap_name("/left/chatter", rules, "talker", "/left") == "/left/first"
    assert remap_name("/right/chatter", rules, "talker", "/right") == "/right/first"
    assert remap_name("/left/other", rules, "talker", "/left") == "/left/other"


def test_remap_relative_match_only_matches_in_the_node_namespace() -> None:
    rules = [RemapRule.parse("chatter:=/news")]
    assert remap_name("/chatter", rules, "talker", "/left") == "/chatter"
    assert remap_name("/left/chatter", rules, "talker", "/left") == "/news"


def test_remap_tilde_rule_expands_for_the_node() -> None:
    rules = [RemapRule.parse("~/status:=/status_all")]
    assert remap_name("/left/cm/status", rules, "cm", "/left") == "/status_all"
    assert remap_name("/left/cm/status", rules, "other", "/left") == "/left/cm/status"


def test_node_prefixed_rule_applies_only_to_that_node() -> None:
    rules = [RemapRule.parse("listener:chatter:=heard"), RemapRule.parse("chatter:=all")]
    assert remap_name("/chatter", rules, "listener", "/") == "/heard"
    assert remap_name("/chatter", rules, "talker", "/") == "/all"


def test_topic_and_service_rules_are_kept_apart() -> None:
    rules = [RemapRule.parse("rosservice://x:=srv_only"), RemapRule.parse("rostopic://x:=t")]
    assert remap_name("/x", rules, "n", "/", service=True) == "/srv_only"
    assert remap_name("/x", rules, "n", "/") == "/t"


def test_node_name_and_namespace_rules() -> None:
    rules = [
        RemapRule.parse("other:__node:=not_me"),
        RemapRule.parse("talker:__node:=speaker"),
        RemapRule.parse("__node:=fallback"),
        RemapRule.parse("speaker:__ns:=/left"),
        RemapRule.parse("__ns:=/right"),
    ]
    assert remap_node_name("talker", rules) == "speaker"
    assert remap_node_name("listener", rules) == "fallback"
    # The namespace rule sees the node's new name, as rcl_node_init passes it.
    assert remap_namespace("/", "speaker", rules) == "/left"
    assert remap_namespace("/", "fallback", rules) == "/right"
    assert remap_namespace("/", "x", []) == "/"


def test_resolve_name_expands_remaps_and_validates() -> None:
    rules = [RemapRule.parse("joint_states:=/left/joint_states_raw")]
    assert resolve_name("joint_states", "jsb", "/left", rules) == "/left/joint_states_raw"
    assert resolve_name("joint_states", "jsb", "/left", rules, only_expand=True) == (
        "/left/joint_states"
    )
    with pytest.raises(InvalidNameError, match="invalid topic name 'bad name'"):
        resolve_name("bad name", "jsb", "/left")


TOKENS = st.from_regex(r"[a-z][a-z0-9]{0,6}(_[a-z0-9]{1,4})?", fullmatch=True)


@settings(max_examples=60, deadline=None)
@given(
    parts=st.lists(TOKENS, min_size=1, max_size=4),
    ns_parts=st.lists(TOKENS, max_size=3),
    node=TOKENS,
)
def test_relative_names_join_the_namespace_and_stay_valid(
    parts: list[str], ns_parts: list[str], node: str
) -> None:
    namespace = "/" + "/".join(ns_parts)
    name = "/".join(parts)
    resolved = resolve_name(name, node, namespace)
    assert resolved == (namespace.rstrip("/") + "/" + name)
    assert validate_full_topic_name(resolved) == resolved
    rule = RemapRule.parse(f"{node}:{name}:=/elsewhere/{parts[-1]}")
    assert remap_name(resolved, [rule], node, namespace) == f"/elsewhere/{parts[-1]}"
