"""Plain HTML of symblade's markdown reports: the subset they are written in (headings,
paragraphs, pipe tables, images on their own line, fenced code, `code`, *emphasis* and
**strong**), with no dependency; figures stay files beside the page, linked as in the markdown."""
from __future__ import annotations

import html
import re

STYLE = ("body{font-family:sans-serif;max-width:60em;margin:2em auto;line-height:1.4}"
         "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #bbb;"
         "padding:.2em .5em}td.number{text-align:right}img{max-width:100%}"
         "pre{background:#f4f4f4;padding:.5em;overflow-x:auto}")
IMAGE = re.compile(r"!\[([^\]]*)\]\(([^)]+)\)$")


def _inline(text: str) -> str:
    """Escaped text with `code`, **strong** and *emphasis*."""
    parts = re.split(r"(`[^`]*`)", text)
    out = []
    for part in parts:
        if part.startswith("`") and part.endswith("`") and len(part) > 1:
            out.append(f"<code>{html.escape(part[1:-1])}</code>")
            continue
        part = html.escape(part, quote=False)
        part = re.sub(r"\*\*([^*]+)\*\*", r"<strong>\1</strong>", part)
        out.append(re.sub(r"(?<![\w*])\*([^*\s][^*]*)\*(?![\w*])", r"<em>\1</em>", part))
    return "".join(out)


def _cells(row: str) -> list:
    return [cell.strip() for cell in row.strip().strip("|").split("|")]


def _table(rows: list) -> list:
    """A pipe table (header, alignment row, body) as HTML lines; right-aligned columns as in
    the alignment row (---:)."""
    header, alignment, body = _cells(rows[0]), _cells(rows[1]), rows[2:]
    right = [a.endswith(":") and not a.startswith(":") for a in alignment]
    lines = ["<table>", "<tr>" + "".join(f"<th>{_inline(c)}</th>" for c in header) + "</tr>"]
    for row in body:
        lines.append("<tr>" + "".join(
            f"<td class=\"number\">{_inline(c)}</td>" if k < len(right) and right[k]
            else f"<td>{_inline(c)}</td>" for k, c in enumerate(_cells(row))) + "</tr>")
    return lines + ["</table>"]


def markdown_html(markdown: str, title: str) -> str:
    """A standalone HTML page of ``markdown`` (the subset in the module docstring)."""
    body, paragraph, lines = [], [], markdown.splitlines()

    def flush():
        if paragraph:
            body.append(f"<p>{_inline(' '.join(paragraph))}</p>")
            paragraph.clear()

    k = 0
    while k < len(lines):
        line = lines[k]
        stripped = line.strip()
        if stripped.startswith("```"):
            flush()
            end = next((j for j in range(k + 1, len(lines)) if lines[j].strip().startswith("```")),
                       len(lines))
            body.append("<pre>" + html.escape("\n".join(lines[k + 1:end])) + "</pre>")
            k = end + 1
            continue
        if stripped.startswith("|") and k + 1 < len(lines) and \
                re.fullmatch(r"\|?(\s*:?-+:?\s*\|)+\s*:?-*:?\s*", lines[k + 1].strip()):
            flush()
            end = k
            while end < len(lines) and lines[end].strip().startswith("|"):
                end += 1
            body.extend(_table(lines[k:end]))
            k = end
            continue
        heading = re.match(r"(#{1,6})\s+(.*)", stripped)
        image = IMAGE.match(stripped)
        if heading:
            flush()
            level = len(heading.group(1))
            body.append(f"<h{level}>{_inline(heading.group(2))}</h{level}>")
        elif image:
            flush()
            alt, source = (html.escape(v) for v in image.groups())
            body.append(f"<figure><img src=\"{source}\" alt=\"{alt}\">"
                        f"<figcaption>{alt}</figcaption></figure>")
        elif not stripped:
            flush()
        else:
            paragraph.append(stripped)
        k += 1
    flush()
    return ("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
            f"<title>{html.escape(title)}</title>\n<style>{STYLE}</style>\n</head>\n<body>\n"
            + "\n".join(body) + "\n</body>\n</html>\n")
