"""Hu & Kashiwagi (2004) dam break, thesis 4.5: pressure at A with and without SPS turbulence.

    python tools/compare_sps_hk.py [--d0 0.01] [--end 1.0] [--cs 0.25] [--out DIR] [--set KEY=VALUE ...]
                                   [--no-run] [--fig-dir DIR]

Runs ``ispher sweep cases/dam_break_hu_kashiwagi.yaml --vary "physics.turbulence=null,{model: sps,
cs: C_s}"`` (one worker; members already complete are skipped) and compares probe A (and
A_face, the 10 mm face of the case) with the experiment's two peaks, the only experimental
numbers available here (thesis 4.2: first 1576.9 Pa at 0.348 s, second 1192.3 Pa at 0.750 s):
the raw peak (one step) and the 5 ms running-mean peak in the windows 0.25-0.5 s and
0.6-0.9 s, their errors, and the ratio |error with SPS| / |error without|. The thesis says
SPS (C_s ~ 0.25) "reduced the prediction errors after both the first and second pressure
peaks by about 50 %" (a ratio of about 0.5); it compares with the experiment's time series,
which is not available here, so the peaks are the measure. Writes ``<DIR name>.png`` (into --fig-dir, default DIR).
"""
import argparse

import numpy as np

from _refdata import ROOT, add_run_options, load_run, peak, pyplot, run_and_collect, running_mean, save_figure

CASE = ROOT / "cases" / "dam_break_hu_kashiwagi.yaml"
EXPERIMENT = {"first": (0.348, 1576.9, (0.25, 0.5)), "second": (0.750, 1192.3, (0.6, 0.9))}
MEAN_WIDTH = 0.005  # s
PROBES = ("A", "A_face")


def label(row):
    return "no SPS" if row["physics.turbulence"] in ("", "None", "null") else "SPS"


def peak_errors(t, p, t_fail=None):
    """{(peak, kind): (t, value, relative error)} for the raw series and its 5 ms running mean; NaN
    for a window the run did not reach in full (a failed run's ``t_fail`` before the window's end)."""
    out = {}
    for kind, series in (("raw", p), ("5 ms mean", running_mean(t, p, MEAN_WIDTH))):
        for name, (_, value, (lo, hi)) in EXPERIMENT.items():
            tp, vp = peak(t, series, lo, hi) if t_fail is None or t_fail >= hi else (np.nan, np.nan)
            out[(name, kind)] = (tp, vp, (vp - value) / value)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--d0", type=float, default=0.01)
    ap.add_argument("--end", type=float, default=1.0)
    ap.add_argument("--cs", type=float, default=0.25, help="Smagorinsky constant (thesis 4.5: about 0.25)")
    ap.add_argument("--wall-strain", default="no_slip", choices=("no_slip", "none"),
                    help="physics.turbulence.wall_strain of the SPS member")
    add_run_options(ap, out_help="sweep directory (default out/hk_sps_d<D0>_t<END>)")
    args = ap.parse_args()
    out, found = run_and_collect(args, CASE, [f"physics.turbulence=null,{{model: sps, cs: {args.cs:g}, wall_strain: {args.wall_strain}}}"],
                                 default_out=ROOT / "out" / f"hk_sps_d{args.d0:g}_t{args.end:g}",
                                 sets=[f"particles.spacing={args.d0}", f"time.end={args.end}"])
    runs = []
    for row, folder in found:
        run = load_run(folder)
        s = run["summary"]
        runs.append((label(row), row, s, run["probes"]))
        print(f"{label(row):7s} {row['status']:7s} steps {s.get('n_steps')} to t = {s.get('t_end', np.nan):.3f} s, "
              f"wall {s.get('wall_time_s', np.nan):.0f} s, fluid {s.get('n_fluid')}, "
              f"E_den_max {s.get('E_den_max', np.nan):.4f} {row.get('reason') or ''}")
    runs.sort(key=lambda r: r[0] != "no SPS")
    errors = {(lab, probe): peak_errors(data["t"], data[probe],
                                        t_fail=None if row["status"] == "ok" else float(data["t"][-1]))
              for lab, row, _, data in runs for probe in PROBES}
    print("\npeaks at the wall (Pa at s) and error against the experiment "
          f"(first {EXPERIMENT['first'][1]} Pa at {EXPERIMENT['first'][0]} s, "
          f"second {EXPERIMENT['second'][1]} Pa at {EXPERIMENT['second'][0]} s)")
    print(f"  {'run':7s} {'probe':7s} {'kind':10s} {'first peak':>26s} {'second peak':>26s}")
    for (lab, probe), e in errors.items():
        for kind in ("raw", "5 ms mean"):
            cells = [f"{e[(n, kind)][1]:7.0f}@{e[(n, kind)][0]:.3f} ({100 * e[(n, kind)][2]:+6.1f} %)"
                     if np.isfinite(e[(n, kind)][1]) else "(not reached in full)" for n in EXPERIMENT]
            print(f"  {lab:7s} {probe:7s} {kind:10s} {cells[0]:>26s} {cells[1]:>26s}")
    labels = [r[0] for r in runs]
    if "SPS" in labels and "no SPS" in labels:
        print("\n|error with SPS| / |error without SPS| (thesis: about 0.5)")
        for probe in PROBES:
            for kind in ("raw", "5 ms mean"):
                ratios = []
                for name in EXPERIMENT:
                    a, b = errors[("SPS", probe)][(name, kind)][2], errors[("no SPS", probe)][(name, kind)][2]
                    ratios.append(f"{name} {abs(a) / abs(b):.2f}" if np.isfinite(a) and np.isfinite(b) and b else
                                  f"{name} n/a")
                print(f"  {probe:7s} {kind:10s} " + ", ".join(ratios))
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(9, 4.5))
    for k, (lab, _, s, data) in enumerate(runs):
        ax.plot(data["t"], data["A"], lw=0.3, color=f"C{k}", alpha=0.35)
        ax.plot(data["t"], running_mean(data["t"], data["A"], MEAN_WIDTH), lw=1.0, color=f"C{k}",
                label=f"{lab}: A, 5 ms mean (raw faint)")
    for name, (t, v, _) in EXPERIMENT.items():
        ax.plot(t, v, "ko", mfc="none", ms=8, label="experiment" if name == "first" else None)
    ax.set_ylim(-300, 4000)
    ax.set_ylabel("pressure at A (Pa)")
    save_figure(fig, ax, args.fig_dir or out, f"{out.name}.png", xlabel="t (s)",
                title=f"Hu & Kashiwagi dam break, D0 = {args.d0:g} m: with and without SPS (C_s = {args.cs:g})")


if __name__ == "__main__":
    main()
