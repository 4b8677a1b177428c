"""Griffe extension of the drill-env site (``extensions:`` of mkdocstrings in mkdocs.yml).

The docstrings are written to be read as text (``help()``); two of their habits are turned into
what mkdocstrings renders well: a ``Parameters`` block of ``name: description`` lines under a rule
of dashes becomes a Google-style ``Args:`` section (a table of parameters on the page), and the
reStructuredText ``text::`` that introduces an indented example becomes ``text:``, and a
reStructuredText simple table (columns under rules of ``=``) becomes a Markdown table.
"""

from __future__ import annotations

import re

import griffe

_PARAMS = re.compile(r"^Parameters\n-{3,}\n((?:.+\n?)+)", re.M)
_LITERAL = re.compile(r"(\S)::\n(\n(?: {4}|\t))")
_RULE = re.compile(r"^=+(?: +=+)+ *$")


def _cells(line: str, starts: list[int]) -> list[str]:
    ends = [*starts[1:], None]
    return [line[a:b].strip() for a, b in zip(starts, ends)]


def _rst_tables(text: str) -> str:
    """Simple tables: a rule, a header row, a rule, rows (a row whose first cell is empty continues
    the one above), a rule."""
    lines = text.split("\n")
    out: list[str] = []
    i = 0
    while i < len(lines):
        if not (_RULE.match(lines[i]) and i + 2 < len(lines) and _RULE.match(lines[i + 2])):
            out.append(lines[i])
            i += 1
            continue
        starts = [m.start() for m in re.finditer(r"=+", lines[i])]

        rows = [_cells(lines[i + 1], starts)]
        j = i + 3
        body: list[list[str]] = []
        while j < len(lines) and not _RULE.match(lines[j]):
            if lines[j].strip():
                c = _cells(lines[j], starts)
                if body and not c[0]:
                    body[-1] = [f"{a} {b}".strip() for a, b in zip(body[-1], c)]
                else:
                    body.append(c)
            j += 1
        rows += body
        out.append("| " + " | ".join(rows[0]) + " |")
        out.append("|" + "---|" * len(starts))
        out += ["| " + " | ".join(r) + " |" for r in rows[1:]]
        i = j + 1
    return "\n".join(out)


def _google(match: re.Match) -> str:
    lines = match.group(1).rstrip("\n").split("\n")
    out = ["Args:"]
    for line in lines:
        out.append(("    " if re.match(r"^\w+\s*:", line) else "        ") + line.strip())
    return "\n".join(out) + "\n"


class DocstringText(griffe.Extension):
    def on_object(self, *, obj, loader, **kwargs) -> None:
        doc = obj.docstring
        if doc is None or not doc.value:
            return
        text = _PARAMS.sub(_google, doc.value)
        text = _LITERAL.sub(r"\1:\n\2", text)
        if "==" in text:
            text = _rst_tables(text)
        if text != doc.value:
            doc.value = text
