"""The simulator's geometry (sim.kinematic): poses by forward kinematics from the joints,
docking by the capture rule, the infrared receivers, and motions refused on collision."""

import math
import time

import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from conro.core import actions as A
from conro.core.joints import PITCH, YAW, deg_to_step, step_to_deg
from conro.core.ports import B, F
from conro.kinematics.fk import forward
from conro.kinematics.frames import flat_pose
from conro.kinematics.infrared import Infrared
from conro.model import configuration
from conro.physics.model import ModuleModel
from conro.plan import plan
from conro.plan.steps import Dock, Motion
from conro.sim import pieces
from conro.sim.build import make_world, schedule
from conro.sim.kinematic import COLLIDE_LIMIT, KinematicBody

MM = ModuleModel()
EXACT = Infrared(noise=0.0, bearing_noise=0.0, loss=0.0)  # no noise: readings compare


def ring_pose():
    """{module: (pitch, yaw) steps} and the dock of the planner's snake:8 -> loop:8."""
    steps, _ = plan(configuration("snake:8"), configuration("loop:8"), "m1")
    motion, dock = steps
    assert isinstance(motion, Motion) and isinstance(dock, Dock)
    return {p.actor: (deg_to_step(p.pitch), deg_to_step(p.yaw)) for p in motion.poses}, dock


def command(world, name, joint, step, t=0.0):
    """A module's JOINT action, carried out by the world as a controller's would be."""
    world._do(world.index[name], t, [(A.JOINT, joint, step)])


def dock_notes(world):
    return [(world.names[i], d) for _, i, what, d in world.obs.records if what == "dock"]


def test_the_world_has_no_contacts_any_more():
    assert not hasattr(make_world("snake:2"), "contacts")


def test_a_dock_succeeds_in_the_planners_ring_pose_and_fails_straight():
    poses, dock = ring_pose()
    assert (dock.actor, dock.connector, dock.to.module, dock.to.connector) == ("m1", "b", "m8", "f")
    world = make_world("snake:8")
    world._dock(0, 0.0, B, True)  # straight: m8.f is a snake's length away
    assert world.peer[0] == -1 and dock_notes(world) == [("m1", (B, False))]
    for name, (pitch, yaw) in poses.items():
        command(world, name, PITCH, pitch)
        command(world, name, YAW, yaw)
    assert world.body.dock_partner(0, B) == (7, F)
    world._dock(0, 0.0, B, True)
    assert world.peer[0] == 7 * 4 + F and dock_notes(world)[-1] == ("m1", (B, True))


def test_a_dock_and_a_sense_with_physics_follow_the_same_rules():
    pytest.importorskip("mujoco")
    from conro.physics.world import PhysicsWorld
    from conro.sim.build import link_ports

    poses, _ = ring_pose()
    cfg = configuration("snake:8")
    links = [link_ports(x) for x in cfg.iter_links()]
    world = PhysicsWorld(cfg.modules, links, make_world("snake:1").p, model=MM)
    body = world.body
    body.ir = EXACT
    assert body.dock_partner(0, B) is None and body.sense(0, B) is None  # straight
    body.external_joints = True  # the test drives the servos, not the controllers
    for name, (pitch, yaw) in poses.items():
        k = body.slot[world.index[name]]
        body.target[2 * k] = math.radians(step_to_deg(pitch))
        body.target[2 * k + 1] = math.radians(step_to_deg(yaw))
    world.run(2.5)
    assert body.dock_partner(0, B) == (7, F)
    assert body.sense(0, B)[0] > 200  # the same infrared model, from MuJoCo's poses


def test_the_infrared_reading_grows_as_the_connectors_approach():
    world = make_world("snake:8")
    world.body.ir = EXACT
    assert world.body.sense(0, B) is None  # straight: out of range
    strengths = []
    for deg in (30, 37, 40, 43, 45):  # m8.f comes round to m1.b: 35 cm, ..., 0.1 cm apart
        for name in world.names:
            command(world, name, YAW, deg_to_step(deg))
        got = world.body.sense(0, B)
        strengths.append(0 if got is None else got[0])
    assert strengths[0] == 0 and strengths[1] > 0
    assert strengths == sorted(strengths) and strengths[-1] > 200
    assert world.body.sense(0, F) is None  # the partners of f are back connectors, linked


def test_a_sense_action_is_read_after_the_sense_time_and_noted():
    from conro.sim.world import SENSE_TIME

    world = make_world("snake:8", seed=2)
    world.body.ir = EXACT
    for name in world.names:
        command(world, name, YAW, deg_to_step(45))
    world._do(0, 0.0, [(A.SENSE, B, None)])
    world.run(SENSE_TIME * 0.9)
    assert not [r for r in world.obs.records if r[2] == "sensed"]
    world.run(SENSE_TIME * 1.1)
    ((t, i, _, (c, reading)),) = [r for r in world.obs.records if r[2] == "sensed"]
    assert (t, i, c) == (pytest.approx(SENSE_TIME), 0, B) and reading[0] > 100


