"""The generated part of a docs page: the text between two marker lines, written by a bench
script (bench/kernel_table.py, bench/accuracy.py) without touching the rest of the page."""

from __future__ import annotations

from pathlib import Path


def write_block(path: Path, text: str, begin: str, end: str) -> None:
    """Replace the text between the markers ``begin`` and ``end`` of ``path`` by ``text``
    (the markers and text appended when the page has none; the page made when missing)."""
    old = path.read_text() if path.exists() else ""
    block = f"{begin}\n\n{text}\n\n{end}"
    if begin in old and end in old:
        head, rest = old.split(begin, 1)
        new = head + block + rest.split(end, 1)[1]
    else:
        new = old + ("\n" if old else "") + block + "\n"
    path.write_text(new)
