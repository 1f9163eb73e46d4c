"""The link layer's state machine, driven cell by cell with a recording owner.

Each test states one transition of docs/protocol.md §2: which actions leave, which timer
is armed for how long, what the owner is told.  Together with the end-to-end tests in
test_link.py they pin the handshake, the copies, the back-offs and the give-up paths.
"""

import pytest

from conro.core import actions as A
from conro.core import link as L
from conro.core.controller import Controller
from conro.core.params import LinkParams
from conro.core.ports import B, F
from conro.core.ports import L as LEFT
from conro.core.ports import R as RIGHT
from conro.core.registry import SLOT_BITS, SLOT_MASK
from conro.core.rng import Rng
from conro.core.wire import MAX_FRAME, OVERHEAD, decode_frame, encode_frame

P = LinkParams()
SIGS = (100, 101, 102, 103)


class Owner(Controller):
    """Stands in for the controller: records every callback of the link layer.  (A
    Controller, so that the compiled build's link can hold it: link.pxd types its owner;
    its own state is never set up, only the callbacks are overridden, below.)"""

    def __init__(self):
        self.calls = []
        self.rng = Rng(5)

    def _record(self, name, args):
        # every callback but link_signed has `now` first: leave it out
        self.calls.append((name,) + (args if name == "link_signed" else args[1:]))

    def link_stamp(self, *args):
        self._record("link_stamp", args)
        return args[2]  # the payload as it was

    def names(self):
        return [c[0] for c in self.calls]


def _recorder(name):
    def record(self, *args):
        self._record(name, args)

    record.__name__ = name
    return record


# the callbacks that only report (link.py's Link docstring lists them all)
for _name in (
    "link_evidence",
    "link_signed",
    "link_delivered",
    "link_received",
    "link_absent",
    "link_retry",
    "link_gave_up",
    "link_bad_frame",
):
    setattr(Owner, _name, _recorder(_name))


def make():
    owner = Owner()
    return L.Link(owner, P, SIGS, owner.rng), owner


def timers(out):
    return [(key & SLOT_MASK, delay) for op, key, delay in out if op == A.TIMER]


def test_a_send_on_an_idle_connector_raises_the_line_and_arms_t1():
    link, _ = make()
    out = []
    link.send(0.0, F, 9, b"ab", out)
    assert out[0] == (A.LINE, F, 1)
    assert timers(out) == [(F, P.t1)]
    assert link.state(F) == L.REQ


def test_the_answer_drops_the_line_and_sends_the_signed_frame_t3_later():
    link, owner = make()
    out = []
    link.send(0.0, F, 9, b"ab", out)
    out = []
    link.on_line(0.001, F, 1, out)
    assert out[0] == (A.LINE, F, 0)
    op, c, frame = out[1]
    assert (op, c) == (A.SEND, F)
    assert decode_frame(frame) == (9, 0, 1, SIGS[F], b"ab")  # first frame: fresh, seq 0
    assert link.state(F) == L.ACKW
    # The frame ends T3 plus its bytes after (C); it ends inside T1: no new timer.
    assert link.times()[L.FRAME_END + F] == 0.001 + P.t3 + P.frame_time(2 + OVERHEAD)
    assert timers(out) == []
    assert owner.names() == ["link_evidence", "link_stamp"]


def test_a_frame_longer_than_t1_gets_its_own_acknowledgement_deadline():
    slow = LinkParams(baud=2400)  # 48 bytes take 0.2 s: longer than T1
    owner = Owner()
    link = L.Link(owner, slow, SIGS, owner.rng)
    out = []
    link.send(0.0, F, 9, bytes(40), out)
    out = []
    link.on_line(0.0, F, 1, out)
    end = slow.t3 + slow.frame_time(40 + OVERHEAD)
    ((slot, delay),) = timers(out)
    assert slot == F and abs(delay - (end + 4 * slow.bit)) < 1e-12


