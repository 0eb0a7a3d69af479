"""Long-run memory check: the hydrostatic tank for 20 s of simulated time, peak RSS at intervals.

    NUMBA_NUM_THREADS=1 python tools/memory_check.py [--spacing 0.04] [--end 20] [--every 1] [--out DIR]

Runs ``cases/hydrostatic.yaml`` at a coarse spacing (10 particles over the depth by default,
so that 20 s take a few minutes) with its XDMF output, and prints at every ``--every``
seconds of simulated time: steps, wall time, the resident set size now and its peak
(``getrusage``), and the memory the run holds by design in its in-memory probe and
diagnostic histories (``Simulation.series`` / ``.diag``, kept for summary.json and the
checkpoint; they grow by one sample per step). The verdict compares the growth of the
RSS after the first interval with what those histories explain, and checks that the peak rises no
more than the resident set itself (a step's transient arrays do not grow with time in a tank at rest).
Until session 13 the peak was set before the first step, by the ghost-table quadrature (180 MiB), and
the check was that it stayed put; that quadrature is now summed row by row and the peak follows the RSS.
"""
from __future__ import annotations

import argparse
import os
import resource
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))


def rss_now_mib() -> float:
    with open("/proc/self/statm") as fh:
        pages = int(fh.read().split()[1])
    return pages * os.sysconf("SC_PAGE_SIZE") / 2**20


def rss_peak_mib() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024  # KiB on Linux


def history_mib(sim) -> float:
    """Bytes held by the per-step histories: a list slot (8 B) and a float object (24 B) per sample."""
    samples = sum(len(v) for v in sim.series.values()) + sum(len(v) for v in sim.diag.values())
    return samples * 32 / 2**20


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--spacing", type=float, default=0.04, help="particle spacing D0 (m)")
    ap.add_argument("--end", type=float, default=20.0, help="simulated time (s)")
    ap.add_argument("--every", type=float, default=1.0, help="report interval of simulated time (s)")
    ap.add_argument("--out", type=Path, default=None, help="output directory (default: a temporary one)")
    args = ap.parse_args()

    from ispher.case import load_case
    from ispher.simulation import Simulation

    case = load_case(ROOT / "cases" / "hydrostatic.yaml",
                     overrides=[f"particles.spacing={args.spacing}", f"time.end={args.end}"])
    tmp = None
    if args.out is None:
        tmp = tempfile.TemporaryDirectory(prefix="ispher_memory_")
        args.out = Path(tmp.name)
    sim = Simulation(case, out_dir=args.out, progress=False)
    print(f"hydrostatic tank, D0 = {args.spacing} m: {sim.particles.n_fluid} fluid, {sim.particles.n} particles "
          f"in all; to t = {args.end} s; output every {case.output.interval} s into {args.out}")
    print(f"{'t (s)':>7} {'steps':>7} {'wall (s)':>9} {'RSS (MiB)':>10} {'peak (MiB)':>11} {'histories (MiB)':>16}")
    rows = []
    wall0 = time.perf_counter()
    next_report = [args.every]

    def report(s, _):
        if s.t >= next_report[0] - 1e-9:
            rows.append((s.t, s.n_steps, time.perf_counter() - wall0, rss_now_mib(), rss_peak_mib(), history_mib(s)))
            print(f"{rows[-1][0]:7.2f} {rows[-1][1]:7d} {rows[-1][2]:9.1f} {rows[-1][3]:10.1f} {rows[-1][4]:11.1f} "
                  f"{rows[-1][5]:16.2f}", flush=True)
            while next_report[0] <= s.t + 1e-9:
                next_report[0] += args.every

    result = sim.run(on_step=[report])
    print(f"status {result.status}{': ' + result.reason if result.reason else ''}; "
          f"{result.summary['n_steps']} steps; wall crossings {result.summary['wall_crossings']}")
    if len(rows) >= 2:
        (t1, n1, _, rss1, peak1, hist1), (t2, n2, _, rss2, peak2, hist2) = rows[0], rows[-1]
        growth = rss2 - rss1
        print(f"RSS {rss1:.1f} MiB at t = {t1:.1f} s, {rss2:.1f} MiB at t = {t2:.1f} s: {growth:+.1f} MiB over "
              f"{n2 - n1} steps ({1024 * growth / max(n2 - n1, 1):.2f} KiB/step), of which the in-memory histories "
              f"{hist2 - hist1:.2f} MiB; peak RSS {peak1:.1f} -> {peak2:.1f} MiB")
        leak = growth > 2.0 * (hist2 - hist1) + 5.0 or peak2 - peak1 > max(growth, 0.0) + 5.0
        print("verdict: " + ("peak RSS grows with simulated time beyond the histories: a leak" if leak else
                             "memory does not grow with simulated time (beyond the histories kept by design)"))
    if tmp is not None:
        tmp.cleanup()
    return 0 if result.status == "ok" else 1


if __name__ == "__main__":
    sys.exit(main())
