"""bench/mutation_recheck.py writes a mutant into a copy of the core from the diff `mutmut
show` prints (the function dedented, its docstring's lines not), and bench/
mutation_score.py takes the outcomes of those runs for the mutants mutmut stopped for
time: the mutant must land in its own function, with the file's indentation."""

import importlib.util
import json
from pathlib import Path

import pytest

BENCH = Path(__file__).resolve().parent.parent / "bench"


def _load(name):
    spec = importlib.util.spec_from_file_location(name, BENCH / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


recheck = _load("mutation_recheck")
score = _load("mutation_score")

SOURCE = '''\
class GuideParams:
    def __init__(self):
        self.c = -1


class Guide:
    def __init__(self, ctl):
        """A guide.
        Its docstring goes on."""
        self.ctl = ctl
        self.c = -1
        self.done = None


def helper(x):
    if x:
        return 1
    return 2
'''


def _package(tmp_path):
    core = tmp_path / "conro" / "core"
    core.mkdir(parents=True)
    (core / "guidance.py").write_text(SOURCE)
    return core / "guidance.py"


def test_a_methods_mutant_lands_in_its_own_class_with_the_files_indentation(tmp_path):
    target = _package(tmp_path)
    diff = """# conro.core.guidance.xǁGuideǁ__init____mutmut_3: timeout
--- src/conro/core/guidance.py
+++ src/conro/core/guidance.py
@@ -1,6 +1,6 @@
 def __init__(self, ctl):
     \"\"\"A guide.
         Its docstring goes on.\"\"\"
     self.ctl = ctl
-    self.c = -1
+    self.c = None
     self.done = None
"""
    bare = "--- src/conro/core/guidance.py\n@@ -5 +5 @@\n-    self.c = -1\n+    self.c = None\n"
    for mutant in (diff, bare):  # the whole function, or only its line: the same place
        target.write_text(SOURCE)
        recheck.apply("conro.core.guidance.xǁGuideǁ__init____mutmut_3", mutant, tmp_path)
        want = SOURCE.replace(
            "        self.ctl = ctl\n        self.c = -1",
            "        self.ctl = ctl\n        self.c = None",
        )
        assert want != SOURCE and target.read_text() == want  # GuideParams' line untouched


def test_a_functions_mutant_keeps_the_indentation_of_its_lines_relative_to_each_other(
    tmp_path,
):
    target = _package(tmp_path)
    diff = """--- src/conro/core/guidance.py
+++ src/conro/core/guidance.py
@@ -1,4 +1,5 @@
 def helper(x):
-    if x:
-        return 1
+    if not x:
+        return (1 +
+            0)
+
     return 2
"""
    recheck.apply("conro.core.guidance.x_helper__mutmut_7", diff, tmp_path)
    assert target.read_text().endswith(
        "def helper(x):\n    if not x:\n        return (1 +\n            0)\n\n    return 2\n"
    )
    assert target.read_text().startswith(SOURCE[: SOURCE.index("def helper")])


def test_a_diff_that_does_not_match_its_function_is_refused(tmp_path):
    _package(tmp_path)
    diff = """--- src/conro/core/guidance.py
+++ src/conro/core/guidance.py
@@ -1,2 +1,2 @@
 def helper(x):
-    if y:
+    if not y:
"""
    with pytest.raises(ValueError, match="not found"):
        recheck.apply("conro.core.guidance.x_helper__mutmut_1", diff, tmp_path)
    with pytest.raises(ValueError, match="not found"):  # no such class
        recheck.apply("conro.core.guidance.xǁPlanǁ__init____mutmut_1", diff, tmp_path)


def test_the_score_takes_the_outcomes_tried_again_for_the_stopped_mutants_only(
    tmp_path, monkeypatch
):
    verdicts = tmp_path / "recheck.json"
    verdicts.write_text(json.dumps({"a": "survived", "b": "survived", "d": "killed"}))
    monkeypatch.setattr(score, "RECHECK", verdicts)
    found = {"a": "timeout", "b": "killed", "c": "timeout"}
    assert score.rechecked(found) == 1
    assert found == {"a": "survived", "b": "killed", "c": "timeout"}
    monkeypatch.setattr(score, "RECHECK", tmp_path / "none.json")
    assert score.rechecked(found) == 0
