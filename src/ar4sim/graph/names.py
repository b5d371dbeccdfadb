"""Names in the node graph: validation, expansion and remapping, with the rules of rcl and rmw.

A user writes a name (`chatter`, `~/status`, `/clock`, `{node}/cmd`); a node expands it against its
own name and namespace into a fully qualified name, then applies the first matching remap rule.
"""

from __future__ import annotations

import enum
import re
from collections.abc import Iterable, Mapping
from dataclasses import dataclass

from ar4sim.graph.errors import GraphError

#: Longest node name rmw accepts.
NODE_NAME_MAX_LENGTH = 255
#: Longest fully qualified topic name rmw accepts (255 less 8 characters kept for prefixes).
TOPIC_NAME_MAX_LENGTH = 255 - 8
#: Longest namespace rmw accepts.
NAMESPACE_MAX_LENGTH = TOPIC_NAME_MAX_LENGTH - 2

_SUBSTITUTION_NODE = "{node}"
_SUBSTITUTIONS_NAMESPACE = ("{ns}", "{namespace}")


class InvalidNameError(GraphError):
    """A name, namespace or remap rule breaks a ROS naming rule.

    Attributes: ``name`` (the offending text), ``kind`` (``node name``, ``namespace``, ``topic
    name``, ``remap rule`` ...), ``rule`` (the rule it breaks, in rcl's words), ``index`` (the
    character where it goes wrong) and ``where`` (who asked, e.g. the node or the argument).
    """

    def __init__(self, name: str, kind: str, rule: str, index: int, where: str = "") -> None:
        self.name = name
        self.kind = kind
        self.rule = rule
        self.index = index
        self.where = where
        place = f" in {where}" if where else ""
        super().__init__(f"invalid {kind} '{name}'{place}: {rule} (at index {index})")


def _is_alnum(char: str) -> bool:
    # rcutils_isalnum_no_locale: ASCII letters and digits only, whatever the locale says.
    return char.isascii() and char.isalnum()


def _full_name_problem(name: str, what: str) -> tuple[str, int] | None:
    """Return (rule, index) for the first rmw full-name rule ``name`` breaks, None when valid."""
    if not name:
        return f"{what} must not be empty", 0
    if name[0] != "/":
        return f"{what} must be absolute, it must lead with a '/'", 0
    if name[-1] == "/":
        if what == "namespace":
            return "namespace must not end with a '/', unless only a '/'", len(name) - 1
        return f"{what} must not end with a '/'", len(name) - 1
    for index, char in enumerate(name):
        if not (_is_alnum(char) or char in "_/"):
            return (
                f"{what} must not contain characters other than alphanumerics, '_', or '/'",
                index,
            )
    for index in range(len(name) - 1):
        if name[index] == "/":
            if name[index + 1] == "/":
                return f"{what} must not contain repeated '/'", index + 1
            if name[index + 1].isdigit():
                if what == "namespace":
                    return "namespace must not have a token that starts with a number", index + 1
                return f"{what} must not have a token that starts with a number", index + 1
    limit = NAMESPACE_MAX_LENGTH if what == "namespace" else TOPIC_NAME_MAX_LENGTH
    if len(name) > limit:
        return f"{what} length should not exceed '{limit}'", limit - 1
    return None


def node_name_problem(name: str) -> tuple[str, int] | None:
    """Return (rule, index) for the first rmw node-name rule ``name`` breaks, None when valid."""
    if not name:
        return "node name must not be empty", 0
    for index, char in enumerate(name):
        if not (_is_alnum(char) or char == "_"):
            return "node name must not contain characters other than alphanumerics or '_'", index
    if name[0].isdigit():
        return "node name must not start with a number", 0
    if len(name) > NODE_NAME_MAX_LENGTH:
        return f"node name length should not exceed '{NODE_NAME_MAX_LENGTH}'", (
            NODE_NAME_MAX_LENGTH - 1
        )
    return None


def namespace_problem(namespace: str) -> tuple[str, int] | None:
    """Return (rule, index) for the first rmw namespace rule broken, None when valid."""
    if namespace == "/":
        return None
    return _full_name_problem(namespace, "namespace")


def full_topic_name_problem(name: str, kind: str = "topic") -> tuple[str, int] | None:
    """Return (rule, index) for the first rule a fully qualified name breaks, None when valid."""
    return _full_name_problem(name, f"{kind} name")


