"""The simulator: determinism, and probing against the global oracle under random changes."""

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from conro.core.params import LinkParams
from conro.core.ports import F
from conro.model.random_shapes import random_configuration
from conro.sim.build import make_world, schedule
from conro.sim.observer import Observer

from simutil import P, views_match


def scripted_run(seed):
    world = make_world("quadruped", seed=seed, observer=Observer(frames=True))
    schedule(world, 1.0, "detach", "s1.f-s2.b")
    schedule(world, 2.0, "attach", "s1.f-s2.b")
    world.schedule(2.5, "send", ("s1", F, b"hi"))
    schedule(world, 3.0, "add", ("X1", ["L1.f-X1.b"]))
    world.schedule(4.0, "fail", "R2")
    world.schedule(5.0, "remove", "L2")
    world.run(8.0)
    return world.obs.jsonl()


def test_same_seed_gives_a_byte_identical_trace():
    assert scripted_run(7) == scripted_run(7)


def test_another_seed_may_differ():
    assert scripted_run(7) != scripted_run(8)


def test_loss_is_not_mistaken_for_a_change_and_a_cut_is_still_seen():
    params = LinkParams(loss=0.3)
    world = make_world("snake:10", params=params, seed=11)
    world.run(15.0)
    assert views_match(world) == []
    quiet = len(world.obs.detections)
    world.run(75.0)
    assert len(world.obs.detections) == quiet, "lost pulses taken for a change"
    schedule(world, 75.0, "detach", "m4.f-m5.b")
    world.run(95.0)
    assert views_match(world) == []
    late = [d for d in world.obs.detections if d[0] >= 75.0]
    assert {d[1] for d in late} == {"m4", "m5"}


def test_a_sudden_rise_in_loss_is_learnt_without_declaring_any_link_gone():
    world = make_world("snake:6", seed=5)
    world.run(5.0)
    quiet = len(world.obs.detections)
    world.schedule(5.0, "loss", 0.3)
    world.run(125.0)
    assert len(world.obs.detections) == quiet
    suspicions = [r for r in world.obs.dicts() if r["ev"] == "suspect"]
    assert suspicions, "loss should have made some connector suspect"
    # The silence limit widened: later suspicions are far rarer than early ones.
    early = sum(1 for r in suspicions if r["t"] < 25.0)
    late = sum(1 for r in suspicions if r["t"] >= 105.0)
    assert late < early
    assert all(world.controller(n).prober.misses > 1 for n in world.live_modules())


@st.composite
def robots_and_changes(draw):
    n = draw(st.integers(2, 40))
    extra = draw(st.integers(0, 2))
    seed = draw(st.integers(0, 2**16))
    cfg = random_configuration(n, seed=seed, extra_links=min(extra, n - 1))
    steps = draw(st.lists(st.tuples(st.booleans(), st.integers(0, 10**6)), max_size=6))
    return cfg, steps, seed


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(robots_and_changes())
def test_after_each_change_settles_every_view_equals_the_true_links(case):
    cfg, steps, seed = case
    world = make_world(cfg, seed=seed)
    world.run(2.5 * P)
    assert views_match(world) == []
    t = world.engine.now
    for detach, pick in steps:
        links = cfg.links
        if detach and links:
            link = links[pick % len(links)]
            cfg = cfg.without_link(link)
            schedule(world, t, "detach", link)
        else:
            males = [(m, c) for m in cfg.modules for c in cfg.free_connectors(m) if c != "b"]
            females = [m for m in cfg.modules if "b" in cfg.free_connectors(m)]
            pairs = [(m, c, f) for m, c in males for f in females if f != m]
            if not pairs:
                continue
            m, c, f = pairs[pick % len(pairs)]
            link = f"{m}.{c}-{f}.b"
            cfg = cfg.with_link(link)
            schedule(world, t, "attach", link)
        t += 2 * P + 0.01
        world.run(t)
        assert views_match(world) == [], f"after {link}"


def test_events_enter_the_heap_only_through_engine_at():
    from pathlib import Path

    import conro

    root = Path(conro.__file__).parent
    pushes = [
        p.relative_to(root).as_posix()
        for host in ("sim", "physics", "scenario")
        for p in (root / host).glob("*.py")
        if "heappush" in p.read_text() or "eng.seq" in p.read_text()
    ]
    assert pushes == ["sim/engine.py"]


def test_an_edge_whose_delivery_raises_leaves_the_undelivered_ones_queued():
    """The handshake edges of an instant wait in a queue until the event's actions are
    carried out; if a controller raises on one, that edge is spent and the ones after it
    stay queued (the world is not left believing it is still draining)."""
    from conro.core.controller import Controller

    class Raising(Controller):
        def on_line(self, now, c, level):
            raise RuntimeError("on_line")

    world = make_world("snake:3")
    j = world.index["m2"]
    world.ctl[j] = Raising(1, LinkParams())
    first, second = (j * 4 + F, 1), (world.index["m3"] * 4 + F, 1)
    world._edges.extend([first, second])
    try:
        world._drain(0.0)
    except RuntimeError:
        pass
    else:
        raise AssertionError("the raising controller was not reached")
    assert world._edges == [second] and not world._draining
