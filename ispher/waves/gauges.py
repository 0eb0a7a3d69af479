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


def arrival_time(t, eta, *, t_min: float = -np.inf, t_max: float = np.inf) -> float:
    """Arrival time of a pulse at a gauge: the centroid in time of the record's part above half the
    crest height (:func:`crest`), over the contiguous stretch around the crest.

    A coarse solitary wave's crest is flat and "breathes" (D0 = d/10: heights -2 .. +30 % of A from
    gauge to gauge), so the time of its largest sample jumps by up to 0.08 s; the half-height
    centroid uses the whole top of the pulse. For a symmetric pulse both are the crest time. The
    record must hold the pulse's whole upper half (else the centroid is early)."""
    t, eta = np.asarray(t, float), np.asarray(eta, float)
    tc, hc = crest(t, eta, t_min=t_min, t_max=t_max)
    i = int(np.argmin(np.abs(t - tc)))
    above = eta > 0.5 * hc
    lo = i
    while lo > 0 and above[lo - 1]:
        lo -= 1
    hi = i
    while hi < len(t) - 1 and above[hi + 1]:
        hi += 1
    if lo == 0 or hi == len(t) - 1:
        raise ValueError(f"the pulse's upper half at t = {tc:.3f} s runs past the record "
                         f"({t[0]:g} .. {t[-1]:g} s): run longer")
    w = eta[lo:hi + 1] - 0.5 * hc
    ts = t[lo:hi + 1]
    return float(np.trapezoid(w * ts, ts) / np.trapezoid(w, ts))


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


def reflected_crest(t, eta, *, t_incident: float, t_after: float, window: float) -> tuple[float, float]:
    """``(height, time)`` of the largest crest above the slowly varying level, after the
    incident wave: from ``t_incident + t_after`` on, the record minus its centred running
    mean over ``window`` seconds (edges padded with the end values).

    In a closed tank a solitary wave's volume M per unit width cannot leave: once absorbed
    the level rises towards M / L_tank everywhere, and that mass returns from an absorbing
    zone as a long, low rise. This separates the reflected wave (a crest) from that rise;
    a crest as long as the window loses about a third of its height to the mean, so take
    the window at least twice the incident wave's duration."""
    t, eta = np.asarray(t, float), np.asarray(eta, float)
    sel = t >= t_incident + t_after
    if not sel.any():
        raise ValueError(f"the record ends at {t[-1]:g} s, before t_incident + t_after = "
                         f"{t_incident + t_after:g} s: run longer to see the reflection")
    ts, es = t[sel], eta[sel]
    # running mean on the record's own (variable) sampling: trapezoid integral of eta
    cum = np.concatenate([[0.0], np.cumsum(0.5 * (es[1:] + es[:-1]) * np.diff(ts))])
    lo = np.clip(ts - 0.5 * window, ts[0], ts[-1])
    hi = np.clip(ts + 0.5 * window, ts[0], ts[-1])
    integral = np.interp(hi, ts, cum) - np.interp(lo, ts, cum)
    # pad with the end values where the window runs past the record
    integral += es[0] * (lo - (ts - 0.5 * window)) + es[-1] * ((ts + 0.5 * window) - hi)
    hp = es - integral / window
    i = int(np.nanargmax(hp))
    return float(hp[i]), float(ts[i])


def smooth(t, eta, *, sigma: float, dt: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """The record resampled uniformly (step ``dt``, default sigma/20) and smoothed by a
    Gaussian of standard deviation ``sigma`` seconds (ends padded with the end values).

    After a solitary wave of the stacked start has passed, a gauge at D0 = d/10 records
    oscillations of about +-D0/3 at periods near 0.5 s with nothing reflected at all
    (trailing waves of the start and the surface's particle noise); a Gaussian of sigma = 0.5/(kc) keeps 83 % of a solitary wave's
    crest and 19 % of a 0.5 s oscillation. Apply it to the incident and the reflected wave
    alike, and compare heights of smoothed records only."""
    t, eta = np.asarray(t, float), np.asarray(eta, float)
    dt = dt or sigma / 20.0
    tt = np.arange(t[0], t[-1] + 0.5 * dt, dt)
    ee = np.interp(tt, t, eta)
    half = int(np.ceil(4.0 * sigma / dt))
    ker = np.exp(-0.5 * (np.arange(-half, half + 1) * dt / sigma) ** 2)
    ker /= ker.sum()
    return tt, np.convolve(np.pad(ee, (half, half), mode="edge"), ker, mode="valid")
