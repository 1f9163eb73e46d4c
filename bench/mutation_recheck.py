"""Mutants that mutmut stopped for time, tried again outside mutmut.

mutmut stops a mutant's tests after (their estimated time + 1 s) × `timeout_multiplier` of
wall time and counts it as killed, as if it had made a test loop. Under mutmut the tests
can run longer than that for a mutant every test passes (those of `Negotiation.__init__`,
estimated at 33 s, were still running at 103 s), so survivors can be counted as killed: on
the code of 54feca9, 62 of a sample's 1,001 mutants were stopped for time, and almost all
of them survived when tried again alone. This applies each one's diff (`mutmut show`) to a
copy of the pure-Python package, runs the same tests as mutmut (pyproject.toml's
`[tool.mutmut]` selection) with a wall limit of ten times the unmutated run, and writes
what came out to `mutants/recheck.json`, which `bench/mutation_score.py` reads: `killed`
(a test failed), `survived` (every test passed) or `timeout` (still running at the limit:
a loop).

    python bench/mutation_recheck.py            # after mutmut run, in the same folder
    python bench/mutation_recheck.py NAME ...   # these mutants only (added to the file)
"""

import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import threading
import time
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "mutants" / "recheck.json"
MUTMUT = [sys.executable, "-m", "mutmut"]
FUNCTION = re.compile(r"^x(?:ǁ(\w+)ǁ|_)(\w+?)__mutmut_\d+$")


def timeouts():
    """The mutants mutmut stopped for time."""
    out = subprocess.run(
        MUTMUT + ["results", "--all", "true"], capture_output=True, text=True, check=True
    ).stdout
    return [line.split(":")[0].strip() for line in out.splitlines() if line.endswith(": timeout")]


def hunks(diff):
    """[[(kind, line)]] of a `mutmut show` diff of one function: kind " ", "-" or "+"."""
    found = []
    for line in diff.splitlines():
        if line.startswith("@@"):
            found.append([])
        elif found and not line.startswith(("--- ", "+++ ")):
            kind = line[:1] if line[:1] in "-+" else " "
            found[-1].append((kind, line[1:]))
    return found


def _indent(line):
    return line[: len(line) - len(line.lstrip())]


def _first(lines, at, want):
    """The first k from `at` on where the lines `want` stand, compared without
    indentation; a str `want` (or a tuple of them): the first line that starts so."""
    for k in range(at, len(lines)):
        if isinstance(want, list):
            if [x.strip() for x in lines[k : k + len(want)]] == want:
                return k
        elif lines[k].lstrip().startswith(want):
            return k
    raise ValueError(f"not found from line {at + 1} on: {want!r}")


def apply(name, diff, package):
    """Write mutant `name` into the copy of the package at `package`.  The diff's lines are
    matched by their text without indentation (mutmut shows the function dedented, its
    docstring's lines not), from the function's def on; a line put in keeps its indentation
    relative to the line before it in the diff."""
    path = [line[4:].strip() for line in diff.splitlines() if line.startswith("--- ")][0]
    m = FUNCTION.match(name.split(".", 3)[3])
    if m is None:
        raise ValueError(f"not a mutant's name: {name}")
    cls, func = m.groups()
    target = package / "conro" / "core" / Path(path).name
    lines = target.read_text(encoding="utf-8").split("\n")
    at = 0
    if cls:
        at = _first(lines, 0, (f"class {cls}(", f"class {cls}:"))
    at = _first(lines, at, f"def {func}(")
    for hunk in hunks(diff):
        old = [x.strip() for kind, x in hunk if kind != "+"]
        k = _first(lines, at, old)
        out, i, here, there = [], k, "", ""  # the indentation in the file, in the diff
        for kind, x in hunk:
            if kind != "+":
                here, there = _indent(lines[i]), _indent(x)
                if kind == " ":
                    out.append(lines[i])
                i += 1
            elif x.strip():
                extra = len(_indent(x)) - len(there)
                out.append((here + " " * extra if extra >= 0 else here[:extra]) + x.strip())
            else:
                out.append("")
        lines[k:i] = out
    target.write_text("\n".join(lines), encoding="utf-8")


def pure_copy(into):
    """src/conro without its compiled modules, at `into`/conro."""
    shutil.copytree(
        ROOT / "src" / "conro", into / "conro", ignore=shutil.ignore_patterns("*.so", "__pycache__")
    )


def selection():
    """pytest's arguments for the tests mutmut runs (pyproject.toml's `[tool.mutmut]`)."""
    cfg = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["mutmut"]
    return cfg["pytest_add_cli_args"] + cfg["pytest_add_cli_args_test_selection"]


def run_tests(package, limit, args):
    """The tests of `args` against the package at `package`: (outcome, seconds)."""
    env = {**os.environ, "PYTHONPATH": str(package)}
    start = time.monotonic()
    try:
        r = subprocess.run(
            [sys.executable, "-m", "pytest", "-p", "no:cacheprovider", *args],
            cwd=ROOT,
            env=env,
            capture_output=True,
            timeout=limit,
        )
    except subprocess.TimeoutExpired:
        return "timeout", time.monotonic() - start
    return ("survived" if r.returncode == 0 else "killed"), time.monotonic() - start


def check(name, limit, args):
    diff = subprocess.run(
        MUTMUT + ["show", name], capture_output=True, text=True, check=True
    ).stdout
    with tempfile.TemporaryDirectory() as tmp:
        package = Path(tmp)
        pure_copy(package)
        apply(name, diff, package)
        return run_tests(package, limit, args)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("names", nargs="*", help="these mutants (default: every one stopped for time)")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    args = ap.parse_args()
    names = args.names or timeouts()
    if not names:
        print("no mutant was stopped for time")
        return
    tests = selection()
    with tempfile.TemporaryDirectory() as tmp:
        pure_copy(Path(tmp))
        outcome, clean = run_tests(Path(tmp), None, tests)
    if outcome != "survived":
        raise SystemExit("the unmutated tests fail: fix them before re-checking mutants")
    limit = 10 * clean
    print(f"trying again {len(names)} mutants outside mutmut (limit {limit:.0f} s each)")
    results = {}
    failed = []  # (name, error): a mutant mutmut cannot show, or whose diff does not apply
    todo = list(names)
    lock = threading.Lock()

    def worker():  # (threads, not concurrent.futures: its `import queue` finds bench/queue.py)
        while True:
            with lock:
                if not todo:
                    return
                name = todo.pop(0)
            try:
                outcome = check(name, limit, tests)
            except (subprocess.CalledProcessError, ValueError) as e:
                with lock:
                    failed.append((name, repr(e)))
                continue
            with lock:
                results[name] = outcome

    threads = [threading.Thread(target=worker) for _ in range(max(1, args.jobs))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    known = json.loads(OUT.read_text(encoding="utf-8")) if OUT.exists() else {}
    known.update({n: o for n, (o, _) in results.items()})
    text = json.dumps(dict(sorted(known.items())), indent=1, ensure_ascii=False)
    OUT.write_text(text + "\n", encoding="utf-8")
    for name, (outcome, seconds) in sorted(results.items()):
        print(f"  {outcome:8} {seconds:5.0f} s  {name}")
    if failed:
        lines = "\n".join(f"  {name}: {error}" for name, error in sorted(failed))
        raise SystemExit(f"{len(failed)} mutants could not be tried again:\n{lines}")


if __name__ == "__main__":
    main()
