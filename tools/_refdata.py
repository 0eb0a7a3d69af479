"""Shared helpers of the dam-break comparison tools (tools/compare_*.py, tools/validate_dam_break.py).

Only what more than one tool needs: where the shared reference data live, reading a CSV
(ispher's own reader, which skips leading ``#`` lines), running an ``ispher run`` or ``sweep`` and
collecting its members, peaks, running means and the RMS error against a reference curve.
Nothing here is fitted to a reference: the tools print the numbers as they come out.
"""
from __future__ import annotations

import subprocess
import sys
from collections.abc import Sequence
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:  # this checkout's ispher, not another installed one
    sys.path.insert(0, str(ROOT))
#: the read-only shared reference data (../shared next to the worktrees)
SHARED_REF = ROOT.parent / "shared" / "reference" / "trixi_dambreak_2d"
G = 9.81        # m/s2, as the TrixiParticles normalisation and ispher's default gravity
RHO0 = 1000.0   # kg/m3


def read_columns(path: str | Path) -> dict[str, np.ndarray]:
    """Columns of a CSV with a header row, as float arrays keyed by header name."""
    from ispher.io import read_probes_csv

    return read_probes_csv(path)


def run_sweep(case: str | Path, varies: Sequence[str], *, out: str | Path, sets: Sequence[str] = ()) -> int:
    """``python -m ispher sweep CASE --vary ... --set ... --jobs 1 --out OUT``; returns its exit status.

    One worker (the machine is shared); members already complete in OUT are skipped by the
    sweep itself, so a second call only analyses."""
    cmd = [sys.executable, "-m", "ispher", "sweep", str(case), "--jobs", "1", "--out", str(out), "--quiet"]
    cmd += [x for v in varies for x in ("--vary", v)] + [x for s in sets for x in ("--set", s)]
    print("$", " ".join(cmd[1:]), flush=True)
    return subprocess.run(cmd, cwd=ROOT, check=False).returncode


def run_case(case: str | Path, out: str | Path, sets: Sequence[str] = ()) -> int:
    """``python -m ispher run CASE --out OUT --quiet --set ...``; returns its exit status (a failed
    run still leaves its summary and probes for the tool to report)."""
    cmd = [sys.executable, "-m", "ispher", "run", str(case), "--out", str(out), "--quiet"]
    cmd += [x for s in sets for x in ("--set", s)]
    print("$", " ".join(cmd[1:]), flush=True)
    return subprocess.run(cmd, cwd=ROOT, check=False).returncode


def run_and_collect(args, case: str | Path, varies: Sequence[str], *, default_out: str | Path,
                    sets: Sequence[str] = ()) -> tuple[Path, list[tuple[dict, Path]]]:
    """Run the sweep (unless ``args.no_run``) into ``args.out`` or ``default_out``, without particle
    output, with ``sets`` then ``args.set`` as overrides; return the folder and the members that
    wrote a probes.csv (a member that failed is kept: its series runs up to its last good step)."""
    out = Path(args.out or default_out)
    if not args.no_run:
        status = run_sweep(case, varies, out=out, sets=[*sets, "output.format=none", *args.set])
        print(f"sweep exit status {status} (1: a member failed; its row in sweep.csv says why)")
    return out, [(row, folder) for row, folder in sweep_members(out) if (folder / "probes.csv").exists()]


def sweep_members(out: str | Path) -> list[tuple[dict, Path]]:
    """(row of sweep.csv, member folder) for every member of the sweep in ``out``."""
    from ispher.sweep.table import read_sweep_csv

    out = Path(out)
    return [(row, out / row["member"]) for row in read_sweep_csv(out / "sweep.csv")]


def peak(t: np.ndarray, p: np.ndarray, lo: float, hi: float) -> tuple[float, float]:
    """(time, value) of the maximum of ``p`` over ``lo <= t <= hi``; (nan, nan) if no sample is there."""
    m = (t >= lo) & (t <= hi)
    if not m.any():
        return float("nan"), float("nan")
    i = int(np.argmax(p[m]))
    return float(t[m][i]), float(p[m][i])


#: a peak this close (s) to the last step of a failed run is taken as the blow-up, not the flow
FAILURE_TAIL_S = 0.03


