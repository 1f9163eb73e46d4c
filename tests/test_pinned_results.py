"""The paper's scenarios give the same result and trace bytes as when these hashes were
taken: a refactoring of the core or of the hosts must not change a byte.

A change that is meant to change behaviour updates the pins on purpose:

    CONRO_UPDATE_PINS=1 python -m pytest tests/test_pinned_results.py

and says so in its commit.
"""

import hashlib
import json
import os
from pathlib import Path

import pytest

from conro.scenario import run_scenario

ROOT = Path(__file__).resolve().parent.parent
PINS = Path(__file__).with_name("data") / "pinned_results.json"
SCENARIOS = sorted(p.stem for p in (ROOT / "scenarios").glob("*.yaml"))


def digests(name):
    result = run_scenario(str(ROOT / "scenarios" / f"{name}.yaml"), trace=True, physics=False)
    return {
        "result": hashlib.sha256(result.to_json().encode()).hexdigest(),
        "trace": hashlib.sha256(result.world.obs.jsonl().encode()).hexdigest(),
    }


@pytest.mark.parametrize("name", SCENARIOS)
def test_the_paper_scenarios_give_the_pinned_bytes(name):
    got = digests(name)
    if os.environ.get("CONRO_UPDATE_PINS"):
        pins = json.loads(PINS.read_text()) if PINS.exists() else {}
        pins[name] = got
        PINS.write_text(json.dumps(pins, indent=2, sort_keys=True) + "\n")
        return
    assert got == json.loads(PINS.read_text())[name]
