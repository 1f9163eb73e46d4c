"""Importing conro changes nothing in the process, and a run leaves the garbage
collector as it found it."""

import gc
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from conro.sim import world as world_module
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


def _in_generation(objects, generation):
    ids = {id(x) for x in objects}
    return any(id(y) in ids for y in gc.get_objects(generation))


def test_a_run_leaves_what_someone_froze_frozen():
    world = make_world("quadruped", seed=1)
    keep = [[] for _ in range(10)]  # the caller's objects, frozen by the caller
    gc.freeze()
    try:
        world.run(3.0)  # (the freeze count may fall: frozen objects can be freed)
        assert all(gc.is_tracked(x) for x in keep)
        assert not any(_in_generation(keep, g) for g in (0, 1, 2))  # still frozen
    finally:
        gc.unfreeze()


def test_what_a_run_made_is_left_to_the_oldest_generation(monkeypatch):
    # Every tick an event (a robot with nothing to do folds all its ticks, sim/world.py,
    # and its queue would be empty).
    monkeypatch.setattr(world_module, "FOLD_QUIET", False)
    world = make_world("quadruped", seed=1)
    was = gc.isenabled()
    gc.disable()  # no collection in between: where the run left things is what is seen
    try:
        world.run(3.0)
        # a later bucket's entries, queued during the run (a list of tuples in pure
        # Python, a Block of arrays compiled: sim/engine.py)
        made = list(world.engine.far.values())
        assert made and all(gc.is_tracked(x) for x in made)
        assert not _in_generation(made, 0) and not _in_generation(made, 1)
        assert all(_in_generation([x], 2) for x in made)
    finally:
        (gc.enable if was else gc.disable)()


def _headless_run(tmp_path, code):
    """Run `code` in a fresh interpreter on a machine without a display or MUJOCO_GL."""
    env = {k: v for k, v in os.environ.items() if k not in ("MUJOCO_GL", "DISPLAY")}
    env["PYTHONPATH"] = str(SRC)
    return subprocess.run(
        [sys.executable, "-c", code], env=env, cwd=tmp_path, capture_output=True, text=True,
        timeout=300,
    )  # fmt: skip


SHORT = (
    "{'name': 'v', 'robot': 'snake:2', 'until': 1.0,"
    " 'physics': {'timestep': 0.008, 'control_period': 0.016}}"
)


def test_a_video_renders_without_a_display_when_nobody_chose_a_backend(tmp_path):
    pytest.importorskip("mujoco")
    code = f"from conro.scenario import run_scenario; run_scenario({SHORT}, video='v.gif')"
    run = _headless_run(tmp_path, code)
    assert run.returncode == 0, run.stderr
    assert (tmp_path / "v.gif").stat().st_size > 1000


def test_mujoco_imported_first_without_a_backend_is_told_how_to_choose_one(tmp_path):
    pytest.importorskip("mujoco")
    code = (
        "import mujoco\nfrom conro.scenario import run_scenario\n"
        "from conro.physics.errors import RenderError\n"
        f"try:\n    run_scenario({SHORT}, video='v.gif')\n"
        "except RenderError as e:\n    print(e)"
    )
    run = _headless_run(tmp_path, code)
    assert "set MUJOCO_GL=egl (or osmesa) before mujoco is first imported" in run.stdout
    assert not (tmp_path / "v.gif").exists()


def test_the_conro_command_leaves_what_is_left_to_the_end_of_the_process(tmp_path):
    """`conro` (cli.main.entry, pyproject's script) hands what is left to the collector's
    permanent generation, so that the interpreter's last collection skips a big robot's
    world; main() itself, for callers whose process goes on, leaves the collector alone."""
    text = (SRC.parent / "pyproject.toml").read_text()
    assert 'conro = "conro.cli.main:entry"' in text
    code = (
        "import gc\n"
        "from conro.cli.main import entry, main\n"
        "assert main(['--version']) == 0 and gc.get_freeze_count() == 0\n"
        "assert entry(['--version']) == 0 and gc.get_freeze_count() > 0\n"
    )
    run = _headless_run(tmp_path, code)
    assert run.returncode == 0, run.stderr
