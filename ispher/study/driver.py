"""One study from start to end: validate, run the members as a sweep, measure each, write the table and plot.

:func:`run_study` is what ``ispher study`` calls. The members are the sweep's
(:func:`ispher.sweep.driver.run_sweep`: the product of the ``--vary`` values, one folder
each, skip-complete, failures recorded, ``sweep.csv`` / ``sweep.png`` too); this module
only adds the measurement (:mod:`.reference`), the front (:mod:`.pareto`) and the
study's own table and plot (:mod:`.report`).
"""
from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from ..sweep.driver import SweepResult, run_sweep
from ..sweep.members import SweepError, Variation, expand, resolve_members
from .pareto import pareto_front
from .reference import (Measure, Reference, error_columns, finest_member, measure, parse_reference, parse_smooth,
                        parse_window)
from .report import plot_study, study_columns, write_study_csv

__all__ = ["StudyResult", "run_study", "STUDY_CSV", "STUDY_PNG"]

STUDY_CSV = "study.csv"
STUDY_PNG = "study.png"


@dataclass
class StudyResult:
    """The study's rows (as in study.csv), its files, and the sweep that ran the members."""

    reference: Reference
    keys: list[str]
    rows: list[dict]
    sweep: SweepResult
    table_path: Path
    plot_path: Path
    reference_member: str | None = None
    smooth: float | None = None

    @property
    def front(self) -> list[dict]:
        """The Pareto-front rows, fastest first."""
        return sorted((r for r in self.rows if r["pareto"] == 1), key=lambda r: r["wall_time_s"])

    @property
    def n_failed(self) -> int:
        return sum(r["status"] != "ok" for r in self.rows)

    @property
    def reference_failed(self) -> bool:
        """A 'finest' study whose reference member failed: nothing could be measured."""
        return self.reference_member is not None and any(
            r["member"] == self.reference_member and r["status"] != "ok" for r in self.rows)


def _probe_series(folder: Path, probe: str):
    from ..io import read_probes_csv

    try:
        data = read_probes_csv(folder / "probes.csv")
    except (OSError, ValueError):
        return None
    return (data["t"], data[probe]) if probe in data else None


def _measure_member(ref: Reference, folder: Path, finest: str | None, finest_series, *, window, smooth) -> Measure:
    """An ok member's measure, or an empty one whose note says why there is none."""
    series = _probe_series(folder, ref.probe)
    if series is None:
        return Measure(None, {}, f"no readable {ref.probe} series in probes.csv")
    if ref.kind == "finest" and finest_series is None:
        return Measure(None, {}, f"the reference member {finest} failed: nothing to compare with")
    return measure(ref, *series, window=window, finest=finest_series, smooth=smooth)


def run_study(case_file: str | Path, variations: Sequence[Variation], *, reference: str, out_dir: str | Path,
              window: str | None = None, smooth: str | None = None, base_overrides: Sequence[str] = (),
              jobs: int | None = None, scheduler: str | None = None, backend=None, progress: bool = True,
              command: str | None = None, keep_failed: bool = False) -> StudyResult:
    """Run the product of ``variations`` on ``case_file`` into ``out_dir`` and measure every member
    against ``reference`` (a REF string, :mod:`.reference`), within ``window`` (``t0:t1``), after a
    running mean over ``smooth`` seconds when given. ``keep_failed``: members a guard stopped are not
    run again (re-measuring a finished study with another reference, window or mean).

    Everything is validated before anything runs (:class:`SweepError` lists the problems):
    the members' cases, the reference (probe name, form, data file), the window, and for
    ``finest`` that every varied key has a finer direction.
    """
    if not variations:
        raise SweepError(["give at least one --vary KEY=SPEC"])
    members = expand(variations)
    resolved = resolve_members(case_file, members, base_overrides=base_overrides)
    probe_names = list(dict.fromkeys(p.name for r in resolved for p in r.case.probes))
    ref = parse_reference(reference, probe_names)
    t_end = min(r.case.time.end for r in resolved)
    win = parse_window(window, t_end=t_end, reference=ref)
    width = parse_smooth(smooth, t_end=t_end)
    keys = [v.key for v in variations]
    finest = finest_member(resolved, variations, f"--reference {reference}").name if ref.kind == "finest" else None

    out_dir = Path(out_dir)
    sweep = run_sweep(case_file, variations, out_dir=out_dir, base_overrides=base_overrides, jobs=jobs,
                      scheduler=scheduler, backend=backend, metric=f"{ref.probe}:max", progress=progress,
                      command=command, keep_failed=keep_failed)
    ok = {name for name, o in sweep.outcomes.items() if o.status == "ok"}
    finest_series = _probe_series(out_dir / finest, ref.probe) if finest in ok else None

    err_cols = error_columns(ref)
    rows, points = [], []
    for m, base in zip(members, sweep.rows):
        summary = sweep.outcomes[m.name].summary
        row = {k: base[k] for k in ("member", *keys, "status", "reason", "wall_time_s")}
        row["n_steps"] = summary.get("n_steps")
        row.update({c: None for c in err_cols})
        row["note"] = ""
        if m.name == finest:
            row["note"] = "reference member"
        elif m.name in ok:
            got = _measure_member(ref, out_dir / m.name, finest, finest_series, window=win, smooth=width)
            row.update(got.columns)
            row["note"] = got.note
        rows.append(row)
        points.append((row["wall_time_s"], row["error"]) if row["error"] is not None else None)
    for row, on in zip(rows, pareto_front(points)):
        row["pareto"] = (1 if on else 0) if row["error"] is not None else None

    table_path = write_study_csv(out_dir / STUDY_CSV, study_columns(keys, err_cols), rows)
    unit = "√(peak_error² + (t_peak_error/TIME)²)" if ref.kind == "peak" else f"RMS of {ref.probe}, probe units"
    span = (f", window {win[0]:g}-{win[1]:g} s" if win else "") + (f", {1000 * width:g} ms running mean"
                                                                  if width else "")
    plot_path = plot_study(out_dir / STUDY_PNG, rows, keys=keys, error_label=f"error ({unit})",
                           title=f"{Path(case_file).name}: error against {ref.describe()}{span}")
    return StudyResult(ref, keys, rows, sweep, table_path, plot_path, finest, width)
