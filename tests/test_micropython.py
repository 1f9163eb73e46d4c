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
