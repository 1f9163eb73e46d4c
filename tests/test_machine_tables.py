"""Every row of the link's and probing's transition tables, driven: the machine is put in
the row's state, the row's event comes with inputs that meet (or miss) its guard, and the
connector must end in one of the row's next states.  Cells with no row are illegal: they
are counted and noted.  (The negotiation's table has its own driver file.)"""

import pytest

from conro.core import actions as A
from conro.core import link as L
from conro.core import probing as P
from conro.core.params import LinkParams
from conro.core.ports import F
from conro.core.wire import encode_frame
from test_link_machine import Owner

PARAMS = LinkParams()


def link_in(state):
    """A Link whose connector F is in `state`; returns (link, now)."""
    owner = Owner()
    link = L.Link(owner, PARAMS, (4, 5, 6, 7), owner.rng)
    now = 0.0
    if state == L.REQ:
        link.send(now, F, 9, b"x", [])
    elif state == L.ACKW:
        link.send(now, F, 9, b"x", [])
        link.on_line(now, F, 1, [])
    elif state == L.ANS:
        link.on_line(now, F, 1, [])
        link.on_line(now + 0.001, F, 0, [])  # (C): the sender's data is on its way
    elif state == L.BACKOFF:
        link.send(now, F, 9, b"x", [])
        link.on_line(now, F, 1, [])
        link.on_timer(now, F, link.words()[L.TOKEN + F], [])  # no acknowledgement: back off
    assert link.state(F) == state
    return link, now + 0.002


def fire_link(link, now, event, meet):
    """Fire `event` on connector F; `meet`: whether the inputs meet the cell's guard."""
    out = []
    if event == L.UP:
        link.on_line(now, F, 1, out)
    elif event == L.DOWN:  # the guard: after our last byte
        link.on_line(link.times()[L.FRAME_END + F] if meet else now, F, 0, out)
    elif event == L.FRAME:
        link.on_frame(now, F, encode_frame(9, 0, b"y", 1, 99), out)
    elif event == L.TIMER_DUE:  # the guard: a line held High, answered max_tries times
        link.set_field(L.LINE_IN + F, 1)
        link.set_field(L.RX_TRIES + F, PARAMS.max_tries - 1 if meet else 0)
        link.on_timer(now, F, link.words()[L.TOKEN + F], out)
    else:
        link.send(now, F, 9, b"z", out)
    return out


def _ids(rows, states, events):
    return [f"{states[r[0]]}-{events[r[1]]}-{r[-2]}" for r in rows]


@pytest.mark.parametrize(
    "row", L.TRANSITIONS, ids=_ids(L.TRANSITIONS, L.STATE_NAMES, L.EVENT_NAMES)
)
def test_every_link_row_leads_where_it_says(row):
    state, event, guard, action, after = row
    link, now = link_in(state)
    out = fire_link(link, now, event, meet=guard is not None)
    assert link.state(F) in after, (L.STATE_NAMES[link.state(F)], action)
    assert not [w for op, w, _ in out if op == A.NOTE and w == "illegal"]
    assert action in L.WHY


def test_a_link_event_without_a_row_is_counted_and_noted():
    link, now = link_in(L.IDLE)
    out = []
    link._fire(now, F, L.TIMER_DUE, out)  # an idle connector's timer: no row
    assert link.illegal == 1 and out == [(A.NOTE, "illegal", ("link", F, L.IDLE, L.TIMER_DUE))]
    assert link.state(F) == L.IDLE


def prober_in(state):
    pr = P.Prober(PARAMS)
    if state != P.INACTIVE:
        pr.topo = 1 << F
        pr.answered(0.0, F, [])  # evidence at 0 (not suspect yet: nothing else)
    if state == P.SUSPECT:
        pr.suspect = 1 << F
    assert pr.state(F) == state
    return pr


@pytest.mark.parametrize(
    "row", P.TRANSITIONS, ids=_ids(P.TRANSITIONS, P.STATE_NAMES, P.EVENT_NAMES)
)
def test_every_probing_row_leads_where_it_says(row):
    state, event, action, after = row
    pr = prober_in(state)
    out = []
    if event in (P.HEARD, P.SILENT):
        seen = (1 << F) if event == P.HEARD else 0
        ping, appeared, _, _ = pr.check(1.0, seen, out)
        assert bool(ping) == (action == "suspect") and bool(appeared) == (action == "appear")
    elif event == P.ANSWERED:
        pr.answered(1.0, F, out)
    elif event == P.GONE:
        assert pr.gone(1.0, F, out) == (state != P.INACTIVE)
    else:
        pr.swapped = 1 << F
        _, _, swapped, _ = pr.check(1.0, 1 << F, out)
        assert swapped == 1 << F
    assert pr.state(F) == after and out == []
    assert action in P.WHY


def test_a_probing_event_without_a_row_is_counted_and_noted():
    pr = prober_in(P.INACTIVE)
    out = []
    pr._step(1.0, F, P.RESIGNED, out)
    assert pr.illegal == 1 and out == [(A.NOTE, "illegal", ("probing", F, P.INACTIVE, P.RESIGNED))]


def test_only_a_suspect_connector_acts_on_an_answer_so_the_others_skip_the_table():
    # probing.answered() and received() test the SUSPECT bit before dispatching.
    acting = [row[0] for row in P.TRANSITIONS if row[1] == P.ANSWERED and row[2] != "nothing"]
    assert acting == [P.SUSPECT]


def test_the_dispatch_tables_are_what_the_transitions_compile_to():
    assert L._compile() == L.CELLS and P._compile() == P.CELLS
    assert len(L.CELLS) == len(L.STATE_NAMES) * len(L.EVENT_NAMES)
    assert L.CELLS[L.IDLE * len(L.EVENT_NAMES) + L.TIMER_DUE] == ()  # illegal: no row
    assert L.CELLS[L.IDLE * len(L.EVENT_NAMES) + L.UP] == L.ACTION_NAMES.index("answer")
    assert P.CELLS[P.INACTIVE * len(P.EVENT_NAMES) + P.RESIGNED] is None


def test_the_probing_table_numbers_each_of_its_actions_once():
    # Prober._act goes by these numbers (C constants in the compiled build, probing.pxd):
    # every action of the table has one, and its method.
    assert sorted(P.ACTION_NAMES) == sorted({row[2] for row in P.TRANSITIONS})
    for name in P.ACTION_NAMES:
        assert callable(getattr(P.Prober, "_" + name))
    cell = P.CELLS[P.ACTIVE * len(P.EVENT_NAMES) + P.SILENT]
    assert P.ACTION_NAMES[cell] == "suspect"


def test_the_link_table_numbers_each_of_its_guards_and_actions_once():
    # Link._act and Link._guard go by these numbers (C constants in the compiled build,
    # link.pxd): every action and guard of the table has one, and each has its method.
    assert sorted(L.ACTION_NAMES) == sorted({row[3] for row in L.TRANSITIONS})
    assert sorted(L.GUARD_NAMES) == sorted({row[2] for row in L.TRANSITIONS} - {None})
    for name in L.ACTION_NAMES + L.GUARD_NAMES:
        assert callable(getattr(L.Link, "_" + name))
    # a cell with a guarded row: the guard by its number, then the unguarded row
    cell = L.CELLS[L.ACKW * len(L.EVENT_NAMES) + L.DOWN]
    guard = L.GUARD_NAMES.index("after_last_byte")
    assert [(g if g == guard else None, L.ACTION_NAMES[a]) for g, a in cell] == [
        (guard, "delivered"),
        (None, "nothing"),
    ]
