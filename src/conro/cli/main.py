"""Entry point of the `conro` command: argument parsing and error reporting.

Each command lives in its own module with a `run(args)` returning the exit code; this
file only wires them to argparse and turns bad user input into exit code 2.
"""

import argparse

from conro import __version__
from conro.cli import demo, run, schema, shapes
from conro.cli.errors import UsageError, report
from conro.model import ConfigurationError


def build_parser():
    parser = argparse.ArgumentParser(
        prog="conro",
        description="FEATURE on CONRO self-reconfigurable robots: a sans-IO module "
        "controller and a deterministic simulator.",
    )
    parser.add_argument("--version", action="version", version=f"conro {__version__}")
    commands = parser.add_subparsers(dest="command", metavar="COMMAND")

    p = commands.add_parser("run", help="run a scenario file")
    p.add_argument("scenario", metavar="SCENARIO.yaml")
    p.add_argument("--out", metavar="RESULT.json", help="write the result file (JSON)")
    p.add_argument("--check", action="store_true", help="exit 1 if an expect entry fails")
    p.add_argument("--trace", metavar="TRACE.jsonl", help="write every event (JSON lines)")
    p.add_argument("--plot", metavar="DIR", help="draw each epoch and a timeline (PNG)")
    p.add_argument("--physics", action="store_true", help="run on the MuJoCo backend")
    p.add_argument("--video", metavar="FILE", help="render a video (implies --physics)")
    p.set_defaults(run=run.run)

    p = commands.add_parser("schema", help="print the JSON schema of scenario files")
    p.set_defaults(run=schema.run)

    p = commands.add_parser("shapes", help="list the shapes, or show one shape's links")
    p.add_argument("shape", nargs="?", help="a shape such as quadruped or snake:5")
    p.set_defaults(run=shapes.run)

    p = commands.add_parser("demo", help="run the quadruped demo into ./conro-demo/")
    p.add_argument(
        "--out",
        default=demo.DEFAULT_OUT,
        metavar="DIR",
        help=f"output directory (default: ./{demo.DEFAULT_OUT}/)",
    )
    p.add_argument("--no-physics", action="store_true", help="skip the MuJoCo run and its video")
    p.set_defaults(run=demo.run)
    return parser


def main(argv=None):
    """Run the command line; returns the exit code (0 ok, 2 bad input)."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as e:  # --help, --version, or argparse's own usage error (2)
        return e.code if isinstance(e.code, int) else 0
    if args.command is None:
        parser.print_help()
        return 0
    try:
        return args.run(args)
    except (ConfigurationError, UsageError) as e:
        return report(str(e))


if __name__ == "__main__":
    raise SystemExit(main())
