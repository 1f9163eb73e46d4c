"""Quiet probing folded into the host (sim/world.py, "quiet probing, folded") changes no
byte: the paper's scenarios and random storms give the same result, trace and counts of
events and pulses as with every tick and pulse an event of its own (World.fold_quiet =
False), and the fold did fold (else these would compare the reference with itself)."""

from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from conro.scenario import run_scenario
from conro.sim.world import World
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
        mp.setattr(World, "fold_quiet", False)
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
    ev = [bytes(c.prober.last_ev) for c in w.ctl]
    w.sync()
    assert (w.events, w.pulses) == first and [bytes(c.prober.last_ev) for c in w.ctl] == ev


@pytest.mark.parametrize("seed", [6, 23])
def test_bigger_lossless_storms_give_the_same_bytes_folded(seed):
    """Storms of 480 and 1,190 modules (bigger trees fold and unfold in more ways)."""
    assert _same(_lossless(make_storm(seed, max_modules=2000))) > 1000
