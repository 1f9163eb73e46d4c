"""Joint motions and guided docks of a plan, in the core (motion.py, guidance.py, plan.py):
the ramp of whole servo steps, MOVE on its way with its wait re-stamped, a `together`
step that waits for every outcome, and the docking loop on the receiver's readings."""

from types import SimpleNamespace

import pytest
from hypothesis import example, given
from hypothesis import strategies as st

from conro.core import actions as A
from conro.core.controller import Controller
from conro.core.guidance import Guide
from conro.core.joints import PITCH, YAW
from conro.core.motion import Ramp
from conro.core.params import LinkParams
from conro.core.plan import (
    DO_DOCK,
    DO_MOVE,
    DO_UNDOCK,
    MOVE_SIZE,
    Plan,
    decode_move,
    encode_move,
    stamp_wait,
)
from conro.core.ports import B, F, L, R
from conro.core.registry import K_MOVE, K_PLAN_DONE, SLOT_MASK, SLOT_MOTION, SLOT_PLAN, key_token
from conro.core.tasks import MOVE, RECONFIGURE

P = LinkParams()


class Ctl:
    """The controller as the plan, the ramp and the guide see it."""

    def __init__(self, topo=0b1111):
        self.p = P
        self.pitch = self.yaw = 127
        self.posed = False
        self.prober = SimpleNamespace(topo=topo)
        self.sent = []
        self.finished = []
        self._out = []

    def move_joint(self, joint, step, out):
        step = max(0, min(254, int(step)))
        if getattr(self, ("pitch", "yaw")[joint]) != step:
            setattr(self, ("pitch", "yaw")[joint], step)
            out.append((A.JOINT, joint, step))

    def hop_time(self, payload_bytes):
        return 0.05

    def send_message(self, now, c, kind, payload, out):
        self.sent.append((c, kind, payload))

    def plan_finished(self, now, then, priority, out):
        self.finished.append((then, priority))


def run_ramp(ramp, now, out):
    """Fire the ramp's timers in order until it is done; returns [(t, joint, step)]."""
    moves = [(now, op_a, op_b) for op, op_a, op_b in out if op == A.JOINT]
    while True:
        timers = [(a, b) for op, a, b in out if op == A.TIMER and a & SLOT_MASK == SLOT_MOTION]
        if not timers:
            return moves
        key, wait = timers[-1]
        now += wait
        out = []
        ramp.on_timer(now, key_token(key), out)
        moves += [(now, a, b) for op, a, b in out if op == A.JOINT]


def test_a_ramp_moves_one_whole_step_at_a_time_and_ends_on_its_targets():
    ctl = Ctl()
    ramp = Ramp(ctl)
    done = []
    out = []
    ramp.run(0.0, 1.0, 2.0, 167, 87, lambda now, out: done.append(now), out)
    assert [op for op, _, _ in out] == [A.TIMER]  # nothing before the start
    moves = run_ramp(ramp, 0.0, out)
    yaws = [s for _, j, s in moves if j == YAW]
    pitches = [s for _, j, s in moves if j == PITCH]
    assert yaws == list(range(126, 86, -1)) and pitches == list(range(128, 168))
    assert done == [pytest.approx(3.0)] and (ctl.pitch, ctl.yaw) == (167, 87)
    times = [t for t, _, _ in moves]
    assert times == sorted(times) and times[0] >= 1.0 and times[-1] == pytest.approx(3.0)
    # linear in time: the 20th step of 40 is reached half way
    assert [t for t, j, s in moves if j == PITCH and s == 147] == [pytest.approx(2.0)]


@given(
    st.integers(0, 254),
    st.integers(0, 254),
    st.floats(0.0, 5.0),
    st.floats(-1.0, 6.0),
)
@example(127, 127, 1.0, 0.0)  # nothing to turn: it still ends at its end
def test_a_ramp_joins_late_and_always_ends_on_its_targets(p1, y1, over, late):
    ctl = Ctl()
    ramp = Ramp(ctl)
    done = []
    out = []
    now = max(0.0, late)
    ramp.run(now, 0.0, over, p1, y1, lambda now, out: done.append(now), out)
    moves = run_ramp(ramp, now, out)
    assert (ctl.pitch, ctl.yaw) == (p1, y1) and len(done) == 1
    assert done[0] >= max(now, over) - 1e-9
    for _, j, s in moves:  # never beyond the targets
        lo, hi = sorted((127, (p1, y1)[j]))
        assert lo <= s <= hi


