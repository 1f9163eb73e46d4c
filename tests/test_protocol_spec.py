"""The protocol end to end on small robots, to the frame and the microsecond.

Clocks do not drift here (drift_ppm 0), so every time follows from the link timing of SPEC
section 4: a hop of an n-byte frame is T3 + 10·n/baud.  One wave on a snake of three is six
frames in a fixed order; every module starts its behaviour at the same instant, the root's
end plus the lead; the root re-sends the reference on schedule; a cut is seen within its
bound and a new link within two pulse spacings.
"""

import pytest

from conro.core.messages import ECHO_SIZE, EXPLORE_SIZE, START_SIZE, SYNC_SIZE
from conro.core.params import LinkParams
from conro.core.tasks import make_task
from conro.core.wire import OVERHEAD
from conro.sim.build import make_world, schedule
from conro.sim.observer import Observer

P = LinkParams(drift_ppm=0)
SYNC_PERIOD = P.sync_period
T0 = 2.5  # probing has settled by now


def hop(payload):
    return P.t3 + P.frame_time(payload + OVERHEAD)


def run(robot, until, task_at="m1", **kw):
    world = make_world(robot, params=P, seed=1, observer=Observer(frames=True), **kw)
    world.schedule(T0, "task", (task_at, make_task("move")))
    world.run(until)
    return world


def events(world, *kinds, since=T0):
    return [r for r in world.obs.dicts() if r["ev"] in kinds and r["t"] >= since]


def test_one_wave_on_a_snake_of_three_is_six_frames_in_order_at_their_hop_times():
    world = run("snake:3", T0 + 1.0)
    got = [(r["m"], r["ev"], r["c"], r["n"]) for r in events(world, "frame_arrived")][:6]
    explore, echo, start = (x + OVERHEAD for x in (EXPLORE_SIZE, ECHO_SIZE, START_SIZE))
    assert got == [
        ("m2", "frame_arrived", "b", explore),
        ("m3", "frame_arrived", "b", explore),
        ("m2", "frame_arrived", "f", echo),
        ("m1", "frame_arrived", "f", echo),
        ("m2", "frame_arrived", "b", start),
        ("m3", "frame_arrived", "b", start),
    ]
    times = [r["t"] for r in events(world, "frame_arrived")][:6]
    h = (hop(EXPLORE_SIZE),) * 2 + (hop(ECHO_SIZE),) * 2 + (hop(START_SIZE),) * 2
    expected, t = [], T0
    for dt in h:
        t += dt
        expected.append(t)
    assert times == pytest.approx(expected, abs=1e-8)
    (end,) = [r["t"] for r in events(world, "terminated")]
    assert end == pytest.approx(expected[3], abs=1e-8)  # the root has every answer
    assert len(events(world, "frame_sent", since=T0)) == 6  # nothing else was said


def test_every_module_starts_its_behaviour_at_the_roots_end_plus_the_lead():
    world = run("snake:5", T0 + 3.0, task_at="m2")
    (end,) = [r["t"] for r in events(world, "terminated")]
    # From m2 the tree is 3 deep (m5); the lead lets START reach the deepest: 4 hops.
    lead = 4 * hop(START_SIZE)
    starts = {r["m"]: r["t"] + r["arg"][2] for r in events(world, "behaviour")}
    assert sorted(starts) == ["m1", "m2", "m3", "m4", "m5"]
    for name, t in starts.items():
        assert t == pytest.approx(end + lead, abs=2e-6), name  # the age is a 32-bit float


def test_modules_that_hear_the_end_last_still_start_in_step():
    world = run("snake:9", T0 + 4.0, task_at="m1")
    (end,) = [r["t"] for r in events(world, "terminated")]
    lead = 9 * hop(START_SIZE)  # height 8 below the root, plus one
    for r in events(world, "behaviour"):
        assert r["t"] + r["arg"][2] == pytest.approx(end + lead, abs=2e-6), r["m"]
        assert r["arg"][2] >= 0.0
    last = max(r["t"] for r in events(world, "agreed"))
    assert last == pytest.approx(end + 8 * hop(START_SIZE), abs=1e-6)
    assert last <= end + lead


