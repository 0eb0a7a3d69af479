"""Helpers of the tools that write generated markdown into docs/: tables and marked sections.

A generated section stands between ``<!-- NAME:begin -->`` and ``<!-- NAME:end -->``;
rewriting it keeps the hand-written text around it.
"""
from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path


def markdown_table(head: Sequence[str], rows: Sequence[Sequence[object]]) -> str:
    lines = ["| " + " | ".join(head) + " |", "|" + " --- |" * len(head)]
    lines += ["| " + " | ".join(str(c).replace("|", "/") for c in row) + " |" for row in rows]
    return "\n".join(lines)


def replace_section(doc: Path, name: str, generated: str, *, title: str) -> None:
    """Put ``generated`` between the NAME markers of ``doc`` (a new doc: the title and the markers;
    a doc without them: the markers appended)."""
    begin, end = f"<!-- {name}:begin -->", f"<!-- {name}:end -->"
    text = doc.read_text() if doc.exists() else f"{title}\n"
    if begin not in text or end not in text:
        text = f"{text.rstrip()}\n\n{begin}\n{end}\n"
    head, _, rest = text.partition(begin)
    doc.write_text(f"{head}{begin}\n{generated.rstrip()}\n{end}{rest.partition(end)[2]}")
