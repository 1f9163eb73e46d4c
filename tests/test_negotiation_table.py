"""Every row of DISTINCT's transition table (negotiation.TRANSITIONS), driven in every state
it names: the negotiation is put in that state, the row's event comes with inputs that meet
its guard, and the test checks that the action the row names happened and that the module
is left in one of the row's next states.  A row without a driver here fails the test, so
the table and the code cannot drift apart."""

import pytest

from conro.core import negotiation as N
from conro.core.ports import B, F, L
from conro.core.registry import K_EXPLORE, K_START, K_SYNC, SLOT_SYNC, key_token, timer_key
from conro.core.tasks import MOVE, STOP
from test_negotiation_cells import BIG, SMALL, neg_with

LEAF = (1, 1, 0, 0, 0, 0)  # the counts of a one-module subtree
NONE = (0, 0, 0, 0)


def in_state(state, settled=True):
    """(negotiation, stand-in controller) in `state`, with F (and B) active."""
    if state == N.IDLE:
        return neg_with(1 << F | 1 << B, settled=settled)
    if state == N.ACTIVE:  # our own tree, waiting on F and B
        neg, ctl = neg_with(1 << F | 1 << B)
        neg.give(0.0, MOVE, 0, [])
    elif state == N.ECHOED:  # in BIG's tree under B, F answered
        neg, ctl = neg_with(1 << F | 1 << B)
        neg.on_explore(0.0, B, MOVE, BIG, F, [])
        neg.on_echo(0.1, F, BIG, B, LEAF, 0, NONE, [])
    else:  # DONE: in BIG's tree under B, F a child, START received
        neg, ctl = in_state(N.ECHOED)
        neg.on_start(0.2, B, MOVE, BIG, F, 3, 1, 1, NONE, 1, 0.2, 0.1, [])
    assert neg.state == state
    ctl.take()
    return neg, ctl


def sync_timer(neg):
    return key_token(timer_key(neg.sync_token, SLOT_SYNC))


def kinds(ctl):
    return [(c, k) for c, k, _ in ctl.take()]


# One driver per row: (event, guard, action) -> f(neg, ctl, out) that fires the event and
# checks the action.
def drive_outranked(neg, ctl, out):
    assert not neg.give(1.0, STOP, neg.key[0] - 1, out)
    assert ("outranked" in [w for _, w, _ in out]) and kinds(ctl) == []


def drive_give(neg, ctl, out):
    before = neg.key
    assert neg.give(1.0, STOP, 0 if before is None else before[0], out)
    assert neg.key[1] == (before[1] if before else 0) + 1 and neg.task == STOP
    assert sorted(kinds(ctl)) == [(B, K_EXPLORE), (F, K_EXPLORE)]


def drive_change(neg, ctl, out):
    before = neg.key
    neg.topology_changed(1.0, out)
    assert neg.key[:3] == (before[0], before[1], neg.max_epoch) and neg.key[2] > before[2]
    assert sorted(kinds(ctl)) == [(B, K_EXPLORE), (F, K_EXPLORE)]


def drive_change_idle(neg, ctl, out):
    neg.topology_changed(1.0, out)
    assert neg.key is None and out == [] and kinds(ctl) == []


def drive_keep(neg, ctl, out):
    neg.on_explore(1.0, F, MOVE, BIG, B, out)
    assert neg.key is None and neg.heard[F] == (MOVE, BIG, B) and kinds(ctl) == []


def drive_join(neg, ctl, out):
    better = (BIG[0] + 1,) + BIG[1:]
    neg.on_explore(1.0, F, MOVE, better, B, out)
    assert neg.key == better and neg.parent == F
    assert kinds(ctl) == [(B, K_EXPLORE)]


def drive_worse_known(neg, ctl, out):
    if neg.parent < 0 and neg.waiting & 1 << F:
        neg.on_echo(0.5, F, neg.key, B, LEAF, 0, NONE, [])  # F answers us first
    c = B if neg.parent == B else F  # our parent, or F, which had answered us
    before = neg.key
    neg.on_explore(1.0, c, MOVE, SMALL, B, out)
    assert "initiate" in [w for _, w, _ in out] and neg.key[2] == before[2] + 1


def drive_answered(neg, ctl, out):
    neg.on_explore(1.0, F, MOVE, neg.key, B, out)
    assert neg.waiting == 1 << B and kinds(ctl) == []


def drive_refuse_wait(neg, ctl, out):
    neg.on_explore(1.0, L, MOVE, SMALL, B, out)
    assert kinds(ctl) == [(L, K_EXPLORE)] and neg.waiting & 1 << L


def drive_refuse(neg, ctl, out):
    neg.on_explore(1.0, L, MOVE, SMALL, B, out)
    assert kinds(ctl) == [(L, K_EXPLORE)] and not neg.waiting & 1 << L


def drive_note(neg, ctl, out):
    key, waiting = neg.key, neg.waiting
    c = F if neg.state != N.ACTIVE else B
    if neg.state == N.ACTIVE:
        neg.on_explore(1.0, B, MOVE, SMALL, F, out)  # a worse key crossing ours on B
    else:
        neg.on_explore(1.0, c, MOVE, neg.key, B | 4, out)  # our key again from F
        assert neg.remotes()[c] == 8 | 4 | B
    assert (neg.key, neg.waiting, kinds(ctl)) == (key, waiting, [])