def test_the_root_resends_the_reference_every_sync_period_down_the_tree():
    world = run("snake:3", T0 + 3 * SYNC_PERIOD + 1.0)
    (end,) = [r["t"] for r in events(world, "terminated")]
    syncs = [r["t"] for r in events(world, "frame_sent") if r["m"] == "m1"]
    syncs = [t for t in syncs if t > end + 1.0]
    assert syncs == pytest.approx([end + k * SYNC_PERIOD + P.t3 for k in (1, 2, 3)], abs=1e-6)
    relayed = [r["t"] for r in events(world, "frame_sent") if r["m"] == "m2" and r["t"] > end + 1.0]
    assert relayed == pytest.approx(
        [end + k * SYNC_PERIOD + P.t3 + hop(SYNC_SIZE) for k in (1, 2, 3)], abs=1e-6
    )


def test_a_cut_is_seen_by_both_ends_within_one_period_one_tick_and_t1():
    world = make_world("snake:2", params=P, seed=2)
    world.run(3.0)
    schedule(world, 3.0, "detach", "m1.f-m2.b")
    world.run(6.0)
    seen = {name: t - 3.0 for t, name, _, _ in world.obs.detections if t > 3.0}
    assert set(seen) == {"m1", "m2"}
    bound = P.probe_period + P.tick + P.t1
    assert all(P.probe_period - P.tick < d <= bound + 1e-9 for d in seen.values()), seen


def test_a_new_link_is_seen_by_both_ends_within_two_pulse_spacings():
    world = make_world({"modules": ["a", "b"], "links": []}, params=P, seed=2)
    world.run(3.0)
    schedule(world, 3.0, "attach", "a.f-b.b")
    world.run(5.0)
    seen = {name: t - 3.0 for t, name, _, _ in world.obs.detections if t > 3.0}
    assert set(seen) == {"a", "b"} and max(seen.values()) <= 2 * P.tick + 1e-9


def test_a_re_negotiation_after_a_cut_is_one_wave_in_each_piece():
    world = run("snake:6", T0 + 2.0)
    before = dict(world.frames_by_kind)
    schedule(world, T0 + 2.0, "detach", "m3.f-m4.b")
    world.run(T0 + 6.0)
    after = {k: world.frames_by_kind.get(k, 0) - before.get(k, 0) for k in (3, 4, 5)}
    # Each piece of three: its detecting end initiates once: 2 EXPLORE, 2 ECHO, 2 START.
    assert after == {3: 4, 4: 4, 5: 4}
    totals = {world.controller(f"m{i}").neg.total for i in range(1, 7)}
    assert totals == {3}


def test_a_plan_runs_through_the_controllers_and_hands_over_to_move():
    # m2 lets m3 go, then docks it again (m3 stays where it was: within capture range).
    from conro.core.plan import DO_DOCK, DO_UNDOCK
    from conro.core.tasks import task_code

    world = make_world("snake:3", params=P, seed=1, observer=Observer(frames=True))
    steps = (((), 3, DO_UNDOCK), ((), 3, DO_DOCK))
    task = make_task("reconfigure", 1) + (steps, task_code("move"))
    world.schedule(T0, "task", ("m2", task))
    world.run(T0 + 6.0)
    notes = [(r["m"], r["ev"], r.get("ok")) for r in events(world, "undock", "dock")]
    assert notes == [("m2", "undock", True), ("m2", "dock", True)]
    (done,) = [r for r in events(world, "plan_done")]
    assert done["m"] == "m2" and done["arg"] == 2
    negs = [world.controller(f"m{i}").neg for i in (1, 2, 3)]
    assert {n.task for n in negs} == {task_code("move")} and {n.total for n in negs} == {3}
    assert {n.key[0] for n in negs} == {1}  # the plan's priority carries over