def test_a_line_falling_after_the_last_byte_is_the_acknowledgement():
    link, owner = make()
    out = []
    link.send(0.0, F, 9, b"ab", out)
    link.on_line(0.0, F, 1, out)
    end = link.times()[L.FRAME_END + F]
    out = []
    link.on_line(end - 0.4 * P.t3, F, 0, out)  # within half of T3: drift, still an ack
    assert ("link_delivered", F, 9) in owner.calls
    assert link.state(F) == L.IDLE and link.queue is None
    assert link.fields()[L.TX_TAG + F] == 1  # the sequence bit flipped, the fresh bit cleared


def test_a_line_falling_exactly_half_of_t3_early_is_still_the_acknowledgement():
    link, owner = make()
    out = []
    link.send(0.0, F, 9, b"ab", out)
    link.on_line(0.0, F, 1, out)
    link.on_line(link.times()[L.FRAME_END + F] - 0.5 * P.t3, F, 0, [])  # the edge of the window
    assert ("link_delivered", F, 9) in owner.calls


def test_a_line_falling_long_before_the_last_byte_is_no_acknowledgement():
    link, owner = make()
    out = []
    link.send(0.0, F, 9, b"ab", out)
    link.on_line(0.0, F, 1, out)
    end = link.times()[L.FRAME_END + F]
    link.on_line(end - 0.6 * P.t3, F, 0, [])
    assert "link_delivered" not in owner.names()
    assert link.state(F) == L.ACKW


def test_with_more_queued_the_receiver_has_the_next_turn():
    link, _ = make()
    out = []
    link.send(0.0, F, 9, b"a", out)
    link.send(0.0, F, 9, b"b", out)
    link.on_line(0.0, F, 1, out)
    out = []
    link.on_line(link.times()[L.FRAME_END + F], F, 0, out)
    assert link.state(F) == L.BACKOFF
    assert timers(out) == [(F, P.t3)]
    assert (A.LINE, F, 1) not in out
    out = []
    # the receiver asks first: we answer
    link.on_line(link.times()[L.FRAME_END + F] + 0.001, F, 1, out)
    assert link.state(F) == L.ANS and out[0] == (A.LINE, F, 1)


def test_after_the_turn_the_sender_requests_again():
    link, _ = make()
    out = []
    link.send(0.0, F, 9, b"a", out)
    link.send(0.0, F, 9, b"b", out)
    link.on_line(0.0, F, 1, out)
    out = []
    link.on_line(link.times()[L.FRAME_END + F], F, 0, out)
    (key,) = [k for op, k, _ in out if op == A.TIMER]
    out = []
    link.on_timer(link.times()[L.FRAME_END + F] + P.t3, F, key >> SLOT_BITS, out)
    assert link.state(F) == L.REQ and out[0] == (A.LINE, F, 1)


def test_no_answer_within_t1_means_the_neighbour_is_absent():
    link, owner = make()
    out = []
    link.send(0.0, F, 9, b"ab", out)
    (key,) = [k for op, k, _ in out if op == A.TIMER]
    out = []
    link.on_timer(P.t1, F, key >> SLOT_BITS, out)
    assert out == [(A.LINE, F, 0)]
    assert owner.calls[-1] == ("link_absent", F)
    assert link.state(F) == L.IDLE and not (link.queue and link.queue[F])


def test_a_replaced_timer_is_ignored():
    link, owner = make()
    out = []
    link.send(0.0, F, 9, b"ab", out)
    (key,) = [k for op, k, _ in out if op == A.TIMER]
    link.on_line(0.0, F, 1, [])
    link.on_line(link.times()[L.FRAME_END + F], F, 0, [])  # delivered: the T1 timer is stale now
    out = []
    link.on_timer(P.t1, F, key >> SLOT_BITS, out)
    assert out == [] and "link_absent" not in owner.names()


def _unacknowledged(link):
    """Send one frame and let it go unacknowledged; returns the ack timer's token."""
    out = []
    link.send(0.0, F, 9, b"ab", out)
    (key,) = [k for op, k, _ in out if op == A.TIMER]
    link.on_line(0.0, F, 1, [])
    return key >> SLOT_BITS


