"""The MuJoCo host: the same controllers move real bodies, dock and undock at run time.

Runs use a coarse timestep (COARSE) so that they fit the CI budget; bench/physics.py
measures the speeds at the default timestep.  Speeds agree within a few per cent.
"""

import json
import math
import subprocess
import sys
from pathlib import Path

import mujoco
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from conro.cli.main import main
from conro.core.params import LinkParams
from conro.core.tasks import make_task
from conro.model import configuration
from conro.model.random_shapes import random_tree
from conro.physics.geometry import connector_frame
from conro.rules import default_rules
from conro.scenario import ScenarioError, run_scenario

SCENARIOS = Path(__file__).resolve().parent.parent / "scenarios"
COARSE = {"timestep": 0.008, "control_period": 0.016}


def scenario(robot, task="move", until=60.0, at="m1", events=(), **physics):
    return {
        "name": f"physics-{robot}",
        "robot": robot,
        "physics": dict(COARSE, **physics),
        "until": until,
        "events": [{"at": 1.0, "task": {"module": at, "name": task}}, *events],
    }


def only_component(result, epoch=0):
    (comp,) = result.to_dict()["epochs"][epoch]["components"]
    return comp


def forward(comp):
    """How far the centre of mass went along +x (the modules' front connectors)."""
    return comp["path"][-1][1] - comp["path"][0][1]


@pytest.mark.parametrize("n", [4, 6, 10])
def test_snakes_advance_under_caterpillar(n):
    comp = only_component(run_scenario(scenario(f"snake:{n}")))
    assert comp["gait"] == "caterpillar"
    assert comp["displacement_m"] >= 0.10  # in 60 simulated seconds
    assert forward(comp) >= 0.10  # head first, straight on
    assert comp["speed_cm_per_min"] > 10.0


@pytest.mark.parametrize(
    "robot, at, gait",
    [("quadruped", "s1", "four-legged-walk"), ("hexapod", "s2", "six-legged-walk")],
)
def test_legged_robots_walk(robot, at, gait):
    comp = only_component(run_scenario(scenario(robot, at=at, until=30.0)))
    assert comp["gait"] == gait
    assert forward(comp) >= 0.5
    ys = [p[2] for p in comp["path"]]
    assert max(ys) - min(ys) < 0.25 * forward(comp)  # mostly straight


def test_tshape_moves_under_butterfly():
    comp = only_component(run_scenario(scenario("tshape", at="s1", until=30.0)))
    assert comp["gait"] == "butterfly"
    assert forward(comp) >= 0.10


@pytest.mark.parametrize("robot, at", [("snake:5", "m1"), ("quadruped", "s1")])
def test_hold_stays_put(robot, at):
    comp = only_component(run_scenario(scenario(robot, task="stop", at=at, until=20.0)))
    assert comp["task"] == "stop"
    assert comp["displacement_m"] < 0.01


def test_quadruped_split_with_physics():
    result = run_scenario(SCENARIOS / "quadruped-split.yaml", physics=True)
    assert result.ok
    assert result.world.warnings() == {}
    epochs = result.to_dict()["epochs"]
    assert [len(e["components"]) for e in epochs] == [1, 2, 1]
    whole, halves, again = epochs
    assert forward(whole["components"][0]) >= 0.5
    for half in halves["components"]:
        assert half["gait"] == "butterfly"
        assert half["displacement_m"] >= 0.05
    assert again["components"][0]["gait"] == "four-legged-walk"
    assert forward(again["components"][0]) >= 0.5
    for e in epochs:
        for comp in e["components"]:
            assert all(math.isfinite(v) for p in comp["path"] for v in p)


