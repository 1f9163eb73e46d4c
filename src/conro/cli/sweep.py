"""`conro sweep SWEEP.yaml --out DIR`: run a grid of scenarios as jobs, sum them up.

Everything that can be wrong with the command (the sweep file, the options, the folder)
is refused before any job runs: one message, exit 2.  Then a progress bar while the jobs
run; at the end DIR/summary.csv, DIR/plots/ and a table of the means over seeds.
Exit 1 when some job failed, 130 when interrupted (the finished jobs stay; running the
same command again resumes).
"""

import argparse
from importlib.util import find_spec
from pathlib import Path

from rich.console import Console
from rich.markup import escape
from rich.progress import (
    BarColumn,
    MofNCompleteColumn,
    Progress,
    TaskID,
    TextColumn,
    TimeElapsedColumn,
    TimeRemainingColumn,
)
from rich.table import Table

from conro.cli.errors import UsageError
from conro.cli.files import write_atomic
from conro.sweep import Sweep, SweepError, finished, load_sweep, run_sweep
from conro.sweep import run as sweep_run
from conro.sweep.engine_local import LocalEngine
from conro.sweep.engine_ray import RayEngine, available
from conro.sweep.schema import Line
from conro.sweep.store import Busy
from conro.sweep.summary import failures, means_table, params_text

EXIT_JOBS_FAILED = 1
EXIT_INTERRUPTED = 130
FAILURES_SHOWN = 5


def _engine(args: argparse.Namespace) -> LocalEngine | RayEngine:
    if args.engine == "local":
        if args.address:
            raise UsageError("--address joins a Ray cluster: give it with --engine ray")
        return LocalEngine(args.workers)
    if not available():
        raise UsageError("--engine ray needs Ray, which is not installed: pip install 'conro[ray]'")
    return RayEngine(args.workers, args.address)


class _Bar(sweep_run.Progress):
    def __init__(self, console: Console, name: str) -> None:
        self.console = console
        self.name = name
        self.bar: Progress | None = None
        self.task: TaskID | None = None
        self.failed = 0
        self.finished = 0  # jobs done, before this run or in it
        self.total = 0

    def start(self, total: int, skipped: int, engine: sweep_run.Engine) -> None:
        if skipped:
            self.console.print(f"{skipped} of {total} jobs done before: skipped (--force redoes)")
        self.console.print(f"{total - skipped} jobs on {engine.describe()}")
        self.finished, self.total = skipped, total
        self.bar = Progress(
            TextColumn(escape(self.name)),
            BarColumn(),
            MofNCompleteColumn(),
            TextColumn("[red]{task.fields[failed]}[/red]"),
            TimeElapsedColumn(),
            TextColumn("ETA"),
            TimeRemainingColumn(),
            console=self.console,
            transient=True,
        )
        self.bar.start()
        self.task = self.bar.add_task("jobs", total=total, completed=skipped, failed="")

    def done(self, line: Line) -> None:
        self.failed += not line["ok"]
        self.finished += 1
        shown = f"{self.failed} failed" if self.failed else ""
        assert self.bar is not None and self.task is not None  # start() came first
        self.bar.update(self.task, advance=1, failed=shown)

    def stop(self) -> None:
        if self.bar is not None:
            self.bar.stop()
            self.bar = None


def _means_table(sweep: Sweep, lines: list[Line]) -> Table:
    header, rows, first_number = means_table(sweep, lines)
    table = Table(title=f"{sweep.name}: mean (lowest–highest) over seeds")
    for k, head in enumerate(header):
        table.add_column(escape(head), justify="right" if k >= first_number else "left")
    for row in rows:
        table.add_row(*[escape(cell) for cell in row])
    return table


def _failures(lines: list[Line], console: Console) -> list[tuple[str, list[Line]]]:
    """Each distinct error once, with how many jobs it failed and one of them."""
    found = failures(lines)
    for k, (error, failed) in enumerate(found):
        if k == FAILURES_SHOWN:
            console.print(f"... and {len(found) - k} more errors (summary.csv has them all)")
            break
        jobs = f"{len(failed)} jobs, e.g." if len(failed) > 1 else "job"
        shown = escape(params_text(failed[0]["params"]))
        console.print(f"[red]failed[/red] ({jobs} {shown}): {escape(error)}")
    return found


def _physics(sweep: Sweep) -> bool:
    return any(j["video"] or j["scenario"].get("physics") not in (None, False) for j in sweep.jobs)


def _plots(out: Path, sweep: Sweep, lines: list[Line], console: Console) -> list[Path]:
    try:
        from conro.present.sweep_plots import draw
    except ImportError:  # matplotlib is an extra
        console.print("[yellow]plots skipped: matplotlib is not installed (conro[plots])[/yellow]")
        return []
    paths = draw(Path(out) / "plots", sweep, lines)
    if paths:
        console.print(f"plots: {len(paths)} pictures in {Path(out) / 'plots'}/")
    else:
        console.print("no plots: the sweep varies nothing but the seed")
    return paths


def run(args: argparse.Namespace) -> int:
    engine = _engine(args)
    out = Path(args.out)
    if out.exists() and not out.is_dir():
        raise UsageError(f"--out {args.out}: exists and is not a folder")
    try:
        sweep = load_sweep(args.sweep)
    except SweepError as e:
        raise UsageError(str(e)) from None
    if engine.name == "local" and _physics(sweep) and find_spec("mujoco") is None:
        raise UsageError(
            f"{args.sweep}: its jobs run physics, and MuJoCo is not installed: "
            "pip install 'conro[physics]'"
        )
    console = Console()
    if not console.is_terminal:  # a log or a pipe: no terminal's width to fit the table in
        console = Console(width=200)
    bar = _Bar(console, sweep.name)
    try:
        outcome = run_sweep(sweep, out, engine, force=args.force, progress=bar)
    except Busy:
        raise UsageError(f"--out {args.out}: another conro sweep is writing there") from None
    except KeyboardInterrupt:
        bar.stop()
        console.print(
            f"[yellow]interrupted[/yellow]: {bar.finished} of {bar.total} jobs are done, in"
            f" {out / 'results.jsonl'}; the same command again runs the rest"
        )
        return EXIT_INTERRUPTED
    finally:
        bar.stop()
    console.print(_means_table(sweep, outcome.lines))
    failed = _failures(outcome.lines, console)
    if outcome.others:
        console.print(f"{outcome.others} lines of jobs not in this sweep kept in results.jsonl")
    console.print(f"results: {out / 'results.jsonl'}, summary: {out / sweep_run.SUMMARY}")
    plots = _plots(out, sweep, outcome.lines, console)
    if args.report:
        from conro.present.sweep_report import page

        _, timings = finished(sweep, out)
        html = page(sweep, outcome.lines, timings, plots, Path(args.sweep).read_text("utf-8"))
        write_atomic(out / "report.html", html)
        console.print(f"report: {out / 'report.html'} (open it in a browser)")
    return EXIT_JOBS_FAILED if failed else 0
