"""The shared name -> object tables: add, replace, refuse unnamed or wrong items, name what exists."""

from types import SimpleNamespace

import pytest

from mrtanav.utils.registry import lookup, register


def test_register_replace_and_lookup():
    table = {}
    a, b = SimpleNamespace(name="a", v=1), SimpleNamespace(name="a", v=2)
    assert register(table, a, True, "register_x", "a named X") is a
    register(table, b, True, "register_x", "a named X")  # same name: replaced
    assert table == {"a": b} and lookup(table, "a", "x").v == 2
    with pytest.raises(ValueError, match=r"^unknown x 'z'; registered: \['a'\]$"):
        lookup(table, "z", "x")


@pytest.mark.parametrize("item,valid",
                         [(SimpleNamespace(name=""), True), (SimpleNamespace(name="a"), False), (3, True)])
def test_register_refuses(item, valid):
    with pytest.raises(ValueError, match=r"^register_x needs a named X, got "):
        register({}, item, valid, "register_x", "a named X")
