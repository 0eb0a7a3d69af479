"""Ensembles: runs of one case that differ only in a tiny random start offset, and the statistics of their probes.

A violent impact is chaotic: two runs whose particles start 1e-6 D0 apart give first peaks at a wall
probe that differ by tens of per cent (docs/performance.md, session 13), as two repeats of a
laboratory test do. A measured impact pressure is then reported as the mean of repeated series
(Hu & Kashiwagi 2004: "the mean value of eight time series", thesis 4.2), and a model is compared
with it the same way: the peak *of the ensemble-mean series*, not the mean of each run's peak (which
is larger: the runs' peaks come at different times).

- :func:`run_ensemble`: ``ispher ensemble``: the members as a sweep over ``particles.jitter_seed``
  (skip-complete), then :func:`analyse_ensemble`;
- :func:`analyse_ensemble`: the members' probe series on a common time grid, their mean and
  standard deviation (``ensemble.csv``), and per probe and window the peak of the mean with a
  bootstrap standard error beside the members' own peaks (``ensemble.json``), and ``ensemble.png``;
- :func:`common_grid`, :func:`ensemble_series`, :func:`peak_statistics`: the pieces, on plain arrays.
"""
from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..sweep.measures import peak_in_window, running_mean
from ..sweep.members import SweepError, Variation, expand, resolve_members
from .reference import parse_smooth, parse_window

__all__ = ["ENSEMBLE_CSV", "ENSEMBLE_JSON", "ENSEMBLE_PNG", "EnsembleResult", "analyse_ensemble", "common_grid",
           "ensemble_series", "peak_statistics", "run_ensemble"]

ENSEMBLE_CSV = "ensemble.csv"
ENSEMBLE_JSON = "ensemble.json"
ENSEMBLE_PNG = "ensemble.png"
SEED_KEY = "particles.jitter_seed"
#: bootstrap resamples of the peak of the mean (members drawn with replacement)
BOOTSTRAP = 2000


@dataclass
class EnsembleResult:
    out_dir: Path
    members: int
    ok: list[str]
    failed: list[tuple[str, str]]
    stats: dict = field(default_factory=dict)
    csv_path: Path | None = None
    json_path: Path | None = None
    plot_path: Path | None = None


def common_grid(times: Sequence[np.ndarray]) -> np.ndarray:
    """Every member's sample times up to the shortest record's end, merged. Each series is linear
    between its samples, so their mean is linear between these times: interpolated onto them, the
    mean (and its peak, a one-step spike included) is exact."""
    end = min(float(t[-1]) for t in times)
    merged = np.unique(np.concatenate([np.asarray(t, float) for t in times]))
    return merged[merged <= end]


def peak_statistics(grid: np.ndarray, series: np.ndarray, window: tuple[float, float] | None, *,
                    bootstrap: int = BOOTSTRAP, seed: int = 0) -> dict:
    """The peak of the ensemble mean of ``series`` (members x grid) inside ``window``, and its time;
    their bootstrap standard errors (the peak of the mean of members resampled with replacement: an
    estimate, biased low for few members); the members' own peaks' mean and standard deviation."""
    series = np.asarray(series, float)
    n = len(series)
    found = peak_in_window(grid, series.mean(axis=0), window=window)
    if found is None:  # no sample inside the window
        return {"window": list(window) if window else None, **{k: None for k in (
            "peak_of_mean", "peak_of_mean_se", "time_of_peak", "time_of_peak_se", "members_peak_mean",
            "members_peak_sd", "members_time_mean", "members_time_sd")}}
    value, time = found
    draws = np.random.default_rng(seed).integers(0, n, (bootstrap, n))
    boot = np.array([peak_in_window(grid, series[d].mean(axis=0), window=window) for d in draws])
    own = np.array([peak_in_window(grid, s, window=window) for s in series])
    return {"window": list(window) if window else None, "peak_of_mean": value, "peak_of_mean_se": float(boot[:, 0].std()),
            "time_of_peak": time, "time_of_peak_se": float(boot[:, 1].std()),
            "members_peak_mean": float(own[:, 0].mean()), "members_peak_sd": float(own[:, 0].std(ddof=1)),
            "members_time_mean": float(own[:, 1].mean()), "members_time_sd": float(own[:, 1].std(ddof=1))}


def ensemble_series(columns: Sequence[Mapping[str, np.ndarray]], *, smooth: float | None = None
                    ) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """The members' probe series on :func:`common_grid`: ``columns`` holds each member's ``t`` and probe
    columns (as ``read_probes_csv`` gives them); returns the grid and, per probe, a members x grid array.
    ``smooth``: each member's series goes through a centred running mean of that many seconds first."""
    grid = common_grid([c["t"] for c in columns])
    series = {}
    for name in (k for k in columns[0] if k != "t"):
        rows = [running_mean(c["t"], c[name], smooth) if smooth else c[name] for c in columns]
        series[name] = np.array([np.interp(grid, c["t"], r) for c, r in zip(columns, rows)])
    return grid, series


