"""Mutation testing of the controller core on a seeded random sample of its mutants.

The full run (`make mutation`) tries all ~3,400 mutants and takes hours on two cores; a
uniform random sample estimates the same score in a fraction of that, with a margin that
`bench/mutation_score.py` prints.  mutmut first makes every mutant and maps each core
function to the tests that run it (here by trying the few mutants of one small function),
then tries the sample; its results stay in `mutants/`, so a later `mutmut run` goes on
with the mutants not yet tried.

    python bench/mutation_sample.py --size 1000 --seed 2026   # make mutation-sample
"""

import argparse
import random
import subprocess
import sys

MUTMUT = [sys.executable, "-m", "mutmut"]
# One mutant, tried first: it makes mutmut generate every mutant and collect its stats.  It
# is counted with the sample (one more than --size).
WARM_UP = "conro.core.rng.x__mix32__mutmut_1"


def all_mutants():
    out = subprocess.run(
        MUTMUT + ["results", "--all", "true"], capture_output=True, text=True, check=True
    ).stdout
    # mutmut's own order (file by file, mutant by mutant), which the seed then shuffles
    return [line.split(":")[0].strip() for line in out.splitlines() if "__mutmut_" in line]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--size", type=int, default=1000, help="mutants in the sample")
    ap.add_argument("--seed", type=int, default=2026)
    ap.add_argument("--max-children", type=int, default=None)
    args = ap.parse_args()
    children = [] if args.max_children is None else ["--max-children", str(args.max_children)]
    subprocess.run(MUTMUT + ["run", *children, WARM_UP], check=True)
    names = all_mutants()
    random.Random(args.seed).shuffle(names)
    sample = sorted(names[: args.size])
    print(f"trying {len(sample)} of {len(names)} mutants (seed {args.seed})", flush=True)
    subprocess.run(MUTMUT + ["run", *children, *sample], check=True)
    subprocess.run([sys.executable, "bench/mutation_recheck.py"], check=True)
    subprocess.run([sys.executable, "bench/mutation_score.py"], check=True)


if __name__ == "__main__":
    main()
