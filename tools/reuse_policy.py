"""Effect of the multigrid-hierarchy reuse policy on time and on probe A, in one process.

    python tools/reuse_policy.py [--spacing 0.01] [--end 0.45] [--policy 1:1e-8 --policy 10:1e-8 ...]
    python tools/reuse_policy.py --ensemble 12 [--policy 1:1e-8 --policy 10:1e-8] [--set KEY=VALUE ...]

Each ``--policy K:TOL`` runs the Hu & Kashiwagi dam break with ``ppe.amg_reuse_steps=K``
and ``ppe.tol=TOL`` one after the other (numba warmed first), and prints ms/step, the
AMG set-up and CG ms/step, PCG iterations, the number of set-ups, probe A's raw and
5 ms-mean peak and the pressure impulse over 0.30-0.45 s. Policies compared in one
invocation share the machine's state; the probe figures do not depend on it.

The impact at A is chaotic: any change of the step sequence moves its peak by tens of per cent
(docs/performance.md), so one run per policy cannot show a 1 % effect. ``--ensemble N`` runs
each policy N times, member ``m`` with its fluid particles displaced at start by a random
``1e-6 D0`` (``particles.jitter = 1e-6``, ``particles.jitter_seed = m``: the same seeds for every policy), and prints for each policy the
members' mean and standard deviation of the peaks, their times and the impulse, and the
difference of each policy's mean from the first policy's, with its standard error
``sqrt(s1^2/N + s2^2/N)``: a systematic effect of the policy shows as a difference of several
standard errors; one within about two is not resolved by N members. ``--set KEY=VALUE`` overrides a case key in
every run (e.g. ``shifting.velocity=0``), so that a discretisation option can be measured the same way.
"""
import argparse
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tools"))
from _refdata import peak, running_mean  # noqa: E402  (tools/ is on the path)

#: the ensemble members' start offset, in D0 (particles.jitter)
JITTER = 1e-6


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--spacing", default="0.01")
    ap.add_argument("--end", default="0.45")
    ap.add_argument("--policy", action="append", default=None, help="K:TOL (repeatable)")
    ap.add_argument("--ensemble", type=int, default=0, help="N members per policy (start jittered by 1e-6 D0)")
    ap.add_argument("--set", dest="sets", action="append", default=[], metavar="KEY=VALUE",
                    help="a case override for every run (e.g. shifting.velocity=0)")
    args = ap.parse_args()
    policies = args.policy or (["1:1e-8", "10:1e-8"] if args.ensemble else
                               ["1:1e-8", "10:1e-8", "1:1e-10", "10:1e-10"])
    from ispher.case import load_case
    from ispher.simulation import Simulation

    case_path = ROOT / "cases" / "dam_break_hu_kashiwagi.yaml"
    base = ["output.format=none", f"time.end={args.end}", f"particles.spacing={args.spacing}"] + args.sets
    Simulation(load_case(case_path, overrides=base + ["time.end=0.002"]), progress=False).run()
    stats, records = {}, {}
    for pol in policies:
        k, tol = pol.split(":")
        for member in range(max(args.ensemble, 1)):
            start = [f"particles.jitter={JITTER}", f"particles.jitter_seed={member}"] if args.ensemble else []
            sim = Simulation(load_case(case_path, overrides=base + start + [f"ppe.amg_reuse_steps={k}",
                                                                               f"ppe.tol={tol}"]), progress=False)
            t0 = time.perf_counter()
            s = sim.run().summary
            wall = time.perf_counter() - t0
            n, tm = s["n_steps"], s["timing"]
            t, a = np.asarray(sim.series["t"]), np.asarray(sim.series["A"])
            tp, pp = peak(t, a, 0.25, min(0.5, t[-1]))
            t5, p5 = peak(t, running_mean(t, a, 0.005), 0.25, min(0.5, t[-1]))
            win = (t >= 0.3) & (t <= 0.45)
            imp = float(np.trapezoid(a[win], t[win]))
            stats.setdefault(pol, []).append((pp, tp, p5, t5, imp, 1000 * wall / n, s["ppe_iterations_mean"],
                                              s["E_den_max"], s["E_div_max"]))
            records.setdefault(pol, []).append((t, a))
            print(f"reuse {int(k):3d} tol {float(tol):g}{f' member {member}' if args.ensemble else ''}: {n} steps, "
                  f"{1000 * wall / n:.1f} ms/step (set-up {1000 * tm['amg_setup'] / n:.1f}, CG "
                  f"{1000 * tm['cg_solve'] / n:.1f}), PCG it {s['ppe_iterations_mean']:.2f}, set-ups "
                  f"{'every step' if int(k) <= 1 else sim.stepper.solver.setups}; A raw peak {pp:.0f} Pa at "
                  f"{tp:.4f} s, 5 ms mean {p5:.0f} Pa at {t5:.4f} s, impulse {imp:.2f} Pa s", flush=True)
    if args.ensemble > 1:
        ensemble_report(stats, args.ensemble)
        mean_series_report(records)


def ensemble_report(stats, n):
    """Mean and standard deviation per policy, and each policy's difference from the first one's."""
    names = ("raw peak (Pa)", "time of raw peak (s)", "5 ms-mean peak (Pa)", "its time (s)", "impulse (Pa s)",
             "ms/step", "PCG iterations", "E_den max", "E_div max (1/s)")
    pols = list(stats)
    arr = {p: np.asarray(stats[p]) for p in pols}
    print(f"\nensemble of {n} members per policy (mean +- standard deviation; difference from {pols[0]} "
          "+- its standard error)")
    for j, name in enumerate(names):
        ref = arr[pols[0]][:, j]
        cells = []
        for p in pols:
            v = arr[p][:, j]
            cell = f"{p}: {v.mean():.5g} +- {v.std(ddof=1):.3g}"
            if p != pols[0]:
                d = v.mean() - ref.mean()
                se = np.sqrt(v.var(ddof=1) / n + ref.var(ddof=1) / n)
                cell += f" (diff {d:+.4g} +- {se:.3g}, {100 * d / ref.mean():+.1f} +- {100 * se / abs(ref.mean()):.1f} %)"
            cells.append(cell)
        print(f"  {name:22s} " + "; ".join(cells))


def mean_series_report(records):
    """Per policy, the first peak of the members' mean series at A (as the experiment's curve is the mean
    of eight measured series), raw and after a 5 ms running mean of each member, with bootstrap SEs."""
    from ispher.study.ensemble import ensemble_series, peak_statistics

    print("\nfirst peak (0.25-0.5 s) of the ensemble-mean series at A (+- bootstrap standard error)")
    for pol, runs in records.items():
        cells = []
        for label, width in (("raw", None), ("5 ms mean", 0.005)):
            grid, series = ensemble_series([{"t": t, "A": a} for t, a in runs], smooth=width)
            st = peak_statistics(grid, series["A"], (0.25, 0.5))
            cells.append(f"{label} {st['peak_of_mean']:.0f} +- {st['peak_of_mean_se']:.0f} Pa at "
                         f"{st['time_of_peak']:.4f} +- {st['time_of_peak_se']:.4f} s")
        print(f"  {pol}: " + "; ".join(cells))


if __name__ == "__main__":
    main()
