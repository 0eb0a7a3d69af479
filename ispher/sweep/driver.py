"""One sweep from start to end: expand, validate every member, run what is missing, write the table.

:func:`run_sweep` is what ``ispher sweep`` calls; ``ispher calibrate`` (and a later
``ispher study``) reuse its parts: :mod:`.members` for expansion and validation,
:mod:`.runner` for running with skip-complete, :mod:`.table` for the table.
"""
from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from .members import SweepError, Variation, expand, resolve_members, warn_inert_options
from .runner import MemberOutcome, SweepProgress, make_backend, run_members
from .table import metric_column, plot_metric, sweep_rows, write_sweep_csv

__all__ = ["SweepResult", "run_sweep", "SWEEP_CSV", "SWEEP_PNG"]

SWEEP_CSV = "sweep.csv"
SWEEP_PNG = "sweep.png"


@dataclass
class SweepResult:
    out_dir: Path
    rows: list[dict]
    outcomes: dict[str, MemberOutcome]
    table_path: Path
    plot_path: Path | None

    @property
    def n_failed(self) -> int:
        return sum(o.status != "ok" for o in self.outcomes.values())

    @property
    def n_skipped(self) -> int:
        return sum(o.skipped for o in self.outcomes.values())


def run_sweep(case_file: str | Path, variations: Sequence[Variation], *, out_dir: str | Path,
              base_overrides: Sequence[str] = (), jobs: int | None = None, scheduler: str | None = None,
              backend=None, metric: str | None = None, progress: bool = True, command: str | None = None,
              keep_failed: bool = False) -> SweepResult:
    """Run the Cartesian product of ``variations`` on ``case_file`` into ``out_dir/<member>``.

    Every member's case is validated before anything runs (:class:`SweepError` lists every
    problem); the metric is checked against the case's probes. Members already complete are
    skipped (with ``keep_failed``, also those a guard stopped: see
    :func:`~ispher.sweep.runner.completed_summary`). ``sweep.csv`` is rewritten after every
    member (atomically), ``sweep.png`` at the end. ``backend`` (a LocalPool or DaskCluster) overrides ``jobs`` / ``scheduler``.
    """
    if not variations:
        raise SweepError(["give at least one --vary KEY=SPEC"])
    members = expand(variations)
    resolved = resolve_members(case_file, members, base_overrides=base_overrides)
    warn_inert_options(resolved)
    probe_names = list(dict.fromkeys(p.name for r in resolved for p in r.case.probes))
    column = metric_column(metric, probe_names)
    backend = backend or make_backend(jobs=jobs, scheduler=scheduler)
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    table_path = out_dir / SWEEP_CSV
    outcomes: dict[str, MemberOutcome] = {}

    def write_table(name=None, outcome=None):
        if name is not None:
            outcomes[name] = outcome
        columns, rows = sweep_rows(members, outcomes, probe_names)
        write_sweep_csv(table_path, columns, rows)
        return rows

    write_table()
    show = SweepProgress(len(resolved), workers=backend.workers, enabled=progress)
    outcomes.update(run_members(resolved, out_dir, backend=backend, progress=show, command=command,
                                on_done=write_table, keep_failed=keep_failed))
    rows = write_table()
    keys = [v.key for v in variations]
    plot_path = plot_metric(out_dir / SWEEP_PNG, rows, x_key=keys[0], metric=column, other_keys=keys[1:],
                            title=f"{Path(case_file).name}: {column} against {keys[0]}")
    return SweepResult(out_dir, rows, outcomes, table_path, plot_path)
