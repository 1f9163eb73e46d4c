"""Reading YAML (scenario, rule and sweep files): fast, and its errors in one line."""

from typing import Any

import yaml

# PyYAML's C parser (libyaml) reads a 100,000-module scenario about five times faster than
# the pure-Python one; both build the same Python objects with the same SafeConstructor.
_FAST = getattr(yaml, "CSafeLoader", None) if getattr(yaml, "__with_libyaml__", False) else None


def safe_load(text: str) -> Any:
    """yaml.safe_load(text), through the C parser where PyYAML has it.

    When the C parser refuses the text, the pure-Python parser reads it again: what it
    says (the data, or its error with its line, column and reason) is the answer, so a bad
    file is explained exactly as without libyaml and a file libyaml alone refuses (an
    unknown %directive) still loads.  The error path pays the slow parser up to the error.
    """
    if _FAST is not None:
        try:
            return yaml.load(text, Loader=_FAST)
        except yaml.YAMLError:
            pass
    return yaml.safe_load(text)


def yaml_problem(e: Exception) -> str:
    """A YAML error in one line: where it is and what is wrong."""
    mark = getattr(e, "problem_mark", None)
    what = getattr(e, "problem", None) or str(e).splitlines()[0]
    return (
        f"not valid YAML at line {mark.line + 1}, column {mark.column + 1}: {what}"
        if mark
        else (f"not valid YAML: {what}")
    )
