"""``probes.csv``: first column ``t`` (s), then one column per probe, then extras.

Every row is formatted completely and handed to the OS in one ``write`` call on
an unbuffered file, so a killed run leaves whole rows only (the page cache keeps
them even without fsync).  Numbers are written with ``repr`` (shortest string
that round-trips a float64); NaN is written as ``nan``, which numpy and pandas
both read back as NaN.
"""
from __future__ import annotations

import math
import os
from pathlib import Path
from typing import Sequence

import numpy as np

from .atomic import write_text_atomic

__all__ = ["ProbeCsvWriter", "read_probes_csv"]


def _fmt(v: float) -> str:
    f = float(v)
    return "nan" if math.isnan(f) else repr(f)


def _complete_lines(text: str) -> list[str]:
    """Lines of ``text``, without a last line cut short (no trailing newline)."""
    lines = text.split("\n")
    lines.pop()  # "" after the final newline, or a partial row
    return [ln.rstrip("\r") for ln in lines]


def _parse_row(line: str, ncol: int) -> list[float] | None:
    fields = line.split(",")
    if len(fields) != ncol:
        return None
    try:
        return [float(x) for x in fields]
    except ValueError:
        return None


class ProbeCsvWriter:
    """Append-only CSV of probe time series.

    ``resume_from=None`` starts a new file (an existing one is overwritten).
    ``resume_from=t`` reopens an existing file with the same header, keeps the rows
    with time ``<= t`` and appends after them; rows with ``t > t_resume`` and any
    damaged tail are dropped.  A header that differs raises ``ValueError``.
    """

    def __init__(
        self,
        path: str | os.PathLike,
        names: Sequence[str],
        extra_columns: Sequence[str] = (),
        *,
        resume_from: float | None = None,
        fsync: bool = False,
    ) -> None:
        self.path = Path(path)
        self.columns = ["t", *names, *extra_columns]
        bad = [c for c in self.columns if not c or any(ch in c for ch in ',\n\r"')]
        if bad:
            raise ValueError(f"{self.path}: column names must be non-empty without , \" or newlines: {bad}")
        dup = sorted({c for c in self.columns if self.columns.count(c) > 1})
        if dup:
            raise ValueError(f"{self.path}: duplicate column names {dup} ('t' is reserved for time)")
        self.fsync = fsync
        self._header = ",".join(self.columns)
        self.path.parent.mkdir(parents=True, exist_ok=True)

        if resume_from is not None and self.path.exists():
            self._truncate(float(resume_from))
        else:
            write_text_atomic(self.path, self._header + "\n")
        self._fh = open(self.path, "ab", buffering=0)

    def write_row(self, t: float, values: Sequence[float]) -> None:
        """Append ``t, *values`` (one value per probe and extra column)."""
        values = list(values)
        if len(values) != len(self.columns) - 1:
            raise ValueError(
                f"{self.path}: got {len(values)} values, expected {len(self.columns) - 1} "
                f"({', '.join(self.columns[1:])})"
            )
        line = (",".join(_fmt(v) for v in [t, *values]) + "\n").encode("ascii")
        view = memoryview(line)
        while view:  # a regular-file write is whole in practice; loop covers the rest
            view = view[self._fh.write(view):]
        if self.fsync:
            os.fsync(self._fh.fileno())

    def flush(self) -> None:
        os.fsync(self._fh.fileno())

    def close(self) -> None:
        if not self._fh.closed:
            self._fh.close()

    def __enter__(self) -> "ProbeCsvWriter":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def _truncate(self, t_resume: float) -> None:
        lines = _complete_lines(self.path.read_text(encoding="ascii", errors="replace"))
        if not lines or lines[0] != self._header:
            found = lines[0] if lines else "<empty file>"
            raise ValueError(
                f"{self.path}: cannot resume, header is {found!r} but this run writes {self._header!r}"
            )
        kept = [self._header]
        for line in lines[1:]:
            row = _parse_row(line, len(self.columns))
            if row is None or not row[0] <= t_resume:
                break
            kept.append(line)
        write_text_atomic(self.path, "\n".join(kept) + "\n")


def read_probes_csv(path: str | os.PathLike) -> dict[str, np.ndarray]:
    """Columns of a probes CSV as float64 arrays, keyed by header name.

    Tolerates a damaged tail (a last line without newline or with the wrong
    number of fields is ignored); a damaged row in the middle raises ``ValueError``.
    Leading lines starting with ``#`` are skipped: a reference CSV states its source and
    conversion there (ispher's own probes.csv has none).
    """
    path = Path(path)
    text = path.read_text(encoding="ascii", errors="replace")
    lines = _complete_lines(text if text.endswith("\n") or "\n" in text else text + "\n")
    while lines and lines[0].startswith("#"):
        lines.pop(0)
    if not lines:
        raise ValueError(f"{path}: empty file, expected a header starting with 't'")
    header = lines[0].split(",")
    rows: list[list[float]] = []
    body = lines[1:]
    for i, line in enumerate(body):
        row = _parse_row(line, len(header))
        if row is None:
            if i == len(body) - 1:
                break
            raise ValueError(f"{path}: line {i + 2} is malformed: {line!r}")
        rows.append(row)
    data = np.array(rows, dtype=np.float64).reshape(len(rows), len(header))
    return {name: data[:, j].copy() for j, name in enumerate(header)}
