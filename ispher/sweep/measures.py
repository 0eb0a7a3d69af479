"""Error measures of a run's probe series against a reference: the pieces calibrate and study share.

- :func:`read_series`: a reference time series (t, value) from a CSV file;
- :func:`series_rms`: RMS difference of a run's series against reference samples, the run
  interpolated (linearly) onto the reference times that lie inside the run's span;
- :func:`peak_in_window`: a series' maximum and its time, optionally inside a window;
- :func:`running_mean`: a centred running mean over a time width (a transducer's finite response).

All take plain arrays; none runs anything.
"""
from __future__ import annotations

import csv
import io
from pathlib import Path

import numpy as np

from .members import SweepError

__all__ = ["read_series", "series_rms", "peak_in_window", "in_window", "running_mean"]


def read_series(path: Path, probe: str, label: str) -> tuple[np.ndarray, np.ndarray]:
    """(t, value) from a CSV with a header: column ``t`` (or the first) and ``probe`` (or the second).

    ``label`` starts every problem line (e.g. ``--target A:csv=exp.csv``).
    """
    try:
        text = Path(path).read_text()
    except OSError as err:
        raise SweepError([f"{label}: cannot read {path}: {err.strerror or err}"]) from None
    rows = list(csv.reader(io.StringIO(text)))
    if len(rows) < 3:
        raise SweepError([f"{label}: {path} needs a header line and at least two rows of t, value"])
    header = [h.strip() for h in rows[0]]
    ti = header.index("t") if "t" in header else 0
    vi = header.index(probe) if probe in header else (1 if len(header) > 1 else None)
    if vi is None or vi == ti:
        raise SweepError([f"{label}: {path} has no column for probe {probe!r} (header: {', '.join(header)})"])
    try:
        data = np.array([[float(r[ti]), float(r[vi])] for r in rows[1:] if r], dtype=float)
    except (ValueError, IndexError):
        raise SweepError([f"{label}: {path}: every row after the header must hold numbers in columns "
                          f"{header[ti]!r} and {header[vi]!r}"]) from None
    if not np.all(np.isfinite(data)) or np.any(np.diff(data[:, 0]) <= 0):
        raise SweepError([f"{label}: {path}: the times must be finite and increasing"])
    return data[:, 0], data[:, 1]


def in_window(t: np.ndarray, window: tuple[float, float] | None) -> np.ndarray:
    """Boolean mask of the times inside the closed window (all True without one)."""
    t = np.asarray(t, float)
    if window is None:
        return np.ones(t.shape, bool)
    return (t >= window[0]) & (t <= window[1])


def series_rms(t: np.ndarray, values: np.ndarray, ref_t: np.ndarray, ref_values: np.ndarray, *,
               window: tuple[float, float] | None = None) -> tuple[float, int] | None:
    """(RMS of run - reference, number of reference samples compared), or None below two samples.

    The reference samples compared are those inside the run's span ``[t[0], t[-1]]`` and
    inside ``window``; the run's series is interpolated linearly onto their times.
    """
    t, values = np.asarray(t, float), np.asarray(values, float)
    ref_t, ref_values = np.asarray(ref_t, float), np.asarray(ref_values, float)
    if len(t) < 2:
        return None
    use = (ref_t >= t[0]) & (ref_t <= t[-1]) & in_window(ref_t, window)
    n = int(use.sum())
    if n < 2:
        return None
    diff = np.interp(ref_t[use], t, values) - ref_values[use]
    return float(np.sqrt(np.mean(diff ** 2))), n


def peak_in_window(t: np.ndarray, values: np.ndarray, *, window: tuple[float, float] | None = None
                   ) -> tuple[float, float] | None:
    """(max value, its time) of the samples inside ``window`` (the first sample of a tie), or None."""
    t, values = np.asarray(t, float), np.asarray(values, float)
    use = np.flatnonzero(in_window(t, window) & np.isfinite(values))
    if use.size == 0:
        return None
    k = use[np.argmax(values[use])]
    return float(values[k]), float(t[k])


def _integral_to(t: np.ndarray, values: np.ndarray, cum: np.ndarray, s: np.ndarray) -> np.ndarray:
    """The integral of the piecewise-linear series from t[0] to each time s (t[0] <= s <= t[-1])."""
    j = np.clip(np.searchsorted(t, s, side="right") - 1, 0, len(t) - 2)
    vs = np.interp(s, t, values)
    return cum[j] + (s - t[j]) * (values[j] + vs) / 2


def running_mean(t: np.ndarray, values: np.ndarray, width: float) -> np.ndarray:
    """At each sample, the mean of the series over ``[t - width/2, t + width/2]`` (clipped to the
    series' span), the series taken as piecewise linear between its samples (exact for it, so
    uneven time steps weigh correctly). A one-step spike of height H over steps of dt comes out
    at about H dt / width."""
    t, values = np.asarray(t, float), np.asarray(values, float)
    if not width > 0:
        raise ValueError(f"the running-mean width must be > 0 s, got {width!r}")
    if len(t) < 2:
        return values.copy()
    cum = np.concatenate([[0.0], np.cumsum(np.diff(t) * (values[1:] + values[:-1]) / 2)])
    a = np.maximum(t - width / 2, t[0])
    b = np.minimum(t + width / 2, t[-1])
    return (_integral_to(t, values, cum, b) - _integral_to(t, values, cum, a)) / (b - a)