def test_links_are_present_exactly_while_their_welds_are_on():
    seen = []

    def watch(world, t):
        active = {k for k, w in world.weld_id.items() if world.d.eq_active[w]}
        linked = set()
        for i in range(len(world.names)):
            for c in (1, 2, 3):
                if world.peer[i * 4 + c] >= 0:
                    linked.add((world.slot[i], c))
        seen.append(active == linked)

    def setup(world):
        for k in range(1, 60):
            world.schedule(k + 0.5, "call", watch)

    run_scenario(SCENARIOS / "quadruped-split.yaml", setup=setup, physics=True)
    assert len(seen) == 59 and all(seen)


def test_attach_by_hand_brings_the_pieces_together_gently():
    gaps = []  # (t, gap) of the first join's two connectors, from the moment it is made

    def watch(world):
        a3, b1 = world.index["a3"], world.index["b1"]
        if world.t_phys <= 22.0 and world.peer[a3 * 4 + 3] == b1 * 4:
            gaps.append((world.t_phys, connector_gap(world, a3, 3, b1)))

    result = run_scenario(
        SCENARIOS / "snake-join.yaml", physics=True, setup=lambda w: w.on_step.append(watch)
    )
    assert result.ok and result.world.warnings() == {}
    w = result.world
    for i in range(len(w.names)):
        for c in (1, 2, 3):
            q = w.peer[i * 4 + c]
            if q >= 0:  # every present link: the connectors sit together
                assert connector_gap(w, i, c, q >> 2) < 0.002
    # the hand leaves the connectors a few cm apart (hand_gap, plus the partner's pitch
    # mid-gait); the soft weld closes the gap within a second, never faster than
    # 0.5 m/s (a weld switched on stiff snaps together at metres per second)
    assert 0.005 < gaps[0][1] < 0.05
    closing = [(g0 - g1) / (t1 - t0) for (t0, g0), (t1, g1) in zip(gaps, gaps[1:], strict=False)]
    assert max(closing) < 0.5
    assert max(g for t, g in gaps if t > 21.0) < 0.002


def connector_gap(w, i, c, j):
    pm, _ = connector_frame(w.mm, c)
    pf, _ = connector_frame(w.mm, 0)
    fi, bj = w.front_id[w.slot[i]], w.back_id[w.slot[j]]
    a = w.d.xpos[fi] + w.d.xmat[fi].reshape(3, 3) @ pm
    b = w.d.xpos[bj] + w.d.xmat[bj].reshape(3, 3) @ pf
    return float(np.linalg.norm(a - b))


SELF_DOCK = {
    "name": "self-dock",
    "robot": "snake:2",
    "physics": COARSE,
    "until": 25.0,  # past the guidance's 20 s
    "events": [
        {
            "at": 1.0,
            "task": {
                "module": "m1",
                "name": "reconfigure",
                "then": "move",
                "plan": [
                    {"path": [], "connector": "f", "do": "undock"},
                    {
                        "path": [],
                        "connector": "f",
                        "do": "dock",
                        "to": {"path": ["f"], "connector": "b"},
                    },
                ],
            },
        }
    ],
}


def dock_notes(result):
    return [
        (r[2], r[3])
        for r in result.world.obs.records
        if r[2] in ("dock", "plan_done", "plan_failed")
    ]


@pytest.mark.parametrize("angle", [0.0, 20.0])
def test_self_dock_inside_the_capture_range_succeeds(angle):
    setup = None if not angle else (lambda w: w.schedule(1.2, "call", turned(angle)))
    result = run_scenario(SELF_DOCK, setup=setup)
    notes = dock_notes(result)
    assert ("dock", (3, True)) in notes and notes[-1][0] == "plan_done"
    last = result.to_dict()["epochs"][-1]["components"]
    assert [c["modules"] for c in last] == [["m1", "m2"]]
    assert last[0]["gait"] == "caterpillar"
    assert connector_gap(result.world, 0, 3, 1) < 0.002


def push_away(world, t):  # 10 cm further along x: out of the capture distance
    k = world.slot[world.index["m2"]]
    world.d.qpos[world.qadr[k]] += 0.10


