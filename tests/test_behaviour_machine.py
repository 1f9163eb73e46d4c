"""Running a behaviour (core/behaviour.py) keyframe by keyframe: the wait for the common
start, the keyframe a phase and a time give, the timers between keyframes, a stale timer
after a stop, a moved reference; and the hold table every module knows without rules."""

import pytest

from conro.core import actions as A
from conro.core.behaviour import RUNNING, STOPPED, WAITING, Runner
from conro.core.controller import Controller
from conro.core.joints import PITCH, YAW
from conro.core.params import LinkParams
from conro.core.registry import SLOT_BEHAVIOUR, key_slot, key_token
from conro.core.rules import ANY, RuleTable, hold_table
from conro.core.shape import GAIT_NAMES

WAVE = ("wave", 2.0, (10, 20, 30, 40), (50,))  # 4 keyframes of 0.5 s
SWAY = ("sway", 1.0, (127,), (1, 2, 3, 4, 5))  # pitch constant, 5 yaw keyframes


class Joints:
    """The controller as a runner sees it."""

    def __init__(self):
        self.moves = []

    def move_joint(self, joint, step, out):
        assert isinstance(out, list)
        self.moves.append((joint, step))
        out.append((A.JOINT, joint, step))


def timers(out):
    return [(key, delay) for op, key, delay in out if op == A.TIMER]


def started(start=1.0, now=0.0, phase=0.0, beh=WAVE):
    joints = Joints()
    runner = Runner(joints)
    out = []
    runner.run(now, 3, beh, phase, start, out)
    return runner, joints, out


def test_before_the_start_the_runner_waits_for_it_with_one_timer():
    runner, joints, out = started(start=1.0, now=0.25)
    assert [(w, d) for op, w, d in out if op == A.NOTE] == [("behaviour", (3, 0.0, 0.75))]
    ((key, delay),) = timers(out)
    assert key_slot(key) == SLOT_BEHAVIOUR and delay == 0.75
    assert joints.moves == [] and runner.state == WAITING


def test_at_the_start_the_phase_picks_the_keyframe_and_the_next_timer_its_end():
    runner, joints, out = started(start=1.0, now=0.0, phase=0.25)
    ((key, _),) = timers(out)
    out = []
    runner.on_timer(1.0, key_token(key), out)
    assert joints.moves == [(PITCH, 20), (YAW, 50)]  # phase 1/4 of 4 keyframes: number 1
    ((_, delay),) = timers(out)
    assert delay == pytest.approx(0.5)  # the rest of keyframe 1
    assert runner.state == RUNNING


def test_mid_cycle_the_keyframe_follows_the_clock():
    runner, joints, out = started(start=1.0, now=2.3)  # 1.3 s in: 0.65 of the cycle
    assert joints.moves == [(PITCH, 30), (YAW, 50)]
    ((_, delay),) = timers(out)
    assert delay == pytest.approx(0.2)  # until 1.5 s in
    assert [d for op, w, d in out if op == A.NOTE][0][2] == 0.0  # late: no wait


def test_the_longer_of_the_two_joint_lists_sets_the_keyframes():
    runner, joints, out = started(start=0.0, now=0.45, beh=SWAY)  # 0.45 of 5 keyframes
    assert joints.moves == [(PITCH, 127), (YAW, 3)]
    ((_, delay),) = timers(out)
    assert delay == pytest.approx(0.15)


def test_a_negative_phase_runs_behind():
    _, joints, _ = started(start=0.0, now=0.0, phase=-0.25)
    assert joints.moves == [(PITCH, 40), (YAW, 50)]  # three quarters: keyframe 3


def test_a_timer_replaced_or_stopped_is_ignored():
    runner, joints, out = started(start=1.0, now=0.0)
    ((old, _),) = timers(out)
    runner.stop()
    assert runner.state == STOPPED
    out = []
    runner.on_timer(1.0, key_token(old), out)
    assert out == [] and joints.moves == []
    out = []
    runner.run(0.5, 3, WAVE, 0.0, 1.0, out)
    ((new, _),) = timers(out)
    assert new != old
    out = []
    runner.on_timer(1.0, key_token(old), out)  # the first run's timer, after a new run
    assert out == [] and joints.moves == []
    runner.on_timer(1.0, key_token(new), out)
    assert joints.moves == [(PITCH, 10), (YAW, 50)]


def test_a_new_behaviour_commands_its_first_keyframe_even_at_the_same_number():
    runner, joints, out = started(start=0.0, now=0.6, phase=0.0)  # keyframe 1 of WAVE
    assert joints.moves[-2:] == [(PITCH, 20), (YAW, 50)]
    other = ("other", 2.0, (60, 70, 80, 90), (51,))
    runner.run(0.6, 4, other, 0.0, 0.0, [])  # also at keyframe 1: still commanded
    assert joints.moves[-2:] == [(PITCH, 70), (YAW, 51)]


def test_a_moved_reference_moves_the_keyframe():
    runner, joints, _ = started(start=0.0, now=0.1)
    assert joints.moves == [(PITCH, 10), (YAW, 50)]
    out = []
    runner.resync(0.1, -0.5, out)  # the reference was half a keyframe earlier
    assert joints.moves[-2:] == [(PITCH, 20), (YAW, 50)]
    ((_, delay),) = timers(out)
    assert delay == pytest.approx(0.4)
    stopped = Runner(Joints())
    out = []
    stopped.resync(0.1, 0.0, out)  # nothing to follow
    assert out == []