def test_a_lost_frame_is_sent_again_after_a_random_back_off():
    link, owner = make()
    token = _unacknowledged(link)
    out = []
    link.on_timer(P.t1, F, token, out)
    assert owner.calls[-1] == ("link_retry", F, 9)
    assert link.state(F) == L.BACKOFF and link.fields()[L.TX_TRIES + F] == 1
    ((slot, wait),) = timers(out)
    low = P.t2 + P.frame_time(MAX_FRAME)
    assert slot == F and low <= wait < low + P.t1


def test_a_frame_lost_max_tries_times_is_given_up():
    link, owner = make()
    now = 0.0
    token = _unacknowledged(link)
    for attempt in range(1, P.max_tries):
        out = []
        link.on_timer(now, F, token, out)  # no acknowledgement by the deadline
        assert owner.calls[-1] == ("link_retry", F, 9), attempt
        assert link.fields()[L.TX_TRIES + F] == attempt
        (key,) = [k for op, k, _ in out if op == A.TIMER]
        link.on_line(now, F, 0, [])  # the receiver's T2 runs out: its line falls
        out = []
        link.on_timer(now, F, key >> SLOT_BITS, out)  # the back-off is over: request again
        assert link.state(F) == L.REQ
        (key,) = [k for op, k, _ in out if op == A.TIMER]
        link.on_line(now, F, 1, [])  # answered; the frame goes and is lost again
        token = key >> SLOT_BITS
    out = []
    link.on_timer(now, F, token, out)
    assert owner.calls[-1] == ("link_gave_up", F, 9)
    assert owner.names().count("link_retry") == P.max_tries - 1
    assert link.queue is None and link.fields()[L.TX_TRIES + F] == 0
    # It backs off like after a retry: the receiver's line may still be High.
    assert link.state(F) == L.BACKOFF
    ((_, wait),) = timers(out)
    assert wait >= P.t2 + P.frame_time(MAX_FRAME)


def test_an_answer_with_no_data_in_t2_backs_off_and_lets_the_line_fall():
    link, owner = make()
    out = []
    link.on_line(0.0, B, 1, out)  # the neighbour wants to send: we answer
    assert out[0] == (A.LINE, B, 1) and link.state(B) == L.ANS
    ((slot, wait),) = timers(out)
    assert slot == B and wait == P.t2 + P.frame_time(MAX_FRAME)
    (key,) = [k for op, k, _ in out if op == A.TIMER]
    link.on_line(0.01, B, 0, [])  # it gave up meanwhile
    out = []
    link.on_timer(wait, B, key >> SLOT_BITS, out)
    assert out[0] == (A.LINE, B, 0) and link.state(B) == L.BACKOFF
    ((_, backoff),) = timers(out)
    assert P.t3 <= backoff < P.t3 + P.t1
    assert "link_absent" not in owner.names()


def test_a_line_held_high_that_never_brings_data_is_an_absent_neighbour():
    link, owner = make()
    assert _line_held_high(link, B, 0.0) == P.max_tries
    assert owner.calls[-1] == ("link_absent", B)


def _line_held_high(link, c, now):
    """The neighbour's line on c rises and stays High with no frame until the link takes
    it for an absent neighbour; returns how many times T2 ran out."""
    out = []
    link.on_line(now, c, 1, out)
    expiries = 0
    while link.state(c) != L.IDLE:
        (key,) = [k for op, k, _ in out if op == A.TIMER]
        out = []
        link.on_timer(now, c, key >> SLOT_BITS, out)
        if link.state(c) in (L.BACKOFF, L.IDLE):
            expiries += 1  # T2 ran out; the line is still High
        else:
            assert link.state(c) == L.ANS  # back-off over: the line answered again
    return expiries