def turned(degrees):
    """m2 turned about the vertical through its own back connector (distance stays 0)."""

    def turn(world, t):
        k = world.slot[world.index["m2"]]
        a = world.qadr[k]
        body = world.back_id[k]
        point, _ = connector_frame(world.mm, 0)
        rot = world.d.xmat[body].reshape(3, 3)
        at = world.d.xpos[body] + rot @ point
        half = math.radians(degrees) / 2
        q = np.array((math.cos(half), 0.0, 0.0, math.sin(half)))
        new = np.zeros(4)
        mujoco.mju_mulQuat(new, q, world.d.qpos[a + 3 : a + 7].copy())
        world.d.qpos[a + 3 : a + 7] = new
        turned_rot = np.zeros(9)
        mujoco.mju_quat2Mat(turned_rot, new)
        world.d.qpos[a : a + 3] = at - turned_rot.reshape(3, 3) @ point

    return turn


turn_away = turned(90.0)  # out of the capture angle, right at the connector


@pytest.mark.parametrize("move", [push_away, turn_away])
def test_self_dock_outside_the_capture_range_fails_and_the_controller_hears_it(move):
    # between the undock (t = 1) and the dock (t = 1.5), m2 is moved out of reach
    result = run_scenario(SELF_DOCK, setup=lambda w: w.schedule(1.2, "call", move))
    notes = dock_notes(result)
    assert ("dock", (3, False)) in notes and notes[-1][0] == "plan_failed"
    last = result.to_dict()["epochs"][-1]["components"]
    assert [c["modules"] for c in last] == [["m1"], ["m2"]]


def test_same_scenario_same_bytes():
    sc = scenario("quadruped", at="s1", until=10.0)
    assert run_scenario(sc).to_json() == run_scenario(sc).to_json()


def test_result_file_has_motion_fields(tmp_path):
    out = tmp_path / "r.json"
    path = tmp_path / "s.yaml"
    path.write_text(json.dumps(scenario("snake:4", until=10.0)))
    assert main(["run", str(path), "--out", str(out), "--plot", str(tmp_path / "p")]) == 0
    data = json.loads(out.read_text())
    comp = data["epochs"][0]["components"][0]
    assert {"displacement_m", "speed_cm_per_min", "path"} <= set(comp)
    assert data["physics"]["parameters"]["timestep"] == COARSE["timestep"]
    assert data["physics"]["warnings"] == {}
    assert (tmp_path / "p" / "paths.png").stat().st_size > 1000


def test_video_renders_offscreen_in_real_time_with_a_caption(tmp_path):
    video = tmp_path / "v.gif"
    sc = scenario("snake:3", until=2.0)
    result = run_scenario(sc, video=video, stills=(1.5,))
    import imageio.v2 as imageio

    frames = imageio.mimread(video)
    assert len(frames) in (20, 21) and frames[0].shape[:2] == (200, 320)  # 2 s, 10 frames/s
    assert frames[0].std() > 10  # a picture, not a blank
    still = result.stills[1.5]
    caption, scene = still[:40, :200], still[200:]
    assert caption.mean() > scene.mean() + 20  # the light caption band over the floor
    assert (caption < 60).any()  # with dark text in it


def test_a_gif_over_its_budget_is_thinned_out(tmp_path, monkeypatch):
    from PIL import Image

    from conro.physics import video

    monkeypatch.setattr(video, "GIF_BUDGET", 150_000)
    rng = np.random.default_rng(1)
    gif = video._Gif(tmp_path / "noise.gif", fps=10)
    for _ in range(40):
        gif.append_data(rng.integers(0, 255, (200, 320, 3), dtype=np.uint8))
    gif.close()
    image = Image.open(tmp_path / "noise.gif")
    assert (tmp_path / "noise.gif").stat().st_size <= 150_000
    assert image.n_frames in (10, 5) and image.info["duration"] == 1000 * 40 / 10 / image.n_frames