def analyse_ensemble(out_dir: str | Path, folders: Sequence[Path], *, windows: Sequence[tuple[float, float]] = (),
                     smooth: float | None = None, plot: bool = True) -> tuple[dict, Path, Path, Path | None]:
    """Statistics of the members in ``folders`` (each with a probes.csv): write ``ensemble.csv`` (t, then
    ``<probe>_mean`` and ``<probe>_sd`` per probe, on :func:`common_grid`), ``ensemble.json`` (per
    probe, per window, or the whole record without one: :func:`peak_statistics`) and ``ensemble.png``.
    ``smooth``: as for :func:`ensemble_series`."""
    from ..io import read_probes_csv, write_json_atomic, write_text_atomic

    out_dir = Path(out_dir)
    grid, series = ensemble_series([read_probes_csv(Path(f) / "probes.csv") for f in folders], smooth=smooth)
    stats = {"members": len(folders), "member_folders": [Path(f).name for f in folders], "smooth_s": smooth,
             "samples": len(grid), "t_end": float(grid[-1]), "probes": {
                 name: [peak_statistics(grid, values, w) for w in (windows or [None])]
                 for name, values in series.items()}}
    csv_path, json_path = out_dir / ENSEMBLE_CSV, out_dir / ENSEMBLE_JSON
    header = ["t"] + [f"{p}_{s}" for p in series for s in ("mean", "sd")]
    table = np.column_stack([grid] + [col for v in series.values() for col in (v.mean(axis=0), v.std(axis=0, ddof=1))])
    lines = [",".join(header)] + [",".join(f"{v:.9g}" for v in row) for row in table]
    write_text_atomic(csv_path, "\n".join(lines) + "\n")
    write_json_atomic(json_path, stats)
    plot_path = _plot(out_dir / ENSEMBLE_PNG, grid, series, smooth) if plot else None
    return stats, csv_path, json_path, plot_path


def _plot(path: Path, grid, series: dict, smooth) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ..sweep.table import save_png_atomic

    names = list(series)[:6]
    fig, axes = plt.subplots(len(names), 1, figsize=(8, 2.6 * len(names)), squeeze=False, sharex=True)
    label = f" ({1000 * smooth:g} ms running mean)" if smooth else ""
    for ax, name in zip(axes[:, 0], names):
        for k, s in enumerate(series[name]):
            ax.plot(grid, s, lw=0.4, color="0.7", label="members" if k == 0 else None)
        ax.plot(grid, series[name].mean(axis=0), lw=1.3, color="C0", label="ensemble mean" + label)
        ax.set_ylabel(name)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    axes[-1, 0].set_xlabel("t (s)")
    fig.tight_layout()
    return save_png_atomic(fig, path)


def run_ensemble(case_file: str | Path, *, members: int, jitter: float = 1e-6, out_dir: str | Path,
                 windows: Sequence[str] = (), smooth: str | None = None, base_overrides: Sequence[str] = (),
                 jobs: int | None = None, scheduler: str | None = None, progress: bool = True,
                 command: str | None = None, keep_failed: bool = False) -> EnsembleResult:
    """``ispher ensemble``: ``members`` runs of ``case_file`` with ``particles.jitter = jitter`` and
    ``particles.jitter_seed = 0 .. members - 1`` (a sweep into ``out_dir``: complete members are
    skipped), then :func:`analyse_ensemble` over the members that finished (at least two).
    ``windows`` are ``t0:t1`` strings, ``smooth`` a width in seconds (as ``ispher study`` reads them).
    Raises :class:`SweepError` on bad input, before anything runs."""
    from ..sweep.driver import run_sweep

    problems = []
    if members < 2:
        problems.append(f"--members {members}: an ensemble needs at least 2 members")
    jitter_ok = 0 < jitter <= 0.25
    if not jitter_ok:
        problems.append(f"--jitter {jitter:g}: the start offset, in D0, must be > 0 and at most 0.25 "
                        "(e.g. 1e-6)")
    overrides = [*base_overrides, f"particles.jitter={jitter!r}"]
    seeds = Variation(SEED_KEY, tuple(range(max(members, 1))))
    try:  # every member's case, validated before anything runs
        resolved = resolve_members(case_file, expand([seeds]), base_overrides=overrides if jitter_ok else base_overrides)
    except SweepError as err:
        raise SweepError(problems + err.problems) from None
    t_end = min(r.case.time.end for r in resolved)
    wins = []
    for text in windows:
        try:
            wins.append(parse_window(text, t_end=t_end))
        except SweepError as err:
            problems += err.problems
    try:
        width = parse_smooth(smooth, t_end=t_end)
    except SweepError as err:
        problems += err.problems
    if problems:
        raise SweepError(problems)
    result = run_sweep(case_file, [seeds], out_dir=out_dir, base_overrides=overrides, jobs=jobs, scheduler=scheduler,
                       progress=progress, command=command, keep_failed=keep_failed)
    out_dir = Path(out_dir)
    ok = [r["member"] for r in result.rows if r["status"] == "ok"]
    failed = [(r["member"], r["reason"]) for r in result.rows if r["status"] != "ok"]
    res = EnsembleResult(out_dir, members, ok, failed)
    if len(ok) >= 2:
        res.stats, res.csv_path, res.json_path, res.plot_path = analyse_ensemble(
            out_dir, [out_dir / m for m in ok], windows=wins, smooth=width)
    return res
