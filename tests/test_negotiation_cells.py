"""DISTINCT's transitions one by one (docs/protocol.md §4), on a negotiation whose
controller is a recording stand-in: which messages leave on which connectors, with which
keys and counts, and what state the module is in afterwards.
"""

from conro.core.controller import Controller
from conro.core.messages import (
    F_HALF,
    F_SPINE,
    START_SIZE,
    decode_echo,
    decode_explore,
    decode_start,
    decode_sync,
)
from conro.core.negotiation import (
    ACTIVE,
    DONE,
    ECHOED,
    IDLE,
    Negotiation,
)
from conro.core.params import LinkParams
from conro.core.ports import B, F, L, R
from conro.core.registry import K_ECHO, K_EXPLORE, K_START, K_SYNC, SLOT_BITS, SLOT_MASK, SLOT_SYNC
from conro.core.rng import Rng
from conro.core.rules import hold_table
from conro.core.shape import (
    G_BUTTERFLY,
    G_CATERPILLAR,
    G_FOUR,
    G_HOLD,
    G_ROLLING,
    GAIT_NAMES,
    ROLE_END,
    ROLE_LEG,
    ROLE_NONE,
    ROLE_SPINE,
)
from conro.core.tasks import MOVE, STOP
from conro.core.wire import OVERHEAD

P = LinkParams()
SYNC_PERIOD, MAX_LEAD = P.sync_period, P.max_lead
DECODE = {
    K_EXPLORE: decode_explore,
    K_ECHO: decode_echo,
    K_START: decode_start,
    K_SYNC: decode_sync,
}


class Ctl(Controller):
    """The controller as the negotiation sees it, recording what it is asked to do.  (A
    Controller, so that the compiled build's negotiation can hold it: negotiation.pxd
    types it; its own state is never set up, and its topology and settledness are plain
    attributes here, not its prober's.)"""

    topology = 0
    settled = True

    def __init__(self, topo, settled=True):
        self.rng = Rng(3)
        self.p = P
        self.topology = topo
        self.settled = settled
        self.rules = hold_table(GAIT_NAMES)
        self.outbox = []  # (connector, kind, decoded payload)
        self.started = 0
        self.stopped = 0
        self.resynced = []

    def send_message(self, now, c, kind, payload, out):
        assert isinstance(now, float) and isinstance(out, list)  # as the link layer needs
        self.outbox.append((c, kind, DECODE[kind](payload)))

    def hop_time(self, payload_bytes):
        return P.t3 + P.frame_time(payload_bytes + OVERHEAD)

    def behaviour_start(self, now, neg, out):
        assert isinstance(now, float) and isinstance(out, list) and neg.state == DONE
        self.started += 1

    def behaviour_stop(self):
        self.stopped += 1

    def behaviour_resync(self, now, start, out):
        assert isinstance(now, float) and isinstance(out, list)
        self.resynced.append(start)

    def take(self):
        sent, self.outbox = self.outbox, []
        return sent


def neg_with(topo, settled=True):
    ctl = Ctl(topo, settled)
    return Negotiation(ctl), ctl


def notes(out, what):
    return [d for op, w, d in out if w == what]


BIG = (5, 9, 9, 9)  # a key that beats every key of these tests
SMALL = (-5, 0, 0, 0)


def test_a_task_given_starts_a_tree_with_a_new_generation_and_epoch():
    neg, ctl = neg_with(1 << F | 1 << B)
    out = []
    assert neg.give(0.0, MOVE, 2, out)
    assert notes(out, "initiate") == [(MOVE, 2)]
    assert neg.key[:3] == (2, 1, 1) and neg.state == ACTIVE and neg.parent == -1
    assert neg.waiting == neg.sent == neg.mask == (1 << F | 1 << B)
    sent = ctl.take()
    assert sorted(c for c, _, _ in sent) == [B, F]
    for c, kind, (task, key, info) in sent:
        assert (kind, task, key) == (K_EXPLORE, MOVE, neg.key) and info & 3 == c