@pytest.mark.parametrize(
    "physics, key",
    [({"bogus": 1.0}, "physics.bogus"), ({"timestep": -1.0}, "physics.timestep")],
)
def test_bad_physics_parameters_are_refused(physics, key):
    sc = scenario("snake:2")
    sc["physics"] = physics
    with pytest.raises(ScenarioError) as e:
        run_scenario(sc)
    assert e.value.path == key


def test_cli_refuses_a_video_of_the_wrong_kind(tmp_path, capsys):
    assert main(["run", str(SCENARIOS / "snake-cut.yaml"), "--video", str(tmp_path / "v.avi")]) == 2
    assert ".mp4 or .gif" in capsys.readouterr().err


@pytest.mark.parametrize(
    "name", [p for p in sorted(SCENARIOS.glob("*.yaml")) if p.stem != "snake-to-t"]
)
def test_paper_experiments_hold_with_physics(name):
    result = run_scenario(name, physics=True)
    assert result.ok, [c for c in result.checks if not c["ok"]]
    assert result.world.warnings() == {}


def test_a_plan_whose_docks_are_out_of_reach_fails_cleanly_with_physics():
    # snake-to-t's old plan names docks by `to:`, which no host grants any more; in physics
    # nothing moves the connectors into the capture range, so the docks fail, the plan
    # reports it, and m4's piece goes on with `move` as it is (the piece that the first
    # undock cut off was never given a task, so it waits).
    from simutil import fiat_snake_to_t

    result = run_scenario(dict(fiat_snake_to_t(), physics=COARSE), physics=True)
    notes = [r[2] for r in result.world.obs.records]
    assert "plan_failed" in notes and "plan_done" not in notes
    comps = result.to_dict()["epochs"][-1]["components"]
    assert [(c["modules"], c["task"]) for c in comps] == [
        (["m1", "m2", "m3", "m4"], "move"),
        (["m5", "m6", "m7"], None),
    ]


def test_fail_remove_and_add_with_physics():
    sc = scenario(
        "snake:4",
        until=40.0,
        events=[
            {"at": 10.0, "fail": "m4"},
            {"at": 15.0, "remove": "m4"},
            {"at": 20.0, "add": {"module": "m5", "links": ["m3.f-m5.b"]}},
        ],
    )
    at_15 = {}

    def look(world, t):
        at_15["m4"] = world.com(world.index["m4"])
        at_15["limp"] = float(world.m.actuator_gainprm[world.slot[world.index["m4"]] * 2, 0])
        k = world.slot[world.index["m4"]]
        at_15["bias"] = [float(b) for b in world.m.actuator_biasprm[2 * k : 2 * k + 2, 1]]

    result = run_scenario(sc, setup=lambda w: w.schedule(15.0, "call", look))
    assert result.world.warnings() == {}
    w = result.world
    assert at_15["limp"] == 0.0  # the failed module's servos went limp
    assert at_15["bias"] == [0.0, 0.0]  # no position feedback left either
    assert abs(w.com(w.index["m4"])[1]) > 10.0  # removed: taken off the floor (parked)
    assert connector_gap(w, w.index["m3"], 3, w.index["m5"]) < 0.002  # added: docked by hand
    last = result.to_dict()["epochs"][-1]["components"]
    assert [c["modules"] for c in last] == [["m1", "m2", "m3", "m5"]]
    assert last[0]["gait"] == "caterpillar" and last[0]["displacement_m"] > 0.05


