"""The controller core runs on MicroPython 1.27 and gives the very same result as CPython.

tests/mpy/host.py is a minimal host that imports nothing but conro.core; it runs two
competing negotiations (snake:5, quadruped) and prints every module's outcome.  Node.js
runs it on MicroPython compiled to WebAssembly (installed by `make test` into .mpy/), with
only the files of src/conro/core copied into MicroPython's file system.
"""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
CORE = ROOT / "src" / "conro" / "core"
HOST = ROOT / "tests" / "mpy" / "host.py"
RUNNER = ROOT / "tests" / "mpy" / "run.mjs"
PACKAGE = Path(
    os.environ.get(
        "CONRO_MICROPYTHON",
        ROOT / ".mpy" / "node_modules" / "@micropython" / "micropython-webassembly-pyscript",
    )
)


def _missing():
    if shutil.which("node") is None:
        return "node is not installed"
    if not (PACKAGE / "micropython.mjs").exists():
        return f"MicroPython WebAssembly package not found in {PACKAGE} (run make test)"
    return None


def test_core_gives_the_same_result_on_micropython_and_cpython():
    why = _missing()
    if why:
        if os.environ.get("CI"):
            pytest.fail(why)  # CI must prove it, not skip it
        pytest.skip(why)
    mpy = subprocess.run(
        ["node", str(RUNNER), str(PACKAGE), str(CORE), str(HOST)],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert mpy.returncode == 0, mpy.stderr[-2000:]
    first, _, mpy_out = mpy.stdout.partition("\n")
    assert first == "micropython", "the runner did not run MicroPython"
    env = dict(os.environ, PYTHONPATH=str(ROOT / "src"))
    cpy = subprocess.run(
        [sys.executable, str(HOST)], capture_output=True, text=True, env=env, timeout=300
    )
    assert cpy.returncode == 0, cpy.stderr[-2000:]
    assert "agreed" in cpy.stdout and cpy.stdout.count("state=3") == 2 * (5 + 6)
    assert mpy_out == cpy.stdout


# -- storms on MicroPython ------------------------------------------------------------------
STORM_HOST = ROOT / "tests" / "mpy" / "storm_host.py"
STORM_SEEDS = range(24)


def small_storm(seed):
    """A storm for both interpreters: up to 10 modules, loss, drift, every topology event,
    competing tasks and a reconfiguration plan (let go of a link, a joint motion that
    leaves the connector off its partner, a guided dock that finds it again)."""
    import random

    sys.path.insert(0, str(ROOT / "tests"))
    from conro.core.tasks import make_task, task_code
    from conro.sim.build import link_ports
    from stormcampaign import KINDS, Robot, _event, random_robot

    rng = random.Random(seed)
    names, links = random_robot(rng, rng.randint(2, 10), rng.choice((0, 1)))
    robot = Robot(names, links)
    loss = rng.choice((0.0, 0.1, 0.3))
    drift = rng.choice((0, 100, 200))
    t, added, events, contacts = rng.uniform(0.0, 1.5), 0, [], {}
    rest = [rng.choice(KINDS + ("task",)) for _ in range(5)] + ["plan"]
    rng.shuffle(rest)
    for what in ["task"] + rest:
        t = round(t, 3)
        if what == "plan":
            mine = [x for x in sorted(robot.links) if x[0] in robot.live() and x[2] in robot.live()]
            if mine:
                a, c, b = mine[rng.randrange(len(mine))]
                # undock, move away and back (a bit off the aligned pose), dock under guidance
                pitch, yaw = rng.randint(110, 144), rng.randint(100, 154)
                off = (((), pitch + rng.randint(-12, 12), yaw + rng.randint(-30, 30)),)
                steps = (
                    ((), "blrf".index(c), 0),
                    (off, round(rng.uniform(0.2, 1.5), 2), 2),
                    ((), "blrf".index(c), 1),
                )
                task = make_task("reconfigure", 1) + (steps, task_code("move"))
                events.append(("task", t, a, task))
                contacts[(a, "blrf".index(c))] = (b, 0, pitch, yaw)
        else:
            ev = _event(rng, robot, what, t, added)
            if ev is not None:
                added += "add" in ev
                events += _host_events(ev, link_ports, make_task)
        t += rng.uniform(0.2, 3.0)
    until = round(t + 8.0, 3)
    ports = [link_ports(f"{a}.{c}-{b}.b") for a, c, b in links]
    return (seed, names, ports, loss, drift, until, events, contacts)


def _host_events(ev, link_ports, make_task):
    at = ev["at"]
    if "task" in ev:
        task = ev["task"]
        return [("task", at, task["module"], make_task(task["name"], task["priority"]))]
    if "swap" in ev:
        half = len(ev["swap"]) // 2
        out = [("detach", at, link_ports(x)) for x in ev["swap"][:half]]
        return out + [("attach", at, link_ports(x)) for x in ev["swap"][half:]]
    if "add" in ev:
        return [("add", at, ev["add"]["module"], [link_ports(x) for x in ev["add"]["links"]])]
    for kind in ("detach", "attach"):
        if kind in ev:
            return [(kind, at, link_ports(ev[kind]))]
    for kind in ("remove", "fail", "loss"):
        if kind in ev:
            return [(kind, at, ev[kind])]
    raise AssertionError(ev)


def storm_script(seeds):
    from conro.rules import default_rules

    rules = default_rules()
    literal = (rules.gaits, rules.behaviours, rules.rules, rules.shapes)
    storms = [small_storm(s) for s in seeds]
    head = f"STORMS = {storms!r}\nRULES = {literal!r}\n"
    return head + STORM_HOST.read_text(encoding="utf-8")


def test_storms_with_loss_drift_and_plans_give_the_same_trace_on_micropython(tmp_path):
    why = _missing()
    if why:
        if os.environ.get("CI"):
            pytest.fail(why)
        pytest.skip(why)
    script = tmp_path / "storms.py"
    script.write_text(storm_script(STORM_SEEDS), encoding="utf-8")
    mpy = subprocess.run(
        ["node", str(RUNNER), str(PACKAGE), str(CORE), str(script)],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert mpy.returncode == 0, mpy.stderr[-2000:]
    first, _, mpy_out = mpy.stdout.partition("\n")
    assert first == "micropython"
    env = dict(os.environ, PYTHONPATH=str(ROOT / "src"))
    cpy = subprocess.run(
        [sys.executable, str(script)], capture_output=True, text=True, env=env, timeout=600
    )
    assert cpy.returncode == 0, cpy.stderr[-2000:]
    out = cpy.stdout
    assert out.count("== storm") == len(STORM_SEEDS)
    for what in (
        "note plan ",
        "undock",
        "note retry",
        "note swapped",
        "note agreed",
        "note motion",
        "note guiding",
        "sensed",
        "note plan_done",
    ):
        assert what in out, f"no storm exercised {what!r}"
    assert any(f"dock {c} 1" in out for c in (1, 2, 3)), "no guided dock caught"
    if mpy_out != out:
        a, b = mpy_out.splitlines(), out.splitlines()
        k = next(k for k in range(min(len(a), len(b))) if a[k] != b[k])
        pytest.fail(f"traces part at line {k}: micropython {a[k]!r}, cpython {b[k]!r}")


def test_a_modules_state_fits_a_microcontroller_on_micropython(tmp_path):
    """Measured with gc.mem_free(); the figures are quoted in docs/protocol.md."""
    why = _missing()
    if why:
        if os.environ.get("CI"):
            pytest.fail(why)
        pytest.skip(why)
    from conro.rules import default_rules

    rules = default_rules()
    host = STORM_HOST.read_text(encoding="utf-8").replace("\nmain()\n", "\n")
    memory = (ROOT / "tests" / "mpy" / "memory.py").read_text(encoding="utf-8")
    literal = (rules.gaits, rules.behaviours, rules.rules, rules.shapes)
    script = tmp_path / "memory.py"
    script.write_text(f"STORMS = []\nRULES = {literal!r}\n" + host + memory, encoding="utf-8")
    mpy = subprocess.run(
        ["node", str(RUNNER), str(PACKAGE), str(CORE), str(script)],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert mpy.returncode == 0, mpy.stderr[-2000:]
    line = mpy.stdout.splitlines()[-1]
    print(line)
    probing, walking = (int(w) for w in line.split() if w.isdigit())
    assert 0 < probing < walking < 4096, line  # measured: 782 and 1,655 bytes
