"""The optional compiled build (setup.py, docs/performance.md) gives the same bytes as the
pure-Python path: the paper's scenarios and random storms, run here (compiled) and in a
child process on a pure-Python copy of the package, give the same result and trace.

Without the compiled build (no Cython or no C compiler at install time) the comparisons
are skipped, but not under CI=true: CI runs the suite once compiled (`make test`) and once
pure (`make test-pure`, CONRO_PURE=1), and each must be the build it says it is."""

import ast
import json
import os
import shutil
import subprocess
import sys
from importlib.util import find_spec
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import conro
from conro.scenario import run_scenario
from stormcampaign import as_scenario, make_storm

ROOT = Path(__file__).resolve().parent.parent
TESTS = Path(__file__).resolve().parent
PAPER = sorted(str(p) for p in (ROOT / "scenarios").glob("*.yaml"))
PURE = os.environ.get("CONRO_PURE") == "1"
CI = os.environ.get("CI") == "true"

# The child: the same runs on the package found first on PYTHONPATH (the pure copy).
CHILD = r"""
import json, sys
import conro
from conro.scenario import run_scenario
from stormcampaign import as_scenario, make_storm
import conro.core.probing, conro.sim.world
assert conro.compiled() == [], conro.compiled()
assert conro.core.probing.__file__.endswith(".py"), conro.core.probing.__file__
assert conro.sim.world.__file__.endswith(".py"), conro.sim.world.__file__
jobs, out = json.loads(sys.argv[1]), sys.argv[2]
got = []
for kind, arg in jobs:
    source = arg if kind == "file" else as_scenario(make_storm(arg, max_modules=60))
    r = run_scenario(source, trace=True, physics=False)
    got.append([r.to_json(), r.world.obs.jsonl()])
with open(out, "w") as f:
    json.dump(got, f)
"""


def _bytes(kind, arg):
    source = arg if kind == "file" else as_scenario(make_storm(arg, max_modules=60))
    r = run_scenario(source, trace=True, physics=False)
    return [r.to_json(), r.world.obs.jsonl()]


def test_setup_compiles_the_modules_conro_lists():
    tree = ast.parse((ROOT / "setup.py").read_text())
    (modules,) = [
        node.value
        for node in tree.body
        if isinstance(node, ast.Assign) and getattr(node.targets[0], "id", None) == "MODULES"
    ]
    # setup.py compiles the package's own list, not a copy of it
    assert ast.unparse(modules) == "list(COMPILABLE)"
    imports = [n for n in tree.body if isinstance(n, ast.ImportFrom) and n.module == "conro"]
    assert [a.name for n in imports for a in n.names] == ["COMPILABLE"]
    for name in conro.COMPILABLE:
        assert (ROOT / "src" / (name.replace(".", "/") + ".py")).is_file()


def test_the_build_is_the_one_asked_for():
    """CONRO_PURE=1: nothing compiled.  Under CI otherwise: every module compiled (one
    that failed would fall back to pure Python silently)."""
    got = conro.compiled()
    if PURE:
        assert got == [] and conro.build() == "pure Python"
    elif CI:
        assert got == list(conro.COMPILABLE)
    assert conro.build().startswith("compiled") == bool(got)


def test_the_queue_keeps_its_entries_in_arrays_only_when_compiled():
    # The entries as arrays are the compiled build's (C arrays); pure Python keeps
    # heapq's heap of tuples, faster there (sim/engine.py): the same pops either way, so
    # only this tells them apart.
    from conro.sim import engine

    assert engine.KEYED == ("conro.sim.engine" in conro.compiled())
    eng = engine.Engine()
    eng.at(0.0, 0, 1)
    eng.at(1.0, 2, 3, "a", "b")  # a later bucket
    if engine.KEYED:
        assert (len(eng.hk), eng.n, len(eng.cur)) == (16, 1, 0)
        block = eng.far[80]
        assert (block.n, block.tk[0], block.kd[0], block.mi[0], block.a[0]) == (1, 1.0, 2, 3, "a")
    else:
        assert (len(eng.hk), eng.n, len(eng.cur)) == (0, 0, 1)
        assert eng.far[80] == [(1.0, 2, 2, 3, "a", "b")]


