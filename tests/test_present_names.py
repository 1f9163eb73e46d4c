"""Module names as a person reads them (present/names.py)."""

from hypothesis import given
from hypothesis import strategies as st

from conro.present.names import module_list, natural, natural_key

NAMES = st.lists(st.from_regex(r"[a-z]{1,2}[0-9]{0,3}", fullmatch=True), max_size=30)


def test_numbers_inside_names_sort_by_value():
    assert natural(["m10", "m2", "s1", "m1", "L3"]) == ["L3", "m1", "m2", "m10", "s1"]


def test_a_short_list_is_given_whole_and_a_long_one_by_its_ends():
    assert module_list(["m3", "m1", "m2"]) == "m1 m2 m3"
    assert module_list([f"m{k}" for k in range(20, 0, -1)]) == "m1 … m20 (20)"


@given(NAMES)
def test_the_ends_of_a_long_list_are_those_of_the_sorted_list(names):
    # module_list finds them in one pass; sorting (stable) is the definition
    if len(names) > 3:
        ends = sorted(names, key=natural_key)
        assert module_list(names, most=3) == f"{ends[0]} … {ends[-1]} ({len(names)})"
    else:
        assert module_list(names, most=3) == " ".join(natural(names))