def test_a_lower_priority_task_is_outranked_and_changes_nothing():
    neg, ctl = neg_with(1 << F)
    neg.give(0.0, MOVE, 2, [])
    key = neg.key
    out = []
    assert not neg.give(1.0, STOP, 1, out)
    assert notes(out, "outranked") == [(STOP, 1)]
    assert neg.key == key and neg.max_gen == 1


def test_a_task_given_later_beats_the_one_held_at_its_priority():
    neg, _ = neg_with(0)
    neg.give(0.0, MOVE, 0, [])
    first = neg.key
    neg.give(1.0, STOP, 0, [])
    assert neg.key > first and neg.key[1] == first[1] + 1 and neg.task == STOP


def test_alone_a_module_terminates_at_once_as_a_caterpillar_and_arms_the_sync():
    neg, ctl = neg_with(0)
    out = []
    neg.give(0.0, MOVE, 0, out)
    assert neg.state == DONE and neg.root and neg.total == 1 and neg.gait == G_CATERPILLAR
    assert notes(out, "terminated") == [(MOVE, 0, 1, 0, G_CATERPILLAR)]
    assert ctl.started == 1
    wave = ctl.hop_time(START_SIZE)
    assert neg.lead == wave  # height 0: one hop
    (timer,) = [(k, d) for op, k, d in out if op == 4]
    assert timer[0] & SLOT_MASK == SLOT_SYNC and timer[1] == SYNC_PERIOD


def test_a_better_explore_makes_the_module_join_with_that_connector_as_parent():
    neg, ctl = neg_with(1 << F | 1 << L)
    neg.give(0.0, MOVE, 0, [])
    ctl.take()
    out = []
    neg.on_explore(0.1, B, STOP, BIG, F | 4, out)  # from a spine module's f: on our b
    assert neg.key == BIG and neg.parent == B and neg.task == STOP and neg.state == ACTIVE
    assert neg.mask == 1 << F | 1 << L | 1 << B  # the parent is there: it just spoke
    assert neg.waiting == neg.sent == 1 << F | 1 << L
    assert neg.remotes()[B] == 8 | 4 | F
    assert sorted(c for c, _, _ in ctl.take()) == [L, F]
    assert neg.max_gen == 9 and neg.max_epoch == 9


def test_joining_stops_the_running_behaviour_of_a_finished_tree():
    neg, ctl = neg_with(1 << B)
    neg.give(0.0, MOVE, 0, [])
    neg.on_explore(0.1, B, MOVE, BIG, F, [])
    neg.on_start(0.2, B, MOVE, BIG, F, 2, 1, G_CATERPILLAR, (0, 0, 0, 0), 1, 0.1, 0.0, [])
    assert neg.state == DONE
    neg.on_explore(0.3, B, MOVE, (6, 0, 0, 0), F, [])
    assert ctl.stopped == 1 and neg.key == (6, 0, 0, 0)
    assert neg.state == ECHOED  # nothing below us: reported at once


def test_the_same_key_from_a_connector_we_wait_on_is_its_answer_a_closing_loop():
    neg, ctl = neg_with(1 << F | 1 << B)
    neg.give(0.0, MOVE, 0, [])
    ctl.take()
    neg.on_explore(0.1, F, MOVE, neg.key, B, [])
    assert neg.waiting == 1 << B and neg.remotes()[F] == 8 | B
    assert ctl.take() == []  # nothing to answer: it has our key already


def test_a_worse_tree_from_a_new_connector_is_refused_and_waited_for_while_active():
    neg, ctl = neg_with(1 << F)
    neg.give(0.0, MOVE, 0, [])
    ctl.take()
    neg.on_explore(0.1, L, MOVE, SMALL, B, [])  # l was not in our tree: a late neighbour
    ((c, kind, (_, key, info)),) = ctl.take()
    assert (c, kind, key) == (L, K_EXPLORE, neg.key) and info & 3 == L
    # it will join us and report, and f still owes its answer
    assert neg.sent == neg.waiting == 1 << F | 1 << L


