"""LazyMapping: every key known at once, each value made once, on first use."""

from __future__ import annotations

import pickle

import pytest

from ar4sim.msgs.lazy import LazyMapping

from .threads import at_once


def _upper(key: str) -> str:
    return key.upper()


def test_values_are_made_on_first_read_only() -> None:
    made: list[str] = []

    def make(key: str) -> str:
        made.append(key)
        return key.upper()

    mapping = LazyMapping(["a", "b", "c"], make)
    assert len(mapping) == 3 and list(mapping) == ["a", "b", "c"] and "b" in mapping
    assert made == []
    assert mapping["b"] == "B" and mapping["b"] == "B"
    assert made == ["b"] and mapping.made() == {"b"}
    assert mapping.get("nope") is None and "nope" not in mapping
    with pytest.raises(KeyError):
        mapping["nope"]
    assert dict(mapping) == {"a": "A", "b": "B", "c": "C"}
    assert made == ["b", "a", "c"]


def test_set_and_delete_behave_as_a_dict() -> None:
    mapping = LazyMapping(["a"], _upper)
    mapping["z"] = "set"
    assert mapping["z"] == "set" and list(mapping) == ["a", "z"]
    del mapping["a"]
    assert "a" not in mapping and len(mapping) == 1


def test_one_value_however_many_threads_ask() -> None:
    mapping = LazyMapping(["k"], lambda key: object())
    seen = at_once(8, lambda: mapping["k"])
    assert len(seen) == 8 and all(value is seen[0] for value in seen)


def test_it_pickles_its_keys_and_maker_not_its_values() -> None:
    mapping = LazyMapping(["a", "b"], _upper)
    assert mapping["a"] == "A"
    back = pickle.loads(pickle.dumps(mapping))
    assert list(back) == ["a", "b"] and back.made() == frozenset()
    assert back["b"] == "B"
