"""The self-contained HTML report of a simulation: figures embedded, no external files."""

from __future__ import annotations

import base64
import html
import io
from pathlib import Path

from activecab import __version__
from activecab.report.figures import plt
from activecab.outputs import write_text

__all__ = ["figure_html", "table_html", "list_html", "write_report"]


def figure_html(fig, caption: str) -> str:
    """A figure as an embedded PNG with its caption (the figure is closed).

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    caption : str
    """
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110)
    plt.close(fig)
    data = base64.b64encode(buf.getvalue()).decode("ascii")
    return (f'<figure><img alt="{html.escape(caption)}" src="data:image/png;base64,{data}">'
            f"<figcaption>{html.escape(caption)}</figcaption></figure>")


def table_html(header: list[str], rows: list[list], caption: str = "") -> str:
    """An HTML table, scrolled sideways inside the page when it is wider than the page.

    Parameters
    ----------
    header : list of str
    rows : list of list
        Cells, formatted by ``str``.
    caption : str
    """
    head = "".join(f"<th>{html.escape(str(h))}</th>" for h in header)
    body = "".join("<tr>" + "".join(f"<td>{html.escape(str(c))}</td>" for c in row) + "</tr>"
                   for row in rows)
    cap = f"<caption>{html.escape(caption)}</caption>" if caption else ""
    return (f"<div class='wide'><table>{cap}<thead><tr>{head}</tr></thead><tbody>{body}"
            "</tbody></table></div>")


def list_html(items: list[str]) -> str:
    """An HTML bullet list of plain-text items (escaped).

    Parameters
    ----------
    items : list of str
    """
    return "<ul>" + "".join(f"<li>{html.escape(str(i))}</li>" for i in items) + "</ul>"


_STYLE = """
body{font-family:system-ui,sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#222}
h1{font-size:1.5em}h2{font-size:1.2em;margin-top:2em;border-bottom:1px solid #ddd}
table{border-collapse:collapse;margin:1em 0;font-size:.9em}
.wide{max-width:100%;overflow-x:auto}
td,th{border:1px solid #ccc;padding:.25em .6em;text-align:right}th{background:#f3f3f3}
td:first-child,th:first-child{text-align:left}caption{text-align:left;font-weight:600}
figure{margin:1.5em 0}img{max-width:100%}figcaption{font-size:.85em;color:#555}
.prov{font-size:.85em;color:#444;background:#f8f8f8;padding:.6em;border-left:3px solid #aaa}
"""


def write_report(path: str | Path, title: str, provenance: dict, sections: list[tuple[str, str]]
                 ) -> Path:
    """Write the report: a title, the provenance, then (heading, HTML) sections.

    Parameters
    ----------
    path : str or Path
    title : str
    provenance : dict
        Shown as a list under the title.
    sections : list of (str, str)
        Headings and their HTML bodies.
    """
    prov = "".join(f"<li><b>{html.escape(str(k))}</b>: {html.escape(str(v))}</li>"
                   for k, v in provenance.items())
    body = "".join(f"<h2>{html.escape(h)}</h2>{b}" for h, b in sections)
    text = (f"<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'>"
            f"<title>{html.escape(title)}</title><style>{_STYLE}</style></head><body>"
            f"<h1>{html.escape(title)}</h1><div class='prov'><ul>{prov}</ul></div>{body}"
            f"<p class='prov'>activecab {__version__}</p></body></html>\n")
    return write_text(path, text)
