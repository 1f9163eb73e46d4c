"""`conro demo`: the quadruped-split experiment, with its report and pictures in ./conro-demo/.

A walking quadruped is cut at its spine; each half goes on as a T-shape doing the butterfly
stroke; the halves are joined again and walk on as one.  Written: result.json (SPEC
section 9), trace.jsonl (every event), epoch-N.png and timeline.png from the simulator;
then the same scenario in MuJoCo: physics.json, quadruped-split.mp4 (a video that follows
the robot), frame.png (a still of the two halves) and paths.png (centre-of-mass paths).
"""

import os
from importlib import resources
from pathlib import Path

from rich.console import Console

from conro.cli.errors import UsageError
from conro.cli.run import summary, write_atomic
from conro.physics.errors import RenderError
from conro.present.plots import draw_epochs, draw_paths, draw_timeline
from conro.scenario import run_scenario

DEFAULT_OUT = "conro-demo"


def scenario_text():
    return (
        resources.files("conro.data")
        .joinpath("scenarios/quadruped-split.yaml")
        .read_text(encoding="utf-8")
    )


def run(args):
    outdir = Path(args.out)
    if outdir.exists() and not outdir.is_dir():
        raise UsageError(f"output directory {str(outdir)!r} exists and is not a directory")
    console = Console()
    console.print("conro demo: a walking quadruped is split at its spine and joined again")
    result = run_scenario(scenario_text(), trace=True)
    summary(result, console)
    outdir.mkdir(parents=True, exist_ok=True)
    write_atomic(outdir / "result.json", result.to_json())
    write_atomic(outdir / "trace.jsonl", result.world.obs.jsonl())
    pictures = draw_epochs(result, outdir)
    pictures.append(draw_timeline(result, outdir / "timeline.png"))
    console.print(
        f"written to {outdir}/: result.json, trace.jsonl, " + ", ".join(p.name for p in pictures)
    )
    ok = result.ok
    if not args.no_physics:
        ok = physics(outdir, console) and ok
    return 0 if ok else 1


STILL = 30.0  # a moment when the two halves do the butterfly stroke apart


def physics(outdir, console):
    """The same scenario on the MuJoCo backend, rendered to a video if this machine can."""
    console.print("the same in MuJoCo physics, rendered offscreen:")
    video = outdir / "quadruped-split.mp4"
    try:
        result = run_scenario(scenario_text(), physics=True, video=video, stills=(STILL,))
    except RenderError as e:
        console.print(f"[yellow]no video: {e}[/yellow]")
        video = None
        result = run_scenario(scenario_text(), physics=True)
    summary(result, console)
    write_atomic(outdir / "physics.json", result.to_json())
    written = ["physics.json"]
    if video is not None:
        save_atomic(outdir / "frame.png", lambda p: _still(result.stills[STILL], p))
        written += [video.name, "frame.png"]
    save_atomic(outdir / "paths.png", lambda p: draw_paths(result, p))
    written.append("paths.png")
    console.print(f"written to {outdir}/: " + ", ".join(written))
    return result.ok


def _still(picture, path):
    import imageio.v2 as imageio

    imageio.imwrite(path, picture, format="PNG")


def save_atomic(path, draw):
    """Draw a picture into a temporary file beside `path`, then put it in place."""
    tmp = path.with_name(".conro-" + path.name)
    try:
        draw(tmp)
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()
