"""`conro plan ROBOT --to ROBOT`: the reconfiguration plan between two configurations, as
the YAML of a scenario's `reconfigure` task (SPEC sections 6 and 8)."""

import argparse
import json
import sys
from pathlib import Path

import yaml

from conro.cli.errors import UsageError
from conro.cli.files import write_atomic
from conro.model import Configuration, configuration
from conro.rules.yaml_errors import safe_load


def robot(text: str, what: str) -> Configuration:
    """A shape, a {modules, links} mapping written inline (JSON or YAML), or a file of it."""
    path = Path(text)
    if not text.lstrip().startswith("{") and path.suffix in (".json", ".yaml", ".yml"):
        try:
            text = path.read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError) as e:
            raise UsageError(f"{what}: cannot read {path}: {e}") from None
    if text.lstrip().startswith("{") or "\n" in text:
        try:
            spec = safe_load(text)
        except yaml.YAMLError:
            raise UsageError(f"{what}: not a shape nor a {{modules, links}} mapping") from None
    else:
        spec = text
    try:
        return configuration(spec)
    except ValueError as e:
        raise UsageError(f"{what}: {e}") from None


def run(args: argparse.Namespace) -> int:
    from conro.physics.model import ModuleModel
    from conro.plan import PlanError, plan
    from conro.plan.emit import plan_yaml

    start = robot(args.robot, "ROBOT")
    goal = robot(args.to, "--to")
    origin = args.at or start.modules[0]
    try:
        steps, _ = plan(start, goal, origin, ModuleModel())
    except PlanError as e:
        raise UsageError(f"--to: {e}") from None
    one_line = lambda text: " ".join(text.split())  # a mapping given over several lines
    header = [
        f"conro plan {one_line(args.robot)} --to {one_line(args.to)} --at {origin}:"
        f" {len(steps)} steps",
        "paste under `task:` in a scenario's events; paths are hops from the module given",
        "the task, on the robot as it is when each step leaves",
        "goal links: " + json.dumps(goal.links),
    ]
    text = plan_yaml(steps, origin, header=header)
    if args.out:
        write_atomic(args.out, text)
        print(f"plan: {len(steps)} steps written to {args.out}", file=sys.stderr)
    else:
        sys.stdout.write(text)
    return 0
