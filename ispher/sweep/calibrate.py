"""Calibrate one real-valued case key against a measured target by a bracketing search.

The thesis found each scene's α by sweeping it in 1 % steps until the computed peak
matched the measured one (thesis 4.2-4.6). ``ispher calibrate`` does the same with far
fewer runs: it evaluates both ends of ``--range`` (in parallel), then

* for a peak target ``PROBE:max=VALUE``, whose signed error (computed - target) changes
  sign across the range: Brent's root finder (``scipy.optimize.brentq``: inverse
  quadratic / secant steps inside a bisection bracket);
* when the signed error does not change sign between the ends (the response is not
  monotone, or the target is out of reach) and for a time-series target
  ``PROBE:csv=PATH`` (RMS error, never negative): Brent's bounded minimiser of
  ``|error|`` (``scipy.optimize.minimize_scalar(method="bounded")``, golden section with
  parabolic steps); for a peak target, as soon as two evaluated points bracket a sign
  change it switches to the root finder inside that bracket.

It stops when ``|error| <= tol``, when the bracket is narrower than ``xtol``, or after
``max_runs`` runs. Each evaluation is a sweep member (folder ``KEY=VALUE`` under the
output directory, run by :mod:`.runner`, so a repeated calibration reuses its runs)
and a row of ``calibrate.csv``.
"""
from __future__ import annotations

import csv
import io
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .measures import read_series, series_rms
from .members import SweepError, Variation, expand, format_value, resolve_members, warn_inert_options
from .runner import make_backend, run_members

__all__ = ["Target", "Evaluation", "CalibrationResult", "CalibrationFailed", "parse_target", "parse_range",
           "target_error", "bracketing_search", "calibrate", "CALIBRATE_CSV"]

CALIBRATE_CSV = "calibrate.csv"


class CalibrationFailed(RuntimeError):
    """The search cannot go on: a run at an end of the range failed, so there is no bracket."""


@dataclass(frozen=True, eq=False)
class Target:
    """What the calibrated run must match: a probe's peak (``stat='max'``) or its time series (``'csv'``)."""

    probe: str
    stat: str
    value: float | None = None
    times: np.ndarray | None = None
    values: np.ndarray | None = None
    source: str = ""

    @property
    def signed(self) -> bool:
        """Peak targets have a signed error (computed - target); RMS errors are never negative."""
        return self.stat == "max"

    def describe(self) -> str:
        return f"{self.probe}:max = {self.value:g}" if self.stat == "max" else \
            f"{self.probe} time series in {self.source} ({len(self.times)} samples, RMS)"


def parse_target(text: str, probe_names: Sequence[str]) -> Target:
    """``PROBE:max=VALUE`` or ``PROBE:csv=PATH``, checked against the case's probe names."""
    label = f"--target {text}"
    head, sep, rhs = text.partition("=")
    probe, colon, stat = head.rpartition(":")
    if not sep or not colon or not probe or stat not in ("max", "csv"):
        raise SweepError([f"{label}: expected PROBE:max=VALUE (a peak, e.g. A:max=1576.9) or "
                          "PROBE:csv=PATH (a time series t, value; RMS error)"])
    if probe not in probe_names:
        raise SweepError([f"{label}: the case has no probe {probe!r} (probes: {', '.join(probe_names) or 'none'})"])
    if stat == "max":
        try:
            value = float(rhs)
        except ValueError:
            value = math.nan
        if not math.isfinite(value):
            raise SweepError([f"{label}: the target peak {rhs!r} is not a finite number"])
        return Target(probe, "max", value=value, source=text)
    times, values = read_series(Path(rhs), probe, label)
    return Target(probe, "csv", times=times, values=values, source=rhs)


def parse_range(text: str) -> tuple[float, float]:
    """``LO:HI`` with LO < HI."""
    try:
        lo, hi = (float(x) for x in text.split(":"))
    except ValueError:
        lo = hi = math.nan
    if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
        raise SweepError([f"--range {text}: expected LO:HI, two finite numbers with LO < HI (e.g. 0:1)"])
    return lo, hi


def target_error(target: Target, summary: dict, member_dir: Path) -> tuple[float, float] | None:
    """(metric, error) of a finished run, None when it failed or the metric is missing.

    Peak: metric = the probe's max in summary.json, error = metric - target; a probe that
    never moved (max = min: e.g. a wall pressure probe the flow did not reach before
    ``time.end``) has no peak, and gives no metric (:func:`missing_metric_reason` says why).
    Series: the run's probe series (probes.csv) is interpolated at the target's times inside
    the simulated span; metric = error = the RMS difference over those times.
    """
    if summary.get("status") != "ok":
        return None
    if target.stat == "max":
        peak = _probe_stats(target, summary).get("max")
        if peak is None or _never_moved(target, summary):
            return None
        return float(peak), float(peak) - target.value
    from ..io import read_probes_csv

    sim = read_probes_csv(member_dir / "probes.csv")
    got = series_rms(sim["t"], sim[target.probe], target.times, target.values)
    return None if got is None else (got[0], got[0])


