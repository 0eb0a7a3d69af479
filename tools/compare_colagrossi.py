"""Colagrossi & Landrini (2003) dam break, thesis 5.4: right-wall pressure against Buchner (2002) P1.

    python tools/compare_colagrossi.py [--d0 0.02[,0.04,...]] [--end 2.4] [--out DIR] [--set KEY=VALUE ...]
                                       [--no-run] [--fig-dir DIR]

Runs ``ispher sweep cases/dam_break_colagrossi.yaml --vary particles.spacing=D0[,...]`` (one
worker; complete members are skipped), mixed source term with the case's alpha (auto from
H/L, recorded in each member's case.yaml). Everything is compared in the normalisation of the
shared data (../shared/reference/trixi_dambreak_2d/README.md): t* = t sqrt(g/H),
p* = p / (rho g H), H = 1 m the column height of the case, g = 9.81, rho = 1000.

- Buchner P1 (experiment, hand-digitised; ``exp_pressure_sensor_P1.csv``) is the reference;
  Marrone et al.'s (2011) delta-SPH at H/dx = 40, 80, 320 (``sim_pressure_sensor_P1.csv``)
  is the peer, measured against Buchner the same way; the ``exp`` column of that file (the
  experiment as Marrone plotted it) shows how far two digitisations of one curve differ.
- RMS error of p* over the experiment's span (its sample times, t* = 2.03...7.30): each
  curve is interpolated linearly at Buchner's times. For ispher raw (every step) and a
  running mean over dt* = 0.05 (16 ms at H = 1 m; the sensor's sampling is not stated).
  RMS_c is the same over the span every curve covers (up to the earliest end of an ispher run),
  so that curves of unequal length compare on equal terms.
- Peaks (one marked '(failure)' lies in the last 0.03 s of a failed run: the blow-up): the first impact (t* 2-4; Buchner ~0.69 at 2.77) and the largest (t* 5-7; Buchner
  0.877 at 5.83, the plunging-jet peak "around 6" of the thesis).
- Probes P1 (0.267 H, Buchner's sensor centre) and P1_02H (0.2 H, where many SPH codes probe).
Writes ``<DIR name>.png`` (into --fig-dir, default DIR). Nothing is fitted.
"""
import argparse
import math

import numpy as np

from _refdata import FAILURE_TAIL_S, G, RHO0, ROOT, SHARED_REF, add_run_options, load_run, peak_cell, pyplot, \
    read_columns, rms_error, run_and_collect, running_mean, save_figure

CASE = ROOT / "cases" / "dam_break_colagrossi.yaml"
H = 1.0            # m, the column height of the case
MEAN_WIDTH = 0.05  # in t*
WINDOWS = {"first impact": (2.0, 4.0), "largest": (5.0, 7.0)}
PROBES = ("P1", "P1_02H")