def test_a_motion_through_another_module_is_refused_and_noted():
    world = make_world("snake:6")
    for name in ("m1", "m2", "m3", "m4"):
        command(world, name, YAW, deg_to_step(65))
    before = world.body.connector(5, F)
    command(world, "m5", YAW, deg_to_step(65), t=1.0)  # the tail would run into the head
    assert [(t, world.names[i], d) for t, i, w, d in world.obs.records if w == "blocked"] == [
        (1.0, "m5", (YAW, deg_to_step(65)))
    ]
    assert (world.body.connector(5, F)[0] == before[0]).all()  # the servo stalled
    command(world, "m5", YAW, deg_to_step(20), t=2.0)  # a smaller bend is fine
    assert sum(r[2] == "blocked" for r in world.obs.records) == 1


def curled_snake():
    """snake:6 with m1 to m4 yawed 65 degrees: the tail, turned as far, would run into the
    head (the stalled-servo tests start here)."""
    world = make_world("snake:6")
    for name in ("m1", "m2", "m3", "m4"):
        command(world, name, YAW, deg_to_step(65))
    return world, world.body


def test_a_stalled_servo_keeps_its_target_and_goes_there_once_the_way_is_free():
    world, body = curled_snake()
    command(world, "m5", YAW, deg_to_step(65), t=1.0)  # the tail would run into the head
    assert body.angles[2 * 4 + YAW] == 0.0  # stalled, straight
    command(world, "m1", YAW, deg_to_step(0), t=2.0)  # the head moves out of the way
    command(world, "m2", YAW, deg_to_step(0), t=2.0)
    assert math.degrees(body.angles[2 * 4 + YAW]) == pytest.approx(65, abs=0.5)  # it went on
    assert sum(r[2] == "blocked" for r in world.obs.records) == 1
    # a new target replaces the one it stalled on; a dead servo turns no more
    command(world, "m1", YAW, deg_to_step(65), t=3.0)
    command(world, "m2", YAW, deg_to_step(65), t=3.0)
    command(world, "m5", YAW, deg_to_step(20), t=3.0)
    assert math.degrees(body.angles[2 * 4 + YAW]) == pytest.approx(20, abs=0.5)
    command(world, "m5", YAW, deg_to_step(65), t=4.0)  # stalls again: m1 is back
    assert math.degrees(body.angles[2 * 4 + YAW]) == pytest.approx(20, abs=0.5)
    body.fail(4)
    command(world, "m1", YAW, deg_to_step(0), t=5.0)
    command(world, "m2", YAW, deg_to_step(0), t=5.0)
    assert math.degrees(body.angles[2 * 4 + YAW]) == pytest.approx(20, abs=0.5)


def test_a_stalled_servo_goes_on_when_a_cut_takes_the_obstacle_away():
    world, body = curled_snake()
    command(world, "m5", YAW, deg_to_step(65), t=1.0)  # stalls against the head
    assert body.angles[2 * 4 + YAW] == 0.0
    schedule(world, 1.5, "detach", "m1.f-m2.b")  # the head leaves the piece
    world.run(1.6)
    assert math.degrees(body.angles[2 * 4 + YAW]) == pytest.approx(65, abs=0.5)


def test_a_module_added_to_a_piece_with_a_stalled_servo_is_posed_with_its_link():
    # The stalled servo tries again while the link is being made (the world's peer table
    # shows it only after): the joined piece's poses must hold the new module (a random
    # storm, seed 5314, found the KeyError).
    world, body = curled_snake()
    command(world, "m5", YAW, deg_to_step(65), t=1.0)  # stalls against the head
    assert body.stalled
    schedule(world, 1.5, "add", ("m7", ["m6.f-m7.b"]))
    world.run(1.6)
    assert body.piece[6] is body.piece[0]
    cached = body.connector(6, B)[0]
    body.piece[6].poses = None  # computed again from the peer table, as after the link
    assert math.dist(cached, body.connector(6, B)[0]) < 1e-12


def test_the_link_being_made_is_laid_out_in_the_order_the_peer_table_gives(monkeypatch):
    # In a piece with a loop the order of the links decides which one closes it, so the
    # poses of the retry during attach() take the links as links() gives them after: here
    # the new link's male end, m1, comes before the snake's other links, not last.
    from conro.sim import kinematic

    world, body = curled_snake()
    seen = []
    real = kinematic._forward

    def spy(mm, links, angles, roots):
        if body._making is not None:
            seen.append(list(links))
        return real(mm, links, angles, roots)

    monkeypatch.setattr(kinematic, "_forward", spy)
    command(world, "m5", YAW, deg_to_step(65), t=1.0)  # stalls against the head
    schedule(world, 1.5, "add", ("m7", ["m1.l-m7.b"]))
    world.run(1.6)
    assert seen and all(x == pieces.links(range(7), world.peer) for x in seen)


