"""The object allocator's arenas on huge pages (sim/hugepages.py, sim/_hugepages.pyx): in
a process of its own each time (the allocator is the whole process's).  Where the kernel
offers transparent huge pages and the extension is built, the arenas are backed by them,
arenas given back are used again, arenas from before the install go back to the system,
and a run's result is the same bytes with and without.  The compiled CI pass must have
the extension (it is built with the others); the pure one must not."""

import os
import subprocess
import sys
from importlib.util import find_spec
from pathlib import Path

import pytest

from conro.sim import hugepages

ROOT = Path(__file__).resolve().parent.parent
PURE = os.environ.get("CONRO_PURE") == "1"
CI = os.environ.get("CI") == "true"
BUILT = find_spec("conro.sim._hugepages") is not None
THP = hugepages.thp_mode() in ("always", "madvise")

needs_pages = pytest.mark.skipif(
    not (BUILT and THP), reason="no _hugepages extension or no transparent huge pages here"
)


def _child(code, **env):
    return _child_args(code, [], **env)


def _child_args(code, args, **env):
    run = subprocess.run(
        [sys.executable, "-c", code, *args],
        capture_output=True,
        text=True,
        env={**os.environ, **env},
        timeout=120,
    )
    assert run.returncode == 0, run.stderr[-2000:]
    return run.stdout.split()


# Reads the process's huge-page and resident kilobytes (smaps_rollup).
MEASURE = r"""
import re
def kb(field):
    text = open('/proc/self/smaps_rollup').read()
    return int(re.search(field + r':\s+(\d+) kB', text).group(1))
"""


def test_the_build_is_the_one_ci_says():
    if CI and PURE:
        assert not BUILT
    elif CI:
        assert BUILT


def test_thp_mode_reads_the_kernel_setting(tmp_path):
    path = tmp_path / "enabled"
    path.write_text("always [madvise] never\n")
    assert hugepages.thp_mode(str(path)) == "madvise"
    path.write_text("[never]\n")
    assert hugepages.thp_mode(str(path)) == "never"
    assert hugepages.thp_mode(str(tmp_path / "absent")) == ""


def test_nothing_is_installed_without_the_extension_or_when_switched_off():
    code = "from conro.sim import hugepages; print(hugepages.install(), hugepages.installed())"
    assert _child(code, CONRO_HUGEPAGES="0") == ["False", "False"]
    if not (BUILT and THP):
        assert _child(code) == ["False", "False"]


def test_nothing_is_installed_where_the_kernel_has_no_huge_pages():
    code = (
        "from conro.sim import hugepages as h\n"
        "h.thp_mode = lambda path=h.THP: 'never'\n"
        "print(h.install(), h.install_for(h.BIG), h.installed())"
    )
    assert _child(code) == ["False", "False", "False"]
    assert _child(code.replace("'never'", "''")) == ["False", "False", "False"]


@needs_pages
def test_conro_run_puts_big_robots_on_huge_pages_only(tmp_path):
    small, big = tmp_path / "small.yaml", tmp_path / "big.yaml"
    small.write_text("name: x\n")
    with open(big, "wb") as f:
        f.truncate(hugepages.BIG_FILE)  # (sparse: only its size is read)
    code = (
        "import sys; from conro.sim import hugepages as h\n"
        "print(h.install_for_file(sys.argv[1]), h.install_for(h.BIG - 1), h.installed(),"
        " h.install_for_file(sys.argv[2]), h.installed())\n"
    )
    files = [str(small), str(big)]
    # a small file and a robot just under BIG: not yet; the big file: from now on
    assert _child_args(code, files) == ["False", "False", "False", "True", "True"]
    assert _child_args(code, files, CONRO_HUGEPAGES="0") == ["False"] * 5
    assert _child_args(code, files, CONRO_HUGEPAGES="1") == ["True"] * 5
    by_size = "from conro.sim import hugepages as h; print(h.install_for(h.BIG), h.installed())"
    assert _child(by_size) == ["True", "True"]


