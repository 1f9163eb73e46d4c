"""Reconfiguration plans step by step (core/plan.py): routing a step along its path, the
acting module's dock or undock, the outcome travelling back, the next step, the undock
that would cut its own way back, the step timeout and the hand-over to the next task.
"""

from types import SimpleNamespace

from conro.core import actions as A
from conro.core.params import LinkParams
from conro.core.plan import (
    DO_DOCK,
    DO_UNDOCK,
    Plan,
    decode_done,
    decode_move,
    decode_plan,
    encode_done,
    encode_plan,
    pack_hops,
    pop_hop,
    push_hop,
)
from conro.core.ports import B, F, L, R
from conro.core.registry import K_MOVE, K_PLAN, K_PLAN_DONE, SLOT_BITS, SLOT_MASK, SLOT_PLAN
from conro.core.tasks import MOVE, STOP

STEP_TIMEOUT = LinkParams().step_timeout


class Ctl:
    """The controller as a plan sees it; like the real one it needs a time and a list."""

    def __init__(self):
        self.p = LinkParams()
        self.sent = []  # (connector, kind, decoded payload)
        self.finished = []  # (then, priority)
        self.prober = SimpleNamespace(topo=0b1111)
        self.pitch = self.yaw = 127
        self.posed = False
        self._out = []

    def move_joint(self, joint, step, out):
        setattr(self, ("pitch", "yaw")[joint], step)
        out.append((A.JOINT, joint, step))

    def hop_time(self, payload_bytes):
        return 0.05

    def send_message(self, now, c, kind, payload, out):
        assert isinstance(now, float) and isinstance(out, list)
        decode = {K_PLAN: decode_plan, K_MOVE: decode_move}.get(kind, decode_done)
        self.sent.append((c, kind, decode(payload)))

    def plan_finished(self, now, then, priority, out):
        assert isinstance(now, float) and isinstance(out, list)
        self.finished.append((then, priority))

    def take(self):
        sent, self.sent = self.sent, []
        return sent


def acts(out, *ops):
    return [(op, a) for op, a, b in out if op in ops]


def test_hops_pack_two_bits_each_first_hop_lowest():
    assert pack_hops((F, B, L)) == (3, F | B << 2 | L << 4)
    n, v = pack_hops((F, B, L))
    assert pop_hop(n, v) == (F, 2, B | L << 2)
    assert push_hop(2, B | L << 2, R) == (3, R | B << 2 | L << 4)
    assert push_hop(16, 0xFFFFFFFF, 1)[1] == 0xFFFFFFFD  # 16 hops fill 32 bits exactly
    assert pack_hops(()) == (0, 0)


def test_plan_and_done_frames_round_trip_and_refuse_a_wrong_size():
    msg = encode_plan(7, DO_DOCK, R, (2, 9), (1, 3))
    assert decode_plan(msg) == (7, DO_DOCK, R, (2, 9), (1, 3))
    assert decode_plan(msg[:-1]) is None
    done = encode_done(4, True, (3, 27))
    assert decode_done(done) == (4, True, (3, 27))
    assert decode_done(encode_done(4, False, (0, 0)))[1] is False
    assert decode_done(done + b"x") is None


def test_the_origin_acts_itself_on_a_step_with_an_empty_path():
    ctl = Ctl()
    plan = Plan(ctl)
    out = []
    plan.begin(0.0, (((), F, DO_UNDOCK),), STOP, 2, out)
    assert [(op, a) for op, a, b in out if op == A.NOTE] == [(A.NOTE, "plan")]
    assert acts(out, A.UNDOCK) == [(A.UNDOCK, F)]
    ((key, delay),) = [(a, b) for op, a, b in out if op == A.TIMER]
    assert key & SLOT_MASK == SLOT_PLAN and delay == STEP_TIMEOUT
    out = []
    plan.docked(0.5, F, True, out)
    assert ("plan_done", 1) in [(a, b) for op, a, b in out if op == A.NOTE]
    assert ctl.finished == [(STOP, 2)]
    assert plan.steps == () and plan.index == -1


