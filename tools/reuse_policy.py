"""Effect of the multigrid-hierarchy reuse policy on time and on probe A, in one process.

    python tools/reuse_policy.py [--spacing 0.01] [--end 0.45] [--policy 1:1e-8 --policy 10:1e-8 ...]

Each ``--policy K:TOL`` runs the Hu & Kashiwagi dam break with ``ppe.amg_reuse_steps=K``
and ``ppe.tol=TOL`` one after the other (numba warmed first), and prints ms/step, the
AMG set-up and CG ms/step, PCG iterations, the number of set-ups, probe A's raw and
5 ms-mean peak and the pressure impulse over 0.30-0.45 s. Policies compared in one
invocation share the machine's state; the probe figures do not depend on it.
"""
import argparse
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tools"))
from _refdata import peak, running_mean  # noqa: E402  (tools/ is on the path)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--spacing", default="0.01")
    ap.add_argument("--end", default="0.45")
    ap.add_argument("--policy", action="append", default=None, help="K:TOL (repeatable)")
    args = ap.parse_args()
    policies = args.policy or ["1:1e-8", "10:1e-8", "1:1e-10", "10:1e-10"]
    from ispher.case import load_case
    from ispher.simulation import Simulation

    case_path = ROOT / "cases" / "dam_break_hu_kashiwagi.yaml"
    base = ["output.format=none", f"time.end={args.end}", f"particles.spacing={args.spacing}"]
    Simulation(load_case(case_path, overrides=base + ["time.end=0.002"]), progress=False).run()
    for pol in policies:
        k, tol = pol.split(":")
        sim = Simulation(load_case(case_path, overrides=base + [f"ppe.amg_reuse_steps={k}", f"ppe.tol={tol}"]),
                         progress=False)
        t0 = time.perf_counter()
        s = sim.run().summary
        wall = time.perf_counter() - t0
        n, tm = s["n_steps"], s["timing"]
        t, a = np.asarray(sim.series["t"]), np.asarray(sim.series["A"])
        tp, pp = peak(t, a, 0.25, min(0.5, t[-1]))
        t5, p5 = peak(t, running_mean(t, a, 0.005), 0.25, min(0.5, t[-1]))
        win = (t >= 0.3) & (t <= 0.45)
        print(f"reuse {int(k):3d} tol {float(tol):g}: {n} steps, {1000 * wall / n:.1f} ms/step (set-up "
              f"{1000 * tm['amg_setup'] / n:.1f}, CG {1000 * tm['cg_solve'] / n:.1f}), PCG it "
              f"{s['ppe_iterations_mean']:.2f}, set-ups {sim.stepper.solver.setups}; A raw peak {pp:.0f} Pa at "
              f"{tp:.4f} s, 5 ms mean {p5:.0f} Pa at {t5:.4f} s, impulse {np.trapezoid(a[win], t[win]):.2f} Pa s",
              flush=True)


if __name__ == "__main__":
    main()
