"""Report pages from blocks: one list, rendered as Markdown and as self-contained HTML.

A report is built as a list of blocks, so its Markdown and HTML files say the same thing
(the reproduction report, a campaign's report). A block is a tuple:

* ``("h1" | "h2" | "h3", text)``: a heading;
* ``("p", text)``: a paragraph;
* ``("ul", [text, ...])``: a list;
* ``("table", header, rows)``: a table, ``header`` a list of str, ``rows`` lists of cells;
* ``("img", path, caption)``: a PNG figure, embedded in the HTML page.

:func:`fmt` writes the numbers of their cells, the same in every report.
"""

from __future__ import annotations

import base64
import html
import math
from pathlib import Path

import numpy as np


def fmt(v, digits: int = 4) -> str:
    """A number with ``digits`` significant digits; "—" for missing."""
    if v is None or v == "":
        return "—"
    if isinstance(v, str):
        return v
    if isinstance(v, (bool, np.bool_)):
        return str(v)
    v = float(v)
    if not math.isfinite(v):
        return "—"
    if v == 0:
        return "0"
    if abs(v) >= 1e5 or abs(v) < 1e-3:
        return f"{v:.{digits - 1}e}"
    return f"{v:.{digits}g}" if abs(v) < 10**digits else f"{v:.0f}"


def render_markdown(blocks) -> str:
    """The blocks as Markdown; an image links to its file name (next to the page)."""
    out = []
    for b in blocks:
        kind = b[0]
        if kind in ("h1", "h2", "h3"):
            out.append("#" * int(kind[1]) + " " + b[1])
        elif kind == "p":
            out.append(b[1])
        elif kind == "ul":
            out.append("\n".join(f"- {x}" for x in b[1]))
        elif kind == "table":
            header, rows = b[1], b[2]
            esc = [[str(c).replace("|", "\\|") for c in r] for r in rows]
            out.append(
                "\n".join(
                    [
                        "| " + " | ".join(header) + " |",
                        "|" + "|".join("---" for _ in header) + "|",
                        *("| " + " | ".join(r) + " |" for r in esc),
                    ]
                )
            )
        elif kind == "img":
            out.append(f"![{b[2]}]({b[1].name})")
    return "\n\n".join(out) + "\n"


CSS = """
body{font-family:system-ui,-apple-system,Segoe UI,Roboto,sans-serif;max-width:1100px;
margin:2em auto;padding:0 1em;color:#222;line-height:1.45}
h1{font-size:1.6em;border-bottom:2px solid #333}h2{margin-top:1.6em;border-bottom:1px solid #ccc}
table{border-collapse:collapse;margin:.8em 0;font-size:.85em;display:block;overflow-x:auto}
th,td{border:1px solid #ccc;padding:3px 7px;text-align:left;vertical-align:top}
td.n{text-align:right;white-space:nowrap}th{background:#f0f0f0}
figure{margin:1.2em 0}figure img{max-width:100%;border:1px solid #ddd}
figcaption{font-size:.9em;color:#555}li{margin:.3em 0}
"""


def _td(cell) -> str:
    """A table cell; numbers (and their placeholders) right-aligned, text left and wrapped."""
    text = str(cell)
    try:
        float(text.replace("%", ""))
        numeric = True
    except ValueError:
        numeric = text in ("—", "n/a", "")
    return f'<td class="n">{html.escape(text)}</td>' if numeric else f"<td>{html.escape(text)}</td>"


def render_html(blocks, title: str) -> str:
    """The blocks as one self-contained HTML page titled ``title``; images embedded."""
    out = [
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8">',
        f"<title>{html.escape(title)}</title><style>{CSS}</style></head><body>",
    ]
    for b in blocks:
        kind = b[0]
        if kind in ("h1", "h2", "h3"):
            out.append(f"<{kind}>{html.escape(b[1])}</{kind}>")
        elif kind == "p":
            out.append(f"<p>{html.escape(b[1])}</p>")
        elif kind == "ul":
            out.append("<ul>" + "".join(f"<li>{html.escape(x)}</li>" for x in b[1]) + "</ul>")
        elif kind == "table":
            head = "".join(f"<th>{html.escape(h)}</th>" for h in b[1])
            rows = "".join("<tr>" + "".join(_td(c) for c in r) + "</tr>" for r in b[2])
            out.append(f"<table><thead><tr>{head}</tr></thead><tbody>{rows}</tbody></table>")
        elif kind == "img":
            data = base64.b64encode(Path(b[1]).read_bytes()).decode("ascii")
            out.append(
                f'<figure><img alt="{html.escape(b[2])}" '
                f'src="data:image/png;base64,{data}"><figcaption>'
                f"{html.escape(b[2])}</figcaption></figure>"
            )
    out.append("</body></html>")
    return "\n".join(out)


__all__ = ["fmt", "render_markdown", "render_html", "CSS"]
