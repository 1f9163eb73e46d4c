"""One job, run in a worker: a whole scenario run, reduced to its results line.

Whatever goes wrong in the job (a value the scenario refuses, a run that fails) becomes the
line's `error`; only the worker dying loses a job, and the engine records that.  The job
brings its rule file's text with it and writes it to a private temporary folder, so that a
worker on another machine needs none of the user's files.
"""

import os
import shutil
import socket
import tempfile
import time
from pathlib import Path

from ..scenario import ScenarioError, run_scenario
from .figures import reduce
from .schema import JobResult, Line, Spec

PHYSICS = ("mujoco", "imageio", "imageio_ffmpeg", "PIL")  # what conro[physics] brings


def quiet_worker() -> None:
    """Process-pool initializer: Ctrl-C is the driver's to handle, not each worker's."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)


def failed(spec: Spec, error: str) -> Line:
    return {"params": spec["params"], "job": spec["job"], "ok": False, "error": error}


def run_job(spec: Spec) -> JobResult:
    """{"line": results line, "wall_s": seconds, "worker": host:pid, "video": bytes or None}."""
    start = time.perf_counter()
    tmp = Path(tempfile.mkdtemp(prefix="conro-job-"))
    video = None
    try:
        scenario = dict(spec["scenario"])
        rules = spec["rules"]
        if rules is not None:
            local = tmp / Path(rules["file"]).name
            local.write_text(rules["text"], encoding="utf-8")
            scenario["rules"] = str(local)
        movie = tmp / f"job.{spec['video']}" if spec["video"] else None
        try:
            result = run_scenario(scenario, video=movie)
            line = {"params": spec["params"], "job": spec["job"], "ok": True, **reduce(result)}
            if movie is not None:
                video = movie.read_bytes()
        except ScenarioError as e:
            line = failed(spec, f"{e.path}: {e.reason}" if e.path else e.reason)
        except ModuleNotFoundError as e:  # an extra that this worker's conro lacks
            hint = " (pip install 'conro[physics]')" if e.name in PHYSICS else ""
            line = failed(spec, f"{e.name} is not installed where this job ran{hint}")
        except Exception as e:  # the run failed: the job is recorded, the others go on
            line = failed(spec, f"{type(e).__name__}: {e}")
        if rules is not None and not line["ok"]:  # name the user's file, not our copy
            copy = str(tmp / Path(rules["file"]).name)
            line["error"] = line["error"].replace(copy, rules["file"])
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return {
        "line": line,
        "wall_s": round(time.perf_counter() - start, 3),
        "worker": f"{socket.gethostname()}:{os.getpid()}",
        "video": video,
    }