def test_a_worse_tree_from_a_new_connector_after_we_reported_is_refused_not_waited_for():
    neg, ctl = neg_with(1 << B)
    neg.on_explore(0.0, B, MOVE, BIG, F, [])
    assert neg.state == ECHOED
    ctl.take()
    neg.on_explore(0.1, F, MOVE, SMALL, B, [])
    assert [(c, k) for c, k, _ in ctl.take()] == [(F, K_EXPLORE)]
    assert neg.waiting == 0 and neg.state == ECHOED


def test_a_worse_tree_from_the_parent_means_another_module_is_there_negotiate_again():
    neg, ctl = neg_with(1 << B)
    neg.on_explore(0.0, B, MOVE, BIG, F, [])
    out = []
    neg.on_explore(0.1, B, MOVE, SMALL, F, out)
    assert notes(out, "initiate") == [(MOVE, BIG[0])]
    assert neg.key[:3] == (BIG[0], BIG[1], BIG[2] + 1) and neg.parent == -1


def test_a_worse_tree_from_a_neighbour_that_had_answered_means_a_new_neighbour():
    neg, ctl = neg_with(1 << F)
    neg.give(0.0, MOVE, 0, [])
    mine = neg.key
    neg.on_echo(0.1, F, mine, B, (1, 1, 0, 0, 0, 0), 0, (0, 0, 0, 0), [])
    assert neg.state == DONE
    out = []
    neg.on_explore(0.2, F, MOVE, SMALL, B, out)
    assert notes(out, "initiate") == [(MOVE, 0)] and neg.key[2] == mine[2] + 1


def test_a_worse_tree_from_a_connector_we_wait_on_changes_nothing():
    neg, ctl = neg_with(1 << F)
    neg.give(0.0, MOVE, 0, [])
    ctl.take()
    key, waiting = neg.key, neg.waiting
    out = []
    neg.on_explore(0.1, F, MOVE, SMALL, B, out)  # crossed our EXPLORE: it will join us
    assert (neg.key, neg.waiting, ctl.take(), out) == (key, waiting, [], [])


def test_the_last_answer_makes_a_module_report_its_subtree_to_its_parent():
    neg, ctl = neg_with(1 << B | 1 << F | 1 << L)
    neg.on_explore(0.0, B, MOVE, BIG, F | 4, [])  # behind us: a spine module's f
    ctl.take()
    neg.on_echo(0.1, F, BIG, B, (3, 5, 2, 1, 1, 1), F_HALF, (0, 0, 0, 0), [])
    assert neg.state == ACTIVE and neg.children == 1 << F
    neg.on_echo(0.2, L, BIG, B, (1, 1, 0, 0, 0, 0), 0, (0, 0, 0, 0), [])
    assert neg.state == ECHOED and neg.acc is None
    ((c, kind, (key, info, counts, flags, role)),) = ctl.take()
    assert (c, kind, key) == (B, K_ECHO, BIG) and info == B  # b, and not a spine module
    # modules 3 + 1 + us; ends 5 + 1 + our 3; height max(2, 0) + 1; lateral: ours (l)
    # 1 + 1 below; no spine module here; one with exactly one of l and r: F_HALF.
    assert counts == (5, 9, 3, 2, 1, 1)
    assert flags == F_HALF and role == (ROLE_NONE, 0, 0, 0)


def test_a_spine_module_counts_itself_and_reports_its_role_upwards():
    neg, ctl = neg_with(1 << B | 1 << L | 1 << R)
    neg.on_explore(0.0, B, MOVE, BIG, F, [])  # behind: not a spine module
    ctl.take()
    neg.on_echo(0.1, L, BIG, B, (1, 1, 0, 0, 0, 0), 0, (0, 0, 0, 0), [])
    neg.on_echo(0.1, R, BIG, B, (1, 1, 0, 0, 0, 0), 0, (0, 0, 0, 0), [])
    ((_, _, (_, info, counts, flags, role)),) = ctl.take()
    assert info == B | 4  # we are a spine module now
    assert counts == (3, 5, 1, 2, 1, 1)  # one spine module, one piece (nothing behind)
    assert flags == F_SPINE and role == (ROLE_SPINE, 0, 0, 0)


