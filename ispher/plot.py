"""``ispher plot DIR``: PNGs of a run's probe histories and error measures, into ``DIR/plots/``.

- ``probe_<name>.png``: the probe's history from ``probes.csv``, with the reference data its
  case names (``probes[].reference``: a CSV curve and/or single labelled points);
- ``diagnostics.png``: ``E_den(t)`` and ``E_div(t)`` from ``diagnostics.csv`` (thesis 4.2, 5.2, 5.3).

Reads only the files of the output contract (``case.yaml``, ``probes.csv``,
``diagnostics.csv``), so it works on a finished, failed or still running run.
matplotlib is imported here, with the Agg backend, never at package import.
"""
from __future__ import annotations

import os
from pathlib import Path

import numpy as np

__all__ = ["PlotError", "plot_run"]

PROBE_UNITS = {"pressure": "pressure (Pa)", "gauge": "surface elevation - datum (m)",
               "force": "force (N/m, or F/(rho g d^2))", "runup": "run-up - datum (m)",
               "fluid_pressure": "pressure (Pa)"}
MARKERS = "osD^v<>"


class PlotError(Exception):
    """The directory is not a run's output (the message names the missing or damaged file)."""


def plot_run(out_dir: str | os.PathLike) -> list[Path]:
    """Write the PNGs of the run in ``out_dir`` into ``out_dir/plots``; return their paths."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out_dir = Path(out_dir)
    case = _case(out_dir)
    probes = _columns(out_dir / "probes.csv")
    diag = _columns(out_dir / "diagnostics.csv")
    plots = out_dir / "plots"
    plots.mkdir(exist_ok=True)
    written = []
    for probe in case.probes:
        if probe.name not in probes:
            raise PlotError(f"{out_dir / 'probes.csv'}: no column {probe.name!r} for probe {probe.name!r} of "
                            f"{out_dir / 'case.yaml'} (columns: {', '.join(probes)})")
        fig, ax = plt.subplots(figsize=(8, 4.5))
        ax.plot(probes["t"], probes[probe.name], lw=1.0, color="C0", label=f"ispher ({case.name})")
        _draw_reference(ax, probe.reference)
        ax.set_xlabel("t (s)")
        ax.set_ylabel(PROBE_UNITS.get(probe.type, probe.type))
        ax.set_title(f"probe {probe.name} {_where(probe)}")
        ax.grid(alpha=0.3)
        ax.legend(loc="best", fontsize="small")
        written.append(_save(fig, plots / f"probe_{probe.name}.png"))
    for name in ("E_den", "E_div"):
        if name not in diag:
            raise PlotError(f"{out_dir / 'diagnostics.csv'}: no column {name!r} (columns: {', '.join(diag)})")
    fig, axes = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    for ax, name, label in zip(axes, ("E_den", "E_div"),
                               ("E_den = mean |rho - rho0| / rho0", "E_div = mean |div u| (1/s)")):
        ax.plot(diag["t"], diag[name], lw=1.0)
        ax.set_ylabel(name)
        ax.set_title(label, fontsize="small")
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel("t (s)")
    fig.suptitle(f"{case.name}: density and divergence errors of the interior particles")
    written.append(_save(fig, plots / "diagnostics.png"))
    return written


def _where(probe) -> str:
    """Where a probe measures, for its plot's title (each type has its own placing key)."""
    if probe.position is not None:
        return f"at ({probe.position[0]:g}, {probe.position[1]:g}) m"
    if probe.x is not None:
        return f"(gauge) at x = {probe.x:g} m"
    if probe.wall is not None:
        return f"({probe.type}) on wall {probe.wall!r}"
    return f"({probe.type})"


def _draw_reference(ax, ref) -> None:
    if ref is None:
        return
    if ref.csv is not None:
        data = _columns(Path(ref.csv))
        ax.plot(data["t"], data["value"], lw=1.0, color="k", ls="--", label=ref.label)
    labels = list(dict.fromkeys(p.label for p in ref.points))
    for k, label in enumerate(labels):
        pts = [p for p in ref.points if p.label == label]
        ax.plot([p.t for p in pts], [p.value for p in pts], ls="none", marker=MARKERS[k % len(MARKERS)],
                ms=7, mfc="none", mew=1.5, color=f"C{k + 1}", label=label)


def _case(out_dir: Path):
    from .case import CaseError, load_case

    path = out_dir / "case.yaml"
    if not out_dir.is_dir():
        raise PlotError(f"{out_dir}: not a directory; give the --out directory of an ispher run")
    if not path.exists():
        raise PlotError(f"{path}: not found; {out_dir} is not the output directory of an ispher run")
    try:
        return load_case(path)
    except CaseError as err:
        raise PlotError(f"{path}: the run's resolved case does not load:\n{err}") from None


def _columns(path: Path) -> dict[str, np.ndarray]:
    from .io import read_probes_csv

    if not path.exists():
        raise PlotError(f"{path}: not found")
    try:
        cols = read_probes_csv(path)
    except ValueError as err:
        raise PlotError(str(err)) from None
    if "t" not in cols:
        raise PlotError(f"{path}: the header has no column 't' (columns: {', '.join(cols)})")
    return cols


def _save(fig, path: Path) -> Path:
    import matplotlib.pyplot as plt

    tmp = path.with_name(f".{path.name}.tmp.png")
    fig.tight_layout()
    fig.savefig(tmp, dpi=120)
    plt.close(fig)
    os.replace(tmp, path)  # a viewer never sees half a PNG
    return path
