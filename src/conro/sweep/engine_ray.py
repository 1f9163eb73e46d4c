"""The Ray engine: each job a Ray task, on a local Ray or on a cluster (`--address`).

With no address Ray starts on this machine with `workers` CPUs (all of them by default)
and stops with the sweep; with one, the driver joins that cluster, whose nodes need the
same conro installed (`pip install 'conro[ray]'`).  A job carries everything it needs
(load.py), so nodes need none of the user's files.  Workers' output is not forwarded:
a job's result, or its error, comes back in its results line.
"""

import logging
from collections.abc import Generator
from typing import Any

from .job import failed, run_job
from .schema import JobResult, Spec

RETRIES = 1  # Ray runs a task again once if its worker died, then the job is recorded failed


def available() -> bool:
    try:
        import ray  # noqa: F401
    except ImportError:
        return False
    return True


class RayEngine:
    name = "ray"

    def __init__(self, workers: int | None = None, address: str | None = None) -> None:
        self.workers = workers
        self.address = address
        self.cpus: float | None = None

    def describe(self) -> str:
        where = f"the Ray cluster at {self.address}" if self.address else "a local Ray"
        return f"{where} ({self.cpus:g} CPUs)" if self.cpus else where

    def run(self, specs: list[Spec]) -> Generator[tuple[Spec, JobResult], None, None]:
        import ray

        local: dict[str, Any] = {} if self.address else {"num_cpus": self.workers}
        if not self.address:
            # A Ray of our own serves this machine alone: keep it on the loopback.
            local["_node_ip_address"] = "127.0.0.1"
        ray.init(
            # "local": a new Ray of our own, even where `ray start` left one running
            address=self.address or "local",
            include_dashboard=False,
            log_to_driver=False,
            logging_level=logging.ERROR,
            **local,
        )
        running: dict[Any, Spec] = {}  # Ray's object refs
        try:
            self.cpus = ray.cluster_resources().get("CPU", 1)
            # Keep the cluster busy but the queue short, so that Ctrl-C has little to undo;
            # --workers caps how many jobs run at once.
            ahead = self.workers or max(1, int(self.cpus) * 2)
            task = ray.remote(num_cpus=1, max_retries=RETRIES)(run_job)
            todo = list(reversed(specs))
            while todo or running:
                while todo and len(running) < ahead:
                    spec = todo.pop()
                    running[task.remote(spec)] = spec
                ready, _ = ray.wait(list(running), num_returns=1)
                for ref in ready:
                    spec = running.pop(ref)
                    try:
                        outcome = ray.get(ref)
                    except ray.exceptions.RayError as e:  # the worker died, twice
                        reason = str(e).strip().splitlines()[0] if str(e).strip() else ""
                        line = failed(spec, f"the Ray task failed: {type(e).__name__} {reason}")
                        outcome = {"line": line, "wall_s": None, "worker": None, "video": None}
                    yield spec, outcome
        finally:
            for ref in list(running):
                ray.cancel(ref, force=True)
            ray.shutdown()