def test_without_rules_every_module_holds_still_in_every_role():
    hold = hold_table(GAIT_NAMES)
    for role in ((0, 0, 0, 0), (2, 1, 0, 3), (3, 0, 9, 2)):
        assert hold.select(1, 4, role, -3, 7) == (0, 0.0)
    assert hold.gaits == GAIT_NAMES
    (rule,) = hold.rules
    assert rule[:4] == (ANY, ANY, ANY, ANY) and rule[4:6] == (0, 65535)


def test_a_behaviour_late_by_more_than_the_lead_starts_at_once_in_step():
    # With a tiny lead START reaches the far modules after the common start: they join the
    # cycle where it is, and say they waited 0.
    from conro.core.tasks import make_task
    from conro.sim.build import make_world

    params = LinkParams(drift_ppm=0, max_lead=0.01)
    world = make_world("snake:6", params=params, seed=2)
    world.schedule(2.5, "task", ("m1", make_task("move")))
    world.run(5.0)
    waits = [r["arg"][2] for r in world.obs.dicts() if r["ev"] == "behaviour"]
    assert len(waits) == 6 and waits.count(0.0) >= 4 and min(waits) >= 0.0
    leads = [world.controller(f"m{i}").neg.lead for i in range(1, 7)]
    assert leads == pytest.approx([0.01] * 6)


def test_a_controller_without_rules_holds_its_joints_straight():
    ctl = Controller(1, LinkParams())
    assert ctl.rules.behaviours == (("hold", 1.0, (127,), (127,)),)


def test_a_phase_a_hair_below_a_whole_cycle_is_the_last_keyframe():
    # (-1e-20) % 1.0 rounds to 1.0: the keyframe number must not run past the last one.
    _, joints, _ = started(start=0.0, now=0.0, phase=-1e-20)
    assert joints.moves == [(PITCH, 40), (YAW, 50)]


def test_a_constant_pose_is_commanded_once_and_sets_no_timer():
    _, joints, out = started(start=0.0, now=0.3, beh=("still", 1.0, (5,), (7,)))
    assert joints.moves == [(PITCH, 5), (YAW, 7)]
    assert timers(out) == []
    _, joints, out = started(start=0.0, now=0.3, beh=("two", 1.0, (5, 6), (7,)))
    assert joints.moves == [(PITCH, 5), (YAW, 7)]
    ((_, delay),) = timers(out)  # two keyframes: the next one comes at 0.5 s
    assert delay == pytest.approx(0.2)


class Agreed:
    """What behaviour_start reads of a finished negotiation."""

    def __init__(self, task=1, gait=0, role=(0, 0, 0, 0), axial=2, total=8, ref=10.0, lead=0.5):
        self.task, self.gait, self.role, self.axial, self.total = task, gait, role, axial, total
        self.ref, self.lead = ref, lead


def test_the_controller_runs_the_rule_it_selects_at_its_phase_from_the_reference_and_lead():
    table = RuleTable(
        GAIT_NAMES,
        (("still", 1.0, (5,), (7,)), ("nod", 2.0, (10, 20), (30,)), ("sway", 1.0, (127,), (1, 2))),
        (
            (
                1,
                ANY,
                ANY,
                ANY,
                0,
                9,
                1,
                (0.0, 0.0, 0.0, 0.0, 0.0, 0.5),
            ),  # move: phase from axial/total
            (2, ANY, ANY, ANY, 0, 9, 0, (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)),  # stop: a constant pose
            (3, ANY, ANY, ANY, 0, 9, 2, (0.25, 0.0, 0.0, 0.0, 0.0, 0.0)),
        ),
    )
    ctl = Controller(1, LinkParams(), table)
    out = []
    ctl.behaviour_start(0.0, Agreed(), out)
    assert [b for op, a, b in out if op == A.NOTE and a == "behaviour"] == [(1, 0.125, 10.5)]
    assert [(k, d) for k, d in timers(out)] and ctl.runner.state == WAITING  # until 10.5
    out = []
    ctl.behaviour_start(0.0, Agreed(task=2), out)  # a constant pose: at once, no runner
    assert [b for op, a, b in out if op == A.NOTE and a == "behaviour"] == [(0, 0.0, 0.0)]
    assert (A.JOINT, PITCH, 5) in out and (A.JOINT, YAW, 7) in out and timers(out) == []
    assert ctl.runner.state == STOPPED
    out = []
    ctl.behaviour_start(0.0, Agreed(task=3), out)  # one pitch, two yaw frames: a cycle
    assert [b for op, a, b in out if op == A.NOTE and a == "behaviour"] == [(2, 0.25, 10.5)]
    assert ctl.runner.state == WAITING


def test_a_new_agreement_stops_the_old_behaviour_whose_timer_is_then_stale():
    table = RuleTable(
        GAIT_NAMES,
        (("nod", 2.0, (10, 20), (30,)), ("sway", 1.0, (127,), (1, 2))),
        (
            (1, ANY, ANY, ANY, 0, 9, 0, (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)),
            (3, ANY, ANY, ANY, 0, 9, 1, (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)),
        ),
    )
    ctl = Controller(1, LinkParams(), table)
    out = []
    ctl.behaviour_start(0.0, Agreed(ref=0.0, lead=0.5), out)
    ((old, _),) = timers(out)
    runner = ctl.runner
    out = []
    ctl.behaviour_start(0.1, Agreed(task=3, ref=0.0, lead=0.5), out)
    ((new, _),) = timers(out)
    assert ctl.runner is runner and old != new  # one runner, its timer replaced
    assert ctl.on_timer(0.5, old) == []  # the old behaviour's keyframe never comes
