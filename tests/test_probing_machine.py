"""Probing's state machine (docs/protocol.md §3), driven tick by tick on one controller.

What each tick pulses, when a silent connector becomes suspect and is probed by a PING,
what an answer or its absence does, how loss is counted from pulse gaps, the pulse codes
that reveal a hot swap, and the settling that a module's negotiation waits for.
"""

import pytest

from conro.core import actions as A
from conro.core.controller import Controller
from conro.core.params import LinkParams
from conro.core.ports import B, F, L, R
from conro.core.probing import NEVER, NO_SIG, Prober
from conro.core.registry import K_PING, SLOT_MASK, TICK_KEY
from conro.core.wire import decode_frame

P = LinkParams()
SETTLE_TICKS = P.settle_ticks
SIG = 4 * 77 + 0  # a neighbour's signature (code 77, its back connector)


def pulses(acts):
    return [(a, b) for op, a, b in acts if op == A.PROBE]


def notes(acts, what):
    return [b for op, a, b in acts if op == A.NOTE and a == what]


def tick_key(ctl):
    return TICK_KEY


def settled_module(topo_sigs=((F, SIG),), seed=1):
    """A controller that booted at 0 and heard a neighbour on each given connector at
    every tick until it settled; returns (controller, local time of its next tick)."""
    ctl = Controller(seed, P)
    t = 0.0
    for _ in range(SETTLE_TICKS + 1):
        for c, sig in topo_sigs:
            ctl.on_probe(t, c, sig)
        ctl.on_timer(t, tick_key(ctl)) if t else ctl.start(t)
        t += P.tick
    return ctl, t


def test_a_new_prober_has_no_evidence_and_has_heard_no_signature():
    pr = Prober(P, 77)
    assert pr.evidence() == [NEVER] * 8
    assert pr.signatures() == [NO_SIG] * 4
    assert pr.sigs == (4 * 77, 4 * 77 + 1, 4 * 77 + 2, 4 * 77 + 3)
    assert Prober(P, 77).sigs is pr.sigs  # one tuple for one code


def test_the_first_tick_pulses_every_connector_and_comes_back_a_spacing_later():
    ctl = Controller(1, P)
    acts = ctl.start(0.0)
    ((mask, sigs),) = pulses(acts)
    assert mask == 0b1111
    code = ctl.prober.sigs[0] >> 2
    assert 1 <= code <= 16383 and sigs == (code * 4, code * 4 + 1, code * 4 + 2, code * 4 + 3)
    assert [(op, a, b) for op, a, b in acts if op == A.TIMER] == [(A.TIMER, tick_key(ctl), P.tick)]


def test_a_neighbour_heard_becomes_active_at_the_next_tick():
    ctl = Controller(1, P)
    ctl.start(0.0)
    ctl.on_probe(0.1, F, SIG)
    assert ctl.topology == 0  # CheckTopology runs at the tick
    acts = ctl.on_timer(P.tick, tick_key(ctl))
    assert ctl.topology == 1 << F
    assert notes(acts, "topology") == [(0, 1 << F)]
    ((mask, _),) = pulses(acts)
    assert mask == 0b1111  # an active connector still gets pulses when nobody speaks


def test_a_connector_that_spoke_recently_gets_no_pulse_the_others_do():
    ctl, t = settled_module(((F, SIG), (B, SIG + 4)))
    ctl.prober.communicated(t - 0.5 * ctl.prober.fresh, F)  # a frame just now on f
    ((mask, _),) = pulses(ctl.on_timer(t, tick_key(ctl)))
    assert mask == 0b1111 & ~(1 << F)
    ctl.on_probe(t, F, SIG)
    ctl.on_probe(t, B, SIG + 4)
    ctl.prober.communicated(t + P.tick - 1.01 * ctl.prober.fresh, F)  # too long ago now
    ((mask, _),) = pulses(ctl.on_timer(t + P.tick, tick_key(ctl)))
    assert mask == 0b1111


def test_no_pulse_on_a_connector_in_the_middle_of_a_handshake():
    pr = Prober(P)
    _, acts = pr.tick(0.0, 1 << R)
    ((op, mask, _), _) = acts
    assert op == A.PROBE and mask == 0b1111 & ~(1 << R)


