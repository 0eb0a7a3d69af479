"""Linear stability of a case's time step about its initial (or settled) state, in seconds.

    python tools/step_stability.py CASE [--set KEY=VALUE ...]
                                   [--settle SECONDS] [--top N] [--eps E]

Builds the case, optionally steps it for --settle seconds at its largest Δt, differentiates
one step by finite differences (ispher.linear_stability) and prints the fastest-growing
modes: growth rate (1/s; positive grows, e-folding time 1/rate), frequency, the share of the
mode on particles within 2h of the free surface, its centroid, and its displacement share
(1: a drift of positions, 0: a velocity mode). Compare discretisation variants with their case
keys, e.g. ``--set shifting.constant=0.02``. For small cases (400 fluid particles: about 10 s on one core).

Example (docs/stability.md, "Linear stability of the tank at rest"):

    python tools/step_stability.py cases/hydrostatic.yaml --set particles.spacing=0.02
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from ispher.case import load_case  # noqa: E402
from ispher.linear_stability import linear_stability  # noqa: E402


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("case")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    ap.add_argument("--settle", type=float, default=0.0, help="seconds of steps before the Jacobian")
    ap.add_argument("--top", type=int, default=5)
    ap.add_argument("--eps", type=float, default=1e-6, help="perturbation, in D0 and D0/dt")
    args = ap.parse_args(argv)
    case = load_case(args.case, args.set)
    t0 = time.perf_counter()
    r = linear_stability(case, settle=args.settle, eps=args.eps, top=args.top)
    wall = time.perf_counter() - t0
    print(f"{args.case} {' '.join(args.set)}".rstrip())
    print(f"{r.n_fluid} fluid particles, dt = {r.dt:.3e} s, settled {args.settle:g} s, {wall:.1f} s wall; "
          f"{r.n_growing} modes grow faster than 0.01 /s")
    print("| rate (1/s) | e-folding (s) | frequency (Hz) | near the surface | centroid (m) | displacement share |")
    print("|---|---|---|---|---|---|")
    for m in r.modes:
        fold = f"{1.0 / m.rate:.1f}" if m.rate > 0 else "–"
        print(f"| {m.rate:+.4f} | {fold} | {m.frequency:.3f} | {100 * m.surface_share:.0f} % | "
              f"({m.centroid[0]:.3f}, {m.centroid[1]:.3f}) | {m.displacement_share:.4f} |")


if __name__ == "__main__":
    main()
