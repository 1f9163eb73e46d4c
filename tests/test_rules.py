"""Rule files: a user's file adds a gait for a new shape; broken files are refused."""

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from conro.core.joints import YAW
from conro.model import configuration
from conro.rules import RulesError, default_rules, load_rules

from gaitutil import trajectories, walk

ELL = {"modules": ["a", "b"], "links": ["a.l-b.b"]}  # a module on another's side: hold

USER = """
gaits: [side-wiggle]
behaviours:
  wiggle: {period: 1.0, pitch: [0], yaw: [20, -20]}
shapes:
  - {modules: 2, lateral: 1, gait: side-wiggle}
rules:
  - {task: move, gait: side-wiggle, behaviour: wiggle}
"""


def test_without_a_user_rule_the_new_shape_holds():
    world = walk(ELL, seconds=4.0)
    assert {default_rules().gaits[world.controller(n).neg.gait] for n in "ab"} == {"hold"}
    assert all(world.controller(n).yaw == 127 for n in "ab")


def test_a_user_rule_file_adds_a_gait_for_a_new_shape(tmp_path):
    path = tmp_path / "my-gaits.yaml"
    path.write_text(USER)
    rules = load_rules(path)
    world = walk(ELL, seconds=4.0, rules=rules)
    assert {rules.gaits[world.controller(n).neg.gait] for n in "ab"} == {"side-wiggle"}
    yaws = {s for _, s in trajectories(world)["a"][YAW]}
    assert len(yaws) == 2 and 127 not in yaws
    # the defaults still hold for the shapes they know
    world = walk("snake:3", seconds=2.0, rules=rules)
    assert rules.gaits[world.controller("m1").neg.gait] == "caterpillar"


def test_user_rules_come_before_the_defaults():
    rules = load_rules(text="rules:\n  - {task: move, gait: caterpillar, behaviour: hold}\n")
    world = walk("snake:4", seconds=4.0, rules=rules)
    assert all((c.pitch, c.yaw) == (127, 127) for c in world.ctl)


BROKEN = [
    ("rules: [{behaviour: nosuch}]", "rules[0]: unknown behaviour 'nosuch'"),
    ("rules: [{gait: flying, behaviour: hold}]", "rules[0]: unknown gait 'flying'"),
    ("rules: [{role: wing, behaviour: hold}]", "rules[0]: unknown role 'wing'"),
    ("rules: [{task: dance, behaviour: hold}]", "rules[0]: unknown task 'dance'"),
    ("rules: [{side: up, behaviour: hold}]", "rules[0]: unknown side 'up'"),
    ("rules: [{behaviour: hold, colour: red}]", "rules.0.colour"),
    ("behaviours: {b: {period: 1, pitch: [90], yaw: [0]}}", "behaviours.b.pitch"),
    ("behaviours: {b: {period: 0, pitch: [0], yaw: [0]}}", "behaviours.b.period"),
    ("shapes: [{modules: 2, gait: nosuch}]", "shapes[0]: unknown gait 'nosuch'"),
    ("rules: [{behaviour: hold, seg: [1, 2, 3]}]", "rules[0]: seg"),
    ("rules: {behaviour: hold}", "rules"),
    ("- just a list", "a rule file is a mapping"),
    ("rules: [", "not valid YAML"),
]


@pytest.mark.parametrize("text,message", BROKEN, ids=[m for _, m in BROKEN])
def test_a_broken_rule_file_is_refused_naming_the_rule(tmp_path, text, message):
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    with pytest.raises(RulesError) as err:
        load_rules(path)
    assert str(path) in str(err.value)
    assert message in str(err.value)


def test_a_missing_rule_file_is_refused():
    with pytest.raises(RulesError, match="cannot read"):
        load_rules("/nonexistent/rules.yaml")


def test_the_default_rules_cover_every_gait():
    rules = default_rules()
    used = {r[1] for r in rules.rules}
    for code in range(1, 7):
        assert code in used, rules.gaits[code]
    assert configuration("quadruped")  # and load without error


def test_a_scenario_names_its_rule_file(tmp_path):
    from conro.scenario import run_scenario

    (tmp_path / "my-gaits.yaml").write_text(USER)
    scenario = tmp_path / "ell.yaml"
    scenario.write_text(
        "name: ell\nrobot: {modules: [a, b], links: ['a.l-b.b']}\nrules: my-gaits.yaml\n"
        "until: 10\nevents:\n  - {at: 1, task: {module: a, name: move}}\n"
        "expect:\n  - {at: 8, component: [a, b], gait: side-wiggle}\n"
    )
    result = run_scenario(scenario)
    assert result.ok
    assert result.epochs[0]["components"][0]["behaviors"] == {"a": "wiggle", "b": "wiggle"}


def test_a_scenario_with_a_broken_rule_file_is_refused(tmp_path):
    from conro.scenario import ScenarioError, run_scenario

    (tmp_path / "bad.yaml").write_text("rules: [{behaviour: nosuch}]\n")
    scenario = tmp_path / "s.yaml"
    scenario.write_text("name: s\nrobot: snake:2\nrules: bad.yaml\nuntil: 5\n")
    with pytest.raises(ScenarioError, match=r"rules: .*bad.yaml: rules\[0\]: unknown behaviour"):
        run_scenario(scenario)


def _first_match(table, task, gait, role, axial, total):
    """RuleTable.select as the rules read, every rule in order (the table indexes its
    rules by task and gait on first use: this is what that must give)."""
    from conro.core.rules import ANY

    r, side, seg, index = role
    for t, g, rr, sd, lo, hi, beh, k in table.rules:
        if (
            t in (ANY, task)
            and g in (ANY, gait)
            and rr in (ANY, r)
            and sd in (ANY, side)
            and lo <= seg <= hi
        ):
            phase = k[0] + axial * k[1] + index * k[2] + side * k[3] + seg * k[4]
            if k[5] and total:
                phase += k[5] * axial / total
            return beh, phase % 1.0
    return None


@settings(max_examples=200, deadline=None)
@given(
    st.lists(
        st.tuples(
            st.integers(0, 3),  # task
            st.integers(0, 7),  # gait
            st.tuples(st.integers(0, 4), st.integers(0, 1), st.integers(0, 5), st.integers(-3, 3)),
            st.integers(-5, 5),  # axial
            st.integers(0, 9),  # total
        ),
        min_size=1,
        max_size=12,
    )
)
def test_select_gives_the_first_matching_rule_whatever_was_asked_before(asks):
    """One table asked for many (task, gait) pairs in turn, as the modules of several
    components ask it: each answer is the first rule, in the table's order, that matches."""
    from conro.core.tasks import MOVE

    table = default_rules()
    for task, gait, role, axial, total in asks:
        task = MOVE if task == 0 else task
        assert table.select(task, gait, role, axial, total) == _first_match(
            table, task, gait, role, axial, total
        )
