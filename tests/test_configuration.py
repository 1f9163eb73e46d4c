"""Configuration: explicit input, every refusal of the rules, components, helpers."""

import pytest

import conro
from conro import Configuration, ConfigurationError, configuration
from conro.model.links import Link


def explicit(modules, links=()):
    return configuration({"modules": list(modules), "links": list(links)})


def test_explicit_configuration_is_canonical_and_sorted():
    c = explicit(["c", "a", "b"], ["b.b-a.f", "b.f-c.b"])
    assert c.modules == ["a", "b", "c"]
    assert c.links == ["a.f-b.b", "b.f-c.b"]
    assert c.components() == [["a", "b", "c"]]
    assert configuration({"modules": ["x"]}).links == []


def test_errors_are_value_errors_and_exported():
    assert issubclass(ConfigurationError, ValueError)
    assert conro.ConfigurationError is ConfigurationError
    assert conro.configuration is configuration and conro.Configuration is Configuration


@pytest.mark.parametrize(
    "modules, links, reason, named",
    [
        (["a", "b"], ["a.f-b.l"], "two male connectors", "'a.f-b.l'"),
        (["a", "b"], ["a.b-b.b"], "two female connectors", "'a.b-b.b'"),
        (["a"], ["a.f-a.b"], "to itself", "'a.f-a.b'"),
        (["a", "b", "c"], ["a.f-b.b", "a.f-c.b"], "connector a.f is used by two links", "a.f-c.b"),
        (["a", "b", "c"], ["a.f-c.b", "b.l-c.b"], "connector c.b is used by two links", "b.l-c.b"),
        (["a", "b"], ["a.f-b.b", "b.b-a.f"], "given twice", "'b.b-a.f'"),
        (["a", "b"], ["a.f-z.b"], "unknown module", "'z'"),
        (["a", "b"], ["z.l-b.b"], "unknown module", "'z'"),
        (["a", "b"], ["a.x-b.b"], "unknown connector", "'x'"),
        (["a", "b", "a"], [], "duplicate module name", "'a'"),
        (["a", ""], [], "invalid module name", "''"),
        (["a", "b.c"], [], "invalid module name", "'b.c'"),
        (["a", "b-c"], [], "invalid module name", "'b-c'"),
        (["a", "b c"], [], "invalid module name", "'b c'"),
        (["a", 3], [], "invalid module name", "3"),
        (["a", "b"], ["a.f b.b"], "malformed", "'a.f b.b'"),
    ],
)
def test_invalid_configurations_are_refused_naming_the_item(modules, links, reason, named):
    with pytest.raises(ConfigurationError, match=reason) as e:
        explicit(modules, links)
    assert named in str(e.value)


@pytest.mark.parametrize(
    "spec, named",
    [
        ({"modules": ["a"], "lnks": []}, "'lnks'"),
        ({"links": []}, "'modules'"),
        ({"modules": "abc"}, "'abc'"),
        ({"modules": ["a"], "links": "a.f-b.b"}, "'a.f-b.b'"),
        (42, "42"),
        (None, "None"),
    ],
)
def test_malformed_specs(spec, named):
    with pytest.raises(ConfigurationError) as e:
        configuration(spec)
    assert named in str(e.value)


def test_components_are_sorted_lists_of_sorted_names():
    c = explicit(["z", "y", "b", "a", "q"], ["z.f-a.b", "y.l-b.b"])
    assert c.components() == [["a", "z"], ["b", "y"], ["q"]]
    assert c.component_of("y") == ["b", "y"]


def test_neighbours_and_connector_queries():
    q = configuration("quadruped")
    assert q.neighbours("s1") == {"l": ("L1", "b"), "r": ("R1", "b"), "f": ("s2", "b")}
    assert q.neighbours("s2") == {"b": ("s1", "f"), "l": ("L2", "b"), "r": ("R2", "b")}
    assert q.neighbours("L1") == {"b": ("s1", "l")}
    assert q.link_at("s2", "b") == Link("s1", "f", "s2")
    assert q.link_at("L1", "f") is None
    assert q.free_connectors("s1") == ["b"]
    assert q.free_connectors("L2") == ["l", "r", "f"]
    assert q.has_link("s2.b-s1.f") and not q.has_link("s2.f-s1.b")
    assert [str(x) for x in q.link_objects()] == q.links
    assert len(q) == 6 and q.link_count == 5 and "s1" in q and "x" not in q
    for call in (lambda: q.neighbours("x"), lambda: q.link_at("x", "b")):
        with pytest.raises(ConfigurationError, match="unknown module 'x'"):
            call()
    with pytest.raises(ConfigurationError, match="unknown connector 'q'"):
        q.link_at("s1", "q")


