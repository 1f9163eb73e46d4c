"""The simulator's event queue (a calendar queue, sim/engine.py) serves entries in exactly
the (time, seq) order of one binary heap: the same runs, byte for byte."""

import heapq
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from conro.scenario import run_scenario
from conro.sim import world as world_module
from conro.sim.engine import Engine
from stormcampaign import as_scenario, make_storm

ROOT = Path(__file__).resolve().parent.parent
PAPER = sorted(p.name for p in (ROOT / "scenarios").glob("*.yaml"))

# Delays as the world makes them: at once, a bit time, frames, timers, ticks, far ahead.
DELAYS = st.sampled_from([0.0, 1e-4, 0.003, 0.0125, 0.05, 0.4, 0.41, 2.0, 37.5])


@settings(max_examples=300, deadline=None)
@given(
    st.sampled_from([0.0125, 0.001, 0.5, 3.0, float("inf")]),
    st.lists(st.one_of(st.none(), DELAYS, st.floats(0.0, 5.0)), max_size=300),
)
def test_the_calendar_queue_pops_in_the_order_of_one_heap(width, ops):
    eng, ref, now, got, want = Engine(width), [], 0.0, [], []
    for op in ops:
        if op is None:  # a pop, then the clock is at that entry
            a, b = eng.pop(), heapq.heappop(ref) if ref else None
            got.append(a)
            want.append(b)
            if a is not None:
                now = a[0]
        else:
            eng.at(now + op, 0, len(got))
            heapq.heappush(ref, (now + op, eng.seq, 0, len(got), None, None))
    while ref:
        got.append(eng.pop())
        want.append(heapq.heappop(ref))
    assert got == want and eng.pop() is None and len(eng) == 0


def _bytes(source):
    result = run_scenario(source, trace=True, physics=False)
    return result.to_json(), result.world.obs.jsonl()


def _both(source, monkeypatch):
    fast = _bytes(source)
    monkeypatch.setattr(world_module, "BUCKETS_PER_TICK", 0)  # one bucket: a plain binary heap
    assert _bytes(source) == fast


@pytest.mark.parametrize("name", PAPER)
def test_the_paper_scenarios_give_the_same_bytes_as_with_one_heap(name, monkeypatch):
    _both(str(ROOT / "scenarios" / name), monkeypatch)


def test_a_refill_keeps_what_the_heap_still_holds():
    eng = Engine(1.0)
    for t in (0.75, 0.5, 2.5, 1.5, 0.25):  # buckets 0 (the heap), 2 and 1
        eng.at(t, 0, int(t * 4))
    assert eng.refill() and eng.bucket == 1  # bucket 1 joins the three of bucket 0
    assert [eng.pop()[0] for _ in range(5)] == [0.25, 0.5, 0.75, 1.5, 2.5]
    assert eng.pop() is None and len(eng) == 0 and not eng.due(10.0)


@settings(max_examples=8, deadline=None)
@given(st.integers(0, 10**6))
def test_random_storms_give_the_same_bytes_as_with_one_heap(seed):
    with pytest.MonkeyPatch.context() as mp:
        _both(as_scenario(make_storm(seed, max_modules=60)), mp)


def test_a_time_that_is_not_a_float_pops_as_given():
    # A scenario's integer time stays an int through the queue in both builds (the
    # compiled one keeps it beside its arrays: sim/engine.py `exact`), in the heap and in
    # a later bucket; a float time pops as the float.
    eng = Engine()
    eng.at(0, 1, 2)
    eng.at(5, 1, 3)
    eng.at(5.0, 1, 4)
    got = [eng.pop() for _ in range(3)]
    assert [(type(e[0]), e[0], e[3]) for e in got] == [(int, 0, 2), (int, 5, 3), (float, 5.0, 4)]
    assert eng.pop() is None and not eng.exact