def test_a_frame_queued_while_the_neighbours_line_is_high_answers_that_line_first():
    """IDLE with the line still High (the absent neighbour above): a frame queued now
    does not raise a request of its own but answers the line, and waits in the queue."""
    link, owner = make()
    _line_held_high(link, B, 0.0)
    out = []
    link.send(1.0, B, 9, b"x", out)
    assert link.state(B) == L.ANS and out[0] == (A.LINE, B, 1)
    assert timers(out) == [(B, P.t2 + P.frame_time(MAX_FRAME))]
    (key,) = [k for op, k, _ in out if op == A.TIMER]
    assert link.armed(B, key >> SLOT_BITS) and link.times()[L.DUE + B] == 1.0 + timers(out)[0][1]
    assert link.queue[B] == [(9, b"x")]


def _deliver(link, c, seq, fresh, sig, payload=b"p"):
    """The neighbour requests (A), we answer (B), it drops its line (C), the frame comes."""
    out = []
    link.on_line(0.0, c, 1, out)
    link.on_line(0.001, c, 0, out)
    out = []
    link.on_frame(0.01, c, encode_frame(9, seq, payload, fresh, sig), out)
    return out


@pytest.mark.parametrize("c", [B, F])
def test_a_frame_delivered_starts_the_count_of_answers_without_data_again(c):
    """An answer that brings a frame clears the empty answers before it (its own
    connector's), so a line held High afterwards has its max_tries whole before it is an
    absent neighbour."""
    link, owner = make()
    link.set_field(L.RX_TRIES + c, 3)  # three answers in a row brought nothing
    _deliver(link, c, 0, 1, 7)
    assert link.fields()[L.RX_TRIES + c] == 0
    assert _line_held_high(link, c, 1.0) == P.max_tries
    assert owner.calls[-1] == ("link_absent", c)


def test_a_good_frame_is_acknowledged_and_handed_up_once():
    link, owner = make()
    out = _deliver(link, B, 0, 1, 7)
    assert (A.LINE, B, 0) in out and link.state(B) == L.IDLE
    assert owner.calls[-1] == ("link_received", B, 9, b"p")
    n = len(owner.calls)
    _deliver(link, B, 0, 1, 7)  # the same tag and signature: a copy, acknowledged only
    assert owner.names()[n:] == ["link_evidence", "link_evidence", "link_signed"]


def test_every_first_frame_is_new_whatever_its_tag():
    for seq in (0, 1):
        for fresh in (0, 1):
            link, owner = make()
            _deliver(link, B, seq, fresh, 7)
            assert owner.calls[-1][0] == "link_received", (seq, fresh)


def test_a_frame_from_another_sender_is_new_even_with_the_same_tag():
    link, owner = make()
    _deliver(link, B, 1, 0, 7)
    _deliver(link, B, 1, 0, 8)  # a hot swap: another module, the same tag
    assert owner.names().count("link_received") == 2
    assert ("link_signed", B, 8) in owner.calls


def test_after_a_reset_the_next_frame_is_new_whatever_its_tag():
    link, owner = make()
    _deliver(link, B, 0, 0, 7)
    link.reset(B, [])
    _deliver(link, B, 0, 0, 7)  # a sender that never noticed the break
    assert owner.names().count("link_received") == 2
    assert link.fields()[L.TX_TAG + B] & 2  # and our own next frame is marked fresh


def test_a_bad_frame_is_reported_and_not_acknowledged():
    link, owner = make()
    out = []
    link.on_line(0.0, B, 1, out)
    out = []
    frame = bytearray(encode_frame(9, 0, b"p", 0, 7))
    frame[-1] ^= 1
    link.on_frame(0.01, B, bytes(frame), out)
    assert owner.calls[-1] == ("link_bad_frame", B)
    assert out == [] and link.state(B) == L.ANS