def test_move_frames_round_trip_and_carry_their_wait():
    msg = encode_move(3, 140, 100, 2.5, (2, 9), (1, 3))
    assert len(msg) == MOVE_SIZE
    assert decode_move(msg) == (3, 140, 100, 2.5, (2, 9), (1, 3), 0.0)
    assert decode_move(stamp_wait(msg, 0.75))[-1] == 0.75
    assert decode_move(msg[:-1]) is None


def test_a_together_step_starts_every_module_at_once_and_waits_for_every_outcome():
    origin = Plan(Ctl())
    steps = (((((), 150, 127), ((F,), 100, 127), ((F, F), 127, 80)), 2.0, DO_MOVE),)
    out = []
    origin.begin(0.0, steps, MOVE, 0, out)
    # the farthest module is two hops away: every start waits 2 * 3 hops of 0.05 s
    assert origin.start == pytest.approx(0.3)
    sent = origin.ctl.sent
    assert [(c, k) for c, k, _ in sent] == [(F, K_MOVE), (F, K_MOVE)]
    assert origin.ctl.posed and ("motion", (0, 150, 127, 2.0)) in [
        (a, b) for op, a, b in out if op == A.NOTE
    ]
    # the wait is written as a frame leaves: the start less the time it takes to arrive
    assert origin.move_wait(0.1, 0.02) == pytest.approx(0.18)
    assert origin.move_wait(0.5, 0.02) == 0.0  # late: start at once
    # a relay passes the far pose on and its wait gives the same start in its own clock
    relay = Plan(Ctl())
    step, pitch, yaw, over, ahead, back, _ = decode_move(sent[1][2])
    relay.on_move(0.12, B, step, pitch, yaw, over, ahead, back, 0.18, [])
    assert relay.start == pytest.approx(0.3)
    ((c, kind, payload),) = relay.ctl.sent
    assert (c, kind) == (F, K_MOVE) and decode_move(payload)[4] == (0, 0)
    # outcomes: the step is over only when all three are in
    origin._reply(3.0, 0, True, (0, 0), [])
    origin._reply(3.0, 0, True, (0, 0), [])
    assert origin.ctl.finished == []
    origin._reply(3.1, 0, True, (0, 0), [])
    assert origin.ctl.finished == [(MOVE, 0)]


def test_a_moved_module_reports_when_its_ramp_is_over():
    actor = Plan(Ctl())
    out = []
    msg = encode_move(0, 137, 127, 1.0, (0, 0), (0, 0))
    actor.on_move(0.0, B, *decode_move(msg)[:-1], 0.5, out)
    moves = run_ramp(actor.ramp, 0.0, out)
    assert moves[-1][0] == pytest.approx(1.5) and actor.ctl.pitch == 137
    ((c, kind, payload),) = actor.ctl.sent
    assert (c, kind) == (B, K_PLAN_DONE)  # the outcome goes back where the move came from


def strong():
    return (P.dock_strength, 0, 0)


@pytest.mark.parametrize(
    "c, topo, yaw_sign",
    [(F, 0b0001, 1), (L, 0b0001, 1), (R, 0b0001, 1), (B, 0b1000, -1), (B, 0b0010, -1)],
)
def test_guidance_turns_the_joints_towards_the_bearing(c, topo, yaw_sign):
    ctl = Ctl(topo)
    guide = Guide(ctl)
    out = []
    guide.begin(0.0, c, lambda *a: None, out)
    assert (A.SENSE, c, None) in out
    out = []
    guide.sensed(0.1, c, (100, 2, -1), out)
    gain = P.steer_gain
    assert (ctl.yaw, ctl.pitch) == (127 + yaw_sign * 2 * gain, 127 - gain)
    assert out[-1] == (A.SENSE, c, None)


def test_guidance_leaves_the_joints_alone_when_they_cannot_move_the_connector():
    ctl = Ctl(0b0010)  # f docks, but only l holds the module: its own joints move the back
    guide = Guide(ctl)
    guide.begin(0.0, F, lambda *a: None, [])
    out = []
    guide.sensed(0.1, F, (100, 3, 3), out)
    assert (ctl.yaw, ctl.pitch) == (127, 127) and out == [(A.SENSE, F, None)]


