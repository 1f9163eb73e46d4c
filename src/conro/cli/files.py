"""Files the commands write: whole or not at all, readable like any other file (0644 under
the usual umask; a temporary file alone would be 0600)."""

import os
import tempfile
from collections.abc import Callable, Iterable
from pathlib import Path


def _mode() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return 0o666 & ~mask


def write_atomic(path: str | os.PathLike[str], text: str) -> None:
    """Write text to path through a temporary file, so that no half file is ever left."""
    save_atomic(path, lambda tmp: tmp.write_text(text, encoding="utf-8"))


def stream_atomic(path: str | os.PathLike[str], chunks: Iterable[str]) -> None:
    """write_atomic for a text made piece by piece (a big robot's result or trace): the
    whole text is never held at once, only a batch of its pieces."""

    def write(tmp: Path) -> None:
        with open(tmp, "w", encoding="utf-8") as fh:
            batch: list[str] = []
            size = 0
            for chunk in chunks:
                batch.append(chunk)
                size += len(chunk)
                if size >= _BATCH:
                    fh.write("".join(batch))
                    batch.clear()
                    size = 0
            fh.write("".join(batch))

    save_atomic(path, write)


_BATCH = 1 << 20  # characters a write: little to hold, and writes few


def save_atomic(path: str | os.PathLike[str], draw: Callable[[Path], object]) -> None:
    """Let draw(tmp) write a file beside `path` (a picture, a text), then put it in place."""
    path = Path(path)
    where = path.parent if str(path.parent) else "."
    fd, name = tempfile.mkstemp(dir=where, prefix=".conro-", suffix=path.suffix)
    os.close(fd)
    tmp = Path(name)
    try:
        draw(tmp)
        os.chmod(tmp, _mode())
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()
