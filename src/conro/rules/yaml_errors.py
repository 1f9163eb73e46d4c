"""One-line messages for YAML syntax errors (rule files and scenario files)."""


def yaml_problem(e: Exception) -> str:
    """A YAML error in one line: where it is and what is wrong."""
    mark = getattr(e, "problem_mark", None)
    what = getattr(e, "problem", None) or str(e).splitlines()[0]
    return (
        f"not valid YAML at line {mark.line + 1}, column {mark.column + 1}: {what}"
        if mark
        else (f"not valid YAML: {what}")
    )