def test_a_step_travels_its_path_and_its_outcome_comes_back_the_same_way():
    origin, relay, actor = Plan(Ctl()), Plan(Ctl()), Plan(Ctl())
    origin.begin(0.0, (((F, F), L, DO_DOCK),), MOVE, 0, [])
    ((c, kind, (step, do, conn, ahead, back)),) = origin.ctl.take()
    assert (c, kind, step, do, conn) == (F, K_PLAN, 0, DO_DOCK, L)
    assert ahead == (1, F) and back == (0, 0)
    relay.on_plan(0.1, B, step, do, conn, ahead, back, [])  # arrives on the relay's b
    ((c, kind, (step, do, conn, ahead, back)),) = relay.ctl.take()
    assert (c, kind, ahead, back) == (F, K_PLAN, (0, 0), (1, B))
    out = []
    actor.on_plan(0.2, B, step, do, conn, ahead, back, out)
    assert acts(out, A.DOCK, A.SENSE) == [(A.SENSE, L)]  # a dock is guided: it looks first
    out = []
    actor.sensed(0.3, L, (255, 0, 0), out)  # strong and centred
    assert acts(out, A.DOCK) == [(A.DOCK, L)]
    actor.docked(0.7, L, True, [])
    ((c, kind, (step, ok, back)),) = actor.ctl.take()
    assert (c, kind, step, ok) == (B, K_PLAN_DONE, 0, True)  # back the way it came
    relay.on_done(0.8, F, step, ok, back, [])
    ((c, kind, (step, ok, back)),) = relay.ctl.take()
    assert (c, kind, back) == (B, K_PLAN_DONE, (0, 0))
    origin.on_done(0.9, F, step, ok, back, [])
    assert origin.ctl.finished == [(MOVE, 0)]


def test_the_next_step_leaves_only_when_the_last_one_is_confirmed():
    ctl = Ctl()
    plan = Plan(ctl)
    out = []
    plan.begin(0.0, (((), F, DO_UNDOCK), ((), R, DO_DOCK)), MOVE, 0, out)
    assert acts(out, A.DOCK, A.UNDOCK) == [(A.UNDOCK, F)]
    out = []
    plan.docked(0.5, R, True, out)  # not the connector of the step under way
    assert out == [] and plan.index == 0
    plan.docked(0.5, F, True, out)
    assert acts(out, A.DOCK, A.UNDOCK, A.SENSE) == [(A.SENSE, R)] and plan.index == 1
    ((_, delay),) = [(a, b) for op, a, b in out if op == A.TIMER]
    assert delay == STEP_TIMEOUT


def test_a_failed_step_ends_the_plan_and_hands_over_to_the_next_task():
    ctl = Ctl()
    plan = Plan(ctl)
    plan.begin(0.0, (((), R, DO_DOCK), ((), F, DO_UNDOCK)), MOVE, 1, [])
    plan.sensed(0.1, R, (250, 0, 0), [])  # DOCK
    out = []
    plan.docked(21.0, R, False, out)  # the latch found nothing, past the guidance's time
    assert ("plan_failed", 1) in [(a, b) for op, a, b in out if op == A.NOTE]
    assert acts(out, A.DOCK, A.UNDOCK) == []  # the second step never leaves
    assert ctl.finished == [(MOVE, 1)]


def test_a_step_not_confirmed_in_time_ends_the_plan():
    ctl = Ctl()
    plan = Plan(ctl)
    out = []
    plan.begin(0.0, (((F,), R, DO_DOCK),), MOVE, 0, out)
    ((key, _),) = [(a, b) for op, a, b in out if op == A.TIMER]
    plan.on_timer(STEP_TIMEOUT - 1, (key >> SLOT_BITS) - 1, [])  # a stale timer: nothing
    assert ctl.finished == []
    out = []
    plan.on_timer(STEP_TIMEOUT, key >> SLOT_BITS, out)
    assert ("plan_failed", 1) in [(a, b) for op, a, b in out if op == A.NOTE]  # step 1
    assert ctl.finished == [(MOVE, 0)]
    plan.on_done(40.0, F, 0, True, (0, 0), [])  # a late confirmation changes nothing
    assert ctl.finished == [(MOVE, 0)]


def test_an_undock_that_cuts_its_way_back_is_confirmed_first_and_done_after():
    ctl = Ctl()
    plan = Plan(ctl)
    out = []
    plan.on_plan(0.0, B, 3, DO_UNDOCK, B, (0, 0), (0, 0), out)  # let go of the link it came by
    assert acts(out, A.UNDOCK) == []
    ((c, kind, (step, ok, back)),) = ctl.take()
    assert (c, kind, step, ok) == (B, K_PLAN_DONE, 3, True)
    out = []
    plan.delivered(0.1, F, K_PLAN_DONE, out)  # another connector: not yet
    assert out == []
    plan.delivered(0.1, B, K_PLAN_DONE, out)
    assert acts(out, A.UNDOCK) == [(A.UNDOCK, B)]
    out = []
    plan.delivered(0.2, B, K_PLAN_DONE, out)  # only once
    assert out == []