def topic_name_problem(name: str) -> tuple[str, int] | None:
    """Return (rule, index) for the first rcl rule a name as written breaks, None when valid.

    This is the check before expansion: `~` and `{substitutions}` are still allowed here.
    """
    if not name:
        return "topic name must not be empty string", 0
    if name[0].isdigit():
        return "topic name token must not start with a number", 0
    if name[-1] == "/":
        return "topic name must not end with a forward slash", len(name) - 1
    in_braces = False
    brace_index = 0
    for index, char in enumerate(name):
        if _is_alnum(char):
            if char.isdigit() and in_braces and index == brace_index + 1:
                return "substitution name must not start with a number", index
        elif char == "_":
            continue
        elif char == "/":
            if in_braces:
                return (
                    "substitution name must not contain characters other than alphanumerics "
                    "or '_'",
                    index,
                )
        elif char == "~":
            if index != 0:
                return "topic name must not have tilde '~' unless it is the first character", index
        elif char == "{":
            if in_braces:
                return (
                    "substitution name must not contain characters other than alphanumerics "
                    "or '_'",
                    index,
                )
            in_braces = True
            brace_index = index
        elif char == "}":
            if not in_braces:
                return "topic name must not have unmatched (unbalanced) curly braces '{}'", index
            in_braces = False
        elif in_braces:
            return (
                "substitution name must not contain characters other than alphanumerics or '_'",
                index,
            )
        else:
            return (
                "topic name must not contain characters other than alphanumerics, '_', '~', "
                "'{', or '}'",
                index,
            )
    if in_braces:
        return "topic name must not have unmatched (unbalanced) curly braces '{}'", brace_index
    for index in range(len(name) - 1):
        if name[index] == "/" and name[index + 1].isdigit():
            return "topic name token must not start with a number", index + 1
        if index == 1 and name[0] == "~" and name[1] != "/":
            return (
                "topic name must not have a tilde '~' that is not followed by a forward slash "
                "'/'",
                1,
            )
    if len(name) == 2 and name[0] == "~" and name[1] != "/":
        return (
            "topic name must not have a tilde '~' that is not followed by a forward slash '/'",
            1,
        )
    return None


def _raise_if(problem: tuple[str, int] | None, name: str, kind: str, where: str) -> None:
    if problem is not None:
        raise InvalidNameError(name, kind, problem[0], problem[1], where)


def validate_node_name(name: str, where: str = "") -> str:
    """Return ``name`` when it is a valid node name; raise InvalidNameError otherwise."""
    _raise_if(node_name_problem(name), name, "node name", where)
    return name


def validate_namespace(namespace: str, where: str = "") -> str:
    """Return ``namespace`` when it is a valid absolute namespace; raise InvalidNameError."""
    _raise_if(namespace_problem(namespace), namespace, "namespace", where)
    return namespace


def validate_topic_name(name: str, where: str = "") -> str:
    """Return ``name`` when it is a valid name as written (before expansion); raise otherwise."""
    _raise_if(topic_name_problem(name), name, "topic name", where)
    return name


def validate_full_topic_name(name: str, where: str = "", kind: str = "topic") -> str:
    """Return ``name`` when it is a valid fully qualified topic (or service) name; raise."""
    _raise_if(full_topic_name_problem(name, kind), name, f"{kind} name", where)
    return name


def normalize_namespace(namespace: str, where: str = "") -> str:
    """Return the namespace rcl makes of ``namespace``: '' is '/', a relative one gains a '/'."""
    if not namespace:
        return "/"
    absolute = namespace if namespace.startswith("/") else "/" + namespace
    return validate_namespace(absolute, where)


def fully_qualified_node_name(namespace: str, name: str) -> str:
    """Return the fully qualified name of node ``name`` in ``namespace`` (e.g. '/left/rsp')."""
    namespace = namespace or "/"
    if namespace.endswith("/"):
        return namespace + name
    return f"{namespace}/{name}"


