"""The handshake link layer: T1 to an absent neighbour, frame timing, loss noticed, the filter."""

from hypothesis import given
from hypothesis import strategies as st

from conro.core import actions as A
from conro.core.controller import Controller
from conro.core.params import LinkParams
from conro.core.ports import F, L
from conro.core.registry import TICK_KEY
from conro.core.wire import MAX_FRAME, OVERHEAD, decode_frame, encode_frame
from conro.sim.build import make_world
from conro.sim.observer import Observer

PARAMS = LinkParams()


def records(world, ev, who=None):
    return [r for r in world.obs.dicts() if r["ev"] == ev and (who is None or r["m"] == who)]


def quiet_pair(seed=3, **kw):
    world = make_world(
        "snake:2", params=LinkParams(**kw), seed=seed, observer=Observer(frames=True)
    )
    world.run(1.0)
    return world


def test_handshake_to_an_absent_neighbour_times_out_after_t1():
    world = quiet_pair()
    world.schedule(1.0, "send", ("m1", L, b"anyone?"))  # nothing is linked to m1.l
    world.run(2.0)
    (absent,) = records(world, "absent", "m1")
    # T1 is counted on m1's own clock, which drifts by at most drift_ppm.
    assert abs(absent["t"] - 1.0 - PARAMS.t1) <= PARAMS.t1 * 2e-4
    assert records(world, "frame_sent") == []


def test_frame_to_a_present_neighbour_arrives_after_its_byte_time():
    world = quiet_pair()
    payload = bytes(range(20))
    world.schedule(1.0, "send", ("m1", F, payload))
    world.run(2.0)
    (sent,) = records(world, "frame_sent", "m1")
    (arrived,) = records(world, "frame_arrived", "m2")
    n = len(payload) + OVERHEAD  # header, signature and CRC
    assert sent["n"] == arrived["n"] == n
    assert abs(arrived["t"] - sent["t"] - n * 10 / PARAMS.baud) < 1e-9
    # Before the data: request and answer edges, then the preparation time T3.
    assert abs(sent["t"] - 1.0 - PARAMS.t3) < 1e-6
    (app,) = records(world, "app", "m2")
    assert app["data"] == payload.hex()
    assert world.controller("m1").sent == 1
    assert world.controller("m2").received == 1


def test_a_frame_lost_to_loss_is_noticed_by_the_sender_and_sent_again():
    for seed in range(50):
        world = quiet_pair(seed=seed, loss=0.5)
        world.schedule(1.0, "send", ("m1", F, b"x"))
        world.run(3.0)
        lost = records(world, "frame_lost", "m1")
        if lost:
            break
    else:
        raise AssertionError("no seed lost the frame")
    retries = records(world, "retry", "m1")
    assert retries and retries[0]["t"] > lost[0]["t"]
    # Noticed right after the acknowledgement window, long before T1 + T2.
    assert retries[0]["t"] - lost[0]["t"] < PARAMS.t1
    delivered = records(world, "app", "m2")
    gave_up = records(world, "gave_up", "m1")
    assert len(delivered) == 1 or gave_up  # delivered exactly once, or the sender knows


def test_simultaneous_requests_deliver_each_frame_exactly_once():
    world = quiet_pair(seed=5)
    world.schedule(1.0, "send", ("m1", F, b"left"))
    world.schedule(1.0, "send", ("m2", 0, b"right"))
    world.run(3.0)
    assert [r["data"] for r in records(world, "app", "m2")] == [b"left".hex()]
    assert [r["data"] for r in records(world, "app", "m1")] == [b"right".hex()]


def test_probing_pulses_never_reach_the_controller_as_data():
    world = quiet_pair()
    world.run(30.0)
    for name in ("m1", "m2"):
        ctl = world.controller(name)
        assert ctl.received == 0 and ctl.bad_frames == 0
        assert ctl.topology == world.true_topology(name)


def test_a_frame_that_does_not_decode_is_dropped_and_counted():
    ctl = Controller(1, PARAMS)
    ctl.start(0.0)
    good = encode_frame(2, 0, b"abc")
    for bad in (b"", b"\x01", good[:-1] + bytes([good[-1] ^ 1]), b"\xff" * (MAX_FRAME + 1)):
        acts = ctl.on_frame(0.1, F, bad)
        assert acts == [(A.NOTE, "bad_frame", F)]
    assert ctl.bad_frames == 4 and ctl.received == 0


@given(
    kind=st.integers(0, 63),
    seq=st.integers(0, 1),
    fresh=st.integers(0, 1),
    sig=st.integers(0, 65535),
    payload=st.binary(max_size=MAX_FRAME - OVERHEAD),
)
def test_wire_round_trip(kind, seq, fresh, sig, payload):
    frame = encode_frame(kind, seq, payload, fresh, sig)
    assert len(frame) == len(payload) + OVERHEAD
    assert decode_frame(frame) == (kind, seq, fresh, sig, payload)


@given(payload=st.binary(min_size=1, max_size=MAX_FRAME - OVERHEAD), bit=st.integers(0, 7))
def test_a_single_flipped_bit_is_caught(payload, bit):
    frame = bytearray(encode_frame(2, 1, payload, 0, 0x1234))
    frame[len(frame) // 2] ^= 1 << bit
    assert decode_frame(bytes(frame)) is None


def test_a_timer_is_armed_until_its_connector_replaces_it():
    """Controller.timer_armed (a host drops timers that are not, sim/world.py): the send's
    T1 is armed through the handshake, and stale once the frame is delivered; a slot the
    link does not own says True."""
    ctl = Controller(1, PARAMS)
    ctl.prober.ticks = PARAMS.settle_ticks + 1
    acts = ctl.send(0.0, F, b"x")
    (t1,) = [key for op, key, _ in acts if op == A.TIMER]
    assert ctl.timer_armed(t1)
    more = ctl.on_line(0.001, F, 1)  # the answer: the frame goes out
    armed = [key for op, key, _ in more if op == A.TIMER] or [t1]  # a deadline, or T1's
    assert [op for op, _, _ in more if op == A.SEND] and ctl.timer_armed(armed[0])
    ctl.on_line(0.5, F, 0)  # the receiver's line falls after the last byte: delivered
    assert ctl.link.busy_mask() == 0
    assert not ctl.timer_armed(t1) and not ctl.timer_armed(armed[0])
    assert ctl.on_timer(0.6, t1) == []  # what makes dropping it exact
    assert Controller(1, PARAMS).timer_armed(t1)  # no link yet: not told apart
    assert ctl.timer_armed(TICK_KEY)