def test_a_reset_drops_a_raised_line_forgets_the_connector_and_marks_the_next_frame_fresh():
    for c in (B, 1, 2, F):
        link, _ = make()
        out = []
        link.send(0.0, c, 9, b"ab", out)  # REQ: our line is High
        link.set_field(L.TX_TAG + c, 1)  # as after one frame delivered: sequence bit 1
        out = []
        link.reset(c, out)
        assert out == [(A.LINE, c, 0)]
        assert link.state(c) == L.IDLE and link.fields()[L.LINE_IN + c] == 0
        assert link.fields()[L.TX_TAG + c] == 3 and link.fields()[L.RX_TAG + c] == 255
        assert link.words()[L.RX_SIG + c] == 0
        for other in range(4):
            if other != c:
                assert link.state(other) == L.IDLE and link.fields()[L.TX_TAG + other] == L.TX_FRESH
                assert link.fields()[L.LINE_IN + other] == 0
        out = []
        link.reset(c, out)  # already idle: nothing to drop
        assert out == []


def test_after_a_reset_the_old_timer_is_stale_and_a_send_requests_anew():
    link, owner = make()
    out = []
    link.on_line(0.0, F, 1, out)  # answering the neighbour
    (key,) = [k for op, k, _ in out if op == A.TIMER]
    link.reset(F, [])
    out = []
    link.on_timer(1.0, F, key >> SLOT_BITS, out)  # the answer's T2 timer, from before the reset
    assert out == [] and link.state(F) == L.IDLE
    out = []
    link.send(1.0, F, 9, b"x", out)  # the line we saw is forgotten: we request, not answer
    assert link.state(F) == L.REQ and out[0] == (A.LINE, F, 1)


def test_a_reset_clears_the_tries_and_the_tag_of_its_connector_only():
    link, _ = make()
    for c in range(4):
        link.set_field(L.RX_TRIES + c, 5)
        link.set_field(L.TX_TRIES + c, 7)
        link.set_field(L.TX_TAG + c, 0)  # sequence bit 0, not fresh
    link.reset(2, [])
    assert link.fields()[L.RX_TRIES + 2] == 0 and link.fields()[L.TX_TRIES + 2] == 0
    assert link.fields()[L.TX_TAG + 2] == L.TX_FRESH  # sequence 0 kept, marked fresh
    for c in (0, 1, 3):
        assert (
            link.fields()[L.RX_TRIES + c],
            link.fields()[L.TX_TRIES + c],
            link.fields()[L.TX_TAG + c],
        ) == (5, 7, 0)


def test_answers_without_data_are_counted_on_their_own_connector():
    link, _ = make()
    out = []
    link.on_line(0.0, F, 1, out)
    (key,) = [k for op, k, _ in out if op == A.TIMER]
    link.on_timer(0.1, F, key >> SLOT_BITS, [])
    assert link.fields()[L.RX_TRIES + F] == 1 and link.fields()[L.RX_TRIES + 0] == 0


def test_copies_and_signatures_are_kept_per_connector():
    for c in (LEFT, RIGHT, F):
        link, owner = make()
        _deliver(link, c, 0, 1, 7)
        _deliver(link, c, 0, 1, 7)  # a copy on the same connector
        assert owner.names().count("link_received") == 1, c
        _deliver(link, c, 0, 1, 8)  # the same tag from another sender: new
        assert owner.names().count("link_received") == 2, c


def test_a_first_frame_after_the_senders_reset_is_new_though_its_sequence_bit_repeats():
    link, owner = make()
    _deliver(link, B, 1, 0, 7)
    _deliver(link, B, 1, 1, 7)  # the sender found the link anew: fresh, its bit kept
    assert owner.names().count("link_received") == 2


def test_a_reset_of_one_connector_leaves_the_others_timers_alone():
    link, owner = make()
    link.send(0.0, LEFT, 9, b"x", [])  # LEFT waits for an answer under its T1 timer
    token = link.words()[LEFT]
    link.reset(F, [])
    assert link.words()[LEFT] == token and link.words()[L.RX_SIG + F] == 0
    link.on_timer(P.t1, LEFT, token, [])  # LEFT's timer still fires: nobody answered
    assert link.state(LEFT) == L.IDLE and ("link_absent", LEFT) in owner.calls
