"""Tsunami-like bore on a vertical wall (Robertson et al. 2013; thesis 5.3; CASES.md §5).

    python tools/validate_bore.py [--out out/bore_small] [--set KEY=VALUE ...] [--no-run]
                                  [--alpha 0 --alpha 1] [--large]

Runs cases/tsunami_bore_robertson.yaml (the small wave, H = 0.532 m, D0 = 0.088 m; ``--large``:
H = 1.064 m, D0 = 0.1 m), then prints the peak of the wall force F_wall (N/m, raw and as a
50 ms running mean) and its time against the thesis's 17.67 s (small) or 14.63 s (large),
from the start of propagation. Each ``--alpha A`` also runs the case at ppe.alpha = A (into
``--out``_alphaA) and prints its peak against the case's own α. The thesis reports α = 1
over-predicting the peak force by 55-60 % and α = 0 under-predicting it by 65-70 % (against
the experiment, whose force is not in ../shared/reference: here the pure schemes are compared
with the mixed α instead, which is what can be measured). Writes bore_force.png. Nothing is fitted.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path


ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tools"))
from _refdata import add_run_options, load_run, peak, pyplot, run_case, running_mean, save_figure  # noqa: E402

CASE = ROOT / "cases" / "tsunami_bore_robertson.yaml"
T_PEAK = {"small": 17.67, "large": 14.63}  # thesis 5.3, s from the start
THESIS_PURE = {1.0: "+55 to +60 %", 0.0: "-65 to -70 %"}  # thesis 5.3, peak force against the experiment
LARGE = ["waves.solitary.amplitude=1.064", "particles.spacing=0.1"]
MEAN_WINDOW = 0.05  # s
# the start-up transient (the standing water at the wall settling under the PPE's first steps,
# 575 N/m at 0.05 s against the hydrostatic 441 N/m) is no impact: the bore needs more than 5 s
# to travel from the wave maker to the wall, so peaks are taken after this time
STARTUP = 1.0  # s


def force_peak(folder: Path) -> dict:
    """Status and the wall force's peak (raw and running mean) of one run folder."""
    r = load_run(folder)
    s, pr = r["summary"], r["probes"]
    t, f = pr["t"], pr["F_wall"]
    t_raw, f_raw = peak(t, f, STARTUP, t[-1])
    t_mean, f_mean = peak(t, running_mean(t, f, MEAN_WINDOW), STARTUP, t[-1])
    return {"status": s.get("status"), "reason": s.get("reason"), "t_end": float(t[-1]),
            "steps": s.get("n_steps"), "wall_s": s.get("wall_time_s"), "n_fluid": s.get("n_fluid"),
            "t": t, "f": f, "raw": (t_raw, f_raw), "mean": (t_mean, f_mean)}


def comparable(res: dict, base: dict) -> bool:
    """Whether two runs' peaks compare: the case alpha's run completed and both ran past its peak
    (a run that stopped before the bore arrived has no impact peak, only its start-up)."""
    t_peak = base["mean"][0]
    return res["t_end"] >= t_peak + MEAN_WINDOW and base["t_end"] >= t_peak + MEAN_WINDOW and base["status"] == "ok"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    add_run_options(ap, out_help="run folder (default out/bore_small or out/bore_large)")
    ap.add_argument("--alpha", action="append", type=float, default=[],
                    help="also run at this ppe.alpha and compare its peak with the case's α")
    ap.add_argument("--large", action="store_true", help="the large wave: H = 1.064 m, D0 = 0.1 m")
    args = ap.parse_args()
    which = "large" if args.large else "small"
    out = Path(args.out or ROOT / "out" / f"bore_{which}")
    sets = (LARGE if args.large else []) + args.set
    folders = {None: out, **{a: out.with_name(f"{out.name}_alpha{a:g}") for a in args.alpha}}
    if not args.no_run:
        for a, folder in folders.items():
            run_case(CASE, folder, sets + ([] if a is None else [f"ppe.alpha={a:g}"]))

    results = {a: force_peak(folder) for a, folder in folders.items()}
    base = results[None]
    print(f"\n{which} wave; thesis: peak force at {T_PEAK[which]} s after the start")
    for a, res in results.items():
        label = "case alpha" if a is None else f"alpha = {a:g}"
        (tr, fr), (tm, fm) = res["raw"], res["mean"]
        line = (f"{label:>11}: {res['status']} to {res['t_end']:.2f} s ({res['steps']} steps, {res['n_fluid']} fluid, "
                f"{res['wall_s'] or float('nan'):.0f} s wall); peak {fr:.0f} N/m at {tr:.2f} s raw, "
                f"{fm:.0f} N/m at {tm:.2f} s as a {MEAN_WINDOW * 1e3:.0f} ms mean "
                f"({tm - T_PEAK[which]:+.2f} s against the thesis)")
        if a is not None:
            if comparable(res, base):
                line += (f"; peak / case alpha's: raw {fr / base['raw'][1] - 1:+.0%}, "
                         f"mean {fm / base['mean'][1] - 1:+.0%}")
            else:
                line += (f"; no ratio: this run ends at {res['t_end']:.2f} s and the case alpha's at "
                         f"{base['t_end']:.2f} s, and both must pass the case alpha's peak at {base['mean'][0]:.2f} s")
            line += f" (thesis, against the experiment: {THESIS_PURE.get(a, 'not reported')})"
        if res["status"] != "ok":
            line += f"\n             stopped: {res['reason']}"
        print(line)

    plt = pyplot()
    fig, ax = plt.subplots(figsize=(8, 4))
    for a, res in results.items():
        ax.plot(res["t"], running_mean(res["t"], res["f"], MEAN_WINDOW),
                label=("case alpha" if a is None else f"alpha = {a:g}") + f", {MEAN_WINDOW * 1e3:.0f} ms mean")
    ax.axvline(T_PEAK[which], color="k", ls="--", lw=0.8, label=f"thesis peak time {T_PEAK[which]} s")
    ax.set_ylabel("force on the wall (N/m)")
    save_figure(fig, ax, args.fig_dir or out, "bore_force.png",
                title=f"Robertson bore, {which} wave: force on the vertical wall at x = 83 m",
                xlabel="t (s), from the start of propagation")


if __name__ == "__main__":
    main()
