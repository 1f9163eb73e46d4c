"""Helpers shared by the simulator tests: the oracle checks of probing."""

from conro.core.params import LinkParams
from conro.sim.build import make_world, schedule

P = LinkParams().probe_period


def views_match(world):
    """Names of live modules whose believed topology differs from the true links."""
    return [
        n for n in world.live_modules() if world.controller(n).topology != world.true_topology(n)
    ]


def true_masks(world):
    return {n: world.true_topology(n) for n in world.live_modules()}


def change_and_watch(robot, what, arg, settle=3.0, after=2.0 * P + 0.01, **kw):
    """Run `robot` until settled, apply one change, and report who noticed it.

    Returns (world, expected, detections): expected is the set of live modules whose true
    local topology changed; detections maps each module that reported a topology change
    after the event to the delay of its first report.
    """
    world = make_world(robot, **kw)
    world.run(settle)
    assert views_match(world) == [], "did not settle before the change"
    before = true_masks(world)
    t0 = world.engine.now
    schedule(world, t0, what, arg)
    world.run(t0 + after)
    after_masks = true_masks(world)
    expected = {n for n, m in after_masks.items() if before.get(n, 0) != m}
    detections = {}
    for t, name, _old, _new in world.obs.detections:
        if t >= t0 and name not in detections:
            detections[name] = t - t0
    return world, expected, detections


def fiat_snake_to_t(until=25.0):
    """snake-to-t as it was before the hosts had geometry: a plan whose docks name their
    partners by `to:` and that no motion brings near (m4.r has nothing in reach right
    after the undock).  It only ever worked by fiat: now it must fail in every host."""
    plan = [
        {"path": [], "connector": "f", "do": "undock"},
        {"path": [], "connector": "r", "do": "dock", "to": {"path": ["f"], "connector": "b"}},
        {"path": [], "connector": "l", "do": "dock", "to": {"path": ["b"] * 3, "connector": "b"}},
        {"path": ["b"], "connector": "f", "do": "undock"},
    ]
    task = {"module": "m4", "name": "reconfigure", "then": "move", "plan": plan}
    return {
        "name": "fiat",
        "robot": "snake:7",
        "until": until,
        "events": [{"at": 1.0, "task": task}],
    }