def test_a_spine_module_behind_a_spine_modules_f_starts_no_new_piece():
    neg, ctl = neg_with(1 << B | 1 << L | 1 << R)
    neg.on_explore(0.0, B, MOVE, BIG, F | 4, [])  # behind: a spine module's f
    ctl.take()
    neg.on_echo(0.1, L, BIG, B, (1, 1, 0, 0, 0, 0), 0, (0, 0, 0, 0), [])
    neg.on_echo(0.1, R, BIG, B, (1, 1, 0, 0, 0, 0), 0, (0, 0, 0, 0), [])
    ((_, _, (_, _, counts, _, _)),) = ctl.take()
    assert counts[4:] == (1, 0)


def test_a_spine_module_whose_back_neighbour_left_starts_a_piece_of_its_own():
    """What it knew of the module behind it (a spine module's f, in an earlier tree) no
    longer counts once its back connector is not linked."""
    neg, ctl = neg_with(1 << B | 1 << L | 1 << R)
    neg.on_explore(0.0, B, MOVE, BIG, F | 4, [])  # behind: a spine module's f
    ctl.topology = 1 << L | 1 << R  # ... which leaves
    better = (6, 0, 0, 0)
    neg.on_explore(1.0, L, MOVE, better, R | 4, [])
    ctl.take()
    neg.on_echo(1.1, R, better, L, (1, 1, 0, 0, 0, 0), 0, (0, 0, 0, 0), [])
    ((c, _, (_, _, counts, _, _)),) = ctl.take()
    assert c == L and counts[4:] == (1, 1)  # one spine module, and the piece it starts


def test_a_report_of_a_tree_we_left_is_ignored():
    neg, ctl = neg_with(1 << F)
    neg.give(0.0, MOVE, 0, [])
    neg.on_echo(0.1, F, SMALL, B, (1, 1, 0, 0, 0, 0), 0, (0, 0, 0, 0), [])
    assert neg.state == ACTIVE and neg.waiting == 1 << F and neg.children == 0


def test_a_late_joiner_after_the_end_is_told_the_end():
    neg, ctl = neg_with(1 << F)
    neg.give(0.0, MOVE, 0, [])
    neg.on_echo(0.1, F, neg.key, B, (1, 1, 0, 0, 0, 0), 0, (0, 0, 0, 0), [])
    ctl.take()
    neg.on_echo(0.5, L, neg.key, B, (1, 1, 0, 0, 0, 0), 0, (0, 0, 0, 0), [])
    ((c, kind, _),) = ctl.take()
    assert (c, kind) == (L, K_START) and neg.children == 1 << F | 1 << L


def test_the_root_decides_the_gait_and_starts_every_child_with_its_place():
    # A root with a chain of 3 behind f: modules 4, 3 links, height 3.
    neg, ctl = neg_with(1 << F)
    neg.give(0.0, MOVE, 0, [])
    ctl.take()
    out = []
    neg.on_echo(0.1, F, neg.key, B, (3, 5, 2, 0, 0, 0), 0, (0, 0, 0, 0), out)
    assert notes(out, "terminated") == [(MOVE, 0, 4, 3, G_CATERPILLAR)]
    assert (neg.total, neg.depth, neg.axial, neg.ref) == (4, 0, 0, 0.1)
    hop = ctl.hop_time(START_SIZE)
    assert neg.lead == 4 * hop  # (height 3 + 1) hops: START reaches the deepest in time
    ((c, kind, start),) = ctl.take()
    task, key, info, total, depth, gait, role, axial, lead, age = start
    assert (c, kind, total, depth, gait, axial) == (F, K_START, 4, 1, G_CATERPILLAR, 1)
    assert abs(lead - 4 * hop) < 1e-6  # a 32-bit float on the wire
    (sync,) = [(k & SLOT_MASK, d) for op, k, d in out if op == 4]
    assert sync == (SLOT_SYNC, SYNC_PERIOD)  # 1.5 waves are far less than 10 s


