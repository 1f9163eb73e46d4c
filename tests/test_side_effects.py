"""Importing conro changes nothing in the process, and a run leaves the garbage
collector as it found it."""

import gc
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from conro.sim.build import make_world

SRC = Path(__file__).resolve().parent.parent / "src"


def _environ_after(code, **env):
    """os.environ (as JSON) in a fresh interpreter that ran `code`, without MUJOCO_GL."""
    clean = {k: v for k, v in os.environ.items() if k not in ("MUJOCO_GL", "DISPLAY")}
    clean.update(PYTHONPATH=str(SRC), **env)
    out = subprocess.run(
        [sys.executable, "-c", f"{code}\nimport json, os; print(json.dumps(dict(os.environ)))"],
        env=clean, capture_output=True, text=True, check=True,
    )  # fmt: skip
    return clean, json.loads(out.stdout.splitlines()[-1])


@pytest.mark.parametrize(
    "code", ["import conro.physics", "import conro.physics.world", "import conro.physics.video"]
)
def test_importing_the_physics_leaves_the_environment_alone(code):
    pytest.importorskip("mujoco")
    before, after = _environ_after(code)
    assert after == before


def test_egl_is_asked_for_only_before_mujoco_is_imported_and_a_users_choice_stands():
    pytest.importorskip("mujoco")
    ask = "from conro.physics.gl import prefer_headless_gl; prefer_headless_gl()"
    assert _environ_after(ask)[1]["MUJOCO_GL"] == "egl"
    assert "MUJOCO_GL" not in _environ_after(f"import mujoco\n{ask}")[1]
    assert _environ_after(ask, MUJOCO_GL="osmesa")[1]["MUJOCO_GL"] == "osmesa"


@pytest.mark.parametrize("enabled", [True, False])
def test_a_run_leaves_the_collector_as_it_was(enabled):
    world = make_world("quadruped", seed=1)
    was = gc.isenabled()
    (gc.enable if enabled else gc.disable)()
    try:
        frozen = gc.get_freeze_count()
        world.run(3.0)
        assert gc.isenabled() is enabled
        assert gc.get_freeze_count() == frozen
    finally:
        (gc.enable if was else gc.disable)()
