"""FEATURE under a storm of topology changes (hypothesis).

Random robots take random cuts, joins, additions, removals and failures at random times,
during negotiations too.  After the last change, within the recovery bound, every component
of the live robot agrees on one task and runs one gait: the one its shape calls for.
"""

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from conro.core.negotiation import DONE
from conro.core.tasks import make_task
from conro.model import Configuration
from conro.model.random_shapes import random_configuration
from conro.rules import default_rules
from conro.scenario.epochs import components
from conro.sim.build import make_world, schedule

from shapeoracle import classify

GAITS = default_rules().gaits
SETTLE_AFTER = 12.0  # seconds after the last change (bench/recovery.py supports far less)


def live_configuration(world):
    names, peer = world.names, world.peer
    live = [i for i in range(len(names)) if world.alive[i] and world.present[i]]
    links = []
    for i in live:
        for c, letter in ((1, "l"), (2, "r"), (3, "f")):
            q = peer[i * 4 + c]
            if q >= 0 and world.alive[q >> 2]:
                links.append(f"{names[i]}.{letter}-{names[q >> 2]}.b")
    return Configuration([names[i] for i in live], links)


@st.composite
def storms(draw):
    n = draw(st.integers(2, 25))
    seed = draw(st.integers(0, 10**6))
    extra = draw(st.integers(0, 1))
    cfg = random_configuration(n, seed=seed, extra_links=extra, trees=1 + extra)
    steps = draw(
        st.lists(
            st.tuples(
                st.sampled_from(["detach", "attach", "add", "remove", "fail"]),
                st.floats(1.0, 10.0),
                st.integers(0, 10**6),
            ),
            max_size=6,
        )
    )
    # One hand: changes come at least a second apart (FEATURE needs a change to be visible
    # to probing; a connector that leaves one partner and meets another at the very same
    # instant is not, see docs/protocol.md).  Negotiations still take longer than that.
    spaced, last = [], -1.0
    for what, t, pick in sorted(steps, key=lambda s: s[1]):
        t = max(t, last + 1.0)
        spaced.append((what, t, pick))
        last = t
    return cfg, seed, spaced


def apply_storm(world, cfg, steps):
    """Schedule the steps that make sense on the configuration of their time."""
    failed, added = set(), 0
    for what, t, pick in steps:
        live = [m for m in cfg.modules if m not in failed]
        if what == "detach" and cfg.links:
            link = cfg.links[pick % len(cfg.links)]
            cfg = cfg.without_link(link)
            schedule(world, t, "detach", link)
        elif what in ("attach", "add"):
            males = [(m, c) for m in live for c in cfg.free_connectors(m) if c != "b"]
            if not males:
                continue
            m, c = males[pick % len(males)]
            if what == "add":
                added += 1
                name = f"X{added}"
                link = f"{m}.{c}-{name}.b"
                cfg = cfg.with_module(name, [link])
                schedule(world, t, "add", (name, [link]))
                continue
            females = [f for f in live if "b" in cfg.free_connectors(f) and f != m]
            if not females:
                continue
            link = f"{m}.{c}-{females[pick % len(females)]}.b"
            cfg = cfg.with_link(link)
            schedule(world, t, "attach", link)
        elif what in ("remove", "fail") and len(live) > 1:
            victim = live[pick % len(live)]
            if what == "remove":
                cfg = cfg.without_module(victim)
                schedule(world, t, "remove", victim)
            else:
                failed.add(victim)
                world.schedule(t, "fail", victim)
    return steps[-1][1] if steps else 1.0


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(storms())
def test_after_a_storm_every_component_agrees_and_runs_its_gait(case):
    cfg, seed, steps = case
    world = make_world(cfg, seed=seed)
    for name in cfg.modules:  # every module is given `move`; the storm then begins
        world.schedule(0.5, "task", (name, make_task("move")))
    last = apply_storm(world, cfg, steps)
    world.run(last + SETTLE_AFTER)
    live = live_configuration(world)
    for comp in components(world):
        names = [world.names[i] for i in comp]
        negs = [world.ctl[i].neg for i in comp]
        if all(n is None or not n.task for n in negs):
            continue  # a module added alone: nobody gave it a task
        assert all(n is not None and n.state == DONE for n in negs), f"{names} not agreed"
        assert len({n.key for n in negs}) == 1, f"{names}: several trees"
        assert {n.task for n in negs} == {make_task("move")[0]}
        assert {GAITS[n.gait] for n in negs} == {classify(live, names)}, names


@settings(max_examples=20, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(storms())
def test_storms_under_heavy_loss_settle_too(case):
    from conro.core.params import LinkParams

    cfg, seed, steps = case
    world = make_world(cfg, seed=seed, params=LinkParams(loss=0.3))
    for name in cfg.modules:
        world.schedule(0.5, "task", (name, make_task("move")))
    last = apply_storm(world, cfg, steps)
    world.run(last + 3 * SETTLE_AFTER)
    live = live_configuration(world)
    for comp in components(world):
        names = [world.names[i] for i in comp]
        negs = [world.ctl[i].neg for i in comp]
        if all(n is None or not n.task for n in negs):
            continue
        assert all(n is not None and n.state == DONE for n in negs), f"{names} not agreed"
        assert len({n.key for n in negs}) == 1, f"{names}: several trees"
        assert {GAITS[n.gait] for n in negs} == {classify(live, names)}, names