def test_silence_beyond_the_limit_makes_a_connector_suspect_and_probes_it_with_a_ping():
    ctl, t = settled_module()
    last = t - P.tick  # the neighbour's last pulse
    assert ctl.prober.limit == P.probe_period
    # Just inside the limit: nothing happens.
    acts = ctl.on_timer(last + P.probe_period - 1e-6, tick_key(ctl))
    assert notes(acts, "suspect") == []
    acts = ctl.on_timer(last + P.probe_period + 1e-6, tick_key(ctl))
    assert notes(acts, "suspect") == [F]
    assert (A.LINE, F, 1) in acts  # the PING handshake begins
    assert ctl.prober.suspect == 1 << F
    assert ctl.topology == 1 << F  # still active: only a failed handshake says gone
    assert list(ctl.link.queue[F]) == [(K_PING, b"")]


def test_a_ping_nobody_answers_reports_the_connector_gone():
    ctl, t = settled_module()
    t = t - P.tick + P.probe_period + 0.01
    acts = ctl.on_timer(t, tick_key(ctl))
    (key,) = [k for op, k, _ in acts if op == A.TIMER and k & SLOT_MASK == F]
    acts = ctl.on_timer(t + P.t1, key)
    assert notes(acts, "absent") == [F]
    assert notes(acts, "topology") == [(1 << F, 0)]
    assert ctl.topology == 0 and ctl.prober.suspect == 0
    assert ctl.prober.evidence()[F] == NEVER and ctl.prober.signatures()[F] == 0


def test_an_answered_ping_proves_the_neighbour_and_counts_the_silence_as_loss():
    ctl, t = settled_module()
    last = t - P.tick
    t = last + P.probe_period + 0.01
    ctl.on_timer(t, tick_key(ctl))
    acts = ctl.on_line(t + 0.001, F, 1)  # answered: evidence
    assert ctl.prober.suspect == 0 and ctl.topology == 1 << F
    assert ctl.prober.lost == int((t + 0.001 - last) / P.tick)  # pulses the silence swallowed
    assert notes(acts, "absent") == []


def test_pulse_gaps_count_the_pulses_loss_took():
    ctl, t = settled_module()
    pr = ctl.prober
    assert pr.lost == 0
    ctl.on_probe(t + 2 * P.tick, F, SIG)  # a gap of three spacings: two pulses lost
    assert pr.lost == 2
    ctl.on_probe(t + 2 * P.tick + 1.4 * P.tick, F, SIG)  # under 1.5 spacings: no loss
    assert pr.lost == 2


def test_a_gap_on_an_inactive_connector_is_no_loss():
    ctl, t = settled_module()
    ctl.on_probe(t, L, SIG + 8)
    ctl.on_probe(t + 5 * P.tick, L, SIG + 8)  # l was not active yet
    assert ctl.prober.lost == 0


def test_the_loss_estimate_widens_the_silence_limit_and_never_below_the_prior():
    pr = Prober(LinkParams(loss=0.1))
    prior = pr.p.misses_needed(0.1)
    assert (pr.misses, pr.limit) == (prior, pr.p.silence_limit(prior))
    t = 0.0
    pr.pulse(t, F, SIG)  # the first evidence, then the connector is active
    pr.topo = 1 << F
    for _k in range(200):  # every other pulse lost: an estimate of about a half
        t += 2 * pr.p.tick
        pr.pulse(t, F, SIG)
    assert pr.lost == 200
    assert pr.misses == pr.p.misses_needed(0.5) > prior
    assert pr.limit == pr.p.silence_limit(pr.misses)
    for _ in range(5000):  # then no loss for long: the estimate forgets, down to the prior
        t += pr.p.tick
        pr.pulse(t, F, SIG)
        pr.lost = 0
        pr._reestimate(t)
    assert pr.misses == prior


def test_the_estimate_halves_its_counts_after_4096_expected_pulses():
    pr = Prober(P)
    pr.topo = 1 << F
    pr.lost = 100
    pr._reestimate(4000 * P.tick)
    assert pr.lost == 100 and pr.since == 0.0
    pr._reestimate(4100 * P.tick)
    assert pr.lost == 50 and pr.since == pytest.approx(2050 * P.tick)


def test_a_new_signature_on_an_active_connector_is_a_hot_swap():
    ctl, t = settled_module()
    ctl.on_probe(t, F, SIG + 400)  # another module, with no gap in the pulses
    assert ctl.prober.swapped == 1 << F
    acts = ctl.on_timer(t, tick_key(ctl))
    assert notes(acts, "swapped") == [F]
    assert ctl.prober.swapped == 0 and not ctl.prober.alert
    acts = ctl.on_timer(t + P.tick, tick_key(ctl))
    assert notes(acts, "swapped") == []