def test_the_state_kept_in_c_arrays_is_read_through_methods_only_when_compiled():
    # The prober's evidence and signatures and the link's tokens and times are C arrays
    # in the compiled build: not attributes from Python there (a public C array would
    # hand out a list copy and drop its writes silently); the methods read them in both.
    from conro.core.link import Link
    from conro.core.params import LinkParams
    from conro.core.probing import NEVER, NO_SIG, Prober
    from conro.core.rng import Rng

    params = LinkParams()
    pr = Prober(params)
    link = Link(None, params, pr.sigs, Rng(1))
    built = conro.compiled()
    for obj, module, names in (
        (pr, "conro.core.probing", ("last_ev", "heard")),
        (link, "conro.core.link", ("h", "t")),
    ):
        for name in names:
            assert hasattr(obj, name) == (module not in built), name
    pr.answered(2.5, 1, [])
    assert pr.evidence() == [NEVER, 2.5] + [NEVER] * 6 and pr.signatures() == [NO_SIG] * 4
    assert link.words() == [0] * 8 and link.times() == [0.0] * 8


def test_no_compiled_module_in_the_source_tree_is_older_than_its_source():
    """An editable install imports the extension module even when its .py file has been
    edited since: make test rebuilds it first (the Makefile's EXT rule)."""
    for name in conro.compiled():
        spec = find_spec(name)
        assert spec is not None and spec.origin is not None
        ext = Path(spec.origin)
        if ext.parent.resolve().is_relative_to(ROOT / "src"):
            for source in ext.parent.glob(name.rsplit(".", 1)[1] + ".p[yx]*"):
                assert ext.stat().st_mtime >= source.stat().st_mtime, (
                    f"{ext.name} is older than {source.name}: run make test "
                    "(or python setup.py build_ext --inplace) to rebuild it"
                )


@pytest.fixture(scope="module")
def pure_copy(tmp_path_factory):
    """A copy of the imported package without its extension modules."""
    if not conro.compiled():
        if CI and not PURE:
            pytest.fail("CI runs make test with the compiled build, and it is missing")
        pytest.skip("the compiled build is not installed (pure Python): nothing to compare")
    folder = tmp_path_factory.mktemp("pure")
    shutil.copytree(
        Path(conro.__file__).parent,
        folder / "conro",
        ignore=shutil.ignore_patterns("*.so", "*.pyd", "__pycache__"),
    )
    return folder


def _pure(folder, jobs, tmp):
    out = tmp / "pure.json"
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(folder), str(TESTS)]))
    subprocess.run(
        [sys.executable, "-c", CHILD, json.dumps(jobs), str(out)],
        env=env,
        check=True,
        cwd=tmp,
        timeout=600,
    )
    return json.loads(out.read_text())


def test_the_compiled_modules_are_the_ones_imported(pure_copy):
    import conro.core.probing
    import conro.sim.world

    assert not conro.core.probing.__file__.endswith(".py")
    assert not conro.sim.world.__file__.endswith(".py")


def test_the_paper_scenarios_give_the_same_bytes_compiled_and_pure(pure_copy, tmp_path):
    jobs = [["file", path] for path in PAPER]
    want = _pure(pure_copy, jobs, tmp_path)
    for job, pure in zip(jobs, want, strict=True):
        assert _bytes(*job) == pure, job[1]


@settings(max_examples=6, deadline=None)
@given(st.lists(st.integers(0, 10**6), min_size=3, max_size=3))
def test_random_storms_give_the_same_bytes_compiled_and_pure(pure_copy, tmp_path_factory, seeds):
    jobs = [["storm", seed] for seed in seeds]
    want = _pure(pure_copy, jobs, tmp_path_factory.mktemp("storms"))
    for job, pure in zip(jobs, want, strict=True):
        assert _bytes(*job) == pure, job
