"""A progress bar over simulated time, for the runs that take a while (physics above all)."""

from collections.abc import Callable, Iterator
from contextlib import contextmanager

from rich.console import Console
from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn


@contextmanager
def progress_bar(
    console: Console, label: str = "simulating"
) -> Iterator[Callable[[float, float], None]]:
    """Yields progress(t, until), to give to run_scenario; the bar goes when it is done."""
    with Progress(
        TextColumn(label),
        BarColumn(),
        TextColumn("{task.fields[t]}"),
        TimeElapsedColumn(),
        console=console,
        transient=True,
    ) as bar:
        job = bar.add_task(label, total=1.0, t="")

        def progress(t: float, until: float) -> None:
            bar.update(job, completed=t / until, t=f"{t:.1f} of {until:g} s")

        yield progress
