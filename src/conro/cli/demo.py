"""`conro demo`: the quadruped demonstration, written into ./conro-demo/.

The simulator part is optional at this stage of the project: if conro.sim.demo provides
run_probing_demo(outdir) it runs, otherwise the demo says so and only shows the robot.
"""

import importlib
import json
from pathlib import Path

from conro.cli.errors import UsageError
from conro.model import configuration

DEFAULT_OUT = "conro-demo"


def _simulator_demo():
    """run_probing_demo from conro.sim.demo, or None if that module does not exist yet."""
    try:
        module = importlib.import_module("conro.sim.demo")
    except ModuleNotFoundError as e:
        # Only a missing conro.sim.demo means "not available"; a missing dependency
        # inside it is a real error and must show.
        if e.name in ("conro.sim", "conro.sim.demo"):
            return None
        raise
    return getattr(module, "run_probing_demo", None)


def run(args):
    outdir = Path(args.out)
    if outdir.exists() and not outdir.is_dir():
        raise UsageError(f"output directory {str(outdir)!r} exists and is not a directory")
    robot = configuration("quadruped")
    print(f"quadruped: {len(robot)} modules, {robot.link_count} links")
    print("modules: " + " ".join(robot.modules))
    print("links:   " + " ".join(robot.links))
    outdir.mkdir(parents=True, exist_ok=True)
    (outdir / "configuration.json").write_text(json.dumps(robot.to_dict(), indent=2) + "\n")
    demo = _simulator_demo()
    if demo is None:
        print("the simulator demo is not available yet (conro.sim.demo is in progress)")
    else:
        demo(outdir)
    print(f"output written to {outdir}/")
    return 0
