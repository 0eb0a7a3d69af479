"""Solitary-wave run-up onto a beach house (Xiao & Huang 2008; thesis 4.3; CASES.md §4).

    python tools/validate_house.py [--out out/house] [--positions=-0.25,0,0.25,0.5,0.75]
                                   [--set KEY=VALUE ...] [--no-run] [--also DIR[=LABEL] ...]

Runs cases/solitary_runup_house.yaml once per house position h/R (R = 2.52 m, the RANS run-up
the thesis quotes), by --set geometry.structures.0.elevation=h, into OUT/h{h/R}. Prints, per
position, the peak of F_house = F/(rho g d^2) on the weather face in the first impact (the 2 s
from the wave's arrival, when the 0.1 s running mean first rises 0.02 above its still-water value;
raw, as that mean and as 0.5 s and 1 s means: :func:`first_impact`; later peaks, e.g. splash landing, are printed
apart) and its time (t sqrt(g/d), t0 = 0: the crest starts 150 m from the shoreline), against
what the thesis gives: 0.238 (thesis ISPH) and 0.236 (RANS) at h = -R/4; at h/R = 0.75, 0.5,
0.25, 0 it gives only the errors of its ISPH against RANS (12.3, 3.5, 2.8, 2.3 %), not the
values, so those positions are reported without a reference. Writes house_forces.png (one
force-time curve per position). ``--also DIR[=LABEL]`` reads another parent folder of runs at the same
positions (another D0, say: ``--set particles.spacing=0.1``), printed after --out's and plotted dashed.
Nothing is fitted.
"""
from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tools"))
from _refdata import (add_run_options, load_run, overlays, peak, pyplot, run_case, running_mean,  # noqa: E402
                      save_figure)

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


def first_impact(t: np.ndarray, f: np.ndarray) -> dict | None:
    """The first impact of a force record ``f(t)``: the wave has arrived at ``t0`` when the 0.1 s running mean
    first rises ARRIVAL_RISE above its still-water value (the median over the record's first half); the
    impact is the IMPACT_WINDOW seconds from t0. Returns the 0.1 s mean itself, the still value, t0, the raw
    peak, the peaks of the 0.1, 0.5 and 1 s running means (each ``(time, value)``) in that window and the 0.1 s
    mean's largest later peak; None if the mean never rises."""
    mean = running_mean(t, f, MEAN_WINDOW)
    still = float(np.median(mean[t < 0.5 * t[-1]]))  # before the wave arrives: the hydrostatic load
    hit = np.flatnonzero(mean > still + ARRIVAL_RISE)
    if hit.size == 0:
        return None
    t0 = float(t[hit[0]])
    window = (t0, t0 + IMPACT_WINDOW)
    return {"mean": mean, "still": still, "t0": t0, "raw": peak(t, f, *window), "later": peak(t, mean, window[1], t[-1]),
            "means": {w: peak(t, mean if w == MEAN_WINDOW else running_mean(t, f, w), *window)
                      for w in (MEAN_WINDOW, 0.5, 1.0)}}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    add_run_options(ap, out_help="parent folder of the runs (default out/house)")
    ap.add_argument("--positions", default="-0.25,0,0.25,0.5,0.75", help="house elevations h/R, comma-separated")
    ap.add_argument("--also", action="append", default=[], metavar="DIR[=LABEL]",
                    help="another parent folder of runs at the same positions (another D0, say), printed and "
                    "plotted beside --out's (dashed); repeatable; never run")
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
    sets = [(out, None)] + [(Path(folder), label) for folder, label in overlays(args.also)]
    for parent, label in sets:
        if label is not None:
            print(f"\n{label} ({parent}):")
        for hr in positions:
            report_position(ax, parent, hr, label, tau)
    ax.axhline(REF[-0.25]["RANS"], color="k", ls="--", lw=0.8, label="RANS peak at h = -R/4 (0.236)")
    ax.set_ylabel("F / (rho g d^2)")
    save_figure(fig, ax, args.fig_dir or out, "house_forces.png",
                title=f"beach house on a 1:20 beach: force on the weather face ({MEAN_WINDOW:g} s mean)",
                xlabel="t sqrt(g/d) (t0 = 0: crest 150 m from the shoreline)")


def run_spacing(folder: Path) -> float:
    """The particle spacing D0 of the run in ``folder`` (its resolved case.yaml), nan if it has none."""
    from ispher.case import load_case

    case = folder / "case.yaml"
    return load_case(case).particles.spacing if case.exists() else float("nan")


def report_position(ax, parent: Path, hr: float, label: str | None, tau: float) -> None:
    """Print the run at h/R = ``hr`` in ``parent`` against the thesis and plot its 0.1 s mean (dashed, and
    labelled ``label``, for an --also set)."""
    folder = folder_for(parent, hr)
    if not (folder / "probes.csv").exists():
        print(f"h = {hr:+.2f} R: no run in {folder}")
        return
    r = load_run(folder)
    s, pr = r["summary"], r["probes"]
    t, f = pr["t"], pr["F_house"]
    hit = first_impact(t, f)
    if hit is None:
        print(f"h = {hr:+.2f} R: the wave has not reached the house by {t[-1]:.2f} s")
        return
    (tr, fr), (tl, fl) = hit["raw"], hit["later"]
    tm, fm = hit["means"][MEAN_WINDOW]
    wider = ", ".join(f"{v:.3f} as a {w:g} s mean" for w, (_, v) in hit["means"].items() if w != MEAN_WINDOW)
    d0 = run_spacing(folder)
    line = (f"h = {hr:+.2f} R ({hr * R_RANS:+.2f} m): {s.get('status')} to {t[-1]:.2f} s "
            f"(D0 = {d0:g} m, {s.get('n_steps')} steps, {s.get('n_fluid')} fluid, {s.get('wall_time_s') or float('nan'):.0f} s wall); "
            f"still water {hit['still']:.4f}; first impact (arrival at t sqrt(g/d) = {hit['t0'] / tau:.1f}): peak "
            f"{fr:.3f} raw at {tr / tau:.1f}, {fm:.3f} as a {MEAN_WINDOW:g} s mean at {tm / tau:.1f} ({wider}); "
            "later: " + (f"{fl:.3f} as a mean at {tl / tau:.1f}" if np.isfinite(fl) else "none"))
    if hr in REF:
        ref = REF[hr]
        line += (f"; thesis {ref['thesis']}, RANS {ref['RANS']}: mean peak {fm / ref['RANS'] - 1:+.1%} of RANS")
    elif hr in THESIS_ERROR:
        line += f"; thesis: {THESIS_ERROR[hr]} % from RANS (values not given)"
    if s.get("status") != "ok":
        line += f"\n    stopped: {s.get('reason')}"
    print(line)
    name = f"h = {hr:+.2f} R, " + (label or f"D0 = {d0:g} m")
    ax.plot(t / tau, hit["mean"], ls="--" if label else "-", label=name)


if __name__ == "__main__":
    main()