def test_a_frame_signed_by_another_sender_is_a_hot_swap_too():
    ctl, t = settled_module()
    from conro.core.wire import encode_frame

    ctl.on_line(t, F, 1)
    ctl.on_line(t + 0.001, F, 0)
    ctl.on_frame(t + 0.01, F, encode_frame(2, 0, b"hi", 0, SIG + 400))
    assert ctl.prober.swapped == 1 << F


def test_a_first_signature_or_one_on_an_inactive_connector_is_no_swap():
    ctl, t = settled_module()
    ctl.on_probe(t, L, SIG + 8)
    ctl.on_probe(t, L, SIG + 12)
    assert ctl.prober.swapped == 0


def test_probing_settles_at_its_second_tick_and_says_so_once():
    ctl = Controller(1, P)
    pr = ctl.prober
    ctl.start(0.0)
    assert not pr.settled and pr.alert
    ctl.on_timer(P.tick, tick_key(ctl))
    assert pr.settled and pr.ticks == SETTLE_TICKS + 1 and not pr.alert
    ctl.on_timer(2 * P.tick, tick_key(ctl))
    assert pr.ticks == SETTLE_TICKS + 1


def test_a_ping_is_an_empty_frame_of_kind_ping():
    ctl, t = settled_module()
    acts = ctl.on_timer(t - P.tick + P.probe_period + 0.01, tick_key(ctl))
    acts = ctl.on_line(t, F, 1)
    (frame,) = [b for op, a, b in acts if op == A.SEND]
    kind, _, fresh, sig, payload = decode_frame(frame)
    assert (kind, payload, sig) == (K_PING, b"", ctl.prober.sigs[F])


def test_a_refuted_suspicion_adds_the_pulses_its_silence_took_and_at_least_one():
    for silence, added in ((0.1, 1), (1.0, 2), (3.3, 8)):
        ctl, t = settled_module()
        pr = ctl.prober
        pr.lost = 5  # earlier losses are kept
        last = t - P.tick
        pr.suspect |= 1 << F  # as the tick does
        ctl.on_line(last + silence, F, 1)  # the PING (or any handshake) answered
        assert pr.lost == 5 + added, silence
        assert pr.suspect == 0


def test_a_frame_from_a_suspect_neighbour_refutes_the_suspicion_too():
    from conro.core.wire import encode_frame

    ctl, t = settled_module()
    pr = ctl.prober
    pr.suspect |= 1 << F
    ctl.on_line(t, F, 1)
    pr.suspect |= 1 << F  # suspect again before its frame arrives
    lost = pr.lost
    ctl.on_frame(t + 0.01, F, encode_frame(2, 0, b"hi", 1, SIG))
    assert pr.suspect == 0 and pr.lost == lost + 1


def test_the_estimate_counts_every_active_connectors_pulses():
    pr = Prober(P)
    pr.topo = 1 << F | 1 << B  # two live neighbours: two pulses per spacing expected
    pr.lost = 10
    pr._reestimate(50 * P.tick)  # 100 pulses expected, 10 lost: a loss of 0.1
    assert pr.misses == P.misses_needed(10 / 100)
    pr.topo = 1 << F
    pr._reestimate(50 * P.tick)  # 50 expected: 0.2
    assert pr.misses == P.misses_needed(10 / 50) > P.misses_needed(0.1)


def test_after_forgetting_half_the_estimate_goes_on_from_the_moved_start():
    pr = Prober(P)
    pr.topo = 1 << F
    pr.lost = 1000
    pr._reestimate(5000 * P.tick)  # 5000 expected: halve to 2500, lost 500
    assert pr.since == pytest.approx(2500 * P.tick) and pr.lost == 500
    assert pr.misses == P.misses_needed(500 / 2500)
    pr.lost = 500
    pr._reestimate(3500 * P.tick)  # from the moved start: 1000 expected, 500 lost
    assert pr.since == pytest.approx(2500 * P.tick)
    assert pr.misses == P.misses_needed(0.5)


def test_two_connectors_silent_at_one_tick_are_both_pinged():
    ctl, t = settled_module(((F, SIG), (B, SIG + 4)))
    acts = ctl.on_timer(t - P.tick + P.probe_period + 0.01, tick_key(ctl))
    assert notes(acts, "suspect") == [B, F]
    assert ctl.prober.suspect == 1 << B | 1 << F


