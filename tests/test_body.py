"""The host interface (sim.body.Body): what the world calls on its body, and when."""

import pytest

from conro.sim.body import KinematicBody
from conro.sim.build import make_world, schedule
from conro.sim.observer import Observer


class Recording(KinematicBody):
    """The simulator's body, writing down every call the world makes."""

    def __init__(self):
        super().__init__()
        self.calls = []

    def bind(self, world):
        super().bind(world)
        self.calls.append(("bind",))

    def built(self):
        self.calls.append(("built", len(self.world.names)))

    def new_module(self, i, name, start):
        # before the world records it: its arrays do not hold module i yet
        self.calls.append(("new", i, name, start, len(self.world.names)))

    def attach(self, male, female, how):
        # before the link is in the peer table
        self.calls.append(("attach", male, female, how, self.world.peer[male]))

    def detach(self, male, female):
        # while it still is
        self.calls.append(("detach", male, female, self.world.peer[male] == female))

    def joint(self, i, t, joint, step):
        self.calls.append(("joint", i, joint, step))

    def remove(self, i):
        self.calls.append(("remove", i, self.world.present[i]))

    def fail(self, i):
        self.calls.append(("fail", i, self.world.alive[i]))

    def run(self, until, events):
        self.calls.append(("run", until))
        return events(until)


def test_the_world_tells_its_body_what_happens_in_order():
    body = Recording()
    world = make_world("snake:2", body=body, observer=Observer(joints=True))
    # snake:2 is m1.f-m2.b: male port 0*4+3 (f), female port 1*4+0 (b)
    assert body.calls == [
        ("bind",),
        ("new", 0, "m1", True, 0),
        ("new", 1, "m2", True, 1),
        ("attach", 3, 4, "start", -1),
        ("built", 2),
    ]
    body.calls.clear()
    schedule(world, 1.0, "detach", "m1.f-m2.b")
    schedule(world, 2.0, "attach", "m1.f-m2.b")
    schedule(world, 3.0, "add", ("m3", ["m2.f-m3.b"]))
    world.schedule(4.0, "fail", "m3")
    world.schedule(5.0, "remove", "m1")
    assert world.run(6.0) > 0
    assert body.calls[0] == ("run", 6.0)
    topology = [c for c in body.calls if c[0] != "joint"]
    assert topology == [
        ("run", 6.0),
        ("detach", 3, 4, True),
        ("attach", 3, 4, "hand", -1),
        ("new", 2, "m3", False, 2),
        ("attach", 7, 8, "hand", -1),
        ("fail", 2, 0),
        ("detach", 3, 4, True),
        ("remove", 0, 0),
    ]
    joints = [r for r in world.obs.records if r[2] == "joint"]
    assert len(joints) == sum(c[0] == "joint" for c in body.calls)


def test_a_body_may_refuse_a_module_before_the_world_records_it():
    class Refusing(KinematicBody):
        def new_module(self, i, name, start):
            if name == "m2":
                raise ValueError("no room for m2")

    with pytest.raises(ValueError, match="no room for m2"):
        make_world("snake:2", body=Refusing())


def test_a_dock_asks_the_body_for_its_partner_and_links_it_as_a_dock():
    class Reaching(Recording):
        def dock_partner(self, i, c):
            self.calls.append(("dock_partner", i, c))
            return (0, 0) if (i, c) == (1, 3) else None  # m2.f reaches m1.b: a loop

    body = Reaching()
    world = make_world("snake:2", body=body)
    world.run(1.0)
    body.calls.clear()
    world._dock(1, world.engine.now, 3, True)
    assert body.calls == [("dock_partner", 1, 3), ("attach", 7, 0, "dock", -1)]
    assert world.peer[7] == 0
