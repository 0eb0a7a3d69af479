"""Lee et al. (2011) dam break, thesis 5.2 / 5.5.1: the source-term weight alpha = 0, 0.03, 1 side by side.

    python tools/compare_alpha_lee2011.py [--d0 0.01] [--end 3.0] [--alphas 0,0.03,1] [--out DIR]
                                          [--set KEY=VALUE ...] [--no-run] [--fig-dir DIR]

Runs ``ispher sweep cases/dam_break_lee2011.yaml --vary ppe.alpha=...`` (one worker; members
already complete in DIR are skipped), then reads DIR/sweep.csv and each member's
probes.csv, diagnostics.csv and summary.json and

- prints, per alpha: status (and the guard's message when a member failed), the pressure at P
  in three windows named after the thesis's peaks (impact 0.3-0.8 s, "before 0.5 s";
  plunging 1.0-1.8 s, "around 1.3 s"; return bore 2.4-3.0 s, "about 2.8 s"), raw and as a
  5 ms running mean, and max / mean of E_den and E_div over the run;
- checks the thesis's statements (5.5.1): E_den stays under 1 % for alpha = 1, reaches
  about 24 % for alpha = 0, and is "only 2 % ~ 3 % larger" for the mixed source than for
  alpha = 1 (read as percentage points of E_den, the reading that fits "under 1 %"; the
  ratio is printed too);
- writes ``<DIR name>.png`` (into --fig-dir, default DIR): P(t) for the three alphas (5 ms mean over the raw series),
  E_den(t) and E_div(t).

The windows are the thesis's words, fixed before any run; nothing is fitted. A member that
failed is shown up to its last good step and named as failed.
"""
import argparse

import numpy as np

from _refdata import ROOT, add_run_options, load_run, peak_cell, pyplot, run_and_collect, running_mean, save_figure

CASE = ROOT / "cases" / "dam_break_lee2011.yaml"
WINDOWS = {"impact": (0.3, 0.8), "plunging": (1.0, 1.8), "return bore": (2.4, 3.0)}
MEAN_WIDTH = 0.005  # s
THESIS = {"E_den_max_alpha1": 0.01, "E_den_max_alpha0": 0.24, "mixed_minus_alpha1": (0.02, 0.03)}


def load_member(row, folder):
    return {"alpha": float(row["ppe.alpha"]), "row": row, **load_run(folder)}


def print_tables(members):
    print("\nmember status")
    for m in members:
        s = m["summary"]
        print(f"  alpha = {m['alpha']:<5g} {m['row']['status']:7s} steps {s.get('n_steps')}  to t = "
              f"{s.get('t_end', float('nan')):.3f} s  wall {s.get('wall_time_s', float('nan')):.0f} s  "
              f"fluid {s.get('n_fluid')}  {m['row'].get('reason') or ''}")
    print("\npressure at P (Pa): peak value@time per window, raw and 5 ms running mean")
    print(f"  {'alpha':>6s} {'':9s} " + " ".join(f"{w:>34s}" for w in WINDOWS))
    for m in members:
        t, p = m["probes"]["t"], m["probes"]["P"]
        pm = running_mean(t, p, MEAN_WIDTH)
        t_fail = float(t[-1]) if m["row"]["status"] != "ok" else None
        for kind, series in (("raw", p), ("5 ms mean", pm)):
            cells = [peak_cell(t, series, lo, hi, t_fail=t_fail) for lo, hi in WINDOWS.values()]
            print(f"  {m['alpha']:6g} {kind:9s} " + " ".join(f"{c:>34s}" for c in cells))
    print("\nerrors over the run (inner fluid particles; E_den = mean |rho - rho0|/rho0, E_div = mean |div u| 1/s)")
    print(f"  {'alpha':>6s} {'E_den max':>10s} {'at t':>6s} {'E_den mean':>11s} {'E_div max':>10s} {'at t':>6s} "
          f"{'E_div mean':>11s}")
    for m in members:
        d = m["diag"]
        i, j = int(np.argmax(d["E_den"])), int(np.argmax(d["E_div"]))
        print(f"  {m['alpha']:6g} {d['E_den'][i]:10.4f} {d['t'][i]:6.3f} {d['E_den'].mean():11.4f} "
              f"{d['E_div'][j]:10.3f} {d['t'][j]:6.3f} {d['E_div'].mean():11.3f}")


