"""The local engine: a pool of worker processes on this machine (concurrent.futures).

Workers are spawned, not forked: each starts clean (no threads, locks or GL state of the
driver's, and MuJoCo chooses its offscreen backend when the worker first imports it).
Workers ignore Ctrl-C; the driver stops them.  A worker that dies (killed, out of memory)
breaks the whole pool, and which of the running jobs killed it is not known: each of them
is then run again alone, and only a job that breaks a pool on its own is recorded as failed.
"""

import multiprocessing
import os
from collections.abc import Callable, Generator
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool

from .job import failed, quiet_worker, run_job
from .schema import JobResult, Spec

Results = Generator[tuple[Spec, JobResult], None, None]

_DIED = "the worker process died while running this job (killed, out of memory or crashed)"


def cores() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


def _terminate(pool: ProcessPoolExecutor) -> None:
    """Stop the workers now (a running job is lost; a rerun does it again)."""
    stop = getattr(pool, "terminate_workers", None)  # Python 3.14
    if stop is not None:
        stop()
        return
    for process in list((getattr(pool, "_processes", None) or {}).values()):
        process.terminate()


class LocalEngine:
    name = "local"

    def __init__(
        self, workers: int | None = None, job: Callable[[Spec], JobResult] = run_job
    ) -> None:
        self.workers = workers or cores()
        self.job = job  # what a worker runs for each spec (tests give their own)

    def describe(self) -> str:
        return f"{self.workers} worker process{'es' if self.workers != 1 else ''} on this machine"

    def run(self, specs: list[Spec]) -> Results:
        """Yield (spec, outcome of the job) as jobs finish, in any order."""
        todo = list(reversed(specs))  # pop() takes them in the given order
        suspects: list[Spec] = []  # running when a pool broke: each is run again alone
        while todo or suspects:
            if suspects:
                yield from self._pool([suspects.pop()], 1, suspects, alone=True)
            else:
                yield from self._pool(todo, self.workers, suspects, alone=False)

    def _pool(self, todo: list[Spec], workers: int, suspects: list[Spec], alone: bool) -> Results:
        """Run `todo` (popped from its end) on a new pool until it is empty or the pool
        breaks; the jobs running then go to `suspects` (or, run alone, fail)."""
        pool = ProcessPoolExecutor(
            max_workers=min(workers, len(todo)),
            mp_context=multiprocessing.get_context("spawn"),
            initializer=quiet_worker,
        )
        running: dict[Future[JobResult], Spec] = {}
        broke = clean = False
        try:
            while todo or running:
                # A few jobs queued ahead of the workers, not all: Ctrl-C and a broken pool
                # then have little to undo.
                while todo and len(running) < 2 * workers:
                    spec = todo.pop()
                    running[pool.submit(self.job, spec)] = spec
                done, _ = wait(running, return_when=FIRST_COMPLETED)
                for future in done:
                    spec = running.pop(future)
                    try:
                        outcome = future.result()
                    except BrokenProcessPool:
                        broke = True
                        if not alone:
                            suspects.append(spec)
                            continue
                        outcome = _lost(spec, _DIED)
                    except Exception as e:  # the job or its result could not travel
                        outcome = _lost(spec, f"the worker could not run it: {e!r}")
                    yield spec, outcome
                if broke:
                    suspects.extend(running.values())  # they break with the pool
                    running.clear()
                    return
            clean = True
        finally:
            if clean:
                pool.shutdown(wait=True)
            else:  # interrupted, or broken: nothing more from these workers
                for future in running:
                    future.cancel()
                _terminate(pool)
                pool.shutdown(wait=True, cancel_futures=True)


def _lost(spec: Spec, error: str) -> JobResult:
    return {"line": failed(spec, error), "wall_s": None, "worker": None, "video": None}
