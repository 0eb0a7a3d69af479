"""The study table (``study.csv``) and plot (``study.png``: error against wall time, Pareto front marked).

Columns of study.csv: ``member`` (its folder), each varied key (dotted), ``status``
(``ok`` | ``failed``), ``reason`` (why it failed), ``wall_time_s``, ``n_steps``, the
columns of the reference form (:func:`ispher.study.reference.error_columns`, ``error``
last), ``pareto`` (1 on the front, 0 off it, blank without an error) and ``note`` (why an
ok member has no error, or ``reference member``). Numbers are written in full precision.
"""
from __future__ import annotations

import os
import textwrap
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from ..sweep.table import format_cell, save_png_atomic, write_sweep_csv

__all__ = ["study_columns", "write_study_csv", "plot_study", "member_label", "SHORT_KEYS"]

#: how the plot labels the usual refinement keys
SHORT_KEYS = {"particles.spacing": "D0", "time.cfl": "C", "ppe.tol": "tol", "time.dt_max": "dt_max",
              "ppe.alpha": "α"}


def study_columns(keys: Sequence[str], error_columns: Sequence[str]) -> list[str]:
    return ["member", *keys, "status", "reason", "wall_time_s", "n_steps", *error_columns, "pareto", "note"]


def write_study_csv(path: str | os.PathLike, columns: Sequence[str], rows: Sequence[Mapping[str, Any]]) -> Path:
    write_sweep_csv(path, columns, rows)  # the sweep's writer: atomic, full precision, one line per row
    return Path(path)


def member_label(row: Mapping[str, Any], keys: Sequence[str]) -> str:
    """``D0=0.01 C=0.1`` from a row's varied keys."""
    return " ".join(f"{SHORT_KEYS.get(k, k.rsplit('.', 1)[-1])}={format_cell(row.get(k))}" for k in keys)


def plot_study(path: str | os.PathLike, rows: Sequence[Mapping[str, Any]], *, keys: Sequence[str],
               error_label: str, title: str = "") -> Path:
    """Log-log PNG of ``error`` against ``wall_time_s`` of the members with an error above 0 (those
    with error 0 are listed); each point labelled; the Pareto front joined by a line and listed in a
    box; failed members listed. Written atomically."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    measured = [r for r in rows if r.get("error") is not None and r.get("error") > 0 and r.get("wall_time_s")]
    exact = [r for r in rows if r.get("error") == 0]  # no place on a log axis: listed instead
    front = sorted((r for r in rows if r.get("pareto") == 1), key=lambda r: r["wall_time_s"])
    drawn_front = [r for r in front if r in measured]
    others = [r for r in measured if r.get("pareto") != 1]
    failed = [r for r in rows if r.get("status") != "ok"]
    fig, ax = plt.subplots(figsize=(8.4, 5.2), dpi=110)
    if others:
        ax.plot([r["wall_time_s"] for r in others], [r["error"] for r in others], "o", color="0.55",
                label="dominated")
    if drawn_front:
        ax.plot([r["wall_time_s"] for r in drawn_front], [r["error"] for r in drawn_front], "o-", color="C3",
                markersize=8, label="Pareto front")
    for r in measured:
        ax.annotate(member_label(r, keys), (r["wall_time_s"], r["error"]), textcoords="offset points",
                    xytext=(4, 4), fontsize=7)
    if measured:
        from matplotlib.ticker import FuncFormatter

        ax.set_xscale("log")
        ax.set_yscale("log")
        plain = FuncFormatter(lambda v, _pos: f"{v:g}")
        sparse = FuncFormatter(lambda v, _pos: f"{v:g}" if f"{v:e}"[0] in "25" else "")  # 2 and 5 of a decade
        for axis in (ax.xaxis, ax.yaxis):
            axis.set_major_formatter(plain)
            axis.set_minor_formatter(sparse)
        ax.margins(0.12)
    else:
        ax.text(0.5, 0.5, "no member has an error value", transform=ax.transAxes, ha="center")
    lines = ["Pareto front (fastest first):"] + [f"  {member_label(r, keys)}" for r in front]
    if exact:
        lines += ["error 0 (not drawn):"] + [f"  {member_label(r, keys)}" for r in exact]
    if failed:
        lines += ["failed:"] + [f"  {member_label(r, keys)}" for r in failed]
    ax.text(1.03, 1.0, "\n".join(lines), transform=ax.transAxes, va="top", fontsize=7, family="monospace")
    ax.set_xlabel("wall time (s)")
    ax.set_ylabel(error_label)
    ax.set_title(textwrap.fill(title, 80), fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    if measured:
        ax.legend(fontsize=8, loc="best")
    fig.tight_layout()  # makes room for the list right of the axes
    return save_png_atomic(fig, path)
