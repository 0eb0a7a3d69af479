"""Solitary-wave run-up onto a beach house (Xiao & Huang 2008; thesis 4.3; CASES.md §4).

    python tools/validate_house.py [--out out/house] [--positions=-0.25,0,0.25,0.5,0.75]
                                   [--set KEY=VALUE ...] [--no-run]

Runs cases/solitary_runup_house.yaml once per house position h/R (R = 2.52 m, the RANS run-up
the thesis quotes), by --set geometry.structures.0.elevation=h, into OUT/h{h/R}. Prints, per
position, the peak of F_house = F/(rho g d^2) on the weather face in the first impact (the 2 s
from the wave's arrival, when the 0.1 s running mean first rises 0.02 above its still-water value;
raw and as that mean; later peaks, e.g. splash landing, are printed apart) and its time (t sqrt(g/d), t0 = 0: the crest starts 150 m from the shoreline), against
what the thesis gives: 0.238 (thesis ISPH) and 0.236 (RANS) at h = -R/4; at h/R = 0.75, 0.5,
0.25, 0 it gives only the errors of its ISPH against RANS (12.3, 3.5, 2.8, 2.3 %), not the
values, so those positions are reported without a reference. Writes house_forces.png (one
force-time curve per position). Nothing is fitted.
"""
from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tools"))
from _refdata import add_run_options, load_run, peak, pyplot, run_case, running_mean, save_figure  # noqa: E402

CASE = ROOT / "cases" / "solitary_runup_house.yaml"
R_RANS = 2.52  # m, run-up without the house (thesis 4.3, RANS)
D, G = 5.0, 9.81
REF = {-0.25: {"thesis": 0.238, "RANS": 0.236}}
THESIS_ERROR = {0.75: 12.3, 0.5: 3.5, 0.25: 2.8, 0.0: 2.3}  # % of its ISPH against RANS, sign not given
MEAN_WINDOW = 0.1  # s
ARRIVAL_RISE = 0.02  # the wave has arrived when the mean force rises this far above its still-water value
IMPACT_WINDOW = 2.0  # s from the arrival: the first impact, whose peak the thesis tabulates


def folder_for(out: Path, h_over_r: float) -> Path:
    return out / f"h{h_over_r:+.2f}R"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    add_run_options(ap, out_help="parent folder of the runs (default out/house)")
    ap.add_argument("--positions", default="-0.25,0,0.25,0.5,0.75", help="house elevations h/R, comma-separated")
    args = ap.parse_args()
    out = Path(args.out or ROOT / "out" / "house")
    positions = [float(p) for p in args.positions.split(",")]
    if not args.no_run:
        for hr in positions:
            run_case(CASE, folder_for(out, hr), [f"geometry.structures.0.elevation={hr * R_RANS:.4f}"] + args.set)

    plt = pyplot()
    fig, ax = plt.subplots(figsize=(8, 4))
    tau = math.sqrt(D / G)
    print(f"\nF_house = F / (rho g d^2) on the weather face; time in sqrt(d/g) = {tau:.3f} s")
    for hr in positions:
        folder = folder_for(out, hr)
        if not (folder / "probes.csv").exists():
            print(f"h = {hr:+.2f} R: no run in {folder}")
            continue
        r = load_run(folder)
        s, pr = r["summary"], r["probes"]
        t, f = pr["t"], pr["F_house"]
        mean = running_mean(t, f, MEAN_WINDOW)
        still = float(np.median(mean[t < 0.5 * t[-1]]))  # before the wave arrives: the hydrostatic load
        hit = np.flatnonzero(mean > still + ARRIVAL_RISE)
        if hit.size == 0:
            print(f"h = {hr:+.2f} R: the wave has not reached the house by {t[-1]:.2f} s")
            continue
        t0 = float(t[hit[0]])  # the first impact's window: IMPACT_WINDOW seconds from the arrival
        tr, fr = peak(t, f, t0, t0 + IMPACT_WINDOW)
        tm, fm = peak(t, mean, t0, t0 + IMPACT_WINDOW)
        tl, fl = peak(t, mean, t0 + IMPACT_WINDOW, t[-1])
        line = (f"h = {hr:+.2f} R ({hr * R_RANS:+.2f} m): {s.get('status')} to {t[-1]:.2f} s "
                f"({s.get('n_steps')} steps, {s.get('n_fluid')} fluid, {s.get('wall_time_s') or float('nan'):.0f} s wall); "
                f"still water {still:.4f}; first impact (arrival at t sqrt(g/d) = {t0 / tau:.1f}): peak {fr:.3f} raw "
                f"at {tr / tau:.1f}, {fm:.3f} as a {MEAN_WINDOW:g} s mean at {tm / tau:.1f}; later: "
                + (f"{fl:.3f} as a mean at {tl / tau:.1f}" if np.isfinite(fl) else "none"))
        if hr in REF:
            ref = REF[hr]
            line += (f"; thesis {ref['thesis']}, RANS {ref['RANS']}: mean peak {fm / ref['RANS'] - 1:+.1%} of RANS")
        elif hr in THESIS_ERROR:
            line += f"; thesis: {THESIS_ERROR[hr]} % from RANS (values not given)"
        if s.get("status") != "ok":
            line += f"\n    stopped: {s.get('reason')}"
        print(line)
        ax.plot(t / tau, running_mean(t, f, MEAN_WINDOW), label=f"h = {hr:+.2f} R")
    ax.axhline(REF[-0.25]["RANS"], color="k", ls="--", lw=0.8, label="RANS peak at h = -R/4 (0.236)")
    ax.set_ylabel("F / (rho g d^2)")
    save_figure(fig, ax, args.fig_dir or out, "house_forces.png",
                title=f"beach house on a 1:20 beach: force on the weather face ({MEAN_WINDOW:g} s mean)",
                xlabel="t sqrt(g/d) (t0 = 0: crest 150 m from the shoreline)")


if __name__ == "__main__":
    main()