def test_the_lead_is_capped_and_the_first_sync_waits_for_a_long_start_wave():
    neg, ctl = neg_with(1 << F)
    neg.give(0.0, MOVE, 0, [])
    out = []
    neg.on_echo(0.1, F, neg.key, B, (300, 598, 299, 0, 0, 0), 0, (0, 0, 0, 0), out)
    wave = (299 + 1 + 1) * ctl.hop_time(START_SIZE)  # the child's height + 1, plus a hop
    assert neg.lead == MAX_LEAD
    (sync,) = [d for op, k, d in out if op == 4]
    assert sync == 1.5 * wave > SYNC_PERIOD


def test_the_first_sync_waits_a_period_while_one_and_a_half_waves_are_shorter():
    for height in (80, 126):  # waves of 82 and 128 hops: 4.2 and 6.5 s
        neg, ctl = neg_with(1 << F)
        neg.give(0.0, MOVE, 0, [])
        out = []
        counts = (height + 1, 2 * height, height, 0, 0, 0)
        neg.on_echo(0.1, F, neg.key, B, counts, 0, (0, 0, 0, 0), out)
        wave = (height + 2) * ctl.hop_time(START_SIZE)
        assert 1.5 * wave < SYNC_PERIOD < 2.5 * wave
        (sync,) = [d for op, k, d in out if op == 4]
        assert sync == SYNC_PERIOD, height


def test_a_loop_rolls_and_a_spine_of_two_walks_on_four_legs():
    neg, ctl = neg_with(1 << F | 1 << B)
    neg.give(0.0, MOVE, 0, [])
    neg.on_explore(0.1, B, MOVE, neg.key, F, [])  # the loop closes on our b
    out = []
    neg.on_echo(0.2, F, neg.key, B, (7, 14, 6, 0, 0, 0), 0, (0, 0, 0, 0), out)
    assert notes(out, "terminated")[0][4] == G_ROLLING
    neg, ctl = neg_with(1 << F | 1 << L | 1 << R)  # s1 of a quadruped
    neg.give(0.0, MOVE, 0, [])
    neg.on_echo(0.1, L, neg.key, B, (1, 1, 0, 0, 0, 0), 0, (0, 0, 0, 0), [])
    neg.on_echo(0.1, R, neg.key, B, (1, 1, 0, 0, 0, 0), 0, (0, 0, 0, 0), [])
    out = []
    neg.on_echo(0.2, F, neg.key, B | 4, (3, 5, 1, 2, 1, 0), F_SPINE, (ROLE_SPINE, 0, 0, 0), out)
    assert neg.gait == G_FOUR and neg.role == (ROLE_SPINE, 0, 0, 0)
    starts = {c: s for c, _, s in ctl.take() if _ == K_START}
    assert starts[L][6] == (ROLE_LEG, 0, 1, 0) and starts[R][6] == (ROLE_LEG, 1, 1, 0)
    assert starts[F][6] == (ROLE_SPINE, 0, 0, 1)


def test_under_stop_every_module_holds_whatever_the_shape():
    neg, ctl = neg_with(1 << L | 1 << R)  # a T's centre
    neg.give(0.0, STOP, 0, [])
    neg.on_echo(0.1, L, neg.key, B, (1, 1, 0, 0, 0, 0), 0, (0, 0, 0, 0), [])
    neg.on_echo(0.1, R, neg.key, B, (1, 1, 0, 0, 0, 0), 0, (0, 0, 0, 0), [])
    assert neg.gait == G_HOLD and neg.role == (ROLE_NONE, 0, 0, 0)
    neg, _ = neg_with(1 << L | 1 << R)
    neg.give(0.0, MOVE, 0, [])
    neg.on_echo(0.1, L, neg.key, B, (1, 1, 0, 0, 0, 0), 0, (0, 0, 0, 0), [])
    neg.on_echo(0.1, R, neg.key, B, (1, 1, 0, 0, 0, 0), 0, (0, 0, 0, 0), [])
    assert neg.gait == G_BUTTERFLY


