"""Big scenarios load fast: PyYAML's C parser where it exists (the pure-Python parser
explains what it refuses, as before), and .json scenarios through the json module."""

import json
from pathlib import Path

import pytest
import yaml

from conro.cli.main import main
from conro.rules import yaml_errors
from conro.rules.yaml_errors import safe_load, yaml_problem
from conro.scenario import ScenarioError, load_scenario, run_scenario

ROOT = Path(__file__).resolve().parent.parent
SHIPPED = sorted(
    [*(ROOT / "scenarios").glob("*.yaml"), *(ROOT / "src" / "conro" / "data").rglob("*.yaml")]
)

SYNTAX = [
    "name: [unclosed\n",
    "name: x\n  robot: indented\n",
    "name: x\nrobot: [snake:3\nuntil: 3\n",
    'name: "unterminated\n',
    "name:\n\t- tab\n",
    "- a\nb: c\n",
    "name: *nope\n",
    "name: @x\n",
    "name: x\x00\n",
]


def test_the_c_parser_is_used_where_pyyaml_has_it():
    assert (yaml_errors._FAST is not None) == yaml.__with_libyaml__


@pytest.mark.parametrize("path", SHIPPED, ids=[p.name for p in SHIPPED])
def test_every_shipped_file_reads_the_same_with_either_parser(path):
    text = path.read_text()
    assert safe_load(text) == yaml.safe_load(text)


@pytest.mark.parametrize("text", SYNTAX)
def test_a_syntax_error_is_explained_as_the_pure_parser_explains_it(text, tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    try:
        yaml.safe_load(text)
    except yaml.YAMLError as e:
        want = yaml_problem(e)
    with pytest.raises(ScenarioError) as err:
        load_scenario(path)
    assert str(err.value) == f"{path}: {want}"


def test_an_error_deep_in_a_big_file_names_its_line_and_column(tmp_path):
    modules = "".join(f"  - m{i}\n" if i != 2500 else "  - @m2500\n" for i in range(1, 5001))
    text = f"name: big\nuntil: 1\nrobot:\n  modules:\n{modules}"
    path = tmp_path / "big.yaml"
    path.write_text(text)
    with pytest.raises(ScenarioError, match=r"line 2504, column 5: found character '@'"):
        load_scenario(path)


def test_a_file_only_libyaml_refuses_still_loads(tmp_path):
    # PyYAML warns about an unknown directive; libyaml refuses it: the slow parser decides.
    path = tmp_path / "directive.yaml"
    path.write_text("%FOO bar\n---\nname: x\nrobot: snake:2\nuntil: 1\n")
    assert load_scenario(path).model.name == "x"


def test_without_libyaml_the_pure_parser_reads_the_same(monkeypatch):
    text = (ROOT / "scenarios" / "snake-cut.yaml").read_text()
    fast = safe_load(text)
    monkeypatch.setattr(yaml_errors, "_FAST", None)
    assert safe_load(text) == fast


def test_a_json_scenario_gives_the_same_result_bytes_as_its_yaml(tmp_path):
    source = ROOT / "scenarios" / "snake-cut.yaml"
    path = tmp_path / "snake-cut.json"
    path.write_text(json.dumps(yaml.safe_load(source.read_text()), indent=1))
    assert run_scenario(str(path)).to_json() == run_scenario(str(source)).to_json()


@pytest.mark.parametrize(
    "text,reason",
    [
        ('{"name": "x",\n "robot": "snake:2",\n "until": 1,,}', "not valid JSON at line 3, column"),
        ('{"name": "x", "robot": "snake:2", "until": NaN}', "NaN is not a number"),
        ('{"name": "x", "robot": "snake:2", "until": -Infinity}', "-Infinity is not a number"),
        ("[1, 2]", "a scenario is a mapping"),
        ("[" * 100000 + "]" * 100000, "not a readable JSON file"),
        ('{"name": "x", "robot": "snake:2"}', "until"),
    ],
)
def test_a_bad_json_scenario_is_refused_with_exit_2(text, reason, tmp_path, capsys):
    path = tmp_path / "bad.json"
    path.write_text(text)
    out = tmp_path / "result.json"
    assert main(["run", str(path), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert str(path) in err and reason in err
    assert err.count("\n") == 1
    assert not out.exists()


def test_a_missing_json_scenario_cannot_be_read(tmp_path):
    with pytest.raises(ScenarioError, match="cannot read the scenario"):
        load_scenario(str(tmp_path / "nosuch.json"))


def test_a_run_takes_the_loaded_robot_and_a_second_run_rebuilds_it():
    loaded = load_scenario(ROOT / "scenarios" / "snake-cut.yaml")
    robot = loaded.robot
    links, modules = sorted(map(str, robot.iter_links())), robot.modules
    first = run_scenario(loaded).to_json()
    assert loaded._robot is None  # handed to the world, not held through the run
    again = loaded.robot  # built again from the file's robot
    assert again is not robot
    assert again.modules == modules and sorted(map(str, again.iter_links())) == links
    assert run_scenario(loaded).to_json() == first