def peak_cell(t: np.ndarray, p: np.ndarray, lo: float, hi: float, *, t_fail: float | None = None,
              tail: float = FAILURE_TAIL_S, fmt: str = "{v:.0f}@{t:.3f}") -> str:
    """The peak over [lo, hi] as text; '(not reached)' when no sample is there, '(window cut at T)'
    when the series ends inside the window. For a failed run (``t_fail`` = its last good time) a
    peak within ``tail`` of ``t_fail`` is marked as the failure and the peak before that tail is
    given too."""
    tp, vp = peak(t, p, lo, hi)
    if not np.isfinite(vp):
        return "(not reached)"
    cell = fmt.format(v=vp, t=tp)
    if t_fail is not None and tp >= t_fail - tail:
        tb, vb = peak(t, p, lo, t_fail - tail)
        cell += " (failure; before: " + (fmt.format(v=vb, t=tb) if np.isfinite(vb) else "none") + ")"
    elif float(t[-1]) < hi:  # the run (failed or not) ended inside the window
        cell += f" (window cut at {float(t[-1]):.3g})"
    return cell


def running_mean(t: np.ndarray, p: np.ndarray, width: float) -> np.ndarray:
    """Centred running mean of ``p`` over ``width`` seconds: ispher's own (``ispher.sweep.measures``), exact
    for the series taken as linear between its uneven samples. Until session 14 the tools took the plain
    mean of the samples in the window instead; the documented 5 ms peaks move by about 1 % with it (the
    session-13 dam break's first peak at A: 3080 Pa then, 3046 Pa now)."""
    from ispher.sweep.measures import running_mean as exact

    return exact(t, p, width)


def rms_error(t_ref: np.ndarray, v_ref: np.ndarray, t: np.ndarray, v: np.ndarray) -> tuple[float, int]:
    """RMS of (v - v_ref) at the reference times covered by ``t`` (``v`` interpolated linearly there),
    and how many reference points that was."""
    order = np.argsort(t_ref, kind="stable")
    t_ref, v_ref = np.asarray(t_ref)[order], np.asarray(v_ref)[order]
    m = (t_ref >= t[0]) & (t_ref <= t[-1])
    if not m.any():
        return float("nan"), 0
    d = np.interp(t_ref[m], t, v) - v_ref[m]
    return float(np.sqrt(np.mean(d * d))), int(m.sum())


def pyplot():
    """matplotlib.pyplot with the Agg backend (no display)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def add_run_options(ap, *, out_help: str) -> None:
    """The options every compare tool shares: --out, --set, --no-run, --fig-dir."""
    ap.add_argument("--out", default=None, help=out_help)
    ap.add_argument("--set", action="append", default=[], help="further case overrides for every member")
    ap.add_argument("--no-run", action="store_true", help="only analyse an existing --out")
    ap.add_argument("--fig-dir", default=None, help="where the PNG goes (default: --out)")


def overlays(also: Sequence[str]) -> list[tuple[str, str]]:
    """``--also`` values, ``DIR`` or ``DIR=LABEL``, as (folder, label) pairs (the label defaults to DIR)."""
    return [tuple(a.split("=", 1)) if "=" in a else (a, a) for a in also]


def load_run(folder: str | Path) -> dict:
    """A member's summary.json (empty if it never finished), probes.csv and diagnostics.csv."""
    import json

    folder = Path(folder)
    summary = json.loads((folder / "summary.json").read_text()) if (folder / "summary.json").exists() else {}
    return {"summary": summary, "probes": read_columns(folder / "probes.csv"),
            "diag": read_columns(folder / "diagnostics.csv")}


def save_figure(fig, axes, fig_dir: str | Path, name: str, *, title: str, xlabel: str) -> Path:
    """Grid and legend on every axis, ``title`` on the first, ``xlabel`` on the last; write fig_dir/name."""
    plt = pyplot()
    axes = list(np.atleast_1d(axes))
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    axes[0].set_title(title, fontsize=9)
    axes[-1].set_xlabel(xlabel)
    fig.tight_layout()
    fig_dir = Path(fig_dir)
    fig_dir.mkdir(parents=True, exist_ok=True)
    path = fig_dir / name
    fig.savefig(path, dpi=110)
    plt.close(fig)
    print(f"\nwrote {path}")
    return path


def particle_frames(out: str | Path, times=None) -> list[dict]:
    """The saved frames nearest ``times`` (every frame when None) of ``out``'s particles.xdmf/h5,
    each a dict: ``t``, ``x`` (n, 2), ``u`` (n, 2) and ``kind``."""
    import xml.etree.ElementTree as ET

    import h5py

    out = Path(out)
    grids = [(float(g.find("Time").attrib["Value"]), g.attrib["Name"])
             for g in ET.parse(out / "particles.xdmf").getroot().iter("Grid") if g.find("Time") is not None]
    chosen = grids if times is None else [min(grids, key=lambda g: abs(g[0] - want)) for want in times]
    frames = []
    with h5py.File(out / "particles.h5", "r") as f:
        for t, name in chosen:
            grp = f[name]
            frames.append({"t": t, "x": grp["points"][:, :2], "u": grp["velocity"][:, :2], "kind": grp["kind"][:]})
    return frames
