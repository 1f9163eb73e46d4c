"""The mutation score of the controller core, from mutmut's results (run `make mutation`).

Reads `mutmut results --all true`, counts the mutants of every core file by outcome, and
prints the score: mutants killed (a test failed, or the tests ran out of time) over all
mutants, and over all mutants but the equivalent ones, those listed with the reason they
change nothing observable in bench/equivalent_mutants.txt.  Every other survivor is listed.
A mutant mutmut stopped for time takes the outcome bench/mutation_recheck.py found for it
when tried again outside mutmut (mutants/recheck.json), if it was.

    python bench/mutation_score.py             # after mutmut run, in the same folder
    python bench/mutation_score.py --markdown  # the table of docs/reliability.md
"""

import argparse
import json
import re
import subprocess
import sys
from collections import Counter, defaultdict
from pathlib import Path

EQUIVALENT = Path(__file__).with_name("equivalent_mutants.txt")
RECHECK = Path(__file__).resolve().parent.parent / "mutants" / "recheck.json"
KILLED = ("killed", "timeout")
LINE = re.compile(r"^\s*(conro\.core\.[^:]+): (.+)$")


def results():
    """{mutant name: outcome} from mutmut."""
    out = subprocess.run(
        [sys.executable, "-m", "mutmut", "results", "--all", "true"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    found = {}
    for line in out.splitlines():
        m = LINE.match(line)
        if m:
            found[m.group(1)] = m.group(2).strip()
    return found


def rechecked(found):
    """Apply bench/mutation_recheck.py's verdicts to the mutants mutmut stopped for time;
    returns how many it had tried again."""
    if not RECHECK.exists():
        return 0
    verdicts = json.loads(RECHECK.read_text(encoding="utf-8"))
    tried = 0
    for name, verdict in verdicts.items():
        if found.get(name) == "timeout":
            found[name] = verdict
            tried += 1
    return tried


def equivalents():
    """{mutant name: why it is equivalent}."""
    out = {}
    for line in EQUIVALENT.read_text(encoding="utf-8").splitlines():
        if line.strip() and not line.startswith("#"):
            name, _, why = line.partition("#")
            out[name.strip()] = why.strip()
    return out


def wilson(k, n, z=1.96):
    """The 95 % Wilson interval of a proportion k / n."""
    if n == 0:
        return 0.0, 1.0
    p = k / n
    mid = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * ((p * (1 - p) / n + z * z / (4 * n * n)) ** 0.5) / (1 + z * z / n)
    return mid - half, mid + half


def module_of(name):
    return name.split(".")[2]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--markdown", action="store_true")
    args = ap.parse_args()
    found = results()
    if not found:
        raise SystemExit("no mutmut results here: run `make mutation` first")
    timed_out = sum(1 for o in found.values() if o == "timeout")
    tried_again = rechecked(found)
    equiv = equivalents()
    unchecked = sum(1 for o in found.values() if o == "not checked")
    found = {name: o for name, o in found.items() if o != "not checked"}
    stale = sorted(set(equiv) - set(found)) if not unchecked else []
    by_file = defaultdict(Counter)
    for name, outcome in found.items():
        kind = "equivalent" if name in equiv and outcome not in KILLED else outcome
        by_file[module_of(name)][kind] += 1
    total = Counter()
    for counts in by_file.values():
        total.update(counts)
    killed = sum(total[k] for k in KILLED)
    n = sum(total.values())
    cols = ("mutants", "killed", "timeout", "survived", "no tests", "equivalent", "score")
    print("| core file | " + " | ".join(cols) + " |")
    print("|" + "|".join(" --- " for _ in range(len(cols) + 1)) + "|")
    for module in sorted(by_file) + ["all"]:
        c = total if module == "all" else by_file[module]
        m = sum(c.values())
        k = c["killed"] + c["timeout"]
        score = k / max(1, m - c["equivalent"])
        name = f"`{module}.py`" if module != "all" else "**all**"
        row = (m, c["killed"], c["timeout"], c["survived"], c["no tests"], c["equivalent"])
        print(f"| {name} | " + " | ".join(str(x) for x in row) + f" | {100 * score:.1f} % |")
    print()
    print(
        f"{killed} of {n} mutants killed: {100 * killed / n:.1f} %; "
        f"{100 * killed / (n - total['equivalent']):.1f} % of the {n - total['equivalent']} "
        f"that are not equivalent ({total['equivalent']} equivalent)"
    )
    if timed_out:
        if tried_again == timed_out:
            print(
                f"the {timed_out} mutants mutmut stopped for time were tried again outside it "
                f"(bench/mutation_recheck.py): their outcomes above are those runs'"
            )
        else:
            print(
                f"{timed_out - tried_again} of the {timed_out} mutants mutmut stopped for time "
                f"are counted as killed without being tried again (run "
                f"bench/mutation_recheck.py: a mutant every test passes can be stopped too)"
            )
    if unchecked:  # a sample (bench/mutation_sample.py): the score is an estimate
        low, high = wilson(killed, n - total["equivalent"])
        print(
            f"{n} of {n + unchecked} mutants tried; if they are a random sample "
            f"(make mutation-sample, not a stopped make mutation: mutmut tries first the "
            f"mutants whose tests take least time in all), the score of all of them lies in "
            f"{100 * low:.1f}–{100 * high:.1f} % (95 %, Wilson)"
        )
    left = [x for x, o in sorted(found.items()) if o not in KILLED and x not in equiv]
    if left:
        print(f"\n{len(left)} survivors not explained in {EQUIVALENT.name}:")
        for name in left:
            print(f"  {name}: {found[name]}")
    if stale:
        print(f"\n{len(stale)} names in {EQUIVALENT.name} that mutmut no longer makes:")
        for name in stale:
            print(f"  {name}")
    if args.markdown:
        print("\nEquivalent mutants:")
        for name in sorted(equiv):
            print(f"* `{name}`: {equiv[name]}")


if __name__ == "__main__":
    main()
