"""Stability at the extremes: where the method breaks, written into docs/stability.md.

1. **Courant ladder** on the coarse Hu & Kashiwagi dam break: ``ispher sweep`` over
   ``particles.spacing`` x ``time.cfl`` (to 10, the schema's bound) to ``--end`` (1 s), and
   the same at α = 0 and α = 1 (the two pure source terms), and α = 0, 0.05, 1 at the coarse
   resolution of 10 particles over the water column (D0 = 0.012 m). Each member either reaches
   the end or stops on a guard; the table gives the guard, the time and the step it fired
   at, and its message.
2. **Hydrostatic hold**: ``cases/hydrostatic.yaml`` at rest for ``--hold`` (20 s) at each
   ``--hold-spacings`` (0.04 m: 10 particles over the 0.4 m depth), sampled every second
   by :class:`ispher.stability.RestMonitor`: pressure against ρ g (H − y) at the bottom and
   at mid-depth, the largest drift from the start (in D0) and speed, particles outside
   the tank, wall crossings.
3. **Solitary waves**: ``cases/solitary_flat.yaml`` at the coarse D0 = 0.015 m (10 particles
   over the 0.15 m depth) and ``cases/solitary_violent_slope.yaml`` (H/d = 0.6 breaking on a
   1:10 slope, 10 particles over the 0.1 m depth), each at α = 0, 0.05 and 1 (C = 0.1), and a
   Courant ladder ``--violent-cfls`` (0.4 to 10) on the violent case; the tables add the
   largest gauge and run-up values reached.

The generated text goes between the ``stability-ladder``, ``stability-hold`` and
``stability-solitary`` markers of
``--doc`` (tools/doc_sections.py); the hand-written text around them is kept. Sweep members already complete are
skipped on a re-run.

    NUMBA_NUM_THREADS=1 python tools/stability_map.py [--skip-hold] [--skip-ladder] [--skip-solitary]
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
from doc_sections import markdown_table, replace_section  # noqa: E402 (tools/ is on the path)
DAM = "cases/dam_break_hu_kashiwagi.yaml"
FLAT = "cases/solitary_flat.yaml"
VIOLENT = "cases/solitary_violent_slope.yaml"
TITLE = "# Stability at the extremes"


def sweep(out: Path, varies: list[str], sets: list[str], jobs: int, case: str = DAM) -> str:
    cmd = [sys.executable, "-m", "ispher", "sweep", case, "--out", str(out.relative_to(ROOT)), "--jobs", str(jobs),
           "--quiet"] + [a for v in varies for a in ("--vary", v)] + [a for s in sets for a in ("--set", s)]
    env = {**os.environ, "PYTHONPATH": str(ROOT), "NUMBA_NUM_THREADS": "1"}
    print("$", "python", *cmd[1:], flush=True)
    r = subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True)
    print(r.stdout, r.stderr, sep="\n", flush=True)
    if r.returncode not in (0, 1):  # 1: members failed, which is what this map looks for
        raise SystemExit(f"ispher sweep exited {r.returncode}")
    return "python -m ispher " + " ".join(cmd[3:])


def ladder_table(out: Path, keys: list[str], probes: tuple[tuple[str, str], ...] = ()) -> str:
    """One row per sweep member: status, time and step reached, the guard and its message;
    ``probes``: (probe name, column head) pairs, the probe's largest value up to the end or the
    failure (summary.json) and the time of it."""
    from ispher.sweep.table import read_sweep_csv

    head = [*keys, "status", "t reached (s)", "steps", "wall (s)", *(h for _, h in probes), "guard", "message"]
    rows = []
    for row in read_sweep_csv(out / "sweep.csv"):
        s = json.loads((out / row["member"] / "summary.json").read_text())
        reason = (s.get("reason") or "").split(" (at t = ")[0]
        message = reason.split(": ", 1)[1] if ": " in reason else reason
        peaks = []
        for name, _ in probes:
            pr = s.get("probes", {}).get(name) or {}
            peaks.append(f"{pr['max']:.4f} at {pr['t_at_max']:.2f} s" if pr.get("max") is not None else "–")
        rows.append([*(row[k] for k in keys), s["status"], f"{s['t_end']:.3f}", s["n_steps"],
                     f"{s['wall_time_s']:.1f}", *peaks, s.get("guard") or "–", message or "–"])
    return markdown_table(head, rows)


def hold(spacing: float, end: float, every: float) -> tuple[str, str]:
    from ispher.case import load_case
    from ispher.simulation import Simulation
    from ispher.stability import RestMonitor

    case = load_case(ROOT / "cases" / "hydrostatic.yaml",
                     overrides=[f"particles.spacing={spacing}", f"time.end={end}", "output.format=none"])
    sim = Simulation(case, progress=False)
    monitor = RestMonitor(sim, every=every)
    t0 = time.perf_counter()
    result = sim.run(on_step=[monitor])
    wall = time.perf_counter() - t0
    if monitor.samples[-1].t != sim.t:
        monitor.sample(sim)  # the final state
    head = ["t (s)", "p/ρg(H−y) bottom", "p/ρg(H−y) mid-depth", "max drift (D0)", "max speed (m/s)",
            "outside tank", "wall crossings"]
    rows = [[f"{s.t:.2f}", f"{s.p_ratio_bottom:.4f}", f"{s.p_ratio_mid:.4f}", f"{s.drift_max_d0:.3f}",
             f"{s.speed_max:.2e}", s.n_outside, s.wall_crossings] for s in monitor.samples]
    w = monitor.worst(after=1.0)
    n_depth = round(monitor.depth / spacing)
    verdict = (f"D0 = {spacing} m ({n_depth} particles over the depth, {sim.particles.n_fluid} fluid), {end:g} s: "
               f"status {result.status}{' (' + result.reason + ')' if result.reason else ''}, "
               f"{sim.n_steps} steps in {wall:.0f} s wall. After 1 s: largest pressure error "
               f"{100 * w['p_error_bottom']:.2f} % at the bottom and {100 * w['p_error_mid']:.2f} % at mid-depth, "
               f"largest drift {w['drift_max_d0']:.3f} D0, largest speed {w['speed_max']:.2e} m/s, "
               f"{w['n_outside']} particles outside the tank, {w['wall_crossings']} wall crossings.")
    return verdict, markdown_table(head, rows)


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--spacings", default="0.02,0.01")
    ap.add_argument("--cfls", default="0.4,1,2,3,4,8,10")
    ap.add_argument("--alpha-cfls", default="0.1,1,4")
    ap.add_argument("--coarse-spacing", default="0.012", help="D0 of the coarse dam break (0.12 m / 10)")
    ap.add_argument("--end", default="1.0")
    ap.add_argument("--hold", type=float, default=20.0)
    ap.add_argument("--hold-spacings", default="0.04")
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--skip-ladder", action="store_true")
    ap.add_argument("--skip-hold", action="store_true")
    ap.add_argument("--skip-solitary", action="store_true")
    ap.add_argument("--solitary-alphas", default="0,0.05,1")
    ap.add_argument("--flat-spacing", default="0.015", help="D0 of the coarse flat-bed solitary wave (0.15 m / 10)")
    ap.add_argument("--violent-cfls", default="0.4,1,2,3,4,8,10",
                    help="Courant ladder on the violent slope case (C = 0.1 is its alpha = 0.05 member)")
    ap.add_argument("--out", type=Path, default=ROOT / "out" / "stability")
    ap.add_argument("--doc", type=Path, default=ROOT / "docs" / "stability.md")
    args = ap.parse_args(argv)
    stamp = (f"Generated by `NUMBA_NUM_THREADS=1 python tools/stability_map.py` ({time.strftime('%Y-%m-%d')}; "
             "2 cores shared with other work: wall times are indicative).")
    if not args.skip_ladder:
        base = [f"time.end={args.end}", "output.format=none"]
        out = args.out / "courant"
        cmd = sweep(out, [f"particles.spacing={args.spacings}", f"time.cfl={args.cfls}"], base, args.jobs)
        parts = [stamp, "", "### Courant ladder (dam break, α = 0.05)", "", "```bash", cmd, "```", "",
                 ladder_table(out, ["particles.spacing", "time.cfl"]), ""]
        out = args.out / "alpha"
        cmd = sweep(out, ["ppe.alpha=0,1", f"time.cfl={args.alpha_cfls}"], [*base, "particles.spacing=0.01"],
                    args.jobs)
        parts += ["### α = 0 and α = 1 (dam break, D0 = 0.01 m)", "", "```bash", cmd, "```", "",
                  ladder_table(out, ["ppe.alpha", "time.cfl"]), ""]
        out = args.out / "coarse"
        cmd = sweep(out, ["ppe.alpha=0,0.05,1"], [*base, f"particles.spacing={args.coarse_spacing}"], args.jobs)
        parts += [f"### Coarse resolution (dam break, D0 = {args.coarse_spacing} m: 10 particles over the 0.12 m "
                  "column, C = 0.1)", "", "```bash", cmd, "```", "", ladder_table(out, ["ppe.alpha"]), ""]
        replace_section(args.doc, "stability-ladder", "\n".join(parts), title=TITLE)
    if not args.skip_solitary:
        base = ["output.format=none"]
        out = args.out / "solitary_flat"
        cmd = sweep(out, [f"ppe.alpha={args.solitary_alphas}"], [*base, f"particles.spacing={args.flat_spacing}"],
                    args.jobs, FLAT)
        parts = [stamp, "", f"### Solitary wave on a flat bed (A/d = 0.2, D0 = {args.flat_spacing} m: 10 particles "
                 "over the 0.15 m depth, C = 0.1, to 1.4 s)", "", "```bash", cmd, "```", "",
                 ladder_table(out, ["ppe.alpha"], (("G0", "G0 max (m)"), ("G10", "G10 max (m)"))), ""]
        violent = (("R", "run-up R max (m)"), ("G_toe", "G_toe max (m)"))
        out = args.out / "violent_alpha"
        cmd = sweep(out, [f"ppe.alpha={args.solitary_alphas}"], base, args.jobs, VIOLENT)
        parts += ["### Violent solitary wave on a 1:10 slope (H/d = 0.6, d = 0.1 m, D0 = 0.01 m, C = 0.1, to 3 s)",
                  "", "```bash", cmd, "```", "", ladder_table(out, ["ppe.alpha"], violent), ""]
        out = args.out / "violent_courant"
        cmd = sweep(out, [f"time.cfl={args.violent_cfls}"], base, args.jobs, VIOLENT)
        parts += ["### Courant ladder (violent solitary wave on a 1:10 slope, α = 0.05)", "", "```bash", cmd, "```",
                  "", ladder_table(out, ["time.cfl"], violent), ""]
        replace_section(args.doc, "stability-solitary", "\n".join(parts), title=TITLE)
    if not args.skip_hold:
        parts = [stamp, "", "### Hydrostatic hold", ""]
        for d0 in (float(x) for x in args.hold_spacings.split(",")):
            verdict, table = hold(d0, args.hold, 1.0)
            print(verdict, flush=True)
            parts += [verdict, "", table, ""]
        replace_section(args.doc, "stability-hold", "\n".join(parts), title=TITLE)
    print(f"wrote {args.doc}")


if __name__ == "__main__":
    main()