def expand_topic_name(
    name: str,
    node_name: str,
    namespace: str,
    substitutions: Mapping[str, str] | None = None,
    where: str = "",
) -> str:
    """Return ``name`` expanded for a node: relative names join the namespace, `~` is the node.

    `{node}` becomes the node name, `{ns}` and `{namespace}` the namespace, other `{key}` come
    from ``substitutions``. The result is not checked as a full name (see ``resolve_name``).
    """
    validate_topic_name(name, where)
    validate_node_name(node_name, where)
    validate_namespace(namespace, where)
    has_substitution = "{" in name
    if name.startswith("/") and not has_substitution:
        return name
    output = name
    if name.startswith("~"):
        output = fully_qualified_node_name(namespace, node_name) + name[1:]
    if has_substitution:
        extra = substitutions or {}

        def substitute(match: re.Match[str]) -> str:
            token = match.group(0)
            if token == _SUBSTITUTION_NODE:
                return node_name
            if token in _SUBSTITUTIONS_NAMESPACE:
                return namespace
            key = match.group(1)
            if key in extra:
                return extra[key]
            raise InvalidNameError(
                name,
                "topic name",
                f"unknown substitution: {token} (known: {{node}}, {{ns}}, {{namespace}}"
                + "".join(f", {{{k}}}" for k in sorted(extra))
                + ")",
                match.start(),
                where,
            )

        output = re.sub(r"\{([^}]*)\}", substitute, output)
    if not output.startswith("/"):
        output = namespace + output if namespace == "/" else f"{namespace}/{output}"
    return output


class RemapKind(enum.Flag):
    """What a remap rule renames: topics, services, the node name or the node's namespace."""

    TOPIC = enum.auto()
    SERVICE = enum.auto()
    NODE_NAME = enum.auto()
    NAMESPACE = enum.auto()


class Lexeme(enum.Enum):
    """The lexemes of rcl's remap and parameter rule grammar."""

    NONE = "invalid text"
    EOF = "end of rule"
    TILDE_SLASH = "'~/'"
    URL_SERVICE = "'rosservice://'"
    URL_TOPIC = "'rostopic://'"
    COLON = "':'"
    NODE = "'__node'"
    NS = "'__ns'"
    SEPARATOR = "':='"
    BACKREFERENCE = "a backreference"
    TOKEN = "a name token"
    FORWARD_SLASH = "'/'"
    WILD_ONE = "'*'"
    WILD_MULTI = "'**'"
    DOT = "'.'"


@dataclass(frozen=True)
class Token:
    """One lexeme of a rule with its text and its position in the rule."""

    kind: Lexeme
    text: str
    start: int


# Order matters: longer fixed lexemes first. A token is letters, digits and single underscores,
# never a leading digit; a double underscore only starts `__node`, `__name` or `__ns`.
_FIXED_LEXEMES: tuple[tuple[str, Lexeme], ...] = (
    ("rosservice://", Lexeme.URL_SERVICE),
    ("rostopic://", Lexeme.URL_TOPIC),
    ("__node", Lexeme.NODE),
    ("__name", Lexeme.NODE),
    ("__ns", Lexeme.NS),
    ("~/", Lexeme.TILDE_SLASH),
    (":=", Lexeme.SEPARATOR),
    (":", Lexeme.COLON),
    ("**", Lexeme.WILD_MULTI),
    ("*", Lexeme.WILD_ONE),
    ("/", Lexeme.FORWARD_SLASH),
    (".", Lexeme.DOT),
)
_TOKEN_RE = re.compile(r"(?:[A-Za-z]|_(?!_))(?:[A-Za-z0-9]|_(?!_))*")
_BACKREFERENCE_RE = re.compile(r"\\[1-9]")


def lex_rule(text: str, stop_after_separator: bool = False) -> list[Token]:
    """Split a remap or parameter rule into lexemes, ending with EOF (or NONE where text is bad).

    With ``stop_after_separator`` the text after the first ':=' is one TOKEN-less tail: the lexer
    stops there, because a parameter rule's value is YAML, not names.
    """
    tokens: list[Token] = []
    position = 0
    while position < len(text):
        if stop_after_separator and tokens and tokens[-1].kind is Lexeme.SEPARATOR:
            return tokens
        for literal, kind in _FIXED_LEXEMES:
            if text.startswith(literal, position):
                tokens.append(Token(kind, literal, position))
                position += len(literal)
                break
        else:
            match = _TOKEN_RE.match(text, position) or _BACKREFERENCE_RE.match(text, position)
            if match is None:
                tokens.append(Token(Lexeme.NONE, text[position:], position))
                return tokens
            kind = Lexeme.TOKEN if match.re is _TOKEN_RE else Lexeme.BACKREFERENCE
            tokens.append(Token(kind, match.group(0), position))
            position = match.end()
    tokens.append(Token(Lexeme.EOF, "", len(text)))
    return tokens


