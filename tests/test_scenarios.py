"""Scenario files end to end: the paper's experiments through the CLI, the result file,
bad input refused, and the demo."""

import json
from pathlib import Path

import pytest

from conro.cli.main import main
from conro.core.params import LinkParams
from conro.scenario import ScenarioError, run_scenario

SCENARIOS = Path(__file__).resolve().parent.parent / "scenarios"
PAPER = sorted(p.name for p in SCENARIOS.glob("*.yaml"))


def test_every_experiment_of_the_paper_ships():
    for name in (
        "snake-to-t",
        "quadruped-split",
        "snake-lengths",
        "snake-cut",
        "snake-join",
        "hexapod-walk",
        "loop-roll",
    ):
        assert f"{name}.yaml" in PAPER


@pytest.mark.parametrize("name", PAPER)
def test_experiment_passes_check_through_the_cli(name, tmp_path, capsys):
    out = tmp_path / "result.json"
    assert main(["run", str(SCENARIOS / name), "--check", "--out", str(out)]) == 0
    result = json.loads(out.read_text())
    assert result["expect"] and all(e["ok"] for e in result["expect"])
    assert list(result) == ["scenario", "seed", "until", "messages", "epochs", "expect"]
    for epoch in result["epochs"]:
        for comp in epoch["components"]:
            assert set(comp) == {
                "modules",
                "task",
                "gait",
                "behaviors",
                "converged_at",
                "messages",
                "displacement_m",
            }


def test_quadruped_split_epochs_and_components():
    result = run_scenario(SCENARIOS / "quadruped-split.yaml").to_dict()
    gaits = [[c["gait"] for c in e["components"]] for e in result["epochs"]]
    assert gaits == [["four-legged-walk"], ["butterfly", "butterfly"], ["four-legged-walk"]]
    assert [(e["start"], e["end"]) for e in result["epochs"]] == [(0, 20), (20, 40), (40, 60)]
    first = result["epochs"][0]["components"][0]
    assert first["modules"] == ["L1", "L2", "R1", "R2", "s1", "s2"]
    assert first["behaviors"]["L1"] == "step-left" and first["behaviors"]["R1"] == "step-right"
    assert 1.0 < first["converged_at"] < 2.0
    total = sum(c["messages"] for e in result["epochs"] for c in e["components"])
    assert total == result["messages"]["total"]


def test_each_epoch_lists_its_links_sorted_male_end_first():
    epochs = run_scenario(SCENARIOS / "quadruped-split.yaml").to_dict()["epochs"]
    assert list(epochs[0]) == ["start", "end", "links", "components"]
    whole = ["s1.f-s2.b", "s1.l-L1.b", "s1.r-R1.b", "s2.l-L2.b", "s2.r-R2.b"]
    assert [e["links"] for e in epochs] == [whole, [x for x in whole if x != "s1.f-s2.b"], whole]


@pytest.mark.parametrize(
    "modules, shared",
    [
        (["a", "a0", "b"], True),  # names whose links come out in their texts' order
        # "a+.f-..." sorts before "a.f-...": sorted afterwards (and not all shared)
        (["a", "a+", "a0", "b"], False),
    ],
)
def test_an_epochs_links_are_sorted_and_share_the_files_own_texts(modules, shared):
    links = [f"{m}.f-{n}.b" for m, n in zip(modules, modules[1:], strict=False)]
    links[0] = f"{modules[1]}.b-{modules[0]}.f"  # this one spelled female end first
    spec = {"name": "s", "robot": {"modules": modules, "links": links}, "until": 1.0}
    from conro.scenario import load_scenario

    loaded = load_scenario(spec)
    got = run_scenario(loaded).epochs[-1]["links"]
    canonical = [f"{modules[0]}.f-{modules[1]}.b", *links[1:]]
    assert got == sorted(canonical)
    if shared:  # every text the file spelled male end first is the file's string
        written = {id(t) for t in loaded.model.robot.links}
        assert [id(t) in written for t in got] == [t != canonical[0] for t in got]


def test_snake_to_t_reconfigures_itself_then_strokes():
    result = run_scenario(SCENARIOS / "snake-to-t.yaml")
    notes = [
        (r["m"], r["ev"])
        for r in result.world.obs.dicts()
        if r["ev"] in ("undock", "dock", "plan_done", "plan_failed")
    ]
    # two loops closed by the modules' own joints and guided docks, each opened again
    assert notes == [
        ("m7", "dock"),
        ("m2", "undock"),
        ("m2", "dock"),
        ("m3", "undock"),
        ("m4", "plan_done"),
    ]
    # every step is a topology change: the epochs follow them
    assert len(result.epochs) == 5
    last = result.epochs[-1]["components"]
    assert [c["gait"] for c in last] == ["butterfly"] and last[0]["task"] == "move"
    assert result.to_dict()["epochs"][-1]["links"] == [
        "m3.f-m4.b",
        "m4.f-m5.b",
        "m5.f-m6.b",
        "m6.f-m7.b",
        "m7.l-m1.b",
        "m7.r-m2.b",
    ]


