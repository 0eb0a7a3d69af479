"""Hu & Kashiwagi (2004) dam break, thesis 4.2: pressure at probe A vs experiment and thesis.

    python tools/validate_dam_break.py [--out out/validate_hk] [--set KEY=VALUE ...]

Runs cases/dam_break_hu_kashiwagi.yaml (D0 = 0.004 m, alpha = 0.05, 1.0 s), then
prints the first peak (0.25 s < t < 0.5 s) and the second peak (0.6 s < t < 0.9 s)
against the reference numbers the thesis quotes, for probe A (the thesis's two-particle
interpolation) and A_face (a 10 mm sensor face, an assumption), each raw (one step) and
as a 5 ms running mean (the experiment's sampling is not stated; ISPH impact pressure
has single-step spikes), max E_den, and writes ``pressure_A.png``. The reference
numbers are the thesis's (experiment read from its text); nothing here is fitted to them.
"""
import argparse
import json
import subprocess
import sys
from pathlib import Path

import numpy as np

from _refdata import ROOT, peak, running_mean

REF = {  # thesis 4.2 (CASES.md §1)
    "exp_first": (0.348, 1576.90), "thesis_first": (0.347, 1668.23), "khayyer_first": (0.345, 1762.19),
    "exp_second": (0.750, 1192.30), "thesis_second": (0.737, 1222.93), "thesis_E_den_max": 0.016,
}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default=str(ROOT / "out" / "validate_hk"))
    ap.add_argument("--set", action="append", default=[])
    ap.add_argument("--no-run", action="store_true", help="only analyse an existing --out")
    args = ap.parse_args()
    out = Path(args.out)
    if not args.no_run:
        cmd = [sys.executable, "-m", "ispher", "run", str(ROOT / "cases" / "dam_break_hu_kashiwagi.yaml"),
               "--out", str(out)] + [x for s in args.set for x in ("--set", s)]
        subprocess.run(cmd, check=False)
    s = json.loads((out / "summary.json").read_text())
    data = np.genfromtxt(out / "probes.csv", delimiter=",", names=True)
    t, p = data["t"], data["A"]
    print(f"status {s['status']} {s.get('reason') or ''}")
    print(f"steps {s['n_steps']}  wall {s['wall_time_s']:.1f} s  fluid {s['n_fluid']}  to t = {s['t_end']:.3f} s")
    e_t, e_p = REF["exp_first"]
    e2_t, e2_p = REF["exp_second"]
    for name in [n for n in data.dtype.names if n.startswith("A")]:
        for label, series in (("raw", data[name]), ("5 ms mean", running_mean(t, data[name], 0.005))):
            t1, p1 = peak(t, series, 0.25, 0.5)
            line = (f"{name:6s} {label:9s} first peak {p1:8.1f} Pa at {t1:.3f} s ({100 * (p1 - e_p) / e_p:+6.1f} %, "
                    f"{t1 - e_t:+.3f} s)")
            if t[-1] > 0.9:
                t2, p2 = peak(t, series, 0.6, 0.9)
                line += f" | second {p2:7.1f} Pa at {t2:.3f} s ({100 * (p2 - e2_p) / e2_p:+6.1f} %, {t2 - e2_t:+.3f} s)"
            print(line)
    print(f"reference: exp first {e_p} Pa at {e_t} s, second {e2_p} Pa at {e2_t} s; thesis ISPH first "
          f"{REF['thesis_first'][1]} Pa at {REF['thesis_first'][0]} s, second {REF['thesis_second'][1]} Pa at "
          f"{REF['thesis_second'][0]} s")
    print(f"E_den_max {s['E_den_max']:.4f} (thesis {REF['thesis_E_den_max']}); wall crossings {s['wall_crossings']}, "
          f"wall contacts {s.get('wall_contacts')}")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8, 4))
    ax.plot(t, p, lw=0.5, color="0.6", label=f"ispher A, raw (alpha = {s.get('alpha')})")
    ax.plot(t, running_mean(t, p, 0.005), lw=1.0, label="ispher A, 5 ms mean")
    if "A_face" in data.dtype.names:
        ax.plot(t, running_mean(t, data["A_face"], 0.005), lw=1.0, label="ispher A_face (10 mm), 5 ms mean")
    for key, mk in (("exp_first", "ko"), ("exp_second", "ko"), ("thesis_first", "r^"), ("thesis_second", "r^"),
                    ("khayyer_first", "gs")):
        ax.plot(*REF[key], mk, label=key.replace("_", " "))
    ax.set_xlabel("t (s)")
    ax.set_ylabel("pressure at A (Pa)")
    ax.set_ylim(-500, 3000)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out / "pressure_A.png", dpi=120)
    print(f"wrote {out / 'pressure_A.png'}")


if __name__ == "__main__":
    main()
