"""`conro shapes`: the shape table, or one shape's modules and links."""

import argparse

from rich.console import Console
from rich.table import Table

from conro.model.shapes import SHAPES, shape


def run(args: argparse.Namespace) -> int:
    console = Console()
    if args.shape is None:
        table = Table(title="CONRO shapes (use as `robot:` in a scenario)")
        table.add_column("shape", style="bold")
        table.add_column("modules", justify="right")
        table.add_column("links", justify="right")
        table.add_column("description")
        for s in SHAPES.values():
            table.add_row(s.usage, s.modules, s.links, s.description)
        console.print(table)
        console.print(
            "N >= 1 for snake and tree, N >= 2 for loop; e.g. snake:5, loop:6, tree:1000:3"
        )
        return 0
    config = shape(args.shape)  # ConfigurationError -> exit 2 in main
    # Plain print: module names like "L1" must not be touched by rich markup.
    print(f"{args.shape}: {len(config)} modules, {config.link_count} links")
    print("modules: " + " ".join(config.modules))
    print("links:   " + " ".join(config.links))
    return 0