def print_thesis_check(members):
    by = {m["alpha"]: m for m in members}
    emax = {a: float(m["diag"]["E_den"].max()) for a, m in by.items()}
    print("\nthesis 5.5.1 statements (measured here; a failed member's value is up to its failure)")
    if 1.0 in emax:
        print(f"  alpha = 1 keeps E_den under 1 %: max {100 * emax[1.0]:.2f} % -> "
              f"{'yes' if emax[1.0] < THESIS['E_den_max_alpha1'] else 'NO'}")
    if 0.0 in emax:
        print(f"  alpha = 0 reaches about 24 %: max {100 * emax[0.0]:.2f} % ({emax[0.0] / 0.24:.2f} of 24 %)")
    mixed = [a for a in emax if 0.0 < a < 1.0]
    for a in mixed:
        if 1.0 in emax:
            lo, hi = THESIS["mixed_minus_alpha1"]
            diff = emax[a] - emax[1.0]
            print(f"  mixed (alpha = {a:g}) 2-3 % above alpha = 1: max E_den {100 * emax[a]:.2f} % vs "
                  f"{100 * emax[1.0]:.2f} %: {100 * diff:+.2f} points ({emax[a] / emax[1.0]:.2f} x) -> "
                  f"{'within 2-3 points' if lo <= diff <= hi else 'outside 2-3 points'}")
    for a in mixed:
        if 0.0 in emax:
            print(f"  mixed below alpha = 0: {100 * emax[a]:.2f} % vs {100 * emax[0.0]:.2f} % -> "
                  f"{'yes' if emax[a] < emax[0.0] else 'NO'}")
    ediv = {a: float(m["diag"]["E_div"].mean()) for a, m in by.items()}
    if 0.0 in ediv and 1.0 in ediv:
        print("  (thesis: alpha = 0 has about half the divergence error of alpha = 1, mixed about that of alpha = 0)"
              "\n  mean E_div: " + ", ".join(f"alpha = {a:g}: {v:.3f} 1/s" for a, v in sorted(ediv.items())))


def plot(members, fig_dir, name, title):
    plt = pyplot()
    fig, axes = plt.subplots(3, 1, figsize=(9, 9), sharex=True)
    for k, m in enumerate(members):
        t, p = m["probes"]["t"], m["probes"]["P"]
        label = f"alpha = {m['alpha']:g}" + ("" if m["row"]["status"] == "ok" else f" ({m['row']['status']})")
        axes[0].plot(t, p, lw=0.3, color=f"C{k}", alpha=0.35)
        axes[0].plot(t, running_mean(t, p, MEAN_WIDTH), lw=1.0, color=f"C{k}", label=label + ", 5 ms mean")
        axes[1].plot(m["diag"]["t"], 100 * m["diag"]["E_den"], lw=0.8, color=f"C{k}", label=label)
        axes[2].plot(m["diag"]["t"], m["diag"]["E_div"], lw=0.8, color=f"C{k}", label=label)
    axes[0].set_ylabel("pressure at P (Pa)")
    axes[1].set_ylabel("E_den (%)")
    axes[2].set_ylabel("E_div (1/s)")
    top = max(float(np.percentile(running_mean(m["probes"]["t"], m["probes"]["P"], MEAN_WIDTH), 99.9))
              for m in members)
    axes[0].set_ylim(-0.1 * top, 1.3 * top)
    save_figure(fig, axes, fig_dir, name, title=title, xlabel="t (s)")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--d0", type=float, default=0.01, help="particle spacing (m); thesis 0.01")
    ap.add_argument("--end", type=float, default=3.0, help="end time (s); thesis 3.0")
    ap.add_argument("--alphas", default="0,0.03,1")
    add_run_options(ap, out_help="sweep directory (default out/lee2011_alpha_d<D0>_t<END>)")
    args = ap.parse_args()
    out, found = run_and_collect(args, CASE, [f"ppe.alpha={args.alphas}"],
                                 default_out=ROOT / "out" / f"lee2011_alpha_d{args.d0:g}_t{args.end:g}",
                                 sets=[f"particles.spacing={args.d0}", f"time.end={args.end}"])
    members = [load_member(row, folder) for row, folder in found]
    members.sort(key=lambda m: m["alpha"])
    print_tables(members)
    print_thesis_check(members)
    plot(members, args.fig_dir or out, f"{out.name}.png",
         f"Lee et al. (2011) dam break, D0 = {args.d0:g} m, time.end = {args.end:g} s"
         + "".join(f", {s}" for s in args.set) + "\npressure at P (0.02 m up the right wall), E_den, E_div")


if __name__ == "__main__":
    main()
