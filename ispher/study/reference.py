"""What a study measures each member against (``--reference REF``, ``--window t0:t1``), and how.

REF forms (PROBE is a probe name of the case):

``PROBE:peak=VALUE@TIME``
    a measured peak. The member's peak is the maximum of its PROBE series (inside the
    window); ``peak_error = (peak - VALUE) / VALUE`` (relative, signed),
    ``t_peak_error = t_peak - TIME`` (s, signed), and the combined measure
    ``error = sqrt(peak_error^2 + (t_peak_error / TIME)^2)``: both errors relative, the
    time error to the time of the reference peak after the start (t = 0). Dimensionless.
``PROBE:csv=PATH``
    a measured series (columns ``t`` and PROBE, or the first two). ``error`` = the RMS of
    member - reference over the reference times inside the member's span and the window,
    the member's series interpolated linearly onto them (probe units, e.g. Pa).
``finest`` or ``PROBE:finest``
    no data: the reference is the member with the smallest value of every varied key
    (all of which must be refinement keys: ``particles.spacing``, ``time.cfl``,
    ``ppe.tol``, ``time.dt_max``; smaller is finer); ``error`` = the RMS of each member
    against its series on its own times, as for ``csv``. ``finest`` alone takes the case's
    first probe. The reference member itself has no error (it is the reference).

``--smooth SECONDS`` measures the members' series after a centred running mean over that
width (:func:`ispher.sweep.measures.running_mean`): a raw ISPH pressure history carries
one-step spikes that a transducer of finite response time would not record.
"""
from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..sweep.measures import peak_in_window, read_series, running_mean, series_rms
from ..sweep.members import Member, ResolvedMember, SweepError, Variation, format_value

__all__ = ["Reference", "Measure", "REFINEMENT_KEYS", "parse_reference", "parse_window", "parse_smooth",
           "finest_member", "measure", "error_columns"]

#: varied keys for which a smaller value is a finer (more accurate, more expensive) run
REFINEMENT_KEYS = ("particles.spacing", "time.cfl", "ppe.tol", "time.dt_max")

FORMS = ("PROBE:peak=VALUE@TIME (a measured peak and its time, e.g. A:peak=1576.9@0.348), "
         "PROBE:csv=PATH (a measured series t, value; RMS error) or finest / PROBE:finest "
         "(RMS against the finest member)")


@dataclass(frozen=True, eq=False)
class Reference:
    """A parsed ``--reference``: ``kind`` is ``peak``, ``csv`` or ``finest``."""

    kind: str
    probe: str
    text: str
    value: float | None = None
    time: float | None = None
    times: np.ndarray | None = None
    values: np.ndarray | None = None

    def describe(self) -> str:
        if self.kind == "peak":
            return f"{self.probe} peak {self.value:g} at {self.time:g} s"
        if self.kind == "csv":
            return f"{self.probe} series in {self.text.partition('=')[2]} ({len(self.times)} samples)"
        return f"{self.probe} series of the finest member"


@dataclass
class Measure:
    """A member's error against the reference: ``error`` (None when it cannot be measured,
    with ``note`` saying why) and the columns of its form (:func:`error_columns`)."""

    error: float | None
    columns: dict
    note: str = ""


def _finite(text: str) -> float | None:
    try:
        value = float(text)
    except ValueError:
        return None
    return value if math.isfinite(value) else None


def parse_reference(text: str, probe_names: Sequence[str]) -> Reference:
    """``--reference`` text -> :class:`Reference`; a :class:`SweepError` names what is wrong and
    what is allowed."""
    label = f"--reference {text}"
    if text.strip() == "finest":
        if not probe_names:
            raise SweepError([f"{label}: the case has no probes to compare"])
        return Reference("finest", probe_names[0], text)
    head, sep, rhs = text.partition("=")
    probe, colon, form = head.rpartition(":")
    if not colon or not probe or form not in ("peak", "csv", "finest") or bool(sep) == (form == "finest"):
        raise SweepError([f"{label}: expected {FORMS}"])
    if probe not in probe_names:
        raise SweepError([f"{label}: the case has no probe {probe!r} (probes: {', '.join(probe_names) or 'none'})"])
    if form == "finest":
        return Reference("finest", probe, text)
    if form == "csv":
        times, values = read_series(Path(rhs), probe, label)
        return Reference("csv", probe, text, times=times, values=values)
    value_text, at, time_text = rhs.partition("@")
    value, when = _finite(value_text), _finite(time_text)
    if not at or value is None or when is None:
        raise SweepError([f"{label}: expected PROBE:peak=VALUE@TIME with VALUE and TIME finite numbers "
                          "(e.g. A:peak=1576.9@0.348)"])
    if value == 0 or when <= 0:
        raise SweepError([f"{label}: the peak VALUE must be non-zero and its TIME > 0 s (the errors are "
                          f"relative to them); got VALUE = {value:g}, TIME = {when:g}"])
    return Reference("peak", probe, text, value=value, time=when)


