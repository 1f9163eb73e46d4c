"""Connector letters, the female/male rule and ports."""

import pickle

import pytest

from conro.core import ports
from conro.model import connectors
from conro.model.connectors import Port, parse_port
from conro.model.errors import ConfigurationError


def test_letters_follow_core_numbering():
    assert connectors.LETTERS == ("b", "l", "r", "f")
    assert [connectors.letter(c) for c in ports.CONNECTORS] == ["b", "l", "r", "f"]
    assert connectors.FEMALE_LETTER == "b"
    assert connectors.MALE_LETTERS == ("l", "r", "f")


def test_female_male_rule():
    assert not connectors.is_male_letter("b")
    assert all(connectors.is_male_letter(c) for c in "lrf")


@pytest.mark.parametrize("bad", ["x", "B", "", "bl", 3, None])
def test_unknown_connector_letter_is_named(bad):
    with pytest.raises(ConfigurationError, match="unknown connector"):
        connectors.check_letter(bad)


def test_port():
    p = Port("m1", "f")
    assert (p.module, p.connector, p.index, p.is_male) == ("m1", "f", ports.F, True)
    assert str(p) == "m1.f" and repr(p) == "Port('m1.f')"
    assert not Port("m2", "b").is_male
    assert parse_port("m1.f") == p
    assert hash(p) == hash(Port("m1", "f"))


def test_a_port_is_a_named_tuple_that_checks_and_pickles():
    p = Port("m1", "f")
    assert p._fields == ("module", "connector") and p._asdict() == {
        "module": "m1",
        "connector": "f",
    }
    assert sorted([Port("m2", "b"), p, Port("m1", "b")]) == [Port("m1", "b"), p, Port("m2", "b")]
    assert pickle.loads(pickle.dumps(p)) == p
    with pytest.raises(ConfigurationError, match="unknown connector"):
        Port("m1", "x")


@pytest.mark.parametrize(
    "bad, named",
    [("m1", "'m1'"), ("m1.x", "'x'"), ("a.b.c", "'a.b.c'"), (".f", "''"), (7, "7")],
)
def test_bad_port_is_refused_naming_it(bad, named):
    with pytest.raises(ConfigurationError) as e:
        parse_port(bad)
    assert named in str(e.value)