def test_a_neighbour_gone_resets_the_connectors_link_state():
    # m1 asks m2, which has died, to take a frame: T1 passes, m1 finds f gone.
    world = make_world("snake:2", params=P, seed=3)
    world.run(T0)
    link = world.controller("m1").link or world.controller("m1")._link()
    link.set_field(link_module().RX_TAG + 3, 1)
    link.set_field(link_module().TX_TAG + 3, 1)
    world.schedule(T0, "fail", "m2")
    world.schedule(T0 + 0.01, "send", ("m1", 3, b"x"))
    world.run(T0 + 0.2)
    assert world.controller("m1").topology == 0
    assert (
        link.fields()[link_module().RX_TAG + 3] == 255
        and link.fields()[link_module().TX_TAG + 3] == 3
    )


def link_module():
    from conro.core import link

    return link


def test_a_frame_given_up_is_noted_with_its_connector_and_kind():
    from conro.core.controller import Controller
    from conro.core.registry import K_APP

    def timer(acts):
        (key,) = [k for op, k, _ in acts if op == 4]
        return key

    ctl = Controller(1, P)
    ctl.start(0.0)
    deadline = timer(ctl.send(0.0, 3, b"x"))  # REQ: T1, later the ack deadline
    for _ in range(P.max_tries):
        ctl.on_line(0.0, 3, 1)  # answered: the frame goes, and is lost
        acts = ctl.on_timer(0.0, deadline)  # no acknowledgement: retry or give up
        backoff = timer(acts)
        ctl.on_line(0.0, 3, 0)  # the receiver's T2 runs out
        deadline = timer(ctl.on_timer(0.0, backoff)) if ("gave_up" not in str(acts)) else None
    assert ("gave_up", (3, K_APP)) in [(w, d) for op, w, d in acts if op == 8]
    assert [w for op, w, d in acts if op == 8].count("retry") == 0


def test_a_plan_travels_to_the_module_that_acts_and_its_outcome_comes_back():
    # m1 has m2 let m3 go and dock it again, then has m2 let m1 itself go: that undock
    # would cut the way back, so m2 confirms first and lets go once its DONE has crossed.
    from conro.core.plan import DO_DOCK, DO_UNDOCK, DONE_SIZE, PLAN_SIZE
    from conro.core.tasks import task_code

    world = make_world("snake:3", params=P, seed=1, observer=Observer(frames=True))
    steps = (((3,), 3, DO_UNDOCK), ((3,), 3, DO_DOCK), ((3,), 0, DO_UNDOCK))
    task = make_task("reconfigure", 1) + (steps, task_code("move"))
    world.schedule(T0, "task", ("m1", task))
    world.run(T0 + 8.0)
    notes = [(r["m"], r["ev"], r.get("ok")) for r in events(world, "undock", "dock")]
    assert notes == [("m2", "undock", True), ("m2", "dock", True), ("m2", "undock", True)]
    (done,) = events(world, "plan_done")
    assert done["m"] == "m1" and done["arg"] == 3
    frames = [(r["m"], r["n"] - OVERHEAD) for r in events(world, "frame_arrived")]
    assert frames.count(("m2", PLAN_SIZE)) == 3 and frames.count(("m1", DONE_SIZE)) == 3
    m1, m2 = world.controller("m1"), world.controller("m2")
    assert m1.sent >= 3 and m2.received >= 3 and m2.sent >= 3 and m1.received >= 3
    assert m1.topology == 0 and m2.neg.total == 2  # m1 alone; m2 and m3 agreed as two


def test_a_plan_step_never_confirmed_fails_at_its_deadline_and_hands_over():
    # m2 fails just before m1's plan asks it to act: nobody confirms the step.
    from conro.core.plan import DO_UNDOCK
    from conro.core.tasks import task_code

    world = make_world("snake:2", params=P, seed=1, observer=Observer(frames=True))
    world.schedule(T0 - 0.01, "fail", "m2")
    task = make_task("reconfigure", 1) + ((((3,), 0, DO_UNDOCK),), task_code("move"))
    world.schedule(T0, "task", ("m1", task))
    world.run(T0 + P.step_timeout + 1.0)
    (failed,) = events(world, "plan_failed")
    assert failed["m"] == "m1" and failed["t"] == pytest.approx(T0 + P.step_timeout)
    assert events(world, "plan_done") == [] and events(world, "undock") == []
    assert world.controller("m1").neg.task == task_code("move")  # `then` taken up alone
