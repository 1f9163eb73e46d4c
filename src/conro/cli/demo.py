"""`conro demo`: the quadruped-split experiment, with its report and pictures in ./conro-demo/.

A walking quadruped is cut at its spine; each half goes on as a T-shape doing the butterfly
stroke; the halves are joined again and walk on as one.  Written: result.json (the result
file), trace.jsonl (every event), epoch-N.png and timeline.png from the simulator; then the
same scenario in MuJoCo: physics.json, quadruped-split.mp4 (a captioned video that follows
the robot), frame.png (a still of the two halves) and paths.png (centre-of-mass paths); and
report.html, the page to open first (the physics run's, with its video and replay; the
simulator's when physics is skipped or cannot run here).
"""

import argparse
from importlib import resources
from importlib.util import find_spec
from pathlib import Path
from typing import Any

from rich.console import Console

from conro.cli.errors import UsageError
from conro.cli.files import save_atomic, stream_atomic, write_atomic
from conro.cli.progress import progress_bar
from conro.cli.run import summary
from conro.scenario import Result, run_scenario

STILL = 30.0  # a moment when the two halves do the butterfly stroke apart


def scenario_text() -> str:
    return (
        resources.files("conro.data")
        .joinpath("scenarios/quadruped-split.yaml")
        .read_text(encoding="utf-8")
    )


def run(args: argparse.Namespace) -> int:
    from conro.present.plots import draw_epochs, draw_timeline
    from conro.present.report import report

    outdir = Path(args.out)
    if outdir.exists() and not outdir.is_dir():
        raise UsageError(f"output directory {str(outdir)!r} exists and is not a directory")
    console = Console()
    console.print("conro demo: a walking quadruped is split at its spine and joined again")
    with progress_bar(console) as bar:
        result = run_scenario(scenario_text(), trace=True, progress=bar)
    summary(result, console)
    outdir.mkdir(parents=True, exist_ok=True)
    stream_atomic(outdir / "result.json", result.json_chunks())
    stream_atomic(outdir / "trace.jsonl", result.world.obs.lines())
    pictures = draw_epochs(result, outdir)
    pictures.append(draw_timeline(result, outdir / "timeline.png"))
    written = ["result.json", "trace.jsonl"] + [p.name for p in pictures]
    ok = result.ok
    page = None
    if not args.no_physics:
        physics_result, video, more = physics(outdir, console)
        if physics_result is not None:
            ok = physics_result.ok and ok
            page = report(physics_result, video=video)
            written += more
    write_atomic(outdir / "report.html", page or report(result))
    console.print(f"written to {outdir}/: " + ", ".join(written))
    console.print(f"[bold]open {outdir / 'report.html'} in a browser[/bold]")
    return 0 if ok else 1


def physics(outdir: Path, console: Console) -> tuple[Result | None, Path | None, list[str]]:
    """The same scenario on the MuJoCo backend, rendered to a video if this machine can;
    returns (result, video or None, files written), or (None, None, []) without MuJoCo."""
    if find_spec("mujoco") is None:  # the physics extra is not installed
        console.print("[yellow]no physics run: MuJoCo is not installed "
                      "(pip install 'conro[physics]')[/yellow]")  # fmt: skip
        return None, None, []
    from conro.physics.errors import RenderError
    from conro.present.plots import draw_paths

    console.print("the same in MuJoCo physics, rendered offscreen:")
    video: Path | None = outdir / "quadruped-split.mp4"
    try:
        with progress_bar(console, "physics") as bar:
            result = run_scenario(
                scenario_text(), trace=True, physics=True, video=video, stills=(STILL,),
                progress=bar,
            )  # fmt: skip
    except RenderError as e:
        console.print(f"[yellow]no video: {e}[/yellow]")
        video = None
        with progress_bar(console, "physics") as bar:
            result = run_scenario(scenario_text(), trace=True, physics=True, progress=bar)
    summary(result, console)
    stream_atomic(outdir / "physics.json", result.json_chunks())
    written = ["physics.json"]
    if video is not None:
        save_atomic(outdir / "frame.png", lambda p: _still(result.stills[STILL], p))
        written += [video.name, "frame.png"]
    save_atomic(outdir / "paths.png", lambda p: draw_paths(result, p))
    written.append("paths.png")
    return result, video, written


def _still(picture: Any, path: Path) -> None:
    import imageio.v2 as imageio

    imageio.imwrite(path, picture, format="PNG")
