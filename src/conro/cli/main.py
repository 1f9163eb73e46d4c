"""Entry point of the `conro` command: argument parsing and error reporting.

Each command lives in its own module with a `run(args)` returning the exit code; this
file only wires them to argparse and turns bad user input into exit code 2.  A command's
module is imported only when it runs, so that `conro shapes` does not wait for pydantic,
MuJoCo or matplotlib.
"""

import argparse
import gc
import importlib
from collections.abc import Callable, Sequence

from conro import __version__, build
from conro.cli.errors import UsageError, report

DEMO_OUT = "conro-demo"
EPILOG = """examples:
  conro demo                                   the paper's quadruped split, report and video
  conro scenarios                              the shipped scenarios (the paper's experiments)
  conro run SCENARIO.yaml --report run.html    a run, and a page with its replay
  conro run SCENARIO.yaml --physics --video run.mp4   the same in MuJoCo physics
  conro plan snake:8 --to loop:8               a reconfiguration plan, as YAML
  conro sweep SWEEP.yaml --out DIR             a scenario over a grid of values, in parallel
A `reconfigure` task carries a plan of dock and undock steps that the modules carry out
themselves (see `conro schema`).  Optional extras: conro[physics] (MuJoCo, video),
conro[plots] (PNG pictures), conro[ray] (sweeps on a Ray cluster).
"""


def _command(name: str) -> Callable[[argparse.Namespace], int]:
    """run(args) of the command module `name`, imported when the command runs."""
    return lambda args: importlib.import_module(f"conro.cli.{name}").run(args)


def _positive(value: str) -> int:
    try:
        n = int(value)
    except ValueError:
        n = 0
    if n < 1:
        raise argparse.ArgumentTypeError(f"{value!r} is not a whole number >= 1")
    return n


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="conro",
        description="FEATURE on CONRO self-reconfigurable robots: the module controller, "
        "a deterministic simulator and a MuJoCo physics backend, with reports and replays.",
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--version", action="version", version=f"conro {__version__}, {build()}")
    commands = parser.add_subparsers(dest="command", metavar="COMMAND")

    p = commands.add_parser("run", help="run a scenario file (simulator or physics)")
    p.add_argument(
        "scenario",
        metavar="SCENARIO.yaml",
        help="a scenario file (YAML; JSON if it ends in .json), or a shipped one's name",
    )
    p.add_argument("--out", metavar="RESULT.json", help="write the result file (JSON)")
    p.add_argument("--check", action="store_true", help="exit 1 if an expect entry fails")
    p.add_argument("--trace", metavar="TRACE.jsonl", help="write every event (JSON lines)")
    p.add_argument("--plot", metavar="DIR", help="draw each epoch and a timeline (PNG)")
    p.add_argument(
        "--report", metavar="FILE.html", help="write a self-contained page with a replay"
    )
    p.add_argument("--physics", action="store_true", help="run on the MuJoCo backend")
    p.add_argument(
        "--video", metavar="FILE", help="render a .mp4 or .gif video (implies --physics)"
    )
    p.set_defaults(run=_command("run"))

    p = commands.add_parser(
        "plan", help="plan a reconfiguration from one robot to another (YAML of the task)"
    )
    p.add_argument(
        "robot", metavar="ROBOT", help="a shape, or {modules, links} (JSON/YAML, or a file)"
    )
    p.add_argument("--to", required=True, metavar="ROBOT", help="the goal, over the same modules")
    p.add_argument("--at", metavar="MODULE", help="the module given the task (default: the first)")
    p.add_argument("--out", metavar="PLAN.yaml", help="write the plan to a file")
    p.set_defaults(run=_command("plan"))

    p = commands.add_parser("scenarios", help="list the shipped scenarios, one line each")
    p.set_defaults(run=_command("scenarios"))

    p = commands.add_parser("schema", help="print the JSON schema of scenario files")
    p.set_defaults(run=_command("schema"))

    p = commands.add_parser("shapes", help="list the shapes, or show one shape's links")
    p.add_argument("shape", nargs="?", help="a shape such as quadruped or snake:5")
    p.set_defaults(run=_command("shapes"))

    p = commands.add_parser(
        "demo", help="run the quadruped demo into ./conro-demo/ (report.html, video)"
    )
    p.add_argument(
        "--out",
        default=DEMO_OUT,
        metavar="DIR",
        help=f"output directory (default: ./{DEMO_OUT}/)",
    )
    p.add_argument("--no-physics", action="store_true", help="skip the MuJoCo run and its video")
    p.set_defaults(run=_command("demo"))

    p = commands.add_parser(
        "sweep",
        help="run a scenario over a grid of values, as parallel jobs",
        description="Run a base scenario over a grid of values; each combination is one "
        "job.  Results go to DIR/results.jsonl, one line per job; DIR/summary.csv and "
        "DIR/plots/ sum them up.  The same command again resumes.  The sweep file's format "
        "is in docs/sweeps.md.",
    )
    p.add_argument("sweep", metavar="SWEEP.yaml", help="the sweep file")
    p.add_argument("--out", required=True, metavar="DIR", help="output folder")
    p.add_argument(
        "--engine",
        choices=("local", "ray"),
        default="local",
        help="local: a process pool on this machine (default); ray: Ray tasks",
    )
    p.add_argument(
        "--workers", type=_positive, metavar="N", help="jobs at once (default: every core)"
    )
    p.add_argument("--force", action="store_true", help="run jobs again that are done")
    p.add_argument("--address", metavar="HOST:PORT", help="join this Ray cluster (--engine ray)")
    p.add_argument(
        "--report", action="store_true", help="also write DIR/report.html, a page of it all"
    )
    p.set_defaults(run=_command("sweep"))
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit code (0 ok, 2 bad input)."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as e:  # --help, --version, or argparse's own usage error (2)
        return e.code if isinstance(e.code, int) else 0
    if args.command is None:
        parser.print_help()
        return 0
    from conro.model import ConfigurationError

    try:
        return args.run(args)
    except (ConfigurationError, UsageError) as e:
        return report(str(e))


def entry(argv: Sequence[str] | None = None) -> int:
    """The `conro` command itself: main(), then an exit that does not tear down the run.
    What is left when the process ends (a big robot's world: millions of objects, tied
    to its observer in a cycle) is handed to the collector's permanent generation, which
    the interpreter's last collection skips: it would traverse it all (2.6 s at 100,000
    modules, 9 s at 300,000) only for the process to end.  Callers of main() in a
    process that goes on keep the collector as it was."""
    code = main(argv)
    gc.freeze()
    return code


if __name__ == "__main__":
    raise SystemExit(entry())
