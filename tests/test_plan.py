"""The planner: what joints alone can close, when a docking approach is needed, plans
that replay on the robot step by step, refusals with their reasons, the YAML round trip."""

import math
import time

import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

from conro.cli.main import main
from conro.kinematics.capture import meets
from conro.kinematics.collide import collisions
from conro.kinematics.fk import forward
from conro.kinematics.frames import flat_pose
from conro.model import configuration
from conro.physics.model import ModuleModel
from conro.plan import PlanError, plan
from conro.plan.emit import plan_yaml
from conro.plan.search import Planner, start_state
from conro.plan.steps import Approach, Dock, Motion, Undock
from conro.scenario import ScenarioError, load_scenario, run_scenario

MM = ModuleModel()
f, b = "f", "b"  # connector letters in paths
T7 = {
    "modules": [f"m{i}" for i in range(1, 8)],
    "links": ["m1.f-m2.b", "m2.f-m3.b", "m4.l-m1.b", "m4.r-m5.b", "m5.f-m6.b", "m6.f-m7.b"],
}


def closes(robot, link, origin="m1"):
    cfg = configuration(robot)
    planner = Planner(MM, cfg, cfg, origin)
    state, _ = planner._dock(start_state(MM, cfg, origin), link)
    return state


@pytest.mark.parametrize("n, ok", [(3, False), (4, False), (5, False), (6, True), (8, True)])
def test_a_snake_closes_into_a_ring_from_six_modules(n, ok):
    state = closes(f"snake:{n}", (f"m{n}", 3, "m1"))
    assert (state is not None) == ok
    if ok:  # flat on the floor, every joint bent alike
        yaws = [math.degrees(state.angles[f"m{i}"][1]) for i in range(1, n + 1)]
        assert max(abs(y - 360 / n) for y in yaws) < 0.5
        assert all(abs(state.angles[m][0]) < 1e-9 for m in state.angles)


@pytest.mark.parametrize("k", range(3, 9))
def test_the_head_reaches_a_left_connector_from_the_sixth_module(k):
    assert (closes(f"snake:{k}", (f"m{k}", 1, "m1")) is not None) == (k >= 6)


def replay(robot, origin, steps):
    """Follow every step's path on the robot as it is when the step leaves."""
    from conro.scenario.load import follow

    cfg = configuration(robot)
    for step in steps:
        for s in step.poses if isinstance(step, Motion) else [step]:
            assert follow(cfg, origin, s.path) == s.actor
        if isinstance(step, Undock):
            cfg = cfg.without_link(cfg.link_at(step.actor, step.connector))
        elif isinstance(step, (Dock, Approach)):
            a, b = (step.actor, step.to.module)
            male, female, c = (
                (a, b, step.connector) if step.connector != "b" else (b, a, step.to.connector)
            )
            cfg = cfg.with_link(f"{male}.{c}-{female}.b")
    return cfg


def test_snake_to_t_needs_docking_approaches():
    steps, _ = plan(configuration("snake:7"), configuration(T7), "m4", MM)
    assert replay("snake:7", "m4", steps) == configuration(T7)
    kinds = [type(s).__name__ for s in steps]
    assert "Approach" in kinds
    # loops through m4.b close no T: every dock into the 4-module loop fails
    assert closes("snake:7", ("m4", 1, "m1"), "m4") is None


@pytest.mark.parametrize("n", [6, 8, 10])
def test_snake_to_loop_is_one_motion_and_one_dock_that_meets(n):
    steps, final = plan(configuration(f"snake:{n}"), configuration(f"loop:{n}"), "m1", MM)
    assert [type(s) for s in steps] == [Motion, Dock]
    assert replay(f"snake:{n}", "m1", steps) == configuration(f"loop:{n}")
    # the motion's angles, as degrees in the plan, bring the connectors within capture
    angles = {p.actor: (math.radians(p.pitch), math.radians(p.yaw)) for p in steps[0].poses}
    links = [(x[0], x.male_index, x[2]) for x in configuration(f"snake:{n}").iter_links()]
    poses = forward(MM, links, angles, {"m1": flat_pose(MM)})
    ok, dist = meets(MM, poses.connector(f"m{n}", 3), poses.connector("m1", 0))
    assert ok and dist < 0.005
    assert collisions(MM, poses, poses.back) == []


def test_loop_to_snake_opens_the_loop():
    steps, _ = plan(configuration("loop:8"), configuration("snake:8"), "m1", MM)
    assert [type(s) for s in steps][-1] is Undock or isinstance(steps[-1], Motion)
    assert replay("loop:8", "m1", steps) == configuration("snake:8")


