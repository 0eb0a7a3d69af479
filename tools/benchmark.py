"""Where the time of a run goes: particles, steps, wall time, particle-steps/s, share of each phase.

    python tools/benchmark.py [CASE] [--set KEY=VALUE ...]   (default: the Hu & Kashiwagi dam break, 0.2 s)

Runs the case twice in this process (the first run warms the numba cache and
is not reported) and reports the second. Shares are of the total wall time; ratios
are measured in the same run, so they survive a noisy machine better than seconds.
"""
import argparse
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("case", nargs="?", default=str(ROOT / "cases" / "dam_break_hu_kashiwagi.yaml"))
    ap.add_argument("--set", action="append", default=[])
    args = ap.parse_args()
    from ispher.case import load_case
    from ispher.simulation import Simulation

    overrides = ["time.end=0.2", "output.format=none"] + args.set
    case = load_case(args.case, overrides=overrides)
    warm = load_case(args.case, overrides=overrides + ["time.end=0.002"])
    Simulation(warm, progress=False).run()
    t0 = time.perf_counter()
    res = Simulation(case, progress=False).run()
    wall = time.perf_counter() - t0
    s = res.summary
    n = s["n_fluid"] + s["n_boundary"]
    print(f"case {case.name}: D0 = {case.particles.spacing} m, to t = {s['t_end']:.3f} s, status {s['status']}")
    print(f"particles: {s['n_fluid']} fluid + {s['n_boundary']} boundary = {n}")
    print(f"steps {s['n_steps']}, wall {wall:.2f} s, {1000 * wall / s['n_steps']:.2f} ms/step, "
          f"{s['n_fluid'] * s['n_steps'] / wall / 1e6:.3f} M fluid-particle-steps/s, "
          f"PPE iterations mean {s['ppe_iterations_mean']:.1f}")
    tim = s["timing"]
    solve = tim["amg_setup"] + tim["cg_solve"]
    for k in ("neighbours", "operators", "ppe_assembly", "amg_setup", "cg_solve", "output", "probes", "build"):
        print(f"  {k:13s} {tim[k]:8.3f} s  {100 * tim[k] / wall:5.1f} %")
    print(f"  step / (AMG set-up + CG solve) = {wall / solve:.2f}")


if __name__ == "__main__":
    main()
