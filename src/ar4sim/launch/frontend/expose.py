"""Decorators that give an action a tag, or a substitution a `$(name)`, in XML and YAML files.

`expose_action(tag)` and `expose_substitution(name)` take a class with a `parse` classmethod
or a plain parse function. ROS 2 makes exposing a side effect of importing the module, and a
launch file may expose its own action and then include an XML file that uses the tag, so the
two tables below are process-wide, as upstream's are: they are the one place state is kept.
A parse method returns the built object, or (as upstream's do) a `(class, kwargs)` pair.
"""

from __future__ import annotations

import functools
import inspect
from collections.abc import Callable, Iterable
from typing import TYPE_CHECKING, Any

from ar4sim.launch.errors import LaunchError
from ar4sim.launch.frontend.errors import UnknownEntityError, entity_parse_error

if TYPE_CHECKING:
    from ar4sim.launch.frontend.entity import Entity
    from ar4sim.launch.frontend.parser import Parser
    from ar4sim.launch.launch_description_entity import LaunchDescriptionEntity
    from ar4sim.launch.substitution import Substitution

ParseMethod = Callable[..., Any]

action_parse_methods: dict[str, ParseMethod] = {}
substitution_parse_methods: dict[str, ParseMethod] = {}


def lookup(parse_methods_map: dict[str, ParseMethod], name: str) -> ParseMethod | None:
    """Return the parse method exposed as `name`; `a-b` and `a_b` name the same tag."""
    for candidate in (name, name.replace("-", "_"), name.replace("_", "-")):
        if candidate in parse_methods_map:
            return parse_methods_map[candidate]
    return None


def build(result: Any) -> Any:
    """Return what a parse method made: the object itself, or `cls(**kwargs)` for a pair."""
    if (
        isinstance(result, tuple)
        and len(result) == 2
        and isinstance(result[0], type)
        and isinstance(result[1], dict)
    ):
        cls, kwargs = result
        return cls(**kwargs)
    return result


def instantiate_action(entity: Entity, parser: Parser) -> LaunchDescriptionEntity:
    """Build the action for `entity` with the parse method exposed under its tag."""
    parse = lookup(action_parse_methods, entity.type_name)
    if parse is None:
        where = getattr(entity, "location", "<entity>")
        known = ", ".join(sorted(action_parse_methods))
        raise UnknownEntityError(
            f"{where}: unknown tag <{entity.type_name}> (Unrecognized entity of the type: "
            f"{entity.type_name}); known tags: {known}"
        )
    try:
        return build(parse(entity, parser))  # type: ignore[no-any-return]
    except LaunchError:
        raise  # the launch's own errors say where they are
    except Exception as exc:
        # A parse that trips over a value it did not check (a float compared with text) must
        # still say which element of which file did it, not leave a bare traceback.
        where = f"{getattr(entity, 'location', '<entity>')}: <{entity.type_name}>"
        wrapped = entity_parse_error(exc, where)
        if wrapped is None:
            raise
        raise wrapped from exc


def instantiate_substitution(type_name: str, args: Iterable[Any] | None = None) -> Substitution:
    """Build the substitution `$(type_name args…)` with the parse method exposed under it."""
    parse = lookup(substitution_parse_methods, type_name)
    if parse is None:
        known = ", ".join(sorted(substitution_parse_methods))
        raise UnknownEntityError(
            f"unknown substitution '$({type_name})' (Unknown substitution: {type_name}); "
            f"known: {known}"
        )
    return build(parse([] if args is None else list(args)))  # type: ignore[no-any-return]


def _origin(method: ParseMethod) -> str:
    """Return where a parse method was defined: module and qualified name of it or its class."""
    method = getattr(method, "__wrapped__", method)
    owner = getattr(method, "__self__", method)
    return f"{getattr(owner, '__module__', '?')}.{getattr(owner, '__qualname__', repr(owner))}"


def __expose_impl(  # noqa: N807 - upstream's name, which its tests import
    name: str, parse_methods_map: dict[str, ParseMethod], exposed_type: str
) -> Callable[[Any], Any]:
    """Return a decorator that stores the parse method of what it decorates under `name`.

    A class must have a `parse` classmethod; a function is the parse method itself. An action's
    parse is wrapped so that an attribute or child the parse did not read is an error.
    Exposing a second, different parse method under a taken name is a RuntimeError, unless it
    comes from the same module and name: a launch file run again defines its classes anew.
    """

    def expose_impl_decorator(exposed: Any) -> Any:
        found: ParseMethod | None = None
        if inspect.isclass(exposed):
            parse_method = getattr(exposed, "parse", None)
            if inspect.ismethod(parse_method):
                found = parse_method
            else:
                raise RuntimeError(
                    "Did not find a class method called 'parse' in the class being decorated."
                )
        elif inspect.isfunction(exposed):
            found = exposed
        if found is None:
            raise RuntimeError(
                f"Exposed {exposed_type} parser for {name} is not a callable or a class"
                " containing a parse method"
            )
        taken = parse_methods_map.get(name)
        if taken is not None and taken != found and getattr(taken, "__wrapped__", None) != found:
            if _origin(taken) != _origin(found):
                raise RuntimeError(
                    f"Two {exposed_type} parsing methods exposed with the same name: [{name}]."
                )
        if exposed_type == "action":
            parse = found

            @functools.wraps(parse)
            def checked(entity: Entity, parser: Parser) -> Any:
                result = parse(entity, parser)
                entity.assert_entity_completely_parsed()
                return result

            parse_methods_map[name] = checked
        else:
            parse_methods_map[name] = found
        return exposed

    return expose_impl_decorator


def expose_substitution(name: str) -> Callable[[Any], Any]:
    """Expose a substitution class (or parse function) as `$(name …)`."""
    return __expose_impl(name, substitution_parse_methods, "substitution")


def expose_action(name: str) -> Callable[[Any], Any]:
    """Expose an action class (or parse function) as the tag `name`."""
    return __expose_impl(name, action_parse_methods, "action")
