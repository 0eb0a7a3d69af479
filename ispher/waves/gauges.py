"""Reading wave-gauge records: crest time and height, celerity, reflected height.

Used by ``tools/validate_solitary.py`` and the tests; plain functions of arrays.
"""
from __future__ import annotations

import numpy as np


def crest(t, eta, *, t_min: float = -np.inf, t_max: float = np.inf) -> tuple[float, float]:
    """``(t_crest, eta_crest)`` of a gauge record: the largest sample in ``[t_min, t_max]``
    refined by the parabola through it and its two neighbours (sub-sample arrival time)."""
    t, eta = np.asarray(t, float), np.asarray(eta, float)
    idx = np.flatnonzero((t >= t_min) & (t <= t_max))
    if idx.size == 0:
        raise ValueError(f"no gauge samples in [{t_min:g}, {t_max:g}] s")
    i = idx[np.nanargmax(eta[idx])]
    if 0 < i < len(t) - 1:
        t3, y3 = t[i - 1:i + 2], eta[i - 1:i + 2]
        a, b, c = np.polyfit(t3 - t[i], y3, 2)
        if a < 0.0:
            s = -b / (2.0 * a)
            if abs(s) <= max(t[i + 1] - t[i], t[i] - t[i - 1]):
                return float(t[i] + s), float(c - b * b / (4.0 * a))
    return float(t[i]), float(eta[i])


def celerity_fit(x, t_crest) -> float:
    """Crest celerity (m/s): the least-squares slope of gauge position over crest arrival time."""
    slope, _ = np.polyfit(np.asarray(t_crest, float), np.asarray(x, float), 1)
    return float(slope)


def reflected_height(t, eta, *, t_incident: float, t_after: float) -> float:
    """Largest elevation at the gauge from ``t_incident + t_after`` on (the incident wave gone)."""
    t, eta = np.asarray(t, float), np.asarray(eta, float)
    sel = t >= t_incident + t_after
    if not sel.any():
        raise ValueError(f"the record ends at {t[-1]:g} s, before t_incident + t_after = "
                         f"{t_incident + t_after:g} s: run longer to see the reflection")
    return float(np.nanmax(eta[sel]))