def test_start_from_the_parent_ends_the_negotiation_and_passes_the_start_on():
    neg, ctl = neg_with(1 << B | 1 << F)
    neg.on_explore(0.0, B, MOVE, BIG, F, [])
    neg.on_echo(0.1, F, BIG, B, (1, 1, 0, 0, 0, 0), 0, (0, 0, 0, 0), [])
    ctl.take()
    role = (ROLE_END, 1, 2, 0)
    out = []
    neg.on_start(0.5, B, MOVE, BIG, F, 9, 3, G_BUTTERFLY, role, -2, 0.3, 0.25, out)
    assert neg.state == DONE and not neg.root
    assert (neg.total, neg.depth, neg.gait, neg.role, neg.axial) == (9, 3, G_BUTTERFLY, role, -2)
    assert (neg.lead, neg.ref) == (0.3, 0.25)  # the reference: now - age
    assert notes(out, "agreed") == [(MOVE, BIG[0], 9, 3, G_BUTTERFLY)]
    ((c, kind, s),) = ctl.take()
    assert (c, kind) == (F, K_START)
    assert (s[4], s[6], s[7]) == (4, (ROLE_END, 1, 3, 0), -1)  # depth, the next segment, axial
    assert ctl.started == 1


def test_start_from_another_connector_or_tree_or_after_the_end_is_ignored():
    neg, ctl = neg_with(1 << B)
    neg.on_explore(0.0, B, MOVE, BIG, F, [])
    args = (MOVE, BIG, F, 2, 1, G_CATERPILLAR, (0, 0, 0, 0), 0, 0.1, 0.0, [])
    neg.on_start(0.1, F, *args)
    neg.on_start(0.1, B, MOVE, SMALL, *args[2:])
    assert neg.state == ECHOED
    neg.on_start(0.2, B, *args)
    assert neg.state == DONE and ctl.started == 1
    neg.on_start(0.3, B, *args)
    assert ctl.started == 1


def test_sync_from_the_parent_resets_the_reference_and_travels_on():
    neg, ctl = neg_with(1 << B | 1 << F)
    neg.on_explore(0.0, B, MOVE, BIG, F, [])
    neg.on_echo(0.1, F, BIG, B, (1, 1, 0, 0, 0, 0), 0, (0, 0, 0, 0), [])
    neg.on_start(0.2, B, MOVE, BIG, F, 3, 1, G_CATERPILLAR, (0, 0, 0, 0), 1, 0.5, 0.1, [])
    ctl.take()
    neg.on_sync(10.2, B, BIG, 10.05, [])
    assert neg.ref == 10.2 - 10.05 and ctl.resynced == [neg.ref + 0.5]
    assert [(c, k) for c, k, _ in ctl.take()] == [(F, K_SYNC)]
    neg.on_sync(10.3, F, BIG, 1.0, [])  # not from the parent
    neg.on_sync(10.3, B, SMALL, 1.0, [])  # another tree
    assert len(ctl.resynced) == 1 and ctl.take() == []


def test_the_root_resends_the_reference_every_sync_period():
    neg, ctl = neg_with(1 << F)
    neg.give(0.0, MOVE, 0, [])
    out = []
    neg.on_echo(0.1, F, neg.key, B, (1, 1, 0, 0, 0, 0), 0, (0, 0, 0, 0), out)
    ((key, delay),) = [(k, d) for op, k, d in out if op == 4]
    ctl.take()
    out = []
    neg.on_sync_timer(0.1 + delay, key >> SLOT_BITS, out)
    assert [(c, k) for c, k, _ in ctl.take()] == [(F, K_SYNC)]
    ((key2, delay2),) = [(k, d) for op, k, d in out if op == 4]
    assert delay2 == SYNC_PERIOD and key2 >> SLOT_BITS == (key >> SLOT_BITS) + 1
    neg.on_sync_timer(20.0, key >> SLOT_BITS, [])  # a stale timer
    assert ctl.take() == []