def test_a_plan_that_only_worked_by_fiat_fails_by_the_capture_rule():
    from simutil import fiat_snake_to_t

    source = fiat_snake_to_t()
    result = run_scenario(source)
    evs = [(r["ev"], r.get("c"), r.get("ok")) for r in result.world.obs.dicts()]
    docks = [e for e in evs if e[0] in ("undock", "dock", "plan_failed")]
    assert docks[0] == ("undock", "f", True) and docks[-1] == ("plan_failed", None, None)
    assert set(docks[1:-1]) == {("dock", "r", False)}  # guidance tries, and nothing catches


@pytest.mark.parametrize("physics", [False, True], ids=["sim", "physics"])
@pytest.mark.parametrize("name, goal, gait", [
    ("snake-to-t", None, "butterfly"),
    ("snake-to-loop", "loop:8", "rolling"),
])  # fmt: skip
def test_planned_reconfigurations_reach_their_goal_in_both_hosts(name, goal, gait, physics):
    from conro.model import configuration
    from conro.scenario import load_scenario

    loaded = load_scenario(SCENARIOS / f"{name}.yaml")
    to = loaded.model.events[0].task.to
    want = configuration(goal if goal else to.model_dump()).links
    result = run_scenario(loaded, physics=physics)
    last = result.to_dict()["epochs"][-1]
    assert sorted(last["links"]) == sorted(want)
    (comp,) = last["components"]
    assert comp["gait"] == gait and comp["task"] == "move"
    evs = [r["ev"] for r in result.world.obs.dicts()]
    assert "plan_done" in evs and "plan_failed" not in evs and "blocked" not in evs


def test_a_dock_with_nothing_in_reach_fails_and_the_plan_ends():
    source = {
        "name": "no-reach",
        "robot": "snake:3",
        "until": 25.0,
        "events": [
            {
                "at": 1.0,
                "task": {
                    "module": "m2",
                    "name": "reconfigure",
                    "plan": [
                        {
                            "path": [],
                            "connector": "l",
                            "do": "dock",
                            "to": {"path": [f], "connector": "b"},
                        }
                        for f in ["f"]
                    ],
                },
            }
        ],
    }
    result = run_scenario(source)
    evs = [
        (r["ev"], r["ok"] if r["ev"] == "dock" else r.get("arg"), r["t"])
        for r in result.world.obs.dicts()
        if r["ev"] in ("dock", "plan_failed", "sensed")
    ]
    # nothing is sensed; guidance tries the latch after its patience, again and again,
    # until its time is up: then the step and the plan have failed
    readings = [e[1] for e in evs if e[0] == "sensed"]
    assert len(readings) > 8 and {reading for _, reading in readings} == {None}  # nothing
    assert {e[:2] for e in evs[:-1] if e[0] == "dock"} == {("dock", False)}
    assert evs[-1][:2] == ("plan_failed", 1)  # its first step
    assert evs[-1][2] == pytest.approx(1.0 + LinkParams().guide_timeout, abs=1.5)


def test_the_result_file_is_the_same_bytes_for_the_same_seed():
    a = run_scenario(SCENARIOS / "snake-cut.yaml").to_json()
    b = run_scenario(SCENARIOS / "snake-cut.yaml").to_json()
    assert a == b


def test_check_fails_with_exit_1_and_says_which(tmp_path, capsys):
    bad = tmp_path / "wrong.yaml"
    bad.write_text(
        "name: wrong\nrobot: snake:3\nuntil: 10\nevents:\n"
        "  - {at: 1, task: {module: m1, name: move}}\n"
        "expect:\n  - {at: 9, component: [m1, m2, m3], gait: rolling}\n"
    )
    assert main(["run", str(bad), "--check"]) == 1
    out = capsys.readouterr().out
    assert "FAILED" in out and "rolling" in out


