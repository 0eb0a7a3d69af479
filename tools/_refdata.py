"""Shared helpers of the dam-break comparison tools (tools/compare_*.py, tools/validate_dam_break.py).

Only what more than one tool needs: where the shared reference data live, reading a CSV
(ispher's own reader, which skips leading ``#`` lines), running an ``ispher sweep`` and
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


def running_mean(t: np.ndarray, p: np.ndarray, width: float) -> np.ndarray:
    """Centred running mean of ``p`` over ``width`` seconds (samples are not evenly spaced)."""
    c = np.concatenate([[0.0], np.cumsum(p)])
    lo = np.searchsorted(t, t - 0.5 * width)
    hi = np.searchsorted(t, t + 0.5 * width, side="right")
    return (c[hi] - c[lo]) / np.maximum(hi - lo, 1)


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
