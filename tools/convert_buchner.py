"""Buchner (2002) sensor P1, normalised by TrixiParticles, to SI at H = 1 m for cases/dam_break_colagrossi.yaml.

    python tools/convert_buchner.py [--height 1.0] [--out cases/reference/buchner2002_P1_H1m.csv]

The shared file ``exp_pressure_sensor_P1.csv`` (see its README) holds ``time = t sqrt(g/H)``
and ``P1 = p / (rho g H)``, digitised by hand from Buchner's thesis. The experiment's water
column was H = 0.6 m; the case models the Colagrossi & Landrini (2003) scene at H = 1 m,
so the curve is rescaled by Froude similarity: ``t = time / sqrt(g/H)``,
``p = P1 rho g H`` with g = 9.81 m/s2, rho = 1000 kg/m3 (the values of the normalisation).
The output is ispher's reference format: leading ``#`` lines with the source and the
conversion, then the columns ``t`` (s) and ``value`` (Pa). Rows are written in the
source's order, with no smoothing or resampling.
"""
import argparse
import math
from pathlib import Path

from _refdata import G, RHO0, ROOT, SHARED_REF, read_columns

SOURCE = SHARED_REF / "exp_pressure_sensor_P1.csv"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--height", type=float, default=1.0, help="water column height H of the case (m)")
    ap.add_argument("--out", default=str(ROOT / "cases" / "reference" / "buchner2002_P1_H1m.csv"))
    args = ap.parse_args()
    data = read_columns(SOURCE)
    tscale, pscale = 1.0 / math.sqrt(G / args.height), RHO0 * G * args.height
    lines = [
        "# Buchner (2002) experiment, pressure sensor P1 (centre 0.267 H up the right wall), digitised by hand",
        "# source: TrixiParticles.jl validation/dam_break_2d/exp_pressure_sensor_P1.csv (commit 0c554cd1a3e0),",
        f"#   shared copy {SOURCE.name} in ../shared/reference/trixi_dambreak_2d/ (columns time = t sqrt(g/H), "
        "P1 = p/(rho g H))",
        f"# conversion (tools/convert_buchner.py, Froude scaling to H = {args.height:g} m): "
        f"t = time / sqrt(g/H) = time * {tscale:.6g} s, value = P1 * rho g H = P1 * {pscale:.6g} Pa "
        f"(g = {G}, rho = {RHO0:g})",
        "t,value",
    ]
    lines += [f"{t * tscale:.6g},{p * pscale:.6g}" for t, p in zip(data["time"], data["P1"])]
    Path(args.out).write_text("\n".join(lines) + "\n")
    print(f"wrote {args.out}: {len(data['time'])} rows, t = {data['time'][0] * tscale:.4f}..."
          f"{data['time'][-1] * tscale:.4f} s")


if __name__ == "__main__":
    main()
