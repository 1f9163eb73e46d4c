"""The output folder of a sweep: results.jsonl, timings.jsonl, and a lock.

Only the driver writes.  Each finished job is one line, written with a single write() on
a file opened for appending, so that a sweep killed at any moment leaves whole lines; a
line cut short by a crash of the machine does not parse and is dropped when the folder is
read again.  When the sweep is over the file is rewritten in the sweep's own order (the
order of the grid's values), through a temporary file: the same sweep gives the same file,
byte for byte, whatever the engine and the number of workers.

timings.jsonl holds each job's wall time and worker, apart from the results, which must
not depend on where or how fast a job ran.
"""

import json
import os
import tempfile
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import IO

from .load import params_key
from .schema import Line

RESULTS = "results.jsonl"
TIMINGS = "timings.jsonl"
LOCK = ".lock"


class Busy(Exception):
    """Another sweep is writing into the folder."""


def _read(path: str | os.PathLike[str]) -> tuple[list[tuple[str, Line]], bool]:
    """[(key, line dict)] of the whole, parseable lines of a JSON-lines file."""
    out: list[tuple[str, Line]] = []
    torn = False
    try:
        text = Path(path).read_text(encoding="utf-8")
    except FileNotFoundError:
        return out, False
    for raw in text.splitlines(keepends=True):
        try:
            if not raw.endswith("\n"):
                raise ValueError("cut short")
            line = json.loads(raw)
            out.append((params_key(line["params"]), line))
        except (ValueError, KeyError, TypeError):
            torn = True
    return out, torn


def write_atomic(path: str | os.PathLike[str], data: bytes) -> None:
    """Write bytes to path through a temporary file beside it: never a half file."""
    fd, tmp = tempfile.mkstemp(dir=Path(path).parent, prefix=".conro-")
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
        os.chmod(tmp, 0o644)  # mkstemp's 0600 is for the temporary name only
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise


def _write_lines(path: Path, lines: Iterable[Line]) -> None:
    write_atomic(path, "".join(json.dumps(line) + "\n" for line in lines).encode("utf-8"))


class Store:
    def __init__(self, folder: str | os.PathLike[str]) -> None:
        self.folder = Path(folder)
        self.results = self.folder / RESULTS
        self.timings = self.folder / TIMINGS
        self._lock: IO[str] | None = None
        self._fds: dict[Path, int] = {}

    def open(self) -> None:
        """Make the folder and take its lock (Busy if another sweep holds it)."""
        self.folder.mkdir(parents=True, exist_ok=True)
        self._lock = open(self.folder / LOCK, "w")
        try:
            import fcntl

            fcntl.flock(self._lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except ImportError:  # no fcntl (Windows): no lock
            pass
        except OSError:
            self._lock.close()
            self._lock = None
            raise Busy(str(self.folder)) from None

    def _close_files(self) -> None:
        for fd in self._fds.values():
            os.close(fd)
        self._fds = {}

    def close(self) -> None:
        self._close_files()
        if self._lock is not None:
            self._lock.close()
            self._lock = None

    def lines(self) -> dict[str, Line]:
        """{params key: line} of the results so far (the last line of a job wins)."""
        found, _ = _read(self.results)
        return dict(found)

    def timing_lines(self) -> dict[str, Line]:
        found, _ = _read(self.timings)
        return dict(found)

    def keep(self, keep: Callable[[Line], bool]) -> None:
        """Start a run: keep only the lines for which keep(line) holds (whole lines only)."""
        for path in (self.results, self.timings):
            found, torn = _read(path)
            kept = [line for _, line in found if keep(line)]
            if torn or len(kept) != len(found):
                _write_lines(path, kept)

    def _append(self, path: Path, line: Line) -> None:
        fd = self._fds.get(path)
        if fd is None:
            fd = self._fds[path] = os.open(path, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o644)
        data = (json.dumps(line) + "\n").encode("utf-8")
        while data:  # one write() in practice; a short write goes on where it stopped
            data = data[os.write(fd, data) :]

    def add(self, line: Line, timing: Line) -> None:
        self._append(self.results, line)
        self._append(self.timings, timing)

    def finish(self, order: Iterable[str]) -> None:
        """Rewrite both files in the sweep's order: `order` is the params keys of its jobs;
        lines of jobs no longer in the sweep follow, as they were."""
        self._close_files()  # appends after a replace would go to the old file
        rank = {key: i for i, key in enumerate(order)}
        for path in (self.results, self.timings):
            found, _ = _read(path)
            latest = dict(found)
            ranked = sorted(latest.items(), key=lambda kv: rank.get(kv[0], len(rank)))
            _write_lines(path, [line for _, line in ranked])