_REMAP_FORMS = (
    "valid forms: 'from:=to', 'node:from:=to', 'rostopic://from:=to', "
    "'rosservice://from:=to', '__node:=new_name', '__ns:=/new/namespace'"
)


class _RuleReader:
    """A cursor over the lexemes of one rule that reports what it expected where."""

    def __init__(self, text: str, kind: str, forms: str) -> None:
        self.text = text
        self.kind = kind
        self.forms = forms
        self.tokens = lex_rule(text)
        self.position = 0

    def peek(self, ahead: int = 0) -> Token:
        index = min(self.position + ahead, len(self.tokens) - 1)
        return self.tokens[index]

    def take(self) -> Token:
        token = self.peek()
        self.position = min(self.position + 1, len(self.tokens) - 1)
        return token

    def fail(self, expected: str, token: Token | None = None) -> InvalidNameError:
        token = token or self.peek()
        if token.kind is Lexeme.EOF:
            found = "the end of the rule"
        elif token.kind is Lexeme.NONE:
            found = f"'{token.text}' (not a name token; tokens are letters, digits and single "
            found += "underscores, not starting with a digit)"
        else:
            found = f"{token.kind.value} '{token.text}'"
        return InvalidNameError(
            self.text, self.kind, f"expected {expected}, found {found}; {self.forms}", token.start
        )

    def expect(self, kind: Lexeme, expected: str) -> Token:
        if self.peek().kind is not kind:
            raise self.fail(expected)
        return self.take()


def _read_name(reader: _RuleReader, end: Lexeme, what: str, wildcard_ok: bool = False) -> str:
    """Read `[~/|/]token(/token)*` up to ``end`` and return its text."""
    start = reader.peek().start
    if reader.peek().kind in (Lexeme.TILDE_SLASH, Lexeme.FORWARD_SLASH):
        reader.take()
    while True:
        token = reader.peek()
        if token.kind in (Lexeme.WILD_ONE, Lexeme.WILD_MULTI):
            raise InvalidNameError(
                reader.text,
                reader.kind,
                f"wildcard '{token.text}' is not implemented in remap rules",
                token.start,
            )
        if token.kind is Lexeme.BACKREFERENCE:
            raise InvalidNameError(
                reader.text,
                reader.kind,
                f"backreference '{token.text}' is not implemented in remap rules",
                token.start,
            )
        reader.expect(Lexeme.TOKEN, f"a name token in the {what}")
        if reader.peek().kind is end:
            return reader.text[start : reader.peek().start]
        reader.expect(Lexeme.FORWARD_SLASH, f"'/' or {end.value} after a token in the {what}")