def test_derived_configurations_leave_the_original_alone():
    q = configuration("quadruped")
    split = q.without_link("s2.b-s1.f")
    assert split.components() == [["L1", "R1", "s1"], ["L2", "R2", "s2"]]
    assert q.components() == [q.modules]
    assert split.with_link("s1.f-s2.b") == q
    assert split.link_at("s1", "f") is None and q.link_at("s1", "f") is not None

    grown = q.with_module("X1", ["s2.f-X1.b"])
    assert grown.neighbours("X1") == {"b": ("s2", "f")} and "X1" not in q
    assert grown.without_module("X1") == q

    no_s1 = q.without_module("s1")
    assert no_s1.modules == ["L1", "L2", "R1", "R2", "s2"]
    assert no_s1.links == ["s2.l-L2.b", "s2.r-R2.b"]
    assert no_s1.neighbours("s2") == {"l": ("L2", "b"), "r": ("R2", "b")}
    assert no_s1.link_count == 2


def test_removing_a_module_of_a_two_loop():
    c = configuration("loop:2").without_module("m1")
    assert c.modules == ["m2"] and c.links == [] and c.free_connectors("m2") == list("blrf")


@pytest.mark.parametrize(
    "change, reason, named",
    [
        (lambda q: q.with_link("s1.f-L1.b"), "used by two links", "s1.f"),
        (lambda q: q.with_link("s2.b-L1.l"), "used by two links", "s2.b"),
        (lambda q: q.with_link("L1.f-Z.b"), "unknown module", "'Z'"),
        (lambda q: q.with_link("L1.f-L2.f"), "two male", "'L1.f-L2.f'"),
        (lambda q: q.without_link("L1.f-L2.b"), "not in the configuration", "'L1.f-L2.b'"),
        (lambda q: q.with_module("s1"), "duplicate module name", "'s1'"),
        (lambda q: q.with_module("a.b"), "invalid module name", "'a.b'"),
        (lambda q: q.with_module("X", ["L1.f-L2.b"]), "does not join", "'L1.f-L2.b'"),
        (lambda q: q.with_module("X", ["X.f-Y.b"]), "unknown module", "'Y'"),
        (lambda q: q.with_module("X", ["s1.f-X.b"]), "used by two links", "s1.f"),
        (lambda q: q.without_module("nope"), "unknown module", "'nope'"),
    ],
)
def test_derived_configurations_are_validated(change, reason, named):
    q = configuration("quadruped")
    with pytest.raises(ConfigurationError, match=reason) as e:
        change(q)
    assert named in str(e.value)
    assert q == configuration("quadruped")


def test_value_behaviour():
    a = explicit(["a", "b"], ["a.f-b.b"])
    b = explicit(["b", "a"], ["b.b-a.f"])
    assert a == b and hash(a) == hash(b) and len({a, b}) == 1
    assert a != explicit(["a", "b"])
    assert configuration(a) is a
    assert a.to_dict() == {"modules": ["a", "b"], "links": ["a.f-b.b"]}
    assert configuration(a.to_dict()) == a
    assert "a.f-b.b" in repr(a)
    a.modules.append("zzz")  # callers get copies
    assert a.modules == ["a", "b"]


def test_links_sort_as_text_not_as_tuples():
    # '!' sorts before '.', so the text order differs from the (module, ...) order.
    c = explicit(["a", "a!", "x", "y"], ["a.f-x.b", "a!.f-y.b"])
    assert c.links == sorted(c.links) == ["a!.f-y.b", "a.f-x.b"]
    assert [str(x) for x in c.link_objects()] == c.links
