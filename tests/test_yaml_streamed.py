"""safe_load builds its data from libyaml's events one at a time (rules/yaml_errors.py):
the data must be exactly what PyYAML's own loader builds, and what that path does not
cover must be left to the loader."""

import datetime

import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

from conro.rules.yaml_errors import _FAST, _streamed, _Unusual, safe_load

pytestmark = pytest.mark.skipif(_FAST is None, reason="PyYAML without libyaml")

PLAIN = """
name: tree
seed: 1
robot:
  modules: [m1, m2, m3]
  links:
  - m1.f-m2.b
  - m2.l-m3.b
until: 10
loss: 0.25
flag: yes
none: null
when: 2001-12-14
tagged: !!str 12
number: !!int "12"
quoted: "12"
empty: {}
nothing: []
nested: [[1, 2.5e3], {a: ~, b: [true, .inf]}]
1: an int key
"""


def test_a_plain_document_is_the_loaders_data_to_the_type():
    got, want = _streamed(PLAIN), yaml.load(PLAIN, Loader=_FAST)
    assert got == want and repr(got) == repr(want)
    assert got["when"] == datetime.date(2001, 12, 14) and got["tagged"] == "12"
    assert got["number"] == 12 and got["flag"] is True and got["none"] is None
    assert got[1] == "an int key"


@pytest.mark.parametrize(
    "text",
    [
        "a: &x [1, 2]\nb: *x\n",  # an anchor and its alias
        "base: &b {x: 1}\nmore:\n  <<: *b\n  y: 2\n",  # a merge key
        "s: !!set {a, b}\n",  # a tag beyond scalars, lists and maps
        "? [1, 2]\n: unhashable\n",  # a list as a key
        "a: 1\n---\nb: 2\n",  # two documents
    ],
)
def test_what_the_stream_does_not_cover_is_left_to_the_loader(text):
    with pytest.raises(_Unusual):
        _streamed(text)
    try:
        want = yaml.safe_load(text)
    except yaml.YAMLError as e:  # the loader's own error, word for word
        with pytest.raises(type(e)) as got:
            safe_load(text)
        assert str(got.value) == str(e)
    else:
        assert safe_load(text) == want


def test_an_empty_text_and_a_bad_one_are_read_as_before():
    assert safe_load("") is None and safe_load("# a comment\n") is None
    with pytest.raises(yaml.YAMLError) as got:
        safe_load("a: [1, 2\nb: 3\n")
    with pytest.raises(yaml.YAMLError) as want:
        yaml.safe_load("a: [1, 2\nb: 3\n")
    assert str(got.value) == str(want.value)


scalars = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(),
    st.floats(allow_nan=False),
    st.text(max_size=8),
)
documents = st.recursive(
    scalars,
    lambda inner: st.one_of(
        st.lists(inner, max_size=4),
        st.dictionaries(st.one_of(st.text(max_size=6), st.integers()), inner, max_size=4),
    ),
    max_leaves=20,
)


@settings(max_examples=150, deadline=None)
@given(documents, st.booleans())
def test_random_documents_are_the_loaders_data(doc, flow):
    text = yaml.safe_dump(doc, default_flow_style=flow, allow_unicode=True)
    got, want = _streamed(text), yaml.load(text, Loader=_FAST)
    assert repr(got) == repr(want)