def parse_window(text: str | None, *, t_end: float, reference: Reference | None = None
                 ) -> tuple[float, float] | None:
    """``t0:t1`` with 0 <= t0 < t1 and t0 < ``t_end`` (the shortest member's end); a peak reference's
    time must lie inside it."""
    if text is None:
        return None
    label = f"--window {text}"
    parts = text.split(":")
    bounds = [_finite(p) for p in parts] if len(parts) == 2 else [None]
    if any(b is None for b in bounds) or not 0 <= bounds[0] < bounds[1]:
        raise SweepError([f"{label}: expected t0:t1 in seconds with 0 <= t0 < t1 (e.g. 0.3:0.4)"])
    t0, t1 = bounds
    if t0 >= t_end:
        raise SweepError([f"{label}: starts at or after the members' time.end = {t_end:g} s"])
    if reference is not None and reference.kind == "peak" and not t0 <= reference.time <= t1:
        raise SweepError([f"{label}: the reference peak's time {reference.time:g} s is outside the window"])
    return t0, t1


def _resolved_value(case, key: str):
    value = case
    for part in key.split("."):
        value = getattr(value, part)
    return value


def parse_smooth(text: str | None, *, t_end: float) -> float | None:
    """``--smooth SECONDS``: a running-mean width > 0 and shorter than the members' ``time.end``."""
    if text is None:
        return None
    width = _finite(text)
    if width is None or not 0 < width < t_end:
        raise SweepError([f"--smooth {text}: expected a running-mean width in seconds, > 0 and below the "
                          f"members' time.end = {t_end:g} s (e.g. 0.002)"])
    return width


def finest_member(resolved: Sequence[ResolvedMember], variations: Sequence[Variation], label: str) -> Member:
    """The member with the smallest resolved value of every varied key (it exists: the members are a
    product). Values are compared as the case holds them (``--vary ppe.tol=1e-4,1e-6`` gives strings
    that the case reads as numbers)."""
    problems = [f"{label}: --vary {v.key} has no finer direction; the finest member needs every varied "
                f"key to be one of {', '.join(REFINEMENT_KEYS)} (smaller is finer)"
                for v in variations if v.key not in REFINEMENT_KEYS]
    if len(resolved) < 2:
        problems.append(f"{label}: needs at least two members (one is the reference)")
    if problems:
        raise SweepError(problems)
    values = [[_resolved_value(r.case, v.key) for v in variations] for r in resolved]
    for j, v in enumerate(variations):
        odd = sorted({format_value(row[j]) for row in values
                      if isinstance(row[j], bool) or not isinstance(row[j], (int, float))})
        if odd:
            problems.append(f"{label}: --vary {v.key} takes values that are not numbers ({', '.join(odd)}); "
                            "the finest member is the one with the smallest numbers")
    if problems:
        raise SweepError(problems)
    smallest = [min(row[j] for row in values) for j in range(len(variations))]
    return next(r.member for r, row in zip(resolved, values) if row == smallest)


def error_columns(reference: Reference) -> list[str]:
    """The study.csv columns of this reference form (``error`` last)."""
    p = reference.probe
    if reference.kind == "peak":
        return [f"{p}_peak", f"{p}_t_peak", "peak_error", "t_peak_error", "error"]
    return ["n_compared", "rms_error", "error"]


def measure(reference: Reference, t: np.ndarray, values: np.ndarray, *,
            window: tuple[float, float] | None = None,
            finest: tuple[np.ndarray, np.ndarray] | None = None, smooth: float | None = None) -> Measure:
    """A member's error from its probe series (``t``, ``values``) against ``reference``.

    ``finest``: the reference member's (t, values), for ``kind == 'finest'``. ``smooth``: a
    centred running mean over this many seconds is taken of the member's series (and of the
    finest member's) before measuring, as a transducer of that response time would see it;
    measured data (``csv``, ``peak``) are taken as they are.
    """
    cols = {c: None for c in error_columns(reference)}
    if smooth is not None:
        values = running_mean(t, values, smooth)
        if finest is not None:
            finest = (finest[0], running_mean(*finest, smooth))
    if reference.kind == "peak":
        got = peak_in_window(t, values, window=window)
        if got is None:
            return Measure(None, cols, "no probe samples inside the window")
        peak, t_peak = got
        rel, dt = (peak - reference.value) / reference.value, t_peak - reference.time
        error = math.hypot(rel, dt / reference.time)
        cols.update({f"{reference.probe}_peak": peak, f"{reference.probe}_t_peak": t_peak, "peak_error": rel,
                     "t_peak_error": dt, "error": error})
        return Measure(error, cols)
    if reference.kind == "csv":
        ref_t, ref_v = reference.times, reference.values
    else:
        if finest is None:
            raise ValueError("a 'finest' reference needs the finest member's series")
        ref_t, ref_v = finest
    got = series_rms(t, values, ref_t, ref_v, window=window)
    if got is None:
        return Measure(None, cols, "fewer than two reference samples inside the run's span and the window")
    rms, n = got
    cols.update({"n_compared": n, "rms_error": rms, "error": rms})
    return Measure(rms, cols)