def _probe_stats(target: Target, summary: dict) -> dict:
    return (summary.get("probes") or {}).get(target.probe) or {}


def _never_moved(target: Target, summary: dict) -> bool:
    """The target's probe kept one value for the whole run (max = min): it has no peak."""
    stats = _probe_stats(target, summary)
    return stats.get("max") is not None and stats.get("max") == stats.get("min")


def missing_metric_reason(target: Target, summary: dict) -> str:
    """Why a run that finished gave no metric for ``target``."""
    if target.stat == "max" and _never_moved(target, summary):
        stats = _probe_stats(target, summary)
        return (f"probe {target.probe} stayed at {stats['max']:g} for the whole run: the event it measures "
                f"did not reach it before time.end = {summary.get('t_end', float('nan')):g} s")
    return f"no {target.describe()} in the run's output"


@dataclass
class Evaluation:
    index: int
    value: float
    metric: float | None
    error: float | None
    status: str
    reason: str | None
    member: str


@dataclass
class CalibrationResult:
    key: str
    target: Target
    evaluations: list[Evaluation]
    best: Evaluation
    method: str
    converged: bool
    stop_reason: str
    table_path: Path | None = None


class _Stop(Exception):
    def __init__(self, why: str):
        self.why = why


def bracketing_search(evaluate: Callable[[list[float]], list[float | None]], lo: float, hi: float, *,
                      signed: bool, tol: float, xtol: float, max_runs: int) -> tuple[str, bool, str]:
    """Drive the search; ``evaluate(xs)`` runs the points and returns their errors (None: failed).

    Returns (method, converged, why it stopped). The caller keeps the evaluations and
    takes the best |error| among them. Evaluations are cached, so the searchers' own
    calls at the ends cost nothing.
    """
    from scipy.optimize import brentq, minimize_scalar

    if max_runs < 2:
        raise SweepError([f"--max-runs {max_runs}: at least 2 (both ends of the range)"])
    cache: dict[float, float | None] = {}
    grid = xtol / 16  # evaluated points sit on a grid finer than xtol: readable folder names

    def run(xs: list[float]) -> list[float | None]:
        todo = [x for x in dict.fromkeys(xs) if x not in cache]
        if len(cache) + len(todo) > max_runs:
            raise _Stop(f"the run budget (--max-runs {max_runs}) is used up")
        if todo:
            cache.update(zip(todo, evaluate(todo)))
        return [cache[x] for x in xs]

    def snap(x: float) -> float:
        for end in (lo, hi):
            if abs(x - end) < 0.5 * grid:
                return end
        return min(hi, max(lo, float(f"{round(x / grid) * grid:.12g}")))

    def signed_error(x: float) -> float:
        (e,) = run([snap(x)])
        if e is None:
            raise _Stop(f"the run at {format_value(snap(x))} failed: the error's sign is unknown")
        if abs(e) <= tol:
            raise _Stop(f"|error| <= tol = {tol:g}")
        return e

    worst = [0.0]

    def abs_error(x: float) -> float:
        (e,) = run([snap(x)])
        if e is None:
            return 10.0 * worst[0] + 1.0  # a failed run is worse than any run that finished
        worst[0] = max(worst[0], abs(e))
        if abs(e) <= tol:
            raise _Stop(f"|error| <= tol = {tol:g}")
        if signed:
            bracket = _sign_change(cache)
            if bracket is not None:
                raise _Bracket(*bracket)
        return abs(e)

    e_lo, e_hi = run([lo, hi])
    failed = [format_value(x) for x, e in ((lo, e_lo), (hi, e_hi)) if e is None]
    if failed:
        raise CalibrationFailed(f"the run at the end(s) {', '.join(failed)} of the range failed or gave no "
                                "metric (calibrate.csv has the reason, the member's summary.json the details); "
                                "narrow --range, or lengthen time.end if the probe was not reached")
    if min(abs(e_lo), abs(e_hi)) <= tol:
        return "ends", True, f"|error| <= tol = {tol:g} at an end of the range"
    method = "brent_root" if signed and e_lo * e_hi < 0 else "brent_bounded_min"
    try:
        a, b = lo, hi
        if method == "brent_bounded_min":
            try:
                minimize_scalar(abs_error, bounds=(lo, hi), method="bounded",
                                options={"xatol": xtol, "maxiter": max_runs})
                return method, not signed, (f"the minimum of |error| is located within xtol = {xtol:g}"
                                            + ("" if not signed else "; the target is not reached inside "
                                               "the range"))
            except _Bracket as found:  # an interior sign change: root-find inside it
                method, a, b = "brent_bounded_min+brent_root", found.a, found.b
        root = brentq(signed_error, a, b, xtol=xtol, rtol=1e-12, maxiter=max_runs)
        best = min(abs(e) for e in cache.values() if e is not None)
        if best > tol > 0:  # the sign flips within xtol, but no run is near the target: a jump
            return method, False, (f"the sign of the error flips within xtol = {xtol:g} of {root:.6g}, but "
                                   f"no run came within tol = {tol:g} of the target: the metric jumps there "
                                   "(a noisy or discontinuous response, e.g. a single-step pressure spike)")
        return method, True, f"the bracket is narrower than xtol = {xtol:g}"
    except _Stop as stop:
        return method, stop.why.startswith("|error|"), stop.why