def test_guidance_docks_when_centred_and_strong_and_retries_a_latch_that_misses():
    ctl = Ctl(0b0001)
    guide = Guide(ctl)
    done = []
    guide.begin(0.0, F, lambda now, ok, out: done.append(ok), [])
    out = []
    guide.sensed(0.1, F, (P.dock_strength - 1, 0, 0), out)  # centred, not strong enough
    assert out == [(A.SENSE, F, None)]
    out = []
    guide.sensed(0.2, F, (P.dock_strength, 2, 0), out)  # strong, not centred: steer
    assert A.DOCK not in [op for op, _, _ in out]
    out = []
    guide.sensed(0.3, F, (P.dock_strength, 1, -1), out)
    assert out == [(A.DOCK, F, None)]
    out = []
    assert guide.latched(0.8, F, False, out)  # nothing caught: look again
    assert out == [(A.SENSE, F, None)] and done == []
    guide.sensed(0.9, F, strong(), [])
    assert guide.latched(1.4, F, True, [])
    assert done == [True]
    assert not guide.latched(1.5, F, True, [])  # not ours any more


def test_guidance_tries_the_latch_after_its_patience_and_fails_at_its_deadline():
    ctl = Ctl(0b0001)
    guide = Guide(ctl)
    done = []
    guide.begin(0.0, F, lambda now, ok, out: done.append((now, ok)), [])
    for k in range(P.guide_patience - 1):
        out = []
        guide.sensed(0.1 * (k + 1), F, None, out)
        assert out == [(A.SENSE, F, None)]
    out = []
    guide.sensed(1.0, F, None, out)
    assert out == [(A.DOCK, F, None)]  # nothing sensed for long: let the latch try
    guide.latched(1.5, F, False, [])
    out = []
    guide.sensed(P.guide_timeout, F, strong(), out)
    assert out == [] and done == [(P.guide_timeout, False)]


def test_a_dock_step_is_guided_and_its_outcome_is_the_guidance_outcome():
    plan = Plan(Ctl(0b0001))
    out = []
    plan.begin(0.0, (((), F, DO_DOCK),), MOVE, 0, out)
    assert (A.SENSE, F, None) in out and A.DOCK not in [op for op, _, _ in out]
    plan.sensed(0.1, F, strong(), out := [])
    assert out == [(A.DOCK, F, None)]
    plan.docked(0.6, F, True, out := [])
    assert plan.ctl.finished == [(MOVE, 0)]


def test_a_posed_module_keeps_its_pose_under_reconfigure_and_gives_it_up_after():
    from conro.rules import default_rules

    ctl = Controller(1, P, default_rules())
    ctl.pitch = 150
    ctl.posed = True
    neg = SimpleNamespace(
        task=RECONFIGURE, gait=0, role=(0, 0, 0, 0), axial=0, total=3, ref=0.0, lead=0.0
    )
    out = []
    ctl.behaviour_start(0.0, neg, out)
    assert A.JOINT not in [op for op, _, _ in out] and ctl.pitch == 150
    ctl.posed = False
    out = []
    ctl.behaviour_start(0.0, neg, out)  # not posed: the safe pose
    assert (A.JOINT, PITCH, 127) in out
    ctl.pitch, ctl.posed = 150, True
    neg.task = MOVE
    ctl.behaviour_start(0.0, neg, [])
    assert not ctl.posed


def test_guidance_that_cannot_steer_tries_the_latch_after_its_patience():
    # strong but off-centre: where its joints cannot turn the connector (the other half is
    # not the held one, or the yaw joint is at its limit) the guide must not read forever
    for topo, yaw in ((0b0010, 127), (0b0001, 254)):
        ctl = Ctl(topo)
        ctl.yaw = yaw
        guide = Guide(ctl)
        guide.begin(0.0, F, lambda *a: None, [])
        for k in range(P.guide_patience - 1):
            out = []
            guide.sensed(0.1 * (k + 1), F, (250, 2, 0), out)
            assert out == [(A.SENSE, F, None)] and ctl.yaw == yaw
        out = []
        guide.sensed(1.0, F, (250, 2, 0), out)
        assert out == [(A.DOCK, F, None)]