@settings(max_examples=6, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(n=st.integers(2, 9), seed=st.integers(0, 10_000), cut=st.integers(0, 100))
def test_random_robots_cut_and_rejoined_stay_sound(n, seed, cut):
    """Any tree: it moves, one link is cut and put back by hand; the physics stays finite
    and warning-free, and at the end every link is a stiff weld with its connectors
    together, and every module agrees on one task."""
    robot = random_tree(n, seed)
    link = robot.link_objects()[cut % len(robot.link_objects())]
    sc = {
        "name": "random",
        "robot": {"modules": robot.modules, "links": robot.links},
        "physics": COARSE,
        "until": 16.0,
        "events": [
            {"at": 1.0, "task": {"module": robot.modules[0], "name": "move"}},
            {"at": 6.0, "detach": str(link)},
            {"at": 10.0, "attach": str(link)},
        ],
    }
    result = run_scenario(sc)
    w = result.world
    assert w.warnings() == {}
    assert np.isfinite(w.d.qpos).all()
    for i in range(n):
        for c in (1, 2, 3):
            q = w.peer[i * 4 + c]
            weld = w.weld_id[(w.slot[i], c)]
            assert bool(w.d.eq_active[weld]) == (q >= 0)
            if q >= 0:
                assert connector_gap(w, i, c, q >> 2) < 0.003
    (last,) = result.to_dict()["epochs"][-1]["components"]
    assert last["task"] == "move"


def test_every_physics_parameter_is_documented():
    from conro.physics.model import DEFAULTS

    doc = (Path(__file__).resolve().parent.parent / "docs" / "physics.md").read_text()
    for key, value in DEFAULTS.items():
        assert f"| `{key}` | {value:g} |" in doc, key


def test_the_default_caterpillar_makes_about_the_hardwares_30_cm_per_min():
    sc = scenario("snake:10", until=40.0)
    del sc["physics"]["timestep"], sc["physics"]["control_period"]  # the default timestep
    assert 20.0 <= only_component(run_scenario(sc))["speed_cm_per_min"] <= 45.0


def closing(n, until=15.0, **physics):
    """A snake of n given `reconfigure` to loop:n (planned at load) in physics."""
    task = {"module": "m1", "name": "reconfigure", "to": f"loop:{n}", "then": "move"}
    sc = scenario(f"snake:{n}", until=until, **physics)
    sc["events"] = [{"at": 1.0, "task": task}]
    return sc


@pytest.mark.parametrize("n", [6, 8])
def test_a_snake_drags_itself_into_a_ring_and_docks_its_tail(n):
    # the modules' own motion (the planner's pose) and m1's guided dock, in MuJoCo
    result = run_scenario(closing(n), trace=True)
    evs = [r["ev"] for r in result.world.obs.dicts()]
    assert evs.count("motion") == n and "plan_done" in evs
    last = result.to_dict()["epochs"][-1]
    assert last["links"] == configuration(f"loop:{n}").links
    assert connector_gap(result.world, n - 1, 3, 0) < 0.002  # the weld pulled it home
    assert result.world.warnings() == {}


def test_the_fast_preset_cannot_drag_an_eight_module_snake_into_a_ring():
    result = run_scenario(closing(8, until=25.0, preset="fast"), trace=True)
    evs = [r["ev"] for r in result.world.obs.dicts()]
    assert "plan_failed" in evs and "plan_done" not in evs
    assert len(result.to_dict()["epochs"]) == 1  # no link was ever made


def test_a_ring_of_eight_stands_on_its_side_and_rolls():
    sc = scenario("loop:8", until=30.0)
    comp = only_component(run_scenario(sc))
    assert comp["gait"] == "rolling" and comp["speed_cm_per_min"] >= 20.0


def test_presets_are_chosen_in_the_scenario():
    sc = scenario("snake:2", until=2.0, preset="fast")
    assert run_scenario(sc).to_dict()["physics"]["parameters"]["servo_speed"] == 350.0
    with pytest.raises(ScenarioError, match="physics.preset: unknown preset 'slow'"):
        run_scenario(scenario("snake:2", until=2.0, preset="slow"))


def test_cli_says_so_when_offscreen_rendering_is_not_available(tmp_path, capsys, monkeypatch):
    import conro.physics.video as video

    def no_gl(*args):
        raise RuntimeError("no EGL display")

    monkeypatch.setattr(video.mujoco, "Renderer", no_gl)
    path = tmp_path / "s.yaml"
    path.write_text(json.dumps(scenario("snake:2", until=2.0)))
    out = tmp_path / "v.mp4"
    assert main(["run", str(path), "--video", str(out)]) == 2
    assert "offscreen rendering is not available" in capsys.readouterr().err
    assert not list(tmp_path.glob("*.mp4"))  # refused before the run: nothing written


def test_a_failed_module_removed_and_added_again_gets_working_servos():
    sc = scenario(
        "snake:3",
        until=30.0,
        events=[
            {"at": 8.0, "fail": "m3"},
            {"at": 10.0, "remove": "m3"},
            {"at": 15.0, "add": {"module": "m3", "links": ["m2.f-m3.b"]}},
        ],
    )
    result = run_scenario(sc)
    w = result.world
    k = w.slot[w.index["m3"]]
    assert list(w.m.actuator_gainprm[2 * k : 2 * k + 2, 0]) == [w.mm.servo_kp] * 2
    assert list(w.m.actuator_biasprm[2 * k : 2 * k + 2, 1]) == [-w.mm.servo_kp] * 2
    assert connector_gap(w, w.index["m2"], 3, w.index["m3"]) < 0.002
    (last,) = result.to_dict()["epochs"][-1]["components"]
    assert last["modules"] == ["m1", "m2", "m3"] and last["gait"] == "caterpillar"
    assert last["displacement_m"] > 0.05


def test_the_control_period_is_a_whole_number_of_timesteps():
    from conro.physics.model import ModuleModel

    assert ModuleModel(timestep=0.002).substeps == 4
    with pytest.raises(ValueError, match="whole number of timesteps"):
        ModuleModel(timestep=0.004, control_period=0.01)
    sc = scenario("snake:2")
    sc["physics"] = {"timestep": 0.003}
    with pytest.raises(ScenarioError, match="whole number"):
        run_scenario(sc)


def test_physics_time_is_mujocos_time_and_independent_of_how_the_run_is_split():
    from conro.physics.world import PhysicsWorld
    from conro.sim.build import link_ports

    def world():
        cfg = configuration("snake:3")
        links = [link_ports(x) for x in cfg.iter_links()]
        w = PhysicsWorld(cfg.modules, links, LinkParams(), seed=2, rules=default_rules())
        w.schedule(0.5, "task", ("m1", make_task("move")))
        return w

    a, b = world(), world()
    a.run(3.0)
    for t in (0.123, 1.0, 1.37, 2.5001, 3.0):
        b.run(t)
    assert a.d.time == pytest.approx(3.0) and a.t_phys == pytest.approx(a.d.time)
    assert (a.d.qpos == b.d.qpos).all()


def test_unstable_physics_stops_the_run_with_a_clear_error(tmp_path, monkeypatch):
    from conro.physics.errors import PhysicsError

    monkeypatch.chdir(tmp_path)  # MuJoCo logs the warning to MUJOCO_LOG.TXT here

    def kick(world, t):
        world.d.qvel[:] = np.nan

    with pytest.raises(PhysicsError, match="unstable"):
        run_scenario(scenario("snake:2", until=3.0), setup=lambda w: w.schedule(1.0, "call", kick))


def test_a_run_that_fails_midway_leaves_no_video(tmp_path):
    def fail(world, t):
        raise RuntimeError("stop here")

    video = tmp_path / "v.mp4"
    with pytest.raises(RuntimeError, match="stop here"):
        run_scenario(
            scenario("snake:2", until=4.0),
            video=video,
            setup=lambda w: w.schedule(2.0, "call", fail),
        )
    assert list(tmp_path.iterdir()) == []


def test_results_repeat_byte_for_byte_in_separate_processes():
    code = (
        "import json, sys; sys.path.insert(0, 'tests'); from test_physics import scenario;"
        "from conro.scenario import run_scenario;"
        "print(run_scenario(scenario('quadruped', at='s1', until=6.0)).to_json())"
    )
    root = Path(__file__).resolve().parent.parent
    runs = [
        subprocess.run(
            [sys.executable, "-c", code], cwd=root, capture_output=True, check=True
        ).stdout
        for _ in range(2)
    ]
    assert runs[0] == runs[1] and b'"displacement_m"' in runs[0]


@pytest.mark.parametrize(
    "overrides, said",
    [
        ({"bogus": 1.0, "timestep": -1.0}, "unknown physics parameter 'bogus'"),
        ({"timestep": -1.0, "bogus": 1.0}, "physics parameter 'timestep' must be a positive"),
        ({"friction": True}, "physics parameter 'friction' must be a positive number"),
        ({"friction": "0.5"}, "physics parameter 'friction' must be a positive number"),
        ({"timestep": 0.003}, "'control_period' must be a whole number of timesteps (0.008 s"),
    ],
)
def test_a_module_model_refuses_with_one_plain_sentence(overrides, said):
    from conro.physics.model import ModuleModel

    with pytest.raises(ValueError) as e:
        ModuleModel(**overrides)
    assert said in str(e.value) and "\n" not in str(e.value) and "pydantic" not in str(e.value)


def test_a_module_model_is_its_table_and_cannot_be_changed():
    from conro.physics.model import DEFAULTS, ModuleModel

    mm = ModuleModel(servo_kp=3)
    assert mm.values == dict(DEFAULTS, servo_kp=3.0) and list(mm.values) == list(DEFAULTS)
    assert mm.servo_kp == 3.0 and isinstance(mm.servo_kp, float) and mm.substeps == 2
    with pytest.raises(ValueError):
        mm.servo_kp = 4.0
    with pytest.raises(AttributeError):
        mm.bogus  # noqa: B018


def test_cli_names_the_file_the_key_and_the_reason_for_a_bad_physics_parameter(tmp_path, capsys):
    sc = scenario("snake:2")
    sc["physics"]["servo_kp"] = -2
    path = tmp_path / "s.yaml"
    path.write_text(json.dumps(sc))
    assert main(["run", str(path)]) == 2
    err = capsys.readouterr().err
    assert "s.yaml" in err and "physics.servo_kp" in err and "must be a positive number" in err


def test_physics_parameters_are_checked_together_and_a_bad_pair_named_by_its_key(tmp_path):
    from conro.scenario import ScenarioError
    from conro.scenario.load import load_scenario

    sc = scenario("snake:2")
    sc["physics"] = {"timestep": 0.003, "control_period": 0.009}  # 3 timesteps: fine together
    path = tmp_path / "s.json"
    path.write_text(json.dumps(sc))
    assert load_scenario(path).physics.substeps == 3
    sc["physics"] = {"timestep": 0.003}  # the default period is no whole number of these
    path.write_text(json.dumps(sc))
    with pytest.raises(ScenarioError, match="physics.control_period"):
        load_scenario(path)


def test_the_model_is_built_with_mjspec_as_the_table_says():
    from conro.physics.mjcf import build_spec, weld
    from conro.physics.model import ModuleModel

    mm = ModuleModel(servo_kp=4.0, joint_range=50.0)
    spec = build_spec(mm, [((0.0, 0.0, 0.022), 0.0), None], 2)
    assert isinstance(spec, mujoco.MjSpec)
    m = spec.compile()
    assert (m.nbody, m.nu, m.neq, m.nexclude) == (1 + 3 * 2, 2 * 2, 3 * 2, 2)
    assert m.opt.timestep == mm.timestep and m.body("mod1l").pos[0] > 0  # the joints' link
    ranges = [m.joint(f"mod{k}{j}").range for k in (0, 1) for j in "py"]
    assert np.allclose(ranges, [-math.radians(50), math.radians(50)], atol=1e-6)
    assert (m.actuator_gainprm[:, 0] == 4.0).all() and (m.actuator_biasprm[:, 1] == -4.0).all()
    assert not m.eq_active0.any() and (m.eq_data[m.equality(weld(0, 1)).id, :3] == 0).all()
    assert m.body("mod1").pos[0] >= 50  # the second module is parked
