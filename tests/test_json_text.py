"""json_text.chunks writes json.dumps(obj, indent=2)'s text, byte for byte, on any value a
result may hold (and on values it never holds: tuples, numbers as keys, NaN)."""

import json
import math
from unittest.mock import patch

from hypothesis import given, settings
from hypothesis import strategies as st

from conro.scenario import json_text
from conro.scenario.json_text import chunks

TEXT = st.text(alphabet=st.characters(codec="utf-8"), max_size=6)
SCALAR = st.one_of(st.none(), st.booleans(), st.integers(), st.floats(allow_nan=True), TEXT)
KEY = st.one_of(TEXT, st.integers(), st.booleans(), st.none(), st.floats(allow_nan=False))
VALUE = st.recursive(
    SCALAR,
    lambda inner: st.one_of(
        st.lists(inner, max_size=5),
        st.lists(TEXT, max_size=5),  # the long lists' shape: strings only
        st.dictionaries(TEXT, TEXT, max_size=5),  # {name: behaviour}
        st.dictionaries(TEXT, inner, max_size=5),
        st.dictionaries(KEY, inner, max_size=3),
        st.tuples(inner, inner),
    ),
    max_leaves=30,
)


@settings(max_examples=500, deadline=None)
@given(VALUE)
def test_the_pieces_are_json_dumps_with_an_indent_of_two(value):
    assert "".join(chunks(value)) == json.dumps(value, indent=2)


def test_a_result_shaped_value():
    value = {
        "scenario": "tree",
        "seed": 1,
        "until": 10.0,
        "messages": {"total": 3, "by_kind": {"EXPLORE": 1}},
        "epochs": [
            {
                "start": 0.0,
                "end": 10.0,
                "links": ["m1.f-m2.b", "m2.l-m3.b"],
                "components": [
                    {
                        "modules": ["m1", "m2", "m3"],
                        "task": None,
                        "behaviors": {"m1": "head", "m2": None, "m3": "tail"},
                        "converged_at": math.pi,
                        "messages": 0,
                    }
                ],
            }
        ],
        "expect": [],
    }
    assert "".join(chunks(value)) == json.dumps(value, indent=2)


@settings(max_examples=200, deadline=None)
@given(VALUE)
def test_the_same_text_when_long_lists_are_cut_into_many_slices(value):
    with patch.object(json_text, "_SLICE", 2):
        assert "".join(chunks(value)) == json.dumps(value, indent=2)


def test_lists_and_dicts_longer_than_a_slice():
    names = [f"m{i}" for i in range(5000)]
    value = {"modules": names, "behaviors": {n: "tail" for n in names}, "links": names[:2049]}
    assert "".join(chunks(value)) == json.dumps(value, indent=2)
