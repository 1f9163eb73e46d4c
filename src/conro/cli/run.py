"""`conro run SCENARIO.yaml`: run a scenario, show a summary, write what was asked.

Bad input (the scenario, its rules, the options) is refused before anything runs or is
written: one message, exit 2.  `--check` exits 1 when an expect entry does not hold.
"""

import os
import tempfile
from pathlib import Path

from rich.console import Console
from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn
from rich.table import Table

from conro.cli.errors import UsageError
from conro.physics import VIDEO_FORMATS
from conro.physics.errors import PhysicsError, RenderError
from conro.scenario import ScenarioError, load_scenario, run_scenario

EXIT_CHECK_FAILED = 1


def write_atomic(path, text):
    """Write text to path through a temporary file, so that no half file is ever left."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent if str(path.parent) else ".", prefix=".conro-")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise


def _check_outputs(args):
    for name in ("out", "trace"):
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


def summary(result, console):
    table = Table(title=f"{result.loaded.model.name} (seed {result.loaded.model.seed})")
    for col, justify in (
        ("epoch (s)", "left"),
        ("modules", "left"),
        ("task", "left"),
        ("gait", "left"),
        ("converged at", "right"),
        ("messages", "right"),
    ) + ((("moved (m)", "right"), ("cm/min", "right")) if result.physics else ()):
        table.add_column(col, justify=justify)
    for epoch in result.epochs:
        span = f"{epoch['start']:g}–{epoch['end']:g}"
        for comp in epoch["components"]:
            mods = comp["modules"]
            names = " ".join(mods) if len(mods) <= 8 else f"{mods[0]} … {mods[-1]} ({len(mods)})"
            conv = comp["converged_at"]
            row = [
                span,
                names,
                comp["task"] or "-",
                comp["gait"] or "-",
                "-" if conv is None else f"{conv:.3f}",
                str(comp["messages"]),
            ]
            if result.physics:
                moved, speed = comp["displacement_m"], comp["speed_cm_per_min"]
                row += ["-" if moved is None else f"{moved:.3f}"]
                row += ["-" if speed is None else f"{speed:.1f}"]
            table.add_row(*row)
            span = ""
    console.print(table)
    msgs = result.to_dict()["messages"]
    kinds = ", ".join(f"{k} {v}" for k, v in msgs["by_kind"].items())
    console.print(f"messages: {msgs['total']} ({kinds})")
    for c in result.checks:
        mark = "[green]ok[/green]" if c["ok"] else "[red]FAILED[/red]"
        what = c.get("gait") or c.get("task")
        console.print(
            f"expect at {c['at']:g} s: {' '.join(c['component'])} -> {what}: {mark}"
            + ("" if c["ok"] else f" (seen: {c.get('seen')})")
        )


def run(args):
    _check_outputs(args)
    try:
        loaded = load_scenario(args.scenario)  # refuse bad input before anything runs
    except ScenarioError as e:
        raise UsageError(str(e)) from None
    console = Console()
    with Progress(
        TextColumn("simulating"),
        BarColumn(),
        TextColumn("{task.fields[t]}"),
        TimeElapsedColumn(),
        console=console,
        transient=True,
    ) as bar:
        job = bar.add_task("run", total=1.0, t="")

        def progress(t, until):
            bar.update(job, completed=t / until, t=f"{t:.1f} of {until:g} s")

        try:
            result = run_scenario(
                loaded,
                trace=args.trace is not None,
                progress=progress,
                physics=True if args.physics else None,
                video=args.video,
            )
        except (RenderError, PhysicsError) as e:  # cannot render, or a NaN
            raise UsageError(str(e)) from None
    summary(result, console)
    if args.out:
        write_atomic(args.out, result.to_json())
        console.print(f"result: {args.out}")
    if args.trace:
        write_atomic(args.trace, result.world.obs.jsonl())
        console.print(f"trace: {args.trace}")
    if args.video:
        console.print(f"video: {args.video}")
    if result.physics is not None and result.world.warnings():
        console.print(f"[yellow]MuJoCo warnings: {result.world.warnings()}[/yellow]")
    if args.plot:
        from conro.present.plots import draw_epochs, draw_paths, draw_timeline

        paths = draw_epochs(result, args.plot)
        paths.append(draw_timeline(result, Path(args.plot) / "timeline.png"))
        if result.physics is not None:
            paths.append(draw_paths(result, Path(args.plot) / "paths.png"))
        console.print(f"plots: {len(paths)} pictures in {args.plot}/")
    if args.check and not result.ok:
        return EXIT_CHECK_FAILED
    return 0