def test_a_change_of_topology_negotiates_again_with_the_task_held():
    neg, ctl = neg_with(1 << F)
    neg.give(0.0, STOP, 3, [])
    key = neg.key
    out = []
    neg.topology_changed(1.0, out)
    assert neg.key[:3] == (3, key[1], key[2] + 1) and neg.task == STOP
    neg, ctl = neg_with(1 << F)
    out = []
    neg.topology_changed(1.0, out)  # no task: nothing to negotiate
    assert neg.key is None and out == [] and neg.state == IDLE


def test_before_probing_settled_explores_are_kept_and_answered_best_first():
    neg, ctl = neg_with(1 << F | 1 << B, settled=False)
    neg.on_explore(0.0, F, MOVE, (0, 1, 1, 5), B, [])
    neg.on_explore(0.0, B, STOP, (1, 1, 1, 5), F, [])
    neg.on_explore(0.0, F, MOVE, (0, 1, 0, 9), B, [])  # worse than f's first: not kept
    assert neg.key is None and ctl.take() == []
    assert neg.heard_priority() == 1 and neg.max_epoch == 1
    ctl.settled = True
    neg.replay_heard(0.1, [])
    assert neg.key == (1, 1, 1, 5) and neg.parent == B and neg.task == STOP
    assert [(c, k) for c, k, _ in ctl.take()] == [(F, K_EXPLORE)]
    assert neg.heard is None


def test_with_nothing_heard_the_priority_heard_is_below_every_priority():
    neg, _ = neg_with(0)
    assert neg.heard_priority() < -32768
    neg.replay_heard(0.0, [])
    assert neg.key is None


def test_the_priority_heard_is_the_best_trees_priority_not_its_generation():
    neg, _ = neg_with(1 << F | 1 << B, settled=False)
    neg.on_explore(0.0, F, MOVE, (1, 9, 1, 5), B, [])  # priority 1, a late generation
    neg.on_explore(0.0, B, MOVE, (2, 1, 1, 5), F, [])  # priority 2
    assert neg.heard_priority() == 2
    neg, _ = neg_with(1 << F | 1 << B, settled=False)
    neg.on_explore(0.0, F, MOVE, (-32768, 0, 1, 5), B, [])
    assert neg.heard_priority() == -32768


def test_the_trees_heard_are_answered_best_key_first_whatever_the_connectors_say():
    neg, ctl = neg_with(1 << F | 1 << B, settled=False)
    neg.on_explore(0.0, B, MOVE, (0, 1, 1, 9), B, [])  # the better key, the smaller info
    neg.on_explore(0.0, F, MOVE, (0, 1, 1, 1), F, [])
    ctl.settled = True
    neg.replay_heard(0.1, [])
    assert neg.parent == B and neg.key == (0, 1, 1, 9)
    # ... and the worse tree was never joined on the way (no EXPLORE of its key sent on)
    assert [(c, k, msg[1]) for c, k, msg in ctl.take()] == [(F, K_EXPLORE, (0, 1, 1, 9))]


def test_a_user_shape_rule_names_the_gait_of_counts_the_built_in_verdict_holds():
    from conro.core.rules import ANY, RuleTable

    hold = hold_table(GAIT_NAMES)
    for shape, gait in (
        ((2, 1, ANY, ANY, G_CATERPILLAR), G_CATERPILLAR),  # two modules, one link
        ((ANY, 1, ANY, ANY, G_ROLLING), G_ROLLING),
        ((3, ANY, ANY, ANY, G_CATERPILLAR), G_HOLD),  # three modules: no match
        ((ANY, 2, ANY, ANY, G_CATERPILLAR), G_HOLD),
    ):
        neg, ctl = neg_with(1 << L)  # a module with one neighbour on its left
        ctl.rules = RuleTable(GAIT_NAMES, hold.behaviours, hold.rules, (shape,))
        neg.give(0.0, MOVE, 0, [])
        neg.on_echo(0.1, L, neg.key, B, (1, 1, 0, 0, 0, 0), 0, (0, 0, 0, 0), [])
        assert neg.total == 2 and neg.gait == gait, shape