@settings(max_examples=8, deadline=None)
@given(n=st.integers(6, 10), cut=st.integers(1, 5))
def test_plans_replay_to_the_goal_from_any_origin(n, cut):
    origin = f"m{cut}"
    steps, _ = plan(configuration(f"snake:{n}"), configuration(f"loop:{n}"), origin, MM)
    assert replay(f"snake:{n}", origin, steps) == configuration(f"loop:{n}")


def test_refusals_say_why():
    with pytest.raises(PlanError, match="m3.f-m1.b cannot be closed: the joints cannot bend"):
        plan(configuration("snake:3"), configuration("loop:3"), "m1", MM)
    with pytest.raises(PlanError, match="other modules: m4 not in the robot"):
        plan(configuration("snake:3"), configuration("snake:4"), "m1", MM)


@pytest.mark.parametrize("n", [7, 8, 10])
def test_the_planner_answers_within_two_seconds(n):
    t0 = time.perf_counter()
    plan(configuration(f"snake:{n}"), configuration(f"loop:{n}"), "m1", MM)
    if n == 7:
        plan(configuration("snake:7"), configuration(T7), "m4", MM)
    assert time.perf_counter() - t0 < 2.0


def scenario(task, robot="snake:8", until=20.0, **more):
    return {
        "name": "planned",
        "robot": robot,
        "until": until,
        "events": [{"at": 1.0, "task": task}],
        **more,
    }


def test_a_goal_in_a_scenario_is_planned_at_load_and_run():
    sc = scenario({"module": "m1", "name": "reconfigure", "to": "loop:8", "then": "move"})
    loaded = load_scenario(sc)
    (_, _, _, (_, _, _, steps)) = loaded.events[0]
    assert [type(s) for s in steps] == [Motion, Dock]
    result = run_scenario(sc)
    last = result.to_dict()["epochs"][-1]
    assert last["links"] == configuration("loop:8").links
    assert last["components"][0]["gait"] == "rolling"


@pytest.mark.parametrize(
    "task, key, reason",
    [
        ({"to": "loop:3"}, "events[0].task.to", "cannot be closed"),
        ({"to": "snake:9"}, "events[0].task.to", "other modules"),
        ({"to": "snake:x"}, "events[0].task.to", ""),
        (
            {"plan": [{"path": [], "pose": {"pitch": 0, "yaw": 80}, "over": 1.0}]},
            "events[0].task.plan[0].pose.yaw",
            "outside the joint range",
        ),
        (
            {"plan": [{"together": [{"path": [f], "pose": {"pitch": -70}}], "over": 1.0}]},
            "events[0].task.plan[0].together[0].pose.pitch",
            "outside the joint range",
        ),
        (
            {
                "plan": [
                    {
                        "path": [],
                        "connector": "f",
                        "do": "approach",
                        "to": {"path": [f], "connector": "b"},
                    }
                ]
            },
            "events[0].task.plan[0]",
            "one piece",
        ),
        ({"plan": [{"path": [], "pose": {"yaw": 10}}]}, "events[0].task.plan[0]", "over"),
        (
            {"plan": [{"path": [b], "connector": "f", "do": "undock"}]},
            "events[0].task.plan[0].path",
            "leads nowhere",
        ),
    ],
)
def test_bad_plans_and_goals_are_refused_at_load(task, key, reason):
    robot = "snake:3" if task.get("to") == "loop:3" else "snake:8"
    sc = scenario({"module": "m1", "name": "reconfigure", **task}, robot=robot)
    with pytest.raises(ScenarioError) as e:
        load_scenario(sc)
    assert e.value.path == key and reason in e.value.reason


def test_printed_plans_load_back_into_a_scenario(tmp_path, capsys):
    out = tmp_path / "plan.yaml"
    assert (
        main(["plan", "snake:7", "--at", "m4", "--to", yaml.safe_dump(T7), "--out", str(out)]) == 0
    )
    task = yaml.safe_load(out.read_text())
    steps = load_scenario(scenario(task, robot="snake:7")).events[0][3][3]
    assert replay("snake:7", "m4", steps) == configuration(T7)
    assert main(["plan", "snake:8", "--to", "loop:8"]) == 0
    text = capsys.readouterr().out
    assert "# m1.b docks to m8.f" in text and yaml.safe_load(text)["plan"][0]["over"] > 0
    assert main(["plan", "snake:3", "--to", "loop:3"]) == 2
    assert "cannot be closed" in capsys.readouterr().err


def test_the_yaml_is_one_line_a_step_with_words():
    steps, _ = plan(configuration("snake:7"), configuration(T7), "m4", MM)
    text = plan_yaml(steps, "m4")
    body = [x for x in text.splitlines() if x.startswith("  - ")]
    assert len(body) == len(steps) and all("  # " in x for x in body)
