"""`conro run SCENARIO.yaml`: run a scenario, show a summary, write what was asked.

Bad input (the scenario, its rules, the options) is refused before anything runs or is
written: one message, exit 2.  `--check` exits 1 when an expect entry does not hold.
"""

import argparse
from pathlib import Path
from typing import TYPE_CHECKING, cast

from rich import box
from rich.console import Console
from rich.markup import escape
from rich.table import Table

from conro.cli.errors import UsageError
from conro.cli.files import stream_atomic, write_atomic
from conro.cli.progress import progress_bar
from conro.cli.scenarios import shipped
from conro.model._bulk import gc_paused
from conro.physics import VIDEO_FORMATS
from conro.physics.errors import PhysicsError, RenderError
from conro.present.names import module_list
from conro.present.words import PLAN_RECORDS, expectation, plans
from conro.scenario import Result, ScenarioError, load_scenario, run_scenario
from conro.sim import hugepages

if TYPE_CHECKING:
    from conro.physics.world import PhysicsWorld

EXIT_CHECK_FAILED = 1


def _check_outputs(args: argparse.Namespace) -> None:
    for name in ("out", "trace", "report"):
        value = getattr(args, name)
        if value is not None and not Path(value).parent.exists():
            raise UsageError(f"--{name} {value}: folder {Path(value).parent} does not exist")
    if args.plot is not None and Path(args.plot).exists() and not Path(args.plot).is_dir():
        raise UsageError(f"--plot {args.plot}: exists and is not a folder")
    if args.video is not None:
        video = Path(args.video)
        if video.suffix.lower() not in VIDEO_FORMATS:
            raise UsageError(f"--video {args.video}: a video is a .mp4 or .gif file")
        if not video.parent.exists():
            raise UsageError(f"--video {args.video}: folder {video.parent} does not exist")
    if args.report is not None and Path(args.report).suffix.lower() not in (".html", ".htm"):
        raise UsageError(f"--report {args.report}: a report is an .html file")


def summary(result: Result, console: Console) -> None:
    """The run in a table (one row per component and epoch), the expectations in words,
    and what became of each plan.  Columns wrap rather than cut a name short."""
    table = Table(
        title=f"{result.loaded.model.name} (seed {result.loaded.model.seed})", box=box.SIMPLE
    )
    data = result.to_dict()
    epochs = data["epochs"]
    longest = max((len(c["gait"] or "") for e in epochs for c in e["components"]), default=4)
    table.add_column("epoch (s)", no_wrap=True)
    table.add_column("modules", overflow="fold", min_width=8)
    table.add_column("task", no_wrap=True)
    table.add_column("gait", no_wrap=True, min_width=max(4, longest))
    table.add_column("agreed at (s)", justify="right")
    table.add_column("msgs", justify="right")
    if result.physics:
        table.add_column("moved (m)", justify="right")
        table.add_column("cm/min", justify="right")
    for epoch in epochs:
        span = f"{epoch['start']:g}–{epoch['end']:g}"
        for comp in epoch["components"]:
            conv = comp["converged_at"]
            row = [
                span,
                module_list(comp["modules"]),
                comp["task"] or "-",
                comp["gait"] or "no agreement",
                "-" if conv is None else f"{conv:.3f}",
                str(comp["messages"]),
            ]
            if result.physics:
                moved, speed = comp["displacement_m"], comp["speed_cm_per_min"]
                row += ["-" if moved is None else f"{moved:.3f}"]
                row += ["-" if speed is None else f"{speed:.1f}"]
            table.add_row(*(escape(x) for x in row))
            span = ""
    console.print(table)
    msgs = data["messages"]
    kinds = ", ".join(f"{k} {v}" for k, v in msgs["by_kind"].items())
    console.print(f"messages: {msgs['total']} ({kinds})")
    for line in plans(result.world.obs.dicts(only=PLAN_RECORDS)):
        mark = "red" if "FAILED" in line else "default"
        console.print(f"[{mark}]plan: {escape(line)}[/{mark}]")
    for c in result.checks:
        mark = "[green]ok[/green]" if c["ok"] else "[red]FAILED[/red]"
        console.print(f"{mark} {escape(expectation(c))}")


def run(args: argparse.Namespace) -> int:
    _check_outputs(args)
    if not Path(args.scenario).exists() and shipped(args.scenario) is not None:
        args.scenario = str(shipped(args.scenario))  # a shipped scenario, by its name
    # A big robot's objects on huge pages (sim/hugepages.py): from the start if its file
    # is big, else once its size is read, before the world is built
    hugepages.install_for_file(args.scenario)
    try:
        loaded = load_scenario(args.scenario)  # refuse bad input before anything runs
    except ScenarioError as e:
        raise UsageError(str(e)) from None
    hugepages.install_for(len(loaded.robot.modules))
    console = Console()
    with progress_bar(console, "physics" if args.physics or args.video else "simulating") as bar:
        try:
            traced = args.trace is not None or args.report is not None
            result = run_scenario(
                loaded,
                trace=traced,
                # without a trace, the records the summary reads (a big robot's others
                # would be a behaviour and a topology record or two a module: 6 MB at
                # 100,000 modules)
                keep=None if traced else PLAN_RECORDS,
                progress=bar,
                physics=True if args.physics else None,
                video=args.video,
            )
        except (RenderError, PhysicsError) as e:  # cannot render, or a NaN
            raise UsageError(str(e)) from None
    # What follows makes many acyclic objects (a big robot's tables and result file):
    # with the collector on, each full collection would rescan the whole world.
    with gc_paused():
        return _outputs(args, result, console)


def _outputs(args: argparse.Namespace, result: Result, console: Console) -> int:
    """The summary table, then every file asked for; the exit code."""
    summary(result, console)
    if args.out:
        stream_atomic(args.out, result.json_chunks())
        console.print(f"result: {args.out}")
    if args.trace:
        stream_atomic(args.trace, result.world.obs.lines())
        console.print(f"trace: {args.trace}")
    if args.video:
        console.print(f"video: {args.video}")
    world = cast("PhysicsWorld", result.world)  # with physics, the run's world is one
    if result.physics is not None and world.warnings():
        console.print(f"[yellow]MuJoCo warnings: {world.warnings()}[/yellow]")
    if args.plot:
        from conro.present.plots import draw_epochs, draw_paths, draw_timeline

        paths = draw_epochs(result, args.plot)
        paths.append(draw_timeline(result, Path(args.plot) / "timeline.png"))
        if result.physics is not None:
            paths.append(draw_paths(result, Path(args.plot) / "paths.png"))
        console.print(f"plots: {len(paths)} pictures in {args.plot}/")
    if args.report:
        from conro.present.report import report

        write_atomic(args.report, report(result, video=args.video))
        console.print(f"report: {args.report} (open it in a browser)")
    if args.check and not result.ok:
        return EXIT_CHECK_FAILED
    return 0