@dataclass(frozen=True)
class RemapRule:
    """One remap rule: ``[node:]from:=to``, ``[node:]__node:=name`` or ``[node:]__ns:=/ns``.

    ``match`` is the name as written (None for node-name and namespace rules), ``replacement``
    the new name, ``node_name`` the node the rule is limited to (None: every node).
    """

    kind: RemapKind
    match: str | None
    replacement: str
    node_name: str | None = None
    text: str = ""

    @classmethod
    def parse(cls, text: str) -> RemapRule:
        """Return the rule that ``text`` spells, or raise InvalidNameError saying what is wrong."""
        reader = _RuleReader(text, "remap rule", _REMAP_FORMS)
        node_name: str | None = None
        if reader.peek().kind is Lexeme.TOKEN and reader.peek(1).kind is Lexeme.COLON:
            node_name = reader.take().text
            reader.take()
        first = reader.peek()
        if first.kind is Lexeme.NODE:
            reader.take()
            reader.expect(Lexeme.SEPARATOR, "':=' after '__node'")
            replacement = reader.expect(Lexeme.TOKEN, "a node name after '__node:='").text
            reader.expect(Lexeme.EOF, "the end of the rule after the new node name")
            _raise_if(node_name_problem(replacement), text, "remap rule", "")
            return cls(RemapKind.NODE_NAME, None, replacement, node_name, text)
        if first.kind is Lexeme.NS:
            reader.take()
            reader.expect(Lexeme.SEPARATOR, "':=' after '__ns'")
            start = reader.expect(Lexeme.FORWARD_SLASH, "a fully qualified namespace ('/...')")
            while reader.peek().kind is Lexeme.TOKEN:
                reader.take()
                if reader.peek().kind is not Lexeme.FORWARD_SLASH:
                    break
                reader.take()
            reader.expect(Lexeme.EOF, "the end of a fully qualified namespace")
            namespace = text[start.start :]
            if len(namespace) > 1 and namespace.endswith("/"):
                namespace = namespace[:-1]
            problem = namespace_problem(namespace)
            if problem is not None:
                raise InvalidNameError(text, "remap rule", problem[0], start.start + problem[1])
            return cls(RemapKind.NAMESPACE, None, namespace, node_name, text)
        kind = RemapKind.TOPIC | RemapKind.SERVICE
        if first.kind is Lexeme.URL_TOPIC:
            kind = RemapKind.TOPIC
            reader.take()
        elif first.kind is Lexeme.URL_SERVICE:
            kind = RemapKind.SERVICE
            reader.take()
        match = _read_name(reader, Lexeme.SEPARATOR, "name to match")
        reader.take()
        replacement = _read_name(reader, Lexeme.EOF, "replacement name")
        return cls(kind, match, replacement, node_name, text)

    def applies_to(self, node_name: str) -> bool:
        """Return whether this rule may apply to node ``node_name`` (its prefix, if any, agrees)."""
        return self.node_name is None or self.node_name == node_name

    def __str__(self) -> str:
        return self.text or f"{self.match}:={self.replacement}"


def _first_match(
    rules: Iterable[RemapRule],
    kinds: RemapKind,
    name: str | None,
    node_name: str,
    namespace: str,
) -> RemapRule | None:
    for rule in rules:
        if not (rule.kind & kinds) or not rule.applies_to(node_name):
            continue
        if rule.kind & (RemapKind.TOPIC | RemapKind.SERVICE):
            assert rule.match is not None
            try:
                expanded = expand_topic_name(rule.match, node_name, namespace)
            except InvalidNameError:
                # rcl skips a rule whose match cannot expand for this node and tries the next.
                continue
            if expanded != name:
                continue
        return rule
    return None


def remap_name(
    fq_name: str,
    rules: Iterable[RemapRule],
    node_name: str,
    namespace: str,
    service: bool = False,
) -> str:
    """Return the fully qualified topic (or service) name after the first matching rule.

    Rules are tried in order; the match side is expanded for this node before comparing, a rule
    with a node prefix only applies to that node. Put a node's own rules before global ones.
    """
    kind = RemapKind.SERVICE if service else RemapKind.TOPIC
    rule = _first_match(rules, kind, fq_name, node_name, namespace)
    if rule is None:
        return fq_name
    return expand_topic_name(rule.replacement, node_name, namespace, where=f"remap rule '{rule}'")


def remap_node_name(node_name: str, rules: Iterable[RemapRule]) -> str:
    """Return the node name after the first `__node:=` rule that applies to ``node_name``."""
    rule = _first_match(rules, RemapKind.NODE_NAME, None, node_name, "/")
    return node_name if rule is None else rule.replacement


def remap_namespace(namespace: str, node_name: str, rules: Iterable[RemapRule]) -> str:
    """Return the namespace after the first `__ns:=` rule for node ``node_name`` (remapped name)."""
    rule = _first_match(rules, RemapKind.NAMESPACE, None, node_name, "/")
    return namespace if rule is None else rule.replacement


def resolve_name(
    name: str,
    node_name: str,
    namespace: str,
    rules: Iterable[RemapRule] = (),
    service: bool = False,
    only_expand: bool = False,
    where: str = "",
) -> str:
    """Return the fully qualified name a node uses for ``name``: expand, remap, then validate."""
    kind = "service" if service else "topic"
    expanded = expand_topic_name(name, node_name, namespace, where=where)
    if only_expand:
        return validate_full_topic_name(expanded, where, kind)
    resolved = remap_name(expanded, rules, node_name, namespace, service)
    return validate_full_topic_name(resolved, where, kind)