def references():
    exp = read_columns(SHARED_REF / "exp_pressure_sensor_P1.csv")
    sim = read_columns(SHARED_REF / "sim_pressure_sensor_P1.csv")
    curves = {"Buchner P1 (exp)": (exp["time"], exp["P1"])}
    curves["exp as in Marrone fig."] = (sim["time"], sim["exp"])
    for col in ("h40", "h80", "h320"):
        curves[f"delta-SPH H/dx={col[1:]}"] = (sim["time"], sim[col])
    return curves


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--d0", default="0.02", help="particle spacing(s), comma list (m); thesis 0.02")
    ap.add_argument("--end", type=float, default=2.4)
    add_run_options(ap, out_help="sweep directory (default out/colagrossi_t<END>)")
    args = ap.parse_args()
    out, found = run_and_collect(args, CASE, [f"particles.spacing={args.d0}"],
                                 default_out=ROOT / "out" / f"colagrossi_t{args.end:g}", sets=[f"time.end={args.end}"])
    tscale, pscale = math.sqrt(G / H), RHO0 * G * H
    refs = references()
    t_exp, p_exp = refs["Buchner P1 (exp)"]
    curves = {}  # label -> (t*, p*, is_ispher)
    failed_at = {}  # label -> t* of the last good step of a failed run
    for row, folder in found:
        run = load_run(folder)
        s = run["summary"]
        print(f"D0 = {row['particles.spacing']} m: {row['status']}, steps {s.get('n_steps')}, to t = "
              f"{s.get('t_end', np.nan):.3f} s (t* = {s.get('t_end', np.nan) * tscale:.2f}), wall "
              f"{s.get('wall_time_s', np.nan):.0f} s, fluid {s.get('n_fluid')}, alpha {s.get('alpha')}, "
              f"E_den_max {s.get('E_den_max', np.nan):.4f} {row.get('reason') or ''}")
        data = run["probes"]
        ts = data["t"] * tscale
        for probe in PROBES:
            ps = data[probe] / pscale
            name = f"ispher D0={row['particles.spacing']} {probe}"
            curves[name + " raw"] = (ts, ps, True)
            if row["status"] != "ok" and ts.size:
                failed_at[name + " raw"] = failed_at[name + " mean"] = float(ts[-1])
            curves[name + " mean"] = (ts, running_mean(ts, ps, MEAN_WIDTH), True)
    for label, (t, p) in refs.items():
        if label != "Buchner P1 (exp)":
            curves[label] = (t, p, False)
    print(f"\nagainst Buchner P1 over t* = {t_exp.min():.2f}...{t_exp.max():.2f} ({t_exp.size} points); p* = p/(rho g H)")
    ends = [float(t[-1]) for label, (t, _, is_ispher) in curves.items() if is_ispher and t.size]
    t_common = min([float(t_exp.max()), *ends])
    m_common = t_exp <= t_common
    print(f"  RMS: over each curve's own span (n points); RMS_c: over t* <= {t_common:.2f}, the span every curve "
          "covers")
    print(f"  {'curve':40s} {'RMS p*':>7s} {'n':>4s} {'RMS_c':>6s} " + " ".join(f"{w + ' peak':>22s}" for w in WINDOWS))
    exp_peaks = " ".join(f"{peak_cell(t_exp, p_exp, lo, hi, fmt='{v:.3f}@{t:.2f}'):>22s}" for lo, hi in WINDOWS.values())
    print(f"  {'Buchner P1 (exp)':40s} {'':>7s} {'':>4s} {'':>6s} {exp_peaks}")
    for label, (t, p, _) in curves.items():
        rms, n = rms_error(t_exp, p_exp, t, p)
        rms_c, _ = rms_error(t_exp[m_common], p_exp[m_common], t, p)
        cells = [peak_cell(t, p, lo, hi, t_fail=failed_at.get(label), tail=FAILURE_TAIL_S * tscale,
                           fmt="{v:.3f}@{t:.2f}") for lo, hi in WINDOWS.values()]
        pk = " ".join(f"{c:>22s}" for c in cells)
        print(f"  {label:40s} {rms:7.3f} {n:4d} {rms_c:6.3f} {pk}")
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(10, 5))
    ax.plot(t_exp, p_exp, "k.-", lw=0.8, ms=3, label="Buchner (2002) P1, experiment")
    colours = iter(["C0", "C1", "C4", "C5", "C6", "C7", "C8", "C9"] * 4)
    for label, (t, p, is_ispher) in curves.items():
        if is_ispher and label.endswith("raw"):
            colour = next(colours)  # the raw series (faint) and its running mean share a colour
            if " P1 " in label:
                ax.plot(t, p, lw=0.3, color=colour, alpha=0.25)
        elif is_ispher and label.endswith("mean"):
            ax.plot(t, p, lw=1.1, color=colour,
                    label=label + f" (dt* = {MEAN_WIDTH}" + ("; raw faint)" if " P1 " in label else ")"))
        elif label.startswith("delta-SPH H/dx=40"):
            ax.plot(t, p, lw=0.9, ls="--", color="C2", label=f"Marrone et al. (2011) {label}")
        elif label.startswith("delta-SPH H/dx=320"):
            ax.plot(t, p, lw=0.9, ls=":", color="C3", label=f"Marrone et al. (2011) {label}")
    ax.set_xlim(1.5, args.end * tscale)
    ax.set_ylim(-0.3, 2.0)
    ax.set_ylabel("p / (rho g H)")
    save_figure(fig, ax, args.fig_dir or out, f"{out.name}.png", xlabel="t sqrt(g/H)",
                title="Colagrossi & Landrini dam break (H = 1 m): right-wall pressure, mixed source term")


if __name__ == "__main__":
    main()
