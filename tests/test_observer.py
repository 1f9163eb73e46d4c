"""The observer keeps its records by column (sim/observer.py): what comes out is what went in."""

from hypothesis import given
from hypothesis import strategies as st

from conro.sim.observer import Observer

KINDS = ("topology", "behaviour", "agreed", "boot", "dock")
NOTE = st.tuples(
    st.floats(0, 1e6, allow_nan=False),
    st.integers(0, 5000),
    st.sampled_from(KINDS),
    st.tuples(st.integers(0, 15), st.integers(0, 15)),
)


def _detail(what, pair):
    return (pair[0], 0.25 * pair[1], 0.0) if what == "behaviour" else pair


@given(st.lists(NOTE, max_size=3000), st.sets(st.sampled_from(KINDS)))
def test_the_kept_records_come_out_as_noted_in_order(notes, kept):
    obs = Observer(notes=kept)
    want, starts = [], {}
    for t, i, what, pair in notes:
        detail = _detail(what, pair)
        obs.note(t, i, what, detail)
        if what in kept:
            want.append((t, i, what, detail))
        if what == "behaviour":
            starts[i] = (t + detail[2], detail[0])
    assert obs.records == want and obs.kept() == len(want)  # (batches of 1024 moved to arrays)
    for i in range(5002):
        assert obs.started(i) == starts.get(i, (None, None))
    assert obs.counts == {k: sum(n[2] == k for n in notes) for k in {n[2] for n in notes}}


def test_topology_notes_share_one_tuple_per_pair_of_masks():
    obs = Observer()
    obs.note(0.0, 0, "topology", (0, 9))
    obs.note(0.1, 1, "topology", (0, 9))
    (_, _, _, a), (_, _, _, b) = obs.records
    assert a == (0, 9) and a is b


def test_behaviour_notes_of_one_text_share_one_tuple_and_equal_ones_that_print_apart_do_not():
    obs = Observer()
    # (made at run time: equal tuple literals in one function are one constant object)
    details = [
        tuple(d)
        for d in (
            [1, 0.5, 0.0],
            [1, 0.5, 0.0],
            [1, 0.5, -0.0],
            [True, 0.5, 0.0],
            [1, 0.5, 0],
            [1, 0.0, 0.5],
            [1, -0.0, 0.5],
        )
    ]
    assert details[0] is not details[1]
    for i, d in enumerate(details):
        obs.note(0.1 * i, i, "behaviour", d)
    got = [r[3] for r in obs.records]
    assert [repr(d) for d in got] == [repr(d) for d in details]  # each prints as noted
    assert got[0] is got[1] and len({id(d) for d in got}) == 6
    # nbytes counts a shared detail once: the second record adds only its columns' share
    one = Observer()
    one.note(0.0, 0, "behaviour", (1, 0.5, 0.0))
    two = Observer()
    two.note(0.0, 0, "behaviour", (1, 0.5, 0.0))
    two.note(0.1, 1, "behaviour", (1, 0.5, 0.0))
    assert two.nbytes() - one.nbytes() < 64


def test_behaviour_texts_kept_for_sharing_are_bounded(monkeypatch):
    from conro.sim import observer

    monkeypatch.setattr(observer, "_SHARED_MAX", 1)
    obs = Observer()
    for i, d in enumerate([[1, 0.5, 0.0], [2, 0.5, 0.0], [2, 0.5, 0.0], [1, 0.5, 0.0]]):
        obs.note(0.1 * i, i, "behaviour", tuple(d))  # (four objects)
    got = [r[3] for r in obs.records]
    assert len(obs._shared) == 1
    assert got[3] is got[0] and got[2] is not got[1]  # only the first text is kept
