"""Griffe extension of the drill-env site (``extensions:`` of mkdocstrings in mkdocs.yml).

The docstrings are written to be read as text (``help()``); two of their habits are turned into
what mkdocstrings renders well: a ``Parameters`` block of ``name: description`` lines under a rule
of dashes becomes a Google-style ``Args:`` section (a table of parameters on the page), and the
reStructuredText ``text::`` that introduces an indented example becomes ``text:``.
"""

from __future__ import annotations

import re

import griffe

_PARAMS = re.compile(r"^Parameters\n-{3,}\n((?:.+\n?)+)", re.M)
_LITERAL = re.compile(r"(\S)::\n(\n(?: {4}|\t))")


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
        if text != doc.value:
            doc.value = text
