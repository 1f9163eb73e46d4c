"""Draw the pictures of README.md and docs/ that come from runs: epoch drawings, timelines,
screenshots of the HTML report (Debian's chromium through Playwright), and the demo's
physics still and centre-of-mass paths (MuJoCo, as `conro demo` makes them), and the
videos of snake-to-loop and snake-to-t in MuJoCo, carried out by the modules' own plans,
with stills from them.

    python docs/make_pictures.py
"""

import sys
import tempfile
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from conro.present.plots import draw_timeline, epoch_figure  # noqa: E402
from conro.present.report import report  # noqa: E402
from conro.scenario import run_scenario  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
IMG = ROOT / "docs" / "img"
EPOCHS = [  # (scenario, epoch, picture)
    ("quadruped-split", 2, "demo-epoch-2.png"),
    ("loop-roll", 1, "epoch-loop-roll.png"),
    ("snake-to-loop", 1, "epoch-snake-to-loop-1.png"),
    ("snake-to-loop", 2, "epoch-snake-to-loop-2.png"),
    ("snake-lengths", 1, "epoch-snake-lengths.png"),
]
ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
        "--disable-component-update", "--disable-sync", "--no-first-run"]  # fmt: skip


def main():
    results = {}
    for name, n, picture in EPOCHS:
        if name not in results:
            results[name] = run_scenario(ROOT / "scenarios" / f"{name}.yaml", trace=True)
        fig = epoch_figure(results[name], n)
        fig.savefig(IMG / picture, dpi=100)
        plt.close(fig)
    draw_timeline(results["snake-to-loop"], IMG / "timeline-snake-to-loop.png")
    from playwright.sync_api import sync_playwright

    with tempfile.TemporaryDirectory() as tmp, sync_playwright() as p:
        page_file = Path(tmp) / "report.html"
        page_file.write_text(report(results["quadruped-split"]), encoding="utf-8")
        browser = p.chromium.launch(executable_path="/usr/bin/chromium", args=ARGS)
        page = browser.new_page(viewport={"width": 1100, "height": 760})
        page.goto(page_file.as_uri())
        page.evaluate("window.conroReplay.setTime(20.4)")  # just after the cut: messages
        page.screenshot(path=IMG / "report.png")
        browser.close()
    physics_pictures()
    reconfiguration_videos()
    return 0


def physics_pictures():
    """The still after the cut and the paths, from the demo's own physics run."""
    import shutil

    from rich.console import Console

    from conro.cli.demo import physics

    with tempfile.TemporaryDirectory() as tmp:
        result, video, written = physics(Path(tmp), Console(quiet=True))
        if "frame.png" in written:
            shutil.copy(Path(tmp) / "frame.png", IMG / "physics-quadruped-split.png")
        shutil.copy(Path(tmp) / "paths.png", IMG / "physics-paths.png")


# (scenario, seconds shown, {simulated time: still}): the reconfigurations in MuJoCo,
# played at twice real time
VIDEOS = [
    (
        "snake-to-t",
        24.0,
        {
            4.4: "physics-snake-to-t-first-loop.png",
            12.4: "physics-snake-to-t-second-loop.png",
            22.0: "physics-snake-to-t-butterfly.png",
        },
    ),
    (
        "snake-to-loop",
        12.0,
        {2.5: "physics-snake-to-loop-closing.png", 6.0: "physics-snake-to-loop-closed.png"},
    ),
]


def reconfiguration_videos():
    """Each reconfiguration in MuJoCo: the modules bend their own joints and dock under
    IR guidance; FEATURE agrees on the new shape's gait.  (snake-to-loop's ring lies flat,
    as the plan closes it with the yaw joints, and the rolling wave of its pitch joints
    does not move it: docs/physics.md says why.)"""
    import yaml
    from PIL import Image

    for name, seconds, stills in VIDEOS:
        source = yaml.safe_load((ROOT / "scenarios" / f"{name}.yaml").read_text())
        source["until"] = seconds
        source["expect"] = [dict(e, at=seconds - 2.0) for e in source["expect"]]
        video = IMG / f"{name}.gif"
        result = run_scenario(source, video=video, speed=2.0, stills=stills)
        assert result.ok, f"{name} did not reach its goal's gait in MuJoCo"
        for t, picture in stills.items():
            Image.fromarray(result.stills[t]).save(IMG / picture)


if __name__ == "__main__":
    sys.exit(main())
