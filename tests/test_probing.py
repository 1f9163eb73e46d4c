"""Probing (the paper's Figure 5): the four kinds of local change, and a dead neighbour.

Each change is detected by exactly the modules whose local topology changed, within two
probing periods, and afterwards every module's view equals the true links.
"""

import pytest

from simutil import P, change_and_watch, views_match

CASES = [
    # (robot, what, arg) for: a new module connects; a module disconnects from all;
    # a new connection between existing modules; some connectors disconnect; a neighbour
    # dies in place.
    ("snake:5", "add", ("X1", ["m5.f-X1.b"])),
    ("snake:5", "remove", "m3"),
    ("snake:5", "attach", "m5.f-m1.b"),
    ("snake:5", "detach", "m2.f-m3.b"),
    ("snake:5", "fail", "m3"),
    ("quadruped", "add", ("X1", ["s2.f-X1.b"])),
    ("quadruped", "remove", "s2"),
    ("quadruped", "attach", "L2.f-s1.b"),
    ("quadruped", "detach", "s1.f-s2.b"),
    ("quadruped", "fail", "s1"),
]


@pytest.mark.parametrize("robot,what,arg", CASES, ids=[f"{r}-{w}" for r, w, _ in CASES])
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_change_detected_by_exactly_the_affected_modules(robot, what, arg, seed):
    world, expected, detections = change_and_watch(robot, what, arg, seed=seed)
    assert expected, "the change must alter somebody's local topology"
    assert set(detections) == expected
    for name, delay in detections.items():
        assert delay <= 2 * P, f"{name} took {delay:.3f} s"
    assert views_match(world) == []


def test_cut_is_seen_after_at_least_most_of_a_period():
    # Not instantly either: silence must last a monitoring period before a link is gone.
    world, expected, detections = change_and_watch("snake:3", "detach", "m1.f-m2.b", seed=4)
    assert set(detections) == {"m1", "m2"}
    assert min(detections.values()) > 0.5 * P


def test_no_false_alarm_over_a_long_quiet_run_with_drift():
    from conro.core.params import LinkParams
    from conro.sim.build import make_world

    world = make_world("hexapod", params=LinkParams(drift_ppm=200), seed=9)
    world.run(2.0)
    n = len(world.obs.detections)
    world.run(120.0)
    assert len(world.obs.detections) == n
    assert views_match(world) == []