def test_a_split_keeps_every_pose_and_each_part_moves_on_its_own():
    world = make_world("snake:6")
    for name in world.names:
        command(world, name, YAW, deg_to_step(20))
    body = world.body
    where = {(i, c): body.connector(i, c)[0] for i in range(6) for c in (B, F)}
    schedule(world, 0.5, "detach", "m3.f-m4.b")
    world.run(0.6)
    assert all((body.connector(i, c)[0] == p).all() for (i, c), p in where.items())
    command(world, "m5", YAW, deg_to_step(-20), t=0.6)
    assert (body.connector(0, B)[0] == where[(0, B)]).all()  # the other part stays
    assert (body.connector(3, B)[0] == where[(3, B)]).all()  # m4, its part's anchor, too
    assert not (body.connector(5, F)[0] == where[(5, F)]).all()
    assert body.dock_partner(2, F) == (3, B)  # the cut ends still meet: they dock again


def test_an_added_module_is_placed_where_its_link_puts_it():
    world = make_world("snake:2")
    command(world, "m2", YAW, deg_to_step(30))
    schedule(world, 0.5, "add", ("m3", ["m2.f-m3.b"]))
    world.run(0.6)
    body = world.body
    here, there = body.connector(1, F), body.connector(2, B)
    assert math.dist(here[0], there[0]) < 1e-9
    assert here[1] @ there[1] == pytest.approx(-1.0)


def test_a_starting_loop_is_closed_when_the_runner_gives_the_closer():
    from conro.plan.search import loop_closer
    from conro.sim.build import link_ports
    from conro.sim.world import World

    cfg = configuration("loop:8")
    links = [link_ports(x) for x in cfg.iter_links()]
    world = World(
        cfg.modules, links, make_world("snake:1").p, body=KinematicBody(MM, close=loop_closer)
    )
    body = world.body
    ((a, c, b),) = [(a, c, b) for a, c, b in pieces.links(range(8), world.peer) if a == 7]
    here, there = body.connector(a, c), body.connector(b, B)
    assert math.dist(here[0], there[0]) < 1e-3


@settings(max_examples=25, deadline=None)
@given(
    st.sampled_from(["snake:5", "hexapod", "quadruped"]),
    st.lists(st.tuples(st.integers(0, 30), st.integers(0, 1), st.integers(0, 254)), max_size=30),
)
@example("quadruped", [(5, 1, 41), (17, 0, 0)])  # a stalled yaw freed by a later motion
def test_the_poses_agree_with_forward_kinematics(shape, moves):
    cfg = configuration(shape)
    world = make_world(cfg)
    body = world.body
    n = len(world.names)
    lim = MM.joint_range
    target, accepted = {}, {}  # (module, joint) -> radians: commanded, and last let through
    for k, joint, step in moves:
        i = k % n
        target[i, joint] = math.radians(max(-lim, min(lim, step_to_deg(step))))
        if body.joint(i, 0.0, joint, step):
            accepted[i, joint] = target[i, joint]
    # a refused joint stays where it was while its servo is stalled, and is at its target
    # once a later motion freed it
    angles = {}
    for (i, joint), want_angle in target.items():
        if 2 * i + joint in body.stalled:
            want_angle = accepted.get((i, joint), 0.0)
        pair = list(angles.get(world.names[i], (0.0, 0.0)))
        pair[joint] = want_angle
        angles[world.names[i]] = tuple(pair)
    links = [(x[0], x.male_index, x[2]) for x in cfg.iter_links()]
    want = forward(MM, links, angles, {world.names[0]: flat_pose(MM, 0.0, 0.0)})
    for i, name in enumerate(world.names):
        for c in range(4):
            got, expected = body.connector(i, c), want.connector(name, c)
            for u, v in zip(got, expected, strict=True):
                assert u == pytest.approx(v, abs=1e-9)


def test_joints_stay_cheap_on_a_big_snake():
    world = make_world("snake:1000")
    body = world.body
    assert len(body.piece[0].members) > COLLIDE_LIMIT
    t = time.perf_counter()
    for k in range(20000):
        body.joint(k % 1000, 0.0, k & 1, 100 + k % 50)
    elapsed = time.perf_counter() - t
    assert elapsed < 0.5  # about 0.01 s measured: no kinematics per joint
    assert body.dock_partner(0, B) is None  # the kinematics, when asked


def test_a_hand_moves_the_smaller_piece_the_female_side_on_a_tie():
    world = make_world("snake:2")
    body = world.body
    schedule(world, 0.5, "detach", "m1.f-m2.b")
    world.run(0.6)
    command(world, "m1", YAW, deg_to_step(40), t=0.6)
    m1_back = body.connector(0, B)[0]
    schedule(world, 1.0, "attach", "m1.f-m2.b")
    world.run(1.1)
    assert (body.connector(0, B)[0] == m1_back).all()  # m1 stayed
    assert math.dist(body.connector(0, F)[0], body.connector(1, B)[0]) < 1e-9  # m2 came
