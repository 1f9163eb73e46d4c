"""Run a sweep into a folder: skip what is done, run the rest on an engine, sum up.

A job is done when the folder holds a successful line for its params made from the same
scenario and rule text under the same conro (the line's `job` fingerprint); failed jobs and
jobs whose scenario changed are run again, and `force` runs everything again.  Lines of
jobs that are no longer in the sweep are kept, but not summed up.
"""

import os
import re
from collections.abc import Generator
from contextlib import closing
from pathlib import Path
from typing import Protocol

from .load import Sweep, params_key
from .schema import JobResult, Line, Params, Spec
from .store import Store, write_atomic
from .summary import csv_text

SUMMARY = "summary.csv"
VIDEOS = "videos"


class Engine(Protocol):
    """What runs the jobs (engine_local.LocalEngine, engine_ray.RayEngine)."""

    name: str

    def describe(self) -> str: ...

    def run(self, specs: list[Spec]) -> Generator[tuple[Spec, JobResult], None, None]:
        """Yield (spec, what the job sent back) as jobs finish, in any order."""
        ...


class Progress:
    """What the caller hears: start(total, skipped, engine), then done(line) per job."""

    def start(self, total: int, skipped: int, engine: Engine) -> None:
        pass

    def done(self, line: Line) -> None:
        pass


class Outcome:
    def __init__(self, total: int, skipped: int) -> None:
        self.total = total  # jobs in the sweep
        self.skipped = skipped  # done before this run
        self.ran = 0
        self.failed = 0  # of this run
        self.lines: list[Line] = []  # every job's line, in the sweep's order (when finished)
        self.others = 0  # lines in the folder of jobs not in this sweep


def _slug(params: Params, job: str) -> str:
    text = ",".join(f"{k}={v}" for k, v in params.items())
    return re.sub(r"[^A-Za-z0-9.=,_-]+", "-", text)[:120] + "-" + job[:8]


def finished(sweep: Sweep, out: str | os.PathLike[str]) -> tuple[list[Line], dict[str, Line]]:
    """(lines of the sweep's jobs found in folder `out`, in the sweep's order; {params
    key: timing}) — what a finished (or half-finished) sweep left there."""
    store = Store(out)
    lines = store.lines()
    order = [params_key(j["params"]) for j in sweep.jobs]
    return [lines[k] for k in order if k in lines], store.timing_lines()


def run_sweep(
    sweep: Sweep,
    out: str | os.PathLike[str],
    engine: Engine,
    force: bool = False,
    progress: Progress | None = None,
) -> Outcome:
    """Run `sweep` (load_sweep's) into folder `out` on `engine`; returns an Outcome.

    Raises store.Busy if another sweep is writing into `out`, and KeyboardInterrupt
    (after stopping the workers) if interrupted; the lines written so far stay.
    """
    progress = progress or Progress()
    out = Path(out)
    store = Store(out)
    store.open()
    try:
        wanted = {params_key(j["params"]): j for j in sweep.jobs}

        def still_good(line: Line) -> bool:
            job = wanted.get(params_key(line["params"]))
            if job is None:
                return True  # another sweep's job: kept
            return not force and line.get("ok") is True and line.get("job") == job["job"]

        store.keep(still_good)
        have = store.lines()
        todo = [j for j in sweep.jobs if params_key(j["params"]) not in have]
        outcome = Outcome(len(sweep.jobs), len(sweep.jobs) - len(todo))
        progress.start(outcome.total, outcome.skipped, engine)
        if todo:
            with closing(engine.run(todo)) as results:
                for spec, result in results:
                    line = result["line"]
                    timing = {
                        "params": line["params"],
                        "job": line["job"],
                        "ok": line["ok"],
                        "wall_s": result["wall_s"],
                        "worker": result["worker"],
                        "engine": engine.name,
                    }
                    if result["video"] is not None:
                        folder = out / VIDEOS
                        folder.mkdir(exist_ok=True)
                        name = f"{_slug(spec['params'], spec['job'])}.{spec['video']}"
                        write_atomic(folder / name, result["video"])
                    store.add(line, timing)
                    outcome.ran += 1
                    outcome.failed += not line["ok"]
                    progress.done(line)
        order = list(wanted)
        store.finish(order)
        lines = store.lines()
        outcome.lines = [lines[k] for k in order]
        outcome.others = len(lines) - len(order)
        text = csv_text(sweep, outcome.lines, store.timing_lines())
        write_atomic(out / SUMMARY, text.encode("utf-8"))
        return outcome
    finally:
        store.close()