def test_a_cut_only_involves_the_modules_of_the_cut_component():
    source = {
        "name": "two-snakes",
        "robot": {
            "modules": ["a1", "a2", "a3", "b1", "b2", "b3"],
            "links": ["a1.f-a2.b", "a2.f-a3.b", "b1.f-b2.b", "b2.f-b3.b"],
        },
        "until": 30.0,
        "events": [
            {"at": 1.0, "task": {"module": "a1", "name": "move"}},
            {"at": 1.0, "task": {"module": "b1", "name": "move"}},
            {"at": 15.0, "detach": "a2.f-a3.b"},
        ],
    }
    result = run_scenario(source)
    keys_before = {n: result.world.controller(n).neg.key for n in ("b1", "b2", "b3")}
    second = result.epochs[1]["components"]
    b = next(c for c in second if c["modules"] == ["b1", "b2", "b3"])
    # the untouched snake kept its tree: only its periodic SYNCs went out
    assert b["messages"] <= 2 * (15 // 10 + 1)
    assert {n: result.world.controller(n).neg.key for n in ("b1", "b2", "b3")} == keys_before
    assert [c["gait"] for c in second] == ["caterpillar", "caterpillar", "caterpillar"]


@pytest.mark.slow
def test_demo_writes_its_report_pictures_and_video(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["demo"]) == 0
    out = tmp_path / "conro-demo"
    result = json.loads((out / "result.json").read_text())
    assert result["scenario"] == "quadruped-split" and all(e["ok"] for e in result["expect"])
    for name in ("epoch-1.png", "epoch-2.png", "epoch-3.png", "timeline.png", "trace.jsonl"):
        assert (out / name).stat().st_size > 0
    physics = json.loads((out / "physics.json").read_text())
    assert all(e["ok"] for e in physics["expect"]) and physics["physics"]["warnings"] == {}
    assert (out / "quadruped-split.mp4").stat().st_size > 100_000
    for name in ("frame.png", "paths.png"):
        assert (out / name).stat().st_size > 10_000
    assert not list(out.glob(".conro-*"))  # no temporary file left behind


def test_schema_is_printed_with_a_description_on_every_field(capsys):
    assert main(["schema"]) == 0
    schema = json.loads(capsys.readouterr().out)
    models = [schema, *schema["$defs"].values()]
    assert all("description" in f for m in models for f in m.get("properties", {}).values())
    assert {"name", "robot", "until"} <= set(schema["required"])


GOOD = "name: x\nrobot: snake:3\nuntil: 10\n"
BAD = [
    ("robot: snake:3\nuntil: 10\n", "name"),
    ("name: x\nuntil: 10\n", "robot"),
    ("name: x\nrobot: snake:3\n", "until"),
    (GOOD + "colour: red\n", "colour"),
    ("name: x\nrobot: snake:3\nuntil: ten\n", "until"),
    ("name: x\nrobot: snake:3\nuntil: -1\n", "until"),
    ("name: x\nrobot: snake:0\nuntil: 10\n", "robot"),
    ("name: x\nrobot: blob\nuntil: 10\n", "robot"),
    ("name: x\nrobot: {modules: [a, b], links: ['a.f-b.f']}\nuntil: 10\n", "robot"),
    ("name: x\nrobot: {modules: [a, a]}\nuntil: 10\n", "robot"),
    ("name: x\nrobot: {modules: [a], links: ['a.f-a.b']}\nuntil: 10\n", "robot"),
    (GOOD + "link: {loss: 1.5}\n", "link.loss"),
    (GOOD + "link: {baud: fast}\n", "link.baud"),
    (GOOD + "link: {speed: 3}\n", "link.speed"),
    (GOOD + "infrared: {range: 0}\n", "infrared.range"),
    (GOOD + "infrared: {loss: 1.5}\n", "infrared.loss"),
    (GOOD + "infrared: {glow: 3}\n", "infrared.glow"),
    (GOOD + "seed: -1\n", "seed"),
    (GOOD + "events: [{at: 1, fly: m1}]\n", "events[0].fly"),
    (GOOD + "events: [{at: 1}]\n", "events[0]"),
    (GOOD + "events: [{at: 1, fail: m1, remove: m2}]\n", "events[0]"),
    (GOOD + "events: [{at: 1, task: {module: m9, name: move}}]\n", "events[0].task.module"),
    (GOOD + "events: [{at: 1, task: {module: m1, name: dance}}]\n", "events[0].task.name"),
    (GOOD + "events: [{at: 1, task: {module: m1, name: reconfigure}}]\n", "events[0].task"),
    (
        GOOD + "events: [{at: 1, detach: 'm2.f-m3.b'}, {at: 2, detach: 'm2.f-m3.b'}]\n",
        "events[1].detach",
    ),
    (GOOD + "events: [{at: 1, attach: 'm1.f-m3.b'}]\n", "events[0].attach"),
    (GOOD + "events: [{at: 1, remove: m2}, {at: 2, fail: m2}]\n", "events[1].fail"),
    (GOOD + "events: [{at: 1, add: {module: m2, links: []}}]\n", "events[0].add.module"),
    (GOOD + "events: [{at: 1, add: {module: X, links: ['m3.f-Y.b']}}]\n", "events[0].add"),
    (GOOD + "events: [{at: 11, fail: m1}]\n", "events[0].at"),
    (GOOD + "events: [{at: 1, loss: 2}]\n", "events[0].loss"),
    (GOOD + "expect: [{at: 5, component: [m1], gait: flying}]\n", "expect[0].gait"),
    (GOOD + "expect: [{at: 50, component: [m1], gait: hold}]\n", "expect[0].at"),
    (GOOD + "rules: nosuch.yaml\n", "rules"),
    (
        GOOD + "events: [{at: 1, task: {module: m1, name: reconfigure, plan: "
        "[{connector: f, do: dock}]}}]\n",
        "events[0].task.plan[0]",
    ),
    (
        GOOD + "events: [{at: 1, task: {module: m1, name: reconfigure, plan: "
        "[{path: [l], connector: f, do: undock}]}}]\n",
        "events[0].task.plan[0].path",
    ),
    (
        GOOD + "events: [{at: 1, task: {module: m1, name: reconfigure, plan: "
        "[{connector: f, do: dock, to: {path: [f], connector: f}}]}}]\n",
        "events[0].task.plan[0]",
    ),
    (
        GOOD + "events: [{at: 1, task: {module: m1, name: move, plan: "
        "[{connector: f, do: undock}]}}]\n",
        "events[0].task",
    ),
    (GOOD + "physics: maybe\n", "physics"),
    ("- a\n- list\n", "mapping"),
    ("name: [unclosed\n", "YAML"),
]


@pytest.mark.parametrize("text,key", BAD, ids=[k for _, k in BAD])
def test_bad_scenario_is_refused_with_exit_2_naming_the_key(text, key, tmp_path, capsys):
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    out = tmp_path / "result.json"
    trace = tmp_path / "trace.jsonl"
    code = main(
        [
            "run",
            str(path),
            "--out",
            str(out),
            "--trace",
            str(trace),
            "--plot",
            str(tmp_path / "plots"),
        ]
    )
    err = capsys.readouterr().err
    assert code == 2
    assert str(path) in err and key in err
    assert err.count("\n") == 1  # one clear message
    assert not out.exists() and not trace.exists() and not (tmp_path / "plots").exists()


def test_bad_scenario_raises_scenario_error_from_the_api():
    with pytest.raises(ScenarioError, match="until"):
        run_scenario({"name": "x", "robot": "snake:2"})


@pytest.mark.parametrize("name", PAPER)
def test_experiment_still_holds_with_heavy_loss(name):
    # SPEC section 4: the robot must still converge with loss up to 0.3.
    import yaml

    source = yaml.safe_load((SCENARIOS / name).read_text())
    source["link"] = {"loss": 0.3}
    result = run_scenario(source)
    assert result.ok, [c for c in result.checks if not c["ok"]]


def test_the_summary_tells_the_motion_the_guided_dock_and_why_a_plan_failed(capsys):
    assert main(["run", str(SCENARIOS / "snake-to-loop.yaml")]) == 0
    out = " ".join(capsys.readouterr().out.split())
    assert "moves: m1–m8 over" in out and "m1 guides b in: " in out and "docked at" in out
    assert "done at" in out
    far = {
        "name": "far",
        "robot": "snake:3",
        "until": 25.0,
        "events": [
            {
                "at": 1.0,
                "task": {
                    "module": "m1",
                    "name": "reconfigure",
                    "plan": [
                        {"path": [], "pose": {"pitch": 0, "yaw": 30}, "over": 1.0},
                        {"path": [], "connector": "b", "do": "dock",
                         "to": {"path": ["f", "f"], "connector": "f"}},
                    ],
                },
            }
        ],
    }  # fmt: skip
    from conro.present.words import PLAN_RECORDS, plans

    result = run_scenario(far)
    (line,) = plans(result.world.obs.dicts())
    assert plans(result.world.obs.dicts(only=PLAN_RECORDS)) == [line]  # what the CLI reads
    assert "moves: m1 over 1 s" in line
    assert "FAILED at step 2" in line and "nothing sensed of a partner" in line
    assert "given up at" in line