def test_a_vanished_connector_forgets_what_it_heard_and_nothing_else():
    ctl, t = settled_module(((F, SIG), (L, SIG + 8), (B, SIG + 4)))
    pr = ctl.prober
    pr.hear(L, SIG + 400)  # a swap pending on l
    pr.hear(F, SIG + 404)  # and on f, which then vanishes
    out = []
    pr.gone(t, F, out)
    assert pr.topo == 1 << L | 1 << B and pr.swapped == 1 << L
    assert pr.evidence()[F] == NEVER and pr.evidence()[4 + F] == NEVER and pr.signatures()[F] == 0
    assert pr.evidence()[1] != NEVER and pr.signatures()[L] == SIG + 400  # l's evidence is kept
    acts = ctl.on_timer(t, tick_key(ctl))
    assert notes(acts, "swapped") == [L]
    ctl.on_probe(t + 0.1, F, SIG)  # f comes back: no swap left over from before
    acts = ctl.on_timer(t + P.tick, tick_key(ctl))
    assert notes(acts, "swapped") == [] and ctl.topology & 1 << F


def test_halving_again_moves_the_start_by_half_of_what_it_covers():
    pr = Prober(P)
    pr.topo = 1 << F
    pr.since = 1000 * P.tick  # already moved once
    pr.lost = 100
    pr._reestimate(6000 * P.tick)  # 5000 expected since the start: halve to 2500
    assert pr.since == pytest.approx(3500 * P.tick) and pr.lost == 50


def test_with_nothing_expected_and_nothing_lost_the_estimate_keeps_the_prior():
    pr = Prober(P)
    pr._reestimate(10.0)  # no active connector: nothing expected, nothing lost
    assert pr.misses == pr.prior == P.misses_needed(P.loss)


def test_a_frame_received_from_a_suspect_neighbour_ends_the_suspicion():
    pr = Prober(P)
    pr.topo = 1 << F
    pr.suspect = 1 << F
    out = []
    pr.received(1.0, F, out)  # the prober on its own: a frame is an answer too
    assert pr.suspect == 0 and pr.state(F) == 1
    assert pr.evidence()[F] == 1.0


def test_evidence_exactly_at_the_silence_limit_still_counts_on_every_connector():
    pr = Prober(P)
    for c in (B, L, R, F):
        pr.answered(0.0, c, [])  # evidence at 0
    seen, _ = pr.tick(pr.limit, 0)  # now − last evidence == the limit, to the bit
    assert seen == 0b1111
    seen, _ = pr.tick(pr.limit + 1e-9, 0)
    assert seen == 0


def test_a_gap_of_exactly_the_lossy_gap_counts_no_loss_and_a_longer_one_does():
    pr = Prober(P)
    pr.topo = 1 << F
    pr.answered(0.0, F, [])  # evidence at 0
    pr.pulse(pr.lossy_gap, F, SIG)  # exactly the threshold: a pulse late, none lost
    assert pr.lost == 0
    pr.pulse(2 * pr.lossy_gap + 1e-9, F, SIG)
    assert pr.lost == 1


def test_the_estimate_halves_only_beyond_4096_expected_pulses():
    pr = Prober(P)
    pr.topo = 1 << F
    pr.lost = 100
    pr._reestimate(P.forget_after * P.tick)  # exactly forget_after expected: kept
    assert pr.lost == 100 and pr.since == 0.0


def test_a_short_window_with_as_many_lost_as_expected_is_the_worst_loss():
    pr = Prober(P)
    pr.topo = 1 << F
    pr.lost = 1
    pr._reestimate(P.tick)  # one pulse expected, one lost
    assert pr.misses == P.max_misses


def test_modules_of_one_code_share_its_signatures_and_probers_share_the_tick_timer():
    # Shared, not copied (a million modules draw from 16,383 codes): the same values as
    # each module's own tuple would hold.
    a, b, c = Prober(P, 5), Prober(P, 5), Prober(P, 6)
    assert a.sigs == (20, 21, 22, 23) and a.sigs is b.sigs
    assert c.sigs == (24, 25, 26, 27)
    _, acts_a = a.tick(0.0, 0)
    _, acts_c = c.tick(0.0, 15)  # every connector busy: no pulse, the timer alone
    assert acts_a[0] == (A.PROBE, 15, a.sigs) and acts_c == (acts_a[1],)
    assert acts_a[1] == (A.TIMER, TICK_KEY, P.tick) and acts_a[1] is acts_c[0]