class _Bracket(Exception):
    def __init__(self, a: float, b: float):
        self.a, self.b = a, b


def _sign_change(errors: dict[float, float | None]) -> tuple[float, float] | None:
    """The narrowest pair of neighbouring evaluated points whose signed errors differ in sign."""
    done = sorted((x, e) for x, e in errors.items() if e is not None)
    pairs = [(x0, x1) for (x0, e0), (x1, e1) in zip(done, done[1:]) if e0 * e1 < 0]
    return min(pairs, key=lambda p: p[1] - p[0]) if pairs else None


def calibrate(case_file: str | Path, *, key: str, target: str, lo: float, hi: float, out_dir: str | Path,
              tol: float | None = None, xtol: float | None = None, max_runs: int = 12,
              base_overrides: Sequence[str] = (), jobs: int | None = 2, scheduler: str | None = None,
              backend=None, on_evaluation: Callable[[Evaluation], None] | None = None,
              command: str | None = None) -> CalibrationResult:
    """Find the value of ``key`` in [lo, hi] whose run best matches ``target`` (see the module doc).

    Defaults: ``tol`` 1 % of a peak target (0 for a series: stop on ``xtol``), ``xtol``
    0.5 % of the range. Both ends are validated before anything runs (a bad key or a
    value the key does not allow is a :class:`SweepError`).
    """
    from ..case import load_case

    lo, hi = float(lo), float(hi)
    ends = expand([Variation(key, (lo, hi))])
    warn_inert_options(resolve_members(case_file, ends, base_overrides=base_overrides,  # the key and both ends are valid
                                       varied_label=f"--key {{key}} --range {lo:g}:{hi:g}"))
    probe_names = [p.name for p in load_case(case_file, overrides=[*base_overrides, *ends[0].overrides]).probes]
    tgt = parse_target(target, probe_names)
    tol = (0.01 * abs(tgt.value) if tgt.signed else 0.0) if tol is None else float(tol)
    xtol = 0.005 * (hi - lo) if xtol is None else float(xtol)
    if tol < 0 or not xtol > 0:
        raise SweepError([f"--tol {tol:g} / --xtol {xtol:g}: tol must be >= 0 and xtol > 0"])
    out_dir = Path(out_dir)
    backend = backend or make_backend(jobs=jobs, scheduler=scheduler)
    evaluations: list[Evaluation] = []

    def evaluate(xs: list[float]) -> list[float | None]:
        members = expand([Variation(key, tuple(xs))])
        resolved = resolve_members(case_file, members, base_overrides=base_overrides)
        outcomes = run_members(resolved, out_dir, backend=backend, command=command)
        errors = []
        for x, m in zip(xs, members):
            o = outcomes[m.name]
            got = target_error(tgt, o.summary, out_dir / m.name)
            status = o.status if got is not None or o.status != "ok" else "no_metric"
            reason = missing_metric_reason(tgt, o.summary) if status == "no_metric" else o.reason
            ev = Evaluation(len(evaluations), x, got[0] if got else None, got[1] if got else None, status,
                            reason, m.name)
            evaluations.append(ev)
            if on_evaluation is not None:
                on_evaluation(ev)
            errors.append(ev.error)
        _write_table(out_dir / CALIBRATE_CSV, key, evaluations)
        return errors

    out_dir.mkdir(parents=True, exist_ok=True)
    with backend:  # one pool / one cluster connection for all evaluations
        method, converged, why = bracketing_search(evaluate, lo, hi, signed=tgt.signed, tol=tol, xtol=xtol,
                                                   max_runs=max_runs)
    finished = [e for e in evaluations if e.error is not None]
    best = min(finished, key=lambda e: abs(e.error))
    return CalibrationResult(key, tgt, evaluations, best, method, converged, why, out_dir / CALIBRATE_CSV)


def _write_table(path: Path, key: str, evaluations: Sequence[Evaluation]) -> None:
    from ..io import write_text_atomic

    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["run", key, "metric", "error", "status", "reason", "member"])
    for e in evaluations:
        w.writerow([e.index, repr(e.value), "" if e.metric is None else repr(e.metric),
                    "" if e.error is None else repr(e.error), e.status, " ".join((e.reason or "").split()), e.member])
    write_text_atomic(path, buf.getvalue(), fsync=False)