@needs_pages
def test_arenas_come_on_huge_pages_and_freed_ones_are_used_again():
    code = MEASURE + (
        "from conro.sim import hugepages, _hugepages\n"
        "print(hugepages.install_for(hugepages.BIG), hugepages.install(), hugepages.installed())\n"
        "before = kb('AnonHugePages')\n"
        "objs = [(i, i + 1) for i in range(2_000_000)]\n"  # about 130 MB of small objects
        "regions, arenas, kept, size = _hugepages.stats()\n"
        "grew = kb('AnonHugePages') - before\n"
        "print(grew > 50_000, regions >= 2, size)\n"
        # every arena on a huge page but the newest region's last one or two: the regions
        # are aligned to huge pages (each unaligned one would lose two of them)
        "print(grew >= (arenas - 2) * size // 1024)\n"
        "full = kb('Rss')\n"
        "del objs\n"
        "in_use = _hugepages.stats()[1]\n"
        # kept whole: their memory stays (returning half a huge page would split it)
        "print(_hugepages.stats()[2] > 0, full - kb('Rss') < 50_000)\n"
        "objs = [(i, i + 2) for i in range(2_000_000)]\n"
        "again = _hugepages.stats()\n"
        "print(in_use < arenas, again[0] == regions, sum(b for a, b in objs[:3]))\n"
    )
    out = _child(code)
    assert out[:3] == ["True", "False", "True"]  # the second install does nothing
    assert out[3:5] == ["True", "True"]  # huge pages back the arenas, from regions
    assert int(out[5]) > 0
    assert out[6] == "True"  # all of them, but at the frontier
    assert out[7] == "True"  # the arenas given back are kept for the next ones,
    assert out[8] == "True"  # whole
    # and the next objects take them: no region more
    assert out[9:] == ["True", "True", "9"]


@needs_pages
def test_before_huge_pages_the_arenas_given_back_return_their_memory():
    code = MEASURE + (
        "from conro.sim import hugepages, _hugepages\n"
        "print(hugepages.install(), hugepages.installed())\n"
        "objs = [(i, i + 1) for i in range(2_000_000)]\n"
        "full = kb('Rss')\n"
        "print(_hugepages.stats()[0] >= 2, kb('AnonHugePages'))\n"
        "del objs\n"
        "print(full - kb('Rss') > 50_000, _hugepages.stats()[2] > 0)\n"
    )
    assert _child(code) == ["True", "False", "True", "0", "True", "True"]


@needs_pages
def test_huge_pages_collapse_the_arenas_in_use():
    code = MEASURE + (
        "from conro.sim import hugepages, _hugepages\n"
        "print(_hugepages.huge())\n"  # not before install
        "hugepages.install()\n"
        "objs = [(i, i + 1) for i in range(2_000_000)]\n"
        "before = kb('AnonHugePages')\n"
        "done = _hugepages.huge()\n"
        "print(done, kb('AnonHugePages') - before > 50_000, _hugepages.huge())\n"
    )
    early, done, grew, again = _child(code)
    assert early == "-1"
    assert again == "-1"  # once
    if int(done) == 0:
        pytest.skip("this kernel cannot collapse pages (MADV_COLLAPSE: Linux 6.1 and later)")
    assert int(done) > 100_000_000 and grew == "True"


@needs_pages
def test_arenas_from_before_the_install_go_back_to_the_system():
    code = MEASURE + (
        "objs = [(i, i + 1) for i in range(2_000_000)]\n"  # arenas of the usual allocator
        "from conro.sim import hugepages\n"
        "hugepages.install_for(hugepages.BIG)\n"
        "full = kb('Rss')\n"
        "del objs\n"
        "print(full - kb('Rss') > 50_000)\n"
    )
    assert _child(code) == ["True"]


@needs_pages
def test_a_run_is_the_same_bytes_with_and_without_huge_pages(tmp_path):
    scenario = ROOT / "scenarios" / "snake-cut.yaml"
    outs = []
    # forced on; off; and by the robot's size (this one is small: off)
    for flag in ("1", "0", ""):
        out = tmp_path / f"result-{flag}.json"
        trace = tmp_path / f"trace-{flag}.jsonl"
        argv = ["run", str(scenario), "--out", str(out), "--trace", str(trace)]
        code = (
            "from conro.cli.main import entry; from conro.sim import hugepages\n"
            f"code = entry({argv!r})\n"
            "print(code, hugepages.installed())"
        )
        # (the last two words: the command prints its summary first)
        got = _child(code, CONRO_HUGEPAGES=flag)[-2:]
        assert got == ["0", "True" if flag == "1" else "False"]
        outs.append((out.read_bytes(), trace.read_bytes()))
    assert outs[0] == outs[1] == outs[2]


@needs_pages
def test_conro_run_decides_on_a_big_file_before_reading_it(tmp_path):
    # A file of BIG_FILE bytes that does not load: the huge pages are on all the same, so
    # they were decided before the reading (a big robot's world is built in its arenas).
    bad = tmp_path / "bad.yaml"
    bad.write_text("# " + "x" * hugepages.BIG_FILE + "\nrobot: snake:3\n")
    code = (
        "from conro.cli.main import entry; from conro.sim import hugepages\n"
        f"code = entry(['run', {str(bad)!r}])\n"
        "print(code, hugepages.installed())"
    )
    assert _child(code, CONRO_HUGEPAGES="")[-2:] == ["2", "True"]
