"""`conro sweep --report`: DIR/report.html, one self-contained page about a sweep.

It shows what the command prints and writes, for a reader who was not at the terminal:
the means over seeds, every plot (embedded, so the page travels alone), the failures by
error, every job's row of summary.csv, and the sweep file.  The style is the run report's
(assets/report.css); no script and no network are needed.
"""

import base64
import html
from collections.abc import Sequence
from importlib import resources
from pathlib import Path

from conro import __version__
from conro.sweep.load import Sweep
from conro.sweep.schema import Line
from conro.sweep.summary import failures, means_table, params_text, rows

_PAGE = """<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>{title}</title>
<style>
{style}
.plots {{ display: flex; flex-wrap: wrap; gap: 10px; }}
.plots figure {{ margin: 0; flex: 0 1 560px; }}
.plots img {{ width: 100%; border: 1px solid #eee; }}
.wide {{ overflow-x: auto; }}
</style>
</head>
<body>
<header><h1>{title}</h1><p>{subtitle}</p></header>
<main>
<section><h2>Means over seeds</h2>{means}</section>
<section><h2>Plots</h2>{plots}</section>
<section><h2>Failures</h2>{failures}</section>
<section><h2>Jobs</h2><div class="wide">{jobs}</div></section>
<section><h2>Sweep file</h2><pre>{source}</pre></section>
</main>
</body>
</html>
"""


def _table(
    header: Sequence[str], body: Sequence[Sequence[str]], first_number: int | None = None
) -> str:
    def cell(tag: str, k: int, value: str) -> str:
        num = first_number is not None and k >= first_number
        attr = ' class="num"' if num else ""
        return f"<{tag}{attr}>{html.escape(value)}</{tag}>"

    head = "".join(cell("th", k, h) for k, h in enumerate(header))
    trs = ["<tr>" + "".join(cell("td", k, v) for k, v in enumerate(r)) + "</tr>" for r in body]
    return f"<table><thead><tr>{head}</tr></thead><tbody>{''.join(trs)}</tbody></table>"


def _figure(path: Path) -> str:
    data = base64.b64encode(path.read_bytes()).decode()
    name = html.escape(path.stem)
    img = f'<img src="data:image/png;base64,{data}" alt="{name}">'
    return f"<figure>{img}<figcaption>{name}</figcaption></figure>"


def page(
    sweep: Sweep,
    lines: Sequence[Line],
    timings: dict[str, Line],
    plots: Sequence[Path],
    source: str,
) -> str:
    """The HTML text: `lines` in the sweep's order, `plots` the PNG paths drawn, `source`
    the sweep file's text."""
    header, body, first_number = means_table(sweep, lines)
    found = failures(lines)
    failed = sum(len(f) for _, f in found)
    if found:
        items = [
            f"<li>{len(f)} job{'s' if len(f) > 1 else ''} (e.g. "
            f"{html.escape(params_text(f[0]['params']))}): {html.escape(error)}</li>"
            for error, f in found
        ]
        failures_html = "<ul>" + "".join(items) + "</ul>"
    else:
        failures_html = "<p>None: every job ran.</p>"
    plots_html = (
        '<div class="plots">' + "".join(_figure(p) for p in plots) + "</div>"
        if plots
        else "<p>No plots (the sweep varies nothing but the seed, or matplotlib is missing).</p>"
    )
    style = resources.files("conro.present").joinpath("assets", "report.css").read_text("utf-8")
    return _PAGE.format(
        title=html.escape(f"conro sweep: {sweep.name}"),
        subtitle=html.escape(
            f"{len(lines)} jobs, {failed} failed; {sweep.where}; conro {__version__}"
        ),
        style=style,
        means=_table(header, body, first_number),
        plots=plots_html,
        failures=failures_html,
        jobs=_table(*rows(sweep, lines, timings)),
        source=html.escape(source),
    )
