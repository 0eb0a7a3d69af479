"""``summary.json``: the one-file answer to "how did the run go?" (DESIGN.md contract).

Keys: ``status`` ("ok" | "failed"), ``reason`` (only when failed), ``n_fluid``,
``n_boundary``, ``n_steps``, ``t_end``, ``wall_time_s``,
``probes: {NAME: {max, t_at_max, min}}``, the diagnostics maxima at top level
(``E_den_max``, ``E_div_max``, ...), ``wall_crossings``, ``timing`` (s per phase),
then any ``extra`` keys.  Non-finite numbers become ``null``: the file is strict
JSON, and a failed run (which is when NaNs appear) still produces a summary.
"""
from __future__ import annotations

import os
from typing import Any, Mapping

import numpy as np

from .atomic import json_safe, write_json_atomic

__all__ = ["build_summary", "probe_stats", "write_summary", "CONTRACT_KEYS"]

CONTRACT_KEYS = (
    "status",
    "reason",
    "n_fluid",
    "n_boundary",
    "n_steps",
    "t_end",
    "wall_time_s",
    "probes",
    "wall_crossings",
    "timing",
)


def probe_stats(t: np.ndarray, values: np.ndarray) -> dict[str, float | None]:
    """``{max, t_at_max, min}`` ignoring NaN samples; all ``None`` if none is finite.

    +inf is a legitimate maximum here only in the sense of "it blew up"; it is kept
    as the max and turned into ``null`` by the JSON writer like NaN.
    """
    t = np.asarray(t, dtype=np.float64).ravel()
    v = np.asarray(values, dtype=np.float64).ravel()
    ok = ~np.isnan(v)
    if not ok.any():
        return {"max": None, "t_at_max": None, "min": None}
    vi = np.where(ok, v, -np.inf)
    i = int(np.argmax(vi))  # first occurrence of the maximum
    return {"max": float(v[i]), "t_at_max": float(t[i]), "min": float(np.min(v[ok]))}


def build_summary(
    *,
    status: str,
    reason: str | None = None,
    n_fluid: int,
    n_boundary: int,
    n_steps: int,
    t_end: float,
    wall_time_s: float,
    probes: Mapping[str, np.ndarray],
    diagnostics: Mapping[str, float],
    wall_crossings: int,
    timing: Mapping[str, float],
    extra: Mapping[str, Any] | None = None,
) -> dict[str, Any]:
    """Assemble the summary dict (JSON-safe: plain types, NaN/inf -> ``None``).

    ``probes`` holds the sampled time series including key ``"t"``.  A status other
    than "ok"/"failed", a reason on an "ok" run, probe series whose lengths differ
    from ``t``, or diagnostics/extra keys that shadow contract keys raise
    ``ValueError``.  A failed run without a reason gets ``"no reason given"``: the
    failure path must still produce a summary.
    """
    if status not in ("ok", "failed"):
        raise ValueError(f"summary status must be 'ok' or 'failed', got {status!r}")
    if status == "ok" and reason is not None:
        raise ValueError(f"summary: reason {reason!r} given for a run with status 'ok'")

    stats: dict[str, Any] = {}
    if probes:
        if "t" not in probes:
            raise ValueError(f"summary: probes need a time series 't'; got keys {sorted(probes)}")
        t = np.asarray(probes["t"], dtype=np.float64).ravel()
        for name, series in probes.items():
            if name == "t":
                continue
            v = np.asarray(series, dtype=np.float64).ravel()
            if v.shape != t.shape:
                raise ValueError(
                    f"summary: probe {name!r} has {v.size} samples but 't' has {t.size}"
                )
            stats[name] = probe_stats(t, v)

    out: dict[str, Any] = {"status": status}
    if status == "failed":
        out["reason"] = str(reason) if reason is not None else "no reason given"
    out.update(
        n_fluid=int(n_fluid),
        n_boundary=int(n_boundary),
        n_steps=int(n_steps),
        t_end=t_end,
        wall_time_s=wall_time_s,
        probes=stats,
    )
    _merge(out, diagnostics, "diagnostics")
    out["wall_crossings"] = int(wall_crossings)
    out["timing"] = dict(timing)
    _merge(out, extra or {}, "extra")
    return json_safe(out)


def _merge(out: dict[str, Any], mapping: Mapping[str, Any], source: str) -> None:
    clash = sorted(set(mapping) & (set(out) | set(CONTRACT_KEYS)))
    if clash:
        raise ValueError(f"summary: {source} keys {clash} collide with keys already in the summary")
    out.update(mapping)


def write_summary(path: str | os.PathLike, summary: Mapping[str, Any]) -> None:
    """Write ``summary`` to ``path`` as strict JSON (indent 2), atomically."""
    write_json_atomic(path, summary, indent=2)