def test_guidance_that_steers_is_patient_only_with_readings_it_cannot_improve():
    ctl = Ctl(0b0001)
    guide = Guide(ctl)
    guide.begin(0.0, F, lambda *a: None, [])
    for k in range(3 * P.guide_patience):  # it turns every time: no latch yet
        out = []
        guide.sensed(0.1 * (k + 1), F, (250, 2 if k % 2 else -2, 0), out)
        assert A.DOCK not in [op for op, _, _ in out]


def test_a_long_motion_has_its_deadline_after_its_end():
    origin = Plan(Ctl())
    out = []
    steps = (((((F,), 150, 127),), 35.0, DO_MOVE), ((), F, DO_DOCK))
    origin.begin(0.0, steps, MOVE, 0, out)
    (wait,) = [b for op, a, b in out if op == A.TIMER and a & SLOT_MASK == SLOT_PLAN]
    assert wait == pytest.approx(origin.start + 35.0 + P.step_timeout)
    assert wait > 35.0 + P.step_timeout
    out = []
    origin._reply(36.0, 0, True, (0, 0), out)  # the motion's outcome, late but in time
    (wait,) = [b for op, a, b in out if op == A.TIMER and a & SLOT_MASK == SLOT_PLAN]
    assert wait == P.step_timeout  # a dock's deadline is the step timeout


def test_another_task_agreed_supersedes_the_plan_everywhere():
    origin = Plan(Ctl(0b0001))
    out = []
    origin.begin(0.0, (((), F, DO_DOCK), ((), F, DO_UNDOCK)), MOVE, 0, out)
    (key,) = [a for op, a, b in out if op == A.TIMER and a & SLOT_MASK == SLOT_PLAN]
    assert origin.guide.state != 0  # guiding
    out = []
    origin.abandon(1.0, out)
    assert out == [(A.NOTE, "plan_superseded", 0)] and origin.steps == ()
    # what was under way is dropped: readings, the latch, the outcome, the deadline
    for event in (
        lambda o: origin.sensed(1.1, F, strong(), o),
        lambda o: origin.docked(1.2, F, True, o),
        lambda o: origin._reply(1.3, 0, True, (0, 0), o),
        lambda o: origin.on_timer(P.step_timeout, key_token(key), o),
    ):
        out = []
        event(out)
        assert out == []
    assert origin.ctl.finished == [] and origin.ctl.sent == []  # no hand-over: the winner runs
    # a module moving for the plan stops at once
    actor = Plan(Ctl())
    msg = encode_move(0, 200, 127, 2.0, (0, 0), (0, 0))
    actor.on_move(0.0, B, *decode_move(msg)[:-1], 0.0, out := [])
    actor.abandon(0.5, out := [])
    assert out == []  # nothing of a plan's own here
    actor.on_ramp_timer(0.6, actor.ramp.token, out)
    assert out == [] and actor.ctl.sent == []  # no more steps, no outcome


def test_a_module_acting_or_letting_go_for_a_superseded_plan_drops_it():
    # a dock carried out for an origin one hop back: no outcome once superseded
    actor = Plan(Ctl(0b0001))
    actor.on_plan(0.0, B, 0, DO_DOCK, F, (0, 0), (0, 0), [])
    assert actor.acting is not None
    actor.abandon(0.5, [])
    actor.docked(1.0, F, True, out := [])
    assert out == [] and actor.ctl.sent == []
    # an undock confirmed first: it lets go no more
    cutter = Plan(Ctl())
    cutter.on_plan(0.0, B, 0, DO_UNDOCK, B, (0, 0), (0, 0), [])
    assert cutter.letting_go == B
    cutter.abandon(0.5, [])
    cutter.delivered(0.6, B, K_PLAN_DONE, out := [])
    assert out == []


def test_a_motion_timer_that_lands_a_hair_before_the_start_moves_at_once():
    ramp = Ramp(Ctl())
    out = []
    ramp.run(0.0, 1.0, 2.0, 137, 127, lambda now, out: None, out)
    (key,) = [a for op, a, b in out if op == A.TIMER]
    out = []
    ramp.on_timer(1.0 - 1e-12, key_token(key), out)  # float rounding of the start
    assert (A.JOINT, PITCH, 127) not in out  # no re-arm for the last picosecond:
    assert [op for op, _, _ in out] == [A.TIMER] and out[0][2] > 0.1  # the next step's wait
