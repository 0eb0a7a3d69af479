"""The sweep table (``sweep.csv``, one row per member) and the plot of one metric against a varied key.

Columns: ``member`` (its folder), each varied key (dotted, as given to ``--vary``),
``status`` (``ok`` | ``failed`` | ``pending`` for a member not run yet), ``reason``,
``wall_time_s``, ``<probe>_max`` and ``<probe>_t_at_max`` for each probe, ``E_den_max``,
``E_div_max``. Numbers are written with full precision (``repr``) so that two runs of the
same sweep can be compared value by value.
"""
from __future__ import annotations

import csv
import io
import math
import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from .members import Member, SweepError, format_value

__all__ = ["DIAGNOSTIC_COLUMNS", "probe_columns", "metric_column", "sweep_rows", "write_sweep_csv",
           "read_sweep_csv", "plot_metric", "save_png_atomic", "format_cell"]

DIAGNOSTIC_COLUMNS = ("E_den_max", "E_div_max")
PROBE_STATS = ("max", "t_at_max")


def probe_columns(probe_names: Sequence[str]) -> list[str]:
    return [f"{p}_{stat}" for p in probe_names for stat in PROBE_STATS]


def metric_column(metric: str | None, probe_names: Sequence[str]) -> str:
    """The sweep.csv column of ``--metric``: ``PROBE:max`` / ``PROBE:t_at_max``, or a column name
    (``E_den_max``, ``wall_time_s``); None means the first probe's max."""
    allowed = [f"{p}:{s}" for p in probe_names for s in PROBE_STATS] + [*DIAGNOSTIC_COLUMNS, "wall_time_s"]
    if metric is None:
        if not probe_names:
            return DIAGNOSTIC_COLUMNS[0]
        return f"{probe_names[0]}_max"
    probe, sep, stat = metric.partition(":")
    if sep and probe in probe_names and stat in PROBE_STATS:
        return f"{probe}_{stat}"
    if not sep and metric in allowed:
        return metric
    raise SweepError([f"--metric {metric}: not a metric of this case; allowed: {', '.join(allowed)}"])


def _number(value: Any) -> float | None:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return None
    return float(value)


def sweep_rows(members: Sequence[Member], outcomes: Mapping[str, Any], probe_names: Sequence[str]
               ) -> tuple[list[str], list[dict[str, Any]]]:
    """(columns, rows) of the sweep table; ``outcomes`` maps member names to MemberOutcome."""
    keys = list(members[0].params) if members else []
    columns = ["member", *keys, "status", "reason", "wall_time_s", *probe_columns(probe_names), *DIAGNOSTIC_COLUMNS]
    rows = []
    for m in members:
        outcome = outcomes.get(m.name)
        s = outcome.summary if outcome is not None else {}
        params = {k: "null" if v is None else v for k, v in m.params.items()}  # null is a value, not a gap
        row: dict[str, Any] = {"member": m.name, **params,
                               "status": outcome.status if outcome is not None else "pending",
                               "reason": (outcome.reason or "") if outcome is not None else "",
                               "wall_time_s": _number(s.get("wall_time_s"))}
        probes = s.get("probes") or {}
        for p in probe_names:
            stats = probes.get(p) or {}
            for stat in PROBE_STATS:
                row[f"{p}_{stat}"] = _number(stats.get(stat))
        for d in DIAGNOSTIC_COLUMNS:
            row[d] = _number(s.get(d))
        rows.append(row)
    return columns, rows


def format_cell(value: Any) -> str:
    """A table cell: full-precision floats, blank for None / non-finite, one line for text."""
    if value is None:
        return ""
    if isinstance(value, float):
        return repr(value) if math.isfinite(value) else ""
    if isinstance(value, str):
        return " ".join(value.split())  # one physical line per row
    return format_value(value)


def write_sweep_csv(path: str | os.PathLike, columns: Sequence[str], rows: Sequence[Mapping[str, Any]]) -> None:
    """Write the table atomically (a reader never sees half a file)."""
    from ..io import write_text_atomic

    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(columns)
    for row in rows:
        w.writerow([format_cell(row.get(c)) for c in columns])
    write_text_atomic(path, buf.getvalue(), fsync=False)


def read_sweep_csv(path: str | os.PathLike) -> list[dict[str, str]]:
    """The rows of a sweep.csv as dicts of strings (column -> cell)."""
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def plot_metric(path: str | os.PathLike, rows: Sequence[Mapping[str, Any]], *, x_key: str, metric: str,
                other_keys: Sequence[str] = (), title: str = "") -> Path:
    """PNG of ``metric`` against ``x_key`` over the ok members: one line per combination of the
    other varied keys; failed members are marked with a red x on the axis. Written atomically."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    path = Path(path)
    fig, ax = plt.subplots(figsize=(6.4, 4.2), dpi=110)
    groups: dict[tuple, list[Mapping[str, Any]]] = {}
    for row in rows:
        groups.setdefault(tuple(row.get(k) for k in other_keys), []).append(row)
    numeric_x = all(_number(r.get(x_key)) is not None for r in rows)
    labels = list(dict.fromkeys(format_cell(r.get(x_key)) for r in rows))
    xpos = (lambda r: float(r[x_key])) if numeric_x else (lambda r: labels.index(format_cell(r.get(x_key))))
    failed_x = []
    for combo, members in groups.items():
        ok = [r for r in members if r.get("status") == "ok" and _number(r.get(metric)) is not None]
        failed_x += [xpos(r) for r in members if r.get("status") == "failed"]
        ok.sort(key=xpos)
        label = ", ".join(f"{k} = {format_cell(v)}" for k, v in zip(other_keys, combo)) or None
        if ok:
            ax.plot([xpos(r) for r in ok], [float(r[metric]) for r in ok], "o-", label=label)
    if failed_x:
        ax.plot(failed_x, [0.0] * len(failed_x), "rx", transform=ax.get_xaxis_transform(), clip_on=False,
                markersize=9, label="failed")
    if not numeric_x:
        ax.set_xticks(range(len(labels)), labels)
    ax.set_xlabel(x_key)
    ax.set_ylabel(metric)
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    if len(groups) > 1 or failed_x:
        ax.legend(fontsize=8)
    fig.tight_layout()
    return save_png_atomic(fig, path)


def save_png_atomic(fig, path: str | os.PathLike) -> Path:
    """Save a matplotlib figure as PNG via a temporary file and a rename, then close it."""
    import matplotlib.pyplot as plt

    path = Path(path)
    tmp = path.with_name(f".{path.name}.tmp")
    fig.savefig(tmp, format="png")
    plt.close(fig)
    os.replace(tmp, path)
    return path