def drive_child(neg, ctl, out):
    neg.on_echo(1.0, F, neg.key, B, LEAF, 0, NONE, out)
    assert neg.children & 1 << F and not neg.waiting & 1 << F and neg.acc[0] == 1


def drive_late_child(neg, ctl, out):
    neg.on_echo(1.0, L, neg.key, B, LEAF, 0, NONE, out)
    assert neg.children & 1 << L
    assert kinds(ctl) == ([(L, K_START)] if neg.state == N.DONE else [])


def drive_echo_nothing(neg, ctl, out):
    children, waiting = neg.children, neg.waiting
    neg.on_echo(1.0, F, SMALL, B, LEAF, 0, NONE, out)  # a tree we left
    assert (neg.children, neg.waiting, kinds(ctl)) == (children, waiting, [])


def drive_done(neg, ctl, out):
    neg.on_start(1.0, B, MOVE, BIG, F, 3, 1, 1, NONE, 1, 0.2, 0.1, out)
    assert kinds(ctl) == [(F, K_START)] and ctl.started == 1


def drive_start_nothing(neg, ctl, out):
    state, started = neg.state, ctl.started
    neg.on_start(1.0, F, MOVE, BIG, F, 3, 1, 1, NONE, 1, 0.2, 0.1, out)  # not the parent
    assert neg.state == state and kinds(ctl) == [] and ctl.started == started


def drive_resync(neg, ctl, out):
    neg.on_sync(11.0, B, neg.key, 9.0, out)
    assert neg.ref == 2.0 and ctl.resynced == [2.0 + neg.lead]
    assert kinds(ctl) == [(F, K_SYNC)]


def drive_sync_nothing(neg, ctl, out):
    neg.on_sync(11.0, L, neg.key or BIG, 9.0, out)  # not from the parent
    assert ctl.resynced == [] and kinds(ctl) == []


def drive_send_sync(neg, ctl, out):
    neg.on_sync_timer(10.0, sync_timer(neg), out)  # not a root: nothing
    assert kinds(ctl) == [] and out == []
    root, ctl = neg_with(1 << F)  # a root with one child
    root.give(0.0, MOVE, 0, [])
    root.on_echo(0.1, F, root.key, B, LEAF, 0, NONE, [])
    ctl.take()
    root.on_sync_timer(10.0, sync_timer(root), out)
    assert kinds(ctl) == [(F, K_SYNC)]
    assert [d for op, k, d in out if op == 4] == [root.ctl.p.sync_period]


def drive_sync_due_nothing(neg, ctl, out):
    neg.on_sync_timer(10.0, sync_timer(neg) + 1, out)  # not the current timer
    assert out == [] and kinds(ctl) == []


def drive_replay(neg, ctl, out):
    neg.on_explore(0.0, F, MOVE, BIG, B, [])
    ctl.settled = True
    neg.replay_heard(1.0, out)
    assert neg.key == BIG and neg.parent == F and kinds(ctl) == [(B, K_EXPLORE)]


DRIVERS = {
    (N.GIVE, "outranked", "outranked"): drive_outranked,
    (N.GIVE, "", "initiate"): drive_give,
    (N.CHANGE, "", "initiate"): drive_change,
    (N.CHANGE, "", "nothing"): drive_change_idle,
    (N.EXPLORE, "unsettled", "keep"): drive_keep,
    (N.EXPLORE, "better", "join"): drive_join,
    (N.EXPLORE, "worse_known", "initiate"): drive_worse_known,
    (N.EXPLORE, "ours_waited", "answered"): drive_answered,
    (N.EXPLORE, "worse_new", "refuse_wait"): drive_refuse_wait,
    (N.EXPLORE, "worse_new", "refuse"): drive_refuse,
    (N.EXPLORE, "", "note"): drive_note,
    (N.ECHO, "ours_waited", "child"): drive_child,
    (N.ECHO, "ours_late", "late_child"): drive_late_child,
    (N.ECHO, "", "nothing"): drive_echo_nothing,
    (N.START, "ours_parent", "done"): drive_done,
    (N.START, "", "nothing"): drive_start_nothing,
    (N.SYNC, "ours_parent", "resync"): drive_resync,
    (N.SYNC, "", "nothing"): drive_sync_nothing,
    (N.SYNC_DUE, "root_current", "send_sync"): drive_send_sync,
    (N.SYNC_DUE, "", "nothing"): drive_sync_due_nothing,
    (N.SETTLED, "", "replay"): drive_replay,
}

CELLS = [
    (state, row)
    for row in N.TRANSITIONS
    for state in row[0]
    if not (row[1] == N.GIVE and row[3] == "outranked" and state == N.IDLE)
]


def test_every_row_has_a_driver_a_reason_and_a_guard_in_words():
    for _, event, guard, action, _ in N.TRANSITIONS:
        assert (event, guard, action) in DRIVERS, (N.EVENT_NAMES[event], guard, action)
        assert action in N.WHY and guard in N.GUARDS


@pytest.mark.parametrize(
    "state,row",
    CELLS,
    ids=[f"{N.STATE_NAMES[s]}-{N.EVENT_NAMES[r[1]]}-{r[3]}" for s, r in CELLS],
)
def test_the_code_does_what_the_row_says(state, row):
    _, event, guard, action, after = row
    neg, ctl = in_state(state, settled=guard != "unsettled" and action != "replay")
    out = []
    DRIVERS[(event, guard, action)](neg, ctl, out)
    assert neg.state in (after if after is not None else (state,)), N.STATE_NAMES[neg.state]
