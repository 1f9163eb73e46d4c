"""The link notation: parsing, canonical form, and every refusal naming the link."""

import pickle

import pytest

from conro.model.errors import ConfigurationError
from conro.model.links import Link, link_text, parse_link


def test_canonical_form_is_male_end_first_whatever_the_order():
    for text in ("m1.f-m2.b", "m2.b-m1.f"):
        link = parse_link(text)
        assert str(link) == "m1.f-m2.b"
        assert (link.male_module, link.male_connector, link.female_module) == ("m1", "f", "m2")
    assert parse_link("a.l-b.b") != parse_link("a.r-b.b")
    assert link_text("x.b-y.r") == "y.r-x.b"


def test_link_is_a_small_immutable_value():
    link = parse_link("s1.l-L1.b")
    assert isinstance(link, tuple) and not hasattr(link, "__dict__")
    assert link == Link("s1", "l", "L1") and hash(link) == hash(Link("s1", "l", "L1"))
    assert str(link.male) == "s1.l" and str(link.female) == "L1.b"
    assert link.male_index == 1 and link.modules == ("s1", "L1")
    assert link.end_at("s1") == "l" and link.end_at("L1") == "b"
    with pytest.raises(ConfigurationError, match="'zz'"):
        link.end_at("zz")
    assert repr(link) == "Link('s1.l-L1.b')"
    assert parse_link(link) is link
    assert link._fields == ("male_module", "male_connector", "female_module")
    assert pickle.loads(pickle.dumps(link)) == link


@pytest.mark.parametrize(
    "text, reason",
    [
        ("a.f-b.l", "two male connectors"),
        ("a.l-b.r", "two male connectors"),
        ("a.b-b.b", "two female connectors"),
        ("a.f-a.b", "to itself"),
        ("a.b-a.r", "to itself"),
        ("a.x-b.b", "unknown connector 'x'"),
        ("a.f-b.q", "unknown connector 'q'"),
        ("a.F-b.b", "unknown connector 'F'"),
        ("a.f", "malformed"),
        ("a.f-b.b-c.b", "malformed"),
        ("af-b.b", "malformed"),
        ("a.f.g-b.b", "malformed"),
        ("", "malformed"),
        ("a b.f-c.b", "invalid module name"),
        (".f-c.b", "invalid module name"),
    ],
)
def test_bad_links_are_refused_naming_the_text(text, reason):
    with pytest.raises(ConfigurationError, match=reason) as e:
        parse_link(text)
    assert repr(text) in str(e.value)


def test_non_string_link():
    with pytest.raises(ConfigurationError, match="42"):
        parse_link(42)


@pytest.mark.parametrize(
    "args, reason",
    [
        (("a", "b", "c"), "not a male connector"),
        (("a", "f", "a"), "to itself"),
        (("a.x", "f", "b"), "invalid module name"),
    ],
)
def test_link_constructor_validates(args, reason):
    with pytest.raises(ConfigurationError, match=reason):
        Link(*args)
