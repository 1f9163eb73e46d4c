"""bench/equivalent_mutants.txt names mutants by mutmut's numbering of each function's
mutations, which shifts whenever the function changes: every name listed must still be a
mutant of the core as it is now (a stale name would excuse nothing, or the wrong mutant)."""

import re
from pathlib import Path

import pytest

file_mutation = pytest.importorskip("mutmut.mutation.file_mutation")

ROOT = Path(__file__).resolve().parent.parent
LISTED = ROOT / "bench" / "equivalent_mutants.txt"
NAME = re.compile(r"conro\.core\.(\w+)\.(\S+)\s+#")


def listed():
    found = []
    for line in LISTED.read_text(encoding="utf-8").splitlines():
        m = NAME.match(line)
        if m:
            found.append(m.groups())
    return found


def test_every_listed_equivalent_mutant_is_a_mutant_of_the_core_as_it_is():
    entries = listed()
    assert entries, "no mutant names read"
    names_of = {}
    missing = []
    for module, name in entries:
        if module not in names_of:
            path = ROOT / "src" / "conro" / "core" / f"{module}.py"
            mutated = file_mutation.mutate_file_contents(str(path), path.read_text("utf-8"))
            names_of[module] = set(mutated.mutant_names)
        if name not in names_of[module]:
            missing.append(f"{module}.{name}")
    assert not missing, f"stale names in {LISTED.name}: {missing}"
