"""`conro demo`: the quadruped-split experiment, with its report and pictures in ./conro-demo/.

A walking quadruped is cut at its spine; each half goes on as a T-shape doing the butterfly
stroke; the halves are joined again and walk on as one.  Written: result.json (SPEC
section 9), trace.jsonl (every event), epoch-N.png and timeline.png.
"""

from importlib import resources
from pathlib import Path

from rich.console import Console

from conro.cli.errors import UsageError
from conro.cli.run import summary, write_atomic
from conro.present.plots import draw_epochs, draw_timeline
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
    return 0 if result.ok else 1
