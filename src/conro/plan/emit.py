"""A plan as YAML that a person reads and edits: a scenario's `task:` mapping, one step a
line in flow style (a `together` step one line per module), each with a comment in words."""

from collections.abc import Iterable
from typing import Any

import yaml

from .steps import Motion, Step, describe, step_dict


def _tidy(value: Any) -> Any:
    """Whole degrees and seconds written without a decimal point."""
    if isinstance(value, float) and value.is_integer():
        return int(value)
    if isinstance(value, dict):
        return {k: _tidy(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_tidy(v) for v in value]
    return value


def _flow(value: Any) -> str:
    text = yaml.safe_dump(_tidy(value), default_flow_style=True, sort_keys=False, width=10**6)
    return text.strip()


def _step_lines(step: Step) -> list[tuple[str, str]]:
    """[(text, comment)] of one step, indented under the plan's `- `."""
    d = step_dict(step)
    if isinstance(step, Motion) and "together" in d:
        out = [("- together:", f"these move their joints at once, over {step.over:g} s")]
        for pose, entry in zip(step.poses, d["together"], strict=True):
            out.append((f"    - {_flow(entry)}", pose.actor))
        out.append((f"  over: {_tidy(step.over)}", ""))
        return out
    return [(f"- {_flow(d)}", describe(step))]


def plan_yaml(
    steps: Iterable[Step], origin: str, then: str = "move", header: Iterable[str] = ()
) -> str:
    """The text of `task: {module, name: reconfigure, plan: [...], then}`; `header`: lines
    of comment on top."""
    rows = [row for s in steps for row in _step_lines(s)]
    width = max((len(t) for t, _ in rows), default=0)
    lines = [f"# {h}" for h in header]
    lines += [f"module: {origin}", "name: reconfigure", "plan:"]
    for t, comment in rows:
        lines.append(f"  {t.ljust(width)}  # {comment}".rstrip(" #") if comment else f"  {t}")
    lines.append(f"then: {then}")
    return "\n".join(lines) + "\n"


__all__ = ["plan_yaml"]
