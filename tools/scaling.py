"""Cost per particle-step and memory per particle against resolution, and the start-up time (issue 3, goals 5, 6).

    python tools/scaling.py [CASE] [--spacings 0.008,0.004,0.002,0.001] [--end 0.03] [--set KEY=VALUE ...]
    python tools/scaling.py --startup [CASE]      (launch to first step, warm numba cache and cold)

Default case: the Hu & Kashiwagi dam break, run from t = 0 to ``--end`` at every spacing (the same
simulated window, so the flow is the same and the steps scale as 1/D0), XDMF output as the case
file says. Each spacing runs in its own process, so that each has its own memory peak:

- *baseline*: the resident set size after the imports and a 2 ms warm-up run of the case at
  D0 = 0.02 m (every kernel loaded from numba's cache), that is, the interpreter with ispher and
  its libraries ready, and nothing of the measured run yet;
- *peak*: the largest resident set size during the measured run, sampled every 2 ms by a thread
  (``/proc/self/statm``) and checked against ``getrusage``'s peak;
- *step*: the wall time of the run's steps (the phases of ``summary.json`` without the particle
  build), over the steps; per particle-step over all particles (fluid and boundary).

``--repeat N`` runs each spacing N times (alternating over the spacings, so that a slow spell of a shared
machine falls on all of them) and keeps the median of the step times and the largest memory peak.

Prints a table (markdown with ``--markdown``): particles, steps, ms/step, microseconds per
particle-step and its ratio to the D0 = 0.004 m row, and the peak above the baseline in MiB and
in kB per particle (issue 3: cost per particle-step at D0 = 0.001 m within 1.5x of that at
0.004 m; at most 2 kB per particle). ``--startup`` times, from the launch of a fresh interpreter,
the end of the first step, with the numba cache as it is (warm after any earlier run) and with an
empty cache (``NUMBA_CACHE_DIR`` a new directory: every kernel compiled), and the cold run's whole
compile time (its run wall time minus the warm run's).
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

from memory_check import rss_now_mib as rss_mib, rss_peak_mib  # tools/ is this script's folder

ROOT = Path(__file__).resolve().parents[1]
DEFAULT_CASE = ROOT / "cases" / "dam_break_hu_kashiwagi.yaml"
STEP_PHASES = ("neighbours", "operators", "ppe_assembly", "amg_setup", "cg_solve", "probes", "output")


class PeakSampler(threading.Thread):
    """The largest resident set size seen while it runs (sampled every ``every`` seconds)."""

    def __init__(self, every=0.002):
        super().__init__(daemon=True)
        self.every, self.peak, self._done = every, rss_mib(), threading.Event()

    def run(self):
        while not self._done.is_set():
            self.peak = max(self.peak, rss_mib())
            time.sleep(self.every)

    def stop(self) -> float:
        self._done.set()
        self.join()
        self.peak = max(self.peak, rss_mib())
        return self.peak


def child_scaling(case_path, spacing, end, sets):
    """One spacing, in this process: the figures as a dict."""
    from ispher.case import load_case
    from ispher.simulation import Simulation

    with tempfile.TemporaryDirectory() as tmp:
        warm = load_case(case_path, overrides=sets + ["particles.spacing=0.02", "time.end=0.002"])
        Simulation(warm, out_dir=Path(tmp) / "warm", progress=False).run()
        baseline = rss_mib()
        maxrss_before = rss_peak_mib()
        sampler = PeakSampler()
        sampler.start()
        case = load_case(case_path, overrides=sets + [f"particles.spacing={spacing}", f"time.end={end}"])
        t0 = time.perf_counter()
        res = Simulation(case, out_dir=Path(tmp) / "run", progress=False).run()
        wall = time.perf_counter() - t0
        peak = sampler.stop()
    maxrss = rss_peak_mib()
    if maxrss > maxrss_before:  # the run set the process's peak: getrusage saw every page
        peak = max(peak, maxrss)
    s = res.summary
    step_s = sum(s["timing"].get(k, 0.0) for k in STEP_PHASES)
    n = s["n_fluid"] + s["n_boundary"]
    return {"spacing": spacing, "status": s["status"], "n_fluid": s["n_fluid"], "n_boundary": s["n_boundary"],
            "n_steps": s["n_steps"], "wall_s": wall, "build_s": s["timing"].get("build", 0.0),
            "ms_per_step": 1000 * step_s / s["n_steps"], "us_per_particle_step": 1e6 * step_s / (s["n_steps"] * n),
            "ppe_iterations_mean": s["ppe_iterations_mean"], "baseline_mib": baseline, "peak_mib": peak,
            "above_mib": peak - baseline, "kb_per_particle": (peak - baseline) * 2**20 / 1000 / n,
            "numba_threads": int(os.environ.get("NUMBA_NUM_THREADS", os.cpu_count() or 1))}


def child_startup(case_path, launched, sets):
    """Launch (``launched``: the parent's clock when it started this interpreter) to the end of the first step."""
    first = {}

    def on_step(sim, report):
        first.setdefault("t", time.time())

    from ispher.case import load_case
    from ispher.simulation import Simulation

    imported = time.time()
    with tempfile.TemporaryDirectory() as tmp:
        case = load_case(case_path, overrides=sets + ["time.end=0.005"])
        t0 = time.perf_counter()
        res = Simulation(case, out_dir=Path(tmp) / "run", progress=False).run(on_step=[on_step])
        wall = time.perf_counter() - t0
    return {"imports_s": imported - launched, "first_step_s": first["t"] - launched, "run_wall_s": wall,
            "n_steps": res.summary["n_steps"]}


def spawn(args, env=None):
    cmd = [sys.executable, __file__] + args
    out = subprocess.run(cmd, env=env, capture_output=True, text=True)
    if out.returncode:
        sys.exit(f"{' '.join(cmd)} failed:\n{out.stderr[-3000:]}")
    return json.loads(out.stdout.strip().splitlines()[-1])


def combined(runs):
    """One row from repeated runs of a spacing: the median step time, the largest memory peak."""
    mid = sorted(runs, key=lambda r: r["ms_per_step"])[(len(runs) - 1) // 2]
    worst = max(runs, key=lambda r: r["above_mib"])
    return dict(mid, above_mib=worst["above_mib"], kb_per_particle=worst["kb_per_particle"],
                baseline_mib=worst["baseline_mib"], peak_mib=worst["peak_mib"], repeats=len(runs),
                ms_per_step_all=[r["ms_per_step"] for r in runs])


def table(rows, markdown):
    ref = next((r for r in rows if abs(r["spacing"] - 0.004) < 1e-12), rows[0])
    head = ["D0 (m)", "particles (fluid + boundary)", "steps", "ms/step", "us per particle-step",
            f"vs D0 = {ref['spacing']:g}", "PPE it.", "peak above baseline (MiB)", "kB per particle"]
    lines = []
    for r in rows:
        lines.append([f"{r['spacing']:g}", f"{r['n_fluid']} + {r['n_boundary']}", str(r["n_steps"]),
                      f"{r['ms_per_step']:.1f}", f"{r['us_per_particle_step']:.2f}",
                      f"x{r['us_per_particle_step'] / ref['us_per_particle_step']:.2f}",
                      f"{r['ppe_iterations_mean']:.1f}", f"{r['above_mib']:.0f}", f"{r['kb_per_particle']:.2f}"])
    if markdown:
        print("| " + " | ".join(head) + " |")
        print("|" + "---|" * len(head))
        for line in lines:
            print("| " + " | ".join(line) + " |")
    else:
        widths = [max(len(h), *(len(line[i]) for line in lines)) for i, h in enumerate(head)]
        for line in [head] + lines:
            print("  ".join(v.rjust(w) for v, w in zip(line, widths)))
    base = rows[0]["baseline_mib"]
    print(f"baseline (interpreter, ispher and its kernels loaded): {base:.0f} MiB; "
          f"numba threads {rows[0]['numba_threads']}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("case", nargs="?", default=str(DEFAULT_CASE))
    ap.add_argument("--spacings", default="0.008,0.004,0.002,0.001")
    ap.add_argument("--end", type=float, default=0.03)
    ap.add_argument("--set", action="append", default=[])
    ap.add_argument("--repeat", type=int, default=1, help="runs per spacing (median time, largest peak)")
    ap.add_argument("--markdown", action="store_true")
    ap.add_argument("--save", help="write the rows as JSON")
    ap.add_argument("--startup", action="store_true")
    ap.add_argument("--child-scaling", type=float, help=argparse.SUPPRESS)
    ap.add_argument("--child-startup", type=float, help=argparse.SUPPRESS)
    args = ap.parse_args()
    sets = [s for s in args.set]
    if args.child_scaling is not None:
        print(json.dumps(child_scaling(args.case, args.child_scaling, args.end, sets)))
        return
    if args.child_startup is not None:
        print(json.dumps(child_startup(args.case, args.child_startup, sets)))
        return
    passed = [x for s in sets for x in ("--set", s)]
    if args.startup:
        spawn([args.case, "--child-startup", "0"] + passed)  # fills the cache if it was empty
        runs = {}
        for label in ("warm", "cold", "warm again"):
            env = dict(os.environ)
            if label == "cold":
                env["NUMBA_CACHE_DIR"] = tempfile.mkdtemp(prefix="ispher-numba-cold-")
            runs[label] = spawn([args.case, "--child-startup", repr(time.time())] + passed, env=env)
            r = runs[label]
            print(f"{label:10s}: launch to imports done {r['imports_s']:.2f} s, to the end of the first step "
                  f"{r['first_step_s']:.2f} s; {r['n_steps']} steps in {r['run_wall_s']:.2f} s")
        compile_s = runs["cold"]["run_wall_s"] - runs["warm"]["run_wall_s"]
        print(f"cold compile: about {compile_s:.0f} s (cold run minus warm run; the cold cache "
              f"is a new NUMBA_CACHE_DIR)")
        return
    spacings = [float(s) for s in args.spacings.split(",")]
    runs = {d: [] for d in spacings}
    for _ in range(max(args.repeat, 1)):
        for spacing in spacings:
            r = spawn([args.case, "--child-scaling", str(spacing), "--end", str(args.end)] + passed)
            runs[spacing].append(r)
            print(f"D0 = {spacing:g} m: {r['n_fluid'] + r['n_boundary']} particles, {r['n_steps']} steps, "
                  f"{r['ms_per_step']:.1f} ms/step, peak +{r['above_mib']:.0f} MiB", flush=True)
    rows = [combined(runs[d]) for d in spacings]
    table(rows, args.markdown)
    if args.save:
        Path(args.save).write_text(json.dumps(rows, indent=1))


if __name__ == "__main__":
    main()
