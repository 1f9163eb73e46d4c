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