def test_an_undock_of_another_link_is_carried_out_at_once():
    ctl = Ctl()
    plan = Plan(ctl)
    out = []
    plan.on_plan(0.0, B, 0, DO_UNDOCK, F, (0, 0), (0, 0), out)
    assert acts(out, A.UNDOCK) == [(A.UNDOCK, F)] and ctl.take() == []
    plan.docked(0.5, F, True, [])
    ((c, kind, (_, ok, _)),) = ctl.take()
    assert (c, kind, ok) == (B, K_PLAN_DONE, True)


def test_a_dock_outcome_nobody_waits_for_is_ignored():
    ctl = Ctl()
    plan = Plan(ctl)
    out = []
    plan.docked(0.5, F, True, out)
    assert out == [] and ctl.take() == [] and ctl.finished == []


def test_a_stale_step_timer_or_confirmation_is_ignored_once_the_next_step_is_out():
    ctl = Ctl()
    plan = Plan(ctl)
    out = []
    plan.begin(0.0, (((F,), R, DO_DOCK), ((F,), L, DO_DOCK)), MOVE, 0, out)
    ((first, _),) = [(a, b) for op, a, b in out if op == A.TIMER]
    plan.on_done(1.0, F, 0, True, (0, 0), [])  # step 0 confirmed: step 1 leaves
    assert plan.index == 1
    plan.on_timer(STEP_TIMEOUT, first >> SLOT_BITS, [])  # the first step's timer, long replaced
    plan.on_done(1.5, F, 0, True, (0, 0), [])  # and a copy of its confirmation
    assert plan.index == 1 and ctl.finished == []
    plan.on_done(2.0, F, 1, True, (0, 0), [])
    assert ctl.finished == [(MOVE, 0)]


def test_a_step_whose_path_runs_through_back_connectors_is_passed_on_through_them():
    ctl = Ctl()
    plan = Plan(ctl)
    plan.begin(0.0, (((B, B), F, DO_UNDOCK),), MOVE, 0, [])
    ((c, kind, (_, _, _, ahead, back)),) = ctl.take()
    assert (c, kind, ahead, back) == (B, K_PLAN, (1, 0), (0, 0))  # hop b packs as 0


def test_the_origin_lets_go_of_its_own_back_at_once():
    plan = Plan(Ctl())
    out = []
    plan.begin(0.0, (((), B, DO_UNDOCK),), MOVE, 0, out)
    assert acts(out, A.UNDOCK) == [(A.UNDOCK, B)]


def test_a_step_that_came_through_f_undocks_b_at_once():
    ctl = Ctl()
    plan = Plan(ctl)
    out = []
    plan.on_plan(0.0, F, 0, DO_UNDOCK, B, (0, 0), (0, 0), out)  # back goes out through f
    assert acts(out, A.UNDOCK) == [(A.UNDOCK, B)] and ctl.take() == []


def test_after_letting_go_a_relayed_confirmation_lets_go_of_nothing_more():
    ctl = Ctl()
    plan = Plan(ctl)
    plan.on_plan(0.0, B, 0, DO_UNDOCK, B, (0, 0), (0, 0), [])
    plan.delivered(0.1, B, K_PLAN_DONE, [])
    for c in (B, L, R, F):
        out = []
        plan.delivered(0.2, c, K_PLAN_DONE, out)
        assert out == [], c


def test_a_relay_that_passes_a_confirmation_on_lets_go_of_nothing():
    plan = Plan(Ctl())
    for c in (B, L, R, F):
        out = []
        plan.delivered(0.0, c, K_PLAN_DONE, out)
        assert out == [], c


def test_a_second_outcome_for_the_same_connector_is_ignored():
    ctl = Ctl()
    plan = Plan(ctl)
    plan.on_plan(0.0, B, 0, DO_DOCK, R, (0, 0), (0, 0), [])
    plan.docked(0.5, R, True, [])
    assert len(ctl.take()) == 1
    out = []
    plan.docked(0.6, R, True, out)
    assert out == [] and ctl.take() == []
