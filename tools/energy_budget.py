"""Energy budget of a run from its saved frames: kinetic and potential energy of the clear water,
and the drag dissipation inside porous zones.

    python tools/energy_budget.py RUN [RUN ...] [--every K]

For each saved frame (every K-th): KE = sum m |u|^2 / 2 and PE - PE(0) = sum m g (y - y0) over the
fluid particles outside the porous zones (m = rho0 D0^2, the lattice mass to within its
calibration), their sum, and, in porous zones (their polygons, as the engine assigns particles
to them), the rate at which the drag of thesis eq. 6.4 dissipates energy, per unit width: Darcy (mu/K_p) |u|^2 and
Forchheimer rho C_f n/sqrt(K_p) |u|^3 per unit volume (u the discharge velocity), integrated over
the zone's particles (volume D0^2 each) and, by the trapezoid rule over the frames, in time.
These are the drag force times u: eq. 6.4, du/dt = ... - (nu n/K_p) u - (C_f n^2/sqrt(K_p)) |u| u,
times the pore water's momentum per unit volume over u, rho/n. (Before session 26 the Forchheimer
term lacked the factor n and read 1/n = 2.6 times too high in the thesis's beds.)

What it is for: an inviscid wave's energy should stay constant, apart from what a paddle or a
porous bed puts in or takes out; a growing total is energy the numerics inject. PE(0) is the
first frame's, so a paddle's displacement (which raises the mean level) shows as potential
energy. Sampling at the output interval misses what happens between frames.
"""
from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tools"))
from _refdata import particle_frames  # noqa: E402


def budget(run: Path) -> list[dict]:
    """The budget rows of one run folder, one per saved frame (its case.yaml gives D0, rho0, nu
    and the porous zones)."""
    from scipy.integrate import cumulative_trapezoid

    from ispher.case import load_case
    from ispher.porous.zones import zone_index

    case = load_case(run / "case.yaml")
    d0, rho0, nu = case.particles.spacing, case.fluid.density, case.fluid.viscosity
    g = float(np.linalg.norm(case.fluid.gravity))
    m, vol = rho0 * d0 * d0, d0 * d0
    zones = case.porous.zones if case.porous else []
    polygons = [np.asarray(z.polygon, float) for z in zones]
    pe0 = None
    rows = []
    for fr in particle_frames(run):
        fluid = fr["kind"] == 0
        zone = zone_index(fr["x"], polygons)  # the engine's own membership (ispher.porous.media)
        clear = fluid & (zone < 0)
        if pe0 is None:  # particles that cross a zone's outline move between the sums (few, slowly)
            pe0 = m * g * fr["x"][clear, 1].sum()
        u2 = np.einsum("ij,ij->i", fr["u"], fr["u"])
        ke = 0.5 * m * u2[clear].sum()
        pe = m * g * fr["x"][clear, 1].sum() - pe0
        darcy = forch = 0.0
        for k, z in enumerate(zones):  # each zone's own K_p and C_f
            inside = fluid & (zone == k)
            darcy += rho0 * nu / z.permeability * u2[inside].sum() * vol
            forch += rho0 * z.cf * z.porosity / math.sqrt(z.permeability) * (u2[inside] ** 1.5).sum() * vol
        rows.append({"t": fr["t"], "ke": ke, "pe": pe, "darcy_w": darcy, "forchheimer_w": forch})
    ts = np.array([r["t"] for r in rows])
    for key in ("darcy", "forchheimer"):
        cum = cumulative_trapezoid([r[f"{key}_w"] for r in rows], ts, initial=0.0)
        for r, c in zip(rows, cum):
            r[f"{key}_j"] = float(c)
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+", type=Path)
    ap.add_argument("--every", type=int, default=4, help="print every K-th frame (the integral uses all)")
    args = ap.parse_args()
    for run in args.runs:
        rows = budget(run)
        print(f"\n## {run}\n\n| t (s) | KE (J/m) | PE - PE(0) (J/m) | KE + PE - PE(0) | drag dissipation rate, "
              "Darcy + Forchheimer (W/m) | dissipated so far (J/m) |\n|---|---|---|---|---|---|")
        for r in rows[::args.every] + ([rows[-1]] if (len(rows) - 1) % args.every else []):
            print(f"| {r['t']:.2f} | {r['ke']:.1f} | {r['pe']:.1f} | {r['ke'] + r['pe']:.1f} | "
                  f"{r['darcy_w']:.2f} + {r['forchheimer_w']:.2f} | {r['darcy_j'] + r['forchheimer_j']:.1f} |")


if __name__ == "__main__":
    main()
