"""Quiet probing folded into the host (sim/world.py, "quiet probing, folded") changes no
byte: the paper's scenarios and random storms give the same result, trace and counts of
events and pulses as with every tick and pulse an event of its own (sim/world.py FOLD_QUIET =
False), and the fold did fold (else these would compare the reference with itself)."""

from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from conro.scenario import run_scenario
from conro.sim import world as world_module
from conro.sim.build import make_world
from stormcampaign import as_scenario, make_storm

ROOT = Path(__file__).resolve().parent.parent
PAPER = sorted(p.name for p in (ROOT / "scenarios").glob("*.yaml"))


def _run(source):
    r = run_scenario(source, trace=True, physics=False)
    w = r.world
    return (r.to_json(), w.obs.jsonl(), w.events, w.pulses, w.pulses_lost), w.folds


def _same(source):
    got, folds = _run(source)
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(world_module, "FOLD_QUIET", False)
        want, none = _run(source)
    assert none == 0
    assert got == want
    return folds


@pytest.mark.parametrize("name", PAPER)
def test_the_paper_scenarios_give_the_same_bytes_folded(name):
    folds = _same(str(ROOT / "scenarios" / name))
    assert folds > 0


def _lossless(storm):
    """The storm with no loss at all (under loss nothing is folded)."""
    s = as_scenario(storm)
    s["link"] = dict(s["link"], loss=0.0)
    s["events"] = [e for e in s["events"] if "loss" not in e]
    return s


@settings(max_examples=12, deadline=None)
@given(st.integers(0, 10**6))
def test_random_lossless_storms_give_the_same_bytes_folded(seed):
    assert _same(_lossless(make_storm(seed, max_modules=60))) > 0


@settings(max_examples=6, deadline=None)
@given(st.integers(0, 10**6))
def test_random_storms_give_the_same_bytes_folded(seed):
    _same(as_scenario(make_storm(seed, max_modules=60)))


def test_counts_read_twice_are_the_same_and_a_sync_after_a_sync_does_nothing():
    r = run_scenario({"name": "s", "robot": "snake:6", "until": 5.0}, physics=False)
    w = r.world
    assert w.nfolded > 0  # a robot with nothing to do folds every module
    first = (w.events, w.pulses)
    ev = [c.prober.evidence() for c in w.ctl]
    w.sync()
    assert (w.events, w.pulses) == first and [c.prober.evidence() for c in w.ctl] == ev


@pytest.mark.parametrize("seed", [6, 23])
def test_bigger_lossless_storms_give_the_same_bytes_folded(seed):
    """Storms of 480 and 1,190 modules (bigger trees fold and unfold in more ways)."""
    assert _same(_lossless(make_storm(seed, max_modules=2000))) > 1000


def test_a_tick_folds_only_if_every_neighbour_is_folded_or_pulsed_it_last():
    """The fold's rule (sim/world.py, _fold_tick), asked directly of a settled snake:3:
    the end module m1 may fold while its neighbour m2 is folded, or real with its latest
    tick having pulsed m1; not while m2's latest tick left m1 out (m1's evidence could
    then fall silent before m2 ticks again), nor with its connectors not the live links."""
    from conro.sim.world import _fold_tick

    world = make_world("snake:3", seed=2)
    world.run(2.0)
    assert list(world.folded) == [1, 1, 1]  # nothing to do: all folded
    m1, m2 = world.index["m1"], world.index["m2"]
    ctl = world.ctl[m1]
    (c,) = [c for c in range(4) if world.peer[m1 * 4 + c] >= 0]
    c2 = world.peer[m1 * 4 + c] & 3  # m2's connector facing m1
    t, step = world.engine.now, world.p.tick / world.rate[m1]

    def fold_m1(m2_folded, m2_pulsed):
        if world.folded[m1]:  # (undo the previous answer's fold)
            world.folded[m1] = 0
            world.nfolded -= 1
        world.folded[m2] = m2_folded
        world.pulsed[m2] = m2_pulsed
        return _fold_tick(world, m1, ctl, t, step)

    assert fold_m1(1, 0)  # m2 folded: its folded pulses keep coming
    assert fold_m1(0, 1 << c2)  # m2 real, its latest tick pulsed m1
    assert not fold_m1(0, 15 & ~(1 << c2))  # m2's latest tick left m1 out
    pr = ctl.prober
    for field, value in (("suspect", 1 << c), ("alert", 1), ("swapped", 1 << c)):
        was = getattr(pr, field)
        setattr(pr, field, value)  # a PING under way, a check due, a swap to report
        assert not fold_m1(1, 15), field
        setattr(pr, field, was)
    pr.ticks = world.p.settle_ticks  # not settled yet
    assert not fold_m1(1, 15)
    pr.ticks = world.p.settle_ticks + 1
    assert fold_m1(1, 15)
    ctl.prober.topo &= ~(1 << c)  # m1 holds the live link inactive
    assert not fold_m1(1, 15)
