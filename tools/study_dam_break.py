"""The speed-accuracy trade of the Hu & Kashiwagi dam break: `ispher study` runs, a markdown table in docs/tradeoff.md.

Two studies against the experiment's first peak at A (1576.9 Pa at 0.348 s):

1. resolution x Courant number: ``--vary particles.spacing=... --vary time.cfl=...`` at the
   case's PPE tolerance;
2. PPE tolerance: ``--vary ppe.tol=...`` at one spacing and the case's Courant number.

Each runs to ``--end`` (default 0.45 s: past the first impact) with no particle output.
Members already complete are skipped (re-running continues a stopped study). The
markdown (tables, Pareto fronts, failures with their guard messages, the PNGs copied to
docs/img/) goes to ``--doc`` between the lines ``<!-- study:begin -->`` and
``<!-- study:end -->`` (tools/doc_sections.py); the hand-written text around them is kept.

    NUMBA_NUM_THREADS=1 python tools/study_dam_break.py --jobs 1
"""
from __future__ import annotations

import argparse
import csv
import os
import shutil
import subprocess
import sys
from pathlib import Path

from doc_sections import markdown_table, replace_section  # tools/ is on the path

ROOT = Path(__file__).resolve().parents[1]
CASE = ROOT / "cases" / "dam_break_hu_kashiwagi.yaml"
REFERENCE = "A:peak=1576.9@0.348"


def run_study(out: Path, varies: list[str], sets: list[str], jobs: int) -> tuple[int, str]:
    shown = out.relative_to(ROOT) if out.is_relative_to(ROOT) else out
    cmd = [sys.executable, "-m", "ispher", "study", str(CASE.relative_to(ROOT)), "--reference", REFERENCE,
           "--out", str(shown),
           "--jobs", str(jobs), "--quiet"]
    for v in varies:
        cmd += ["--vary", v]
    for s in sets:
        cmd += ["--set", s]
    env = {**os.environ, "PYTHONPATH": str(ROOT), "NUMBA_NUM_THREADS": "1"}
    print("$", " ".join(cmd[1:]), flush=True)
    r = subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True)
    print(r.stdout, r.stderr, sep="\n", flush=True)
    if r.returncode not in (0, 1):  # 1: some member failed (recorded in the table)
        raise SystemExit(f"ispher study exited {r.returncode}")
    return r.returncode, "python -m ispher " + " ".join(c if " " not in c else repr(c) for c in cmd[3:])


def _f(text: str, fmt: str) -> str:
    return format(float(text), fmt) if text not in ("", None) else "–"


def study_table(rows: list[dict], keys: list[str]) -> str:
    head = [*keys, "status", "wall (s)", "steps", "A peak (Pa)", "t peak (s)", "peak error", "t error (ms)",
            "combined", "front"]
    cells = []
    for r in rows:
        ok = r["status"] == "ok"
        front = "**yes**" if r["pareto"] == "1" else ("no" if r["pareto"] == "0" else "–")
        cells.append([*(r[k] for k in keys), r["status"], _f(r["wall_time_s"], ".1f"), r["n_steps"] or "–",
                      _f(r["A_peak"], ".0f"), _f(r["A_t_peak"], ".3f"),
                      f"{100 * float(r['peak_error']):+.0f} %" if ok and r["peak_error"] else "–",
                      f"{1000 * float(r['t_peak_error']):+.0f}" if ok and r["t_peak_error"] else "–",
                      _f(r["error"], ".3f"), front])
    return markdown_table(head, cells)


def section(title: str, out: Path, command: str, keys: list[str], img: Path) -> str:
    with open(out / "study.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    shutil.copyfile(out / "study.png", img)
    failed = [r for r in rows if r["status"] != "ok"]
    front = sorted((r for r in rows if r["pareto"] == "1"), key=lambda r: float(r["wall_time_s"]))
    text = [f"### {title}", "", "```bash", command, "```", "", study_table(rows, keys), "",
            "Pareto front (fastest first): " + ", ".join(
                " ".join(f"{k.rsplit('.', 1)[-1]}={r[k]}" for k in keys) for r in front) + ".", ""]
    if failed:
        text += ["Failed members (the guard's message, from summary.json):", ""]
        text += [f"- `{r['member']}`: {r['reason']}" for r in failed]
        text.append("")
    text += [f"![{title}]({img.relative_to(ROOT / 'docs').as_posix()})", ""]
    return "\n".join(text)


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--spacings", default="0.01,0.008,0.006")
    ap.add_argument("--cfls", default="0.05,0.1,0.2,0.4")
    ap.add_argument("--tols", default="1e-4,1e-6,1e-8,1e-10")
    ap.add_argument("--tol-spacing", default="0.01")
    ap.add_argument("--fine-spacing", default="0.004", help="a finer spacing run only at --fine-cfls ('' skips it)")
    ap.add_argument("--fine-cfls", default="0.2,0.4")
    ap.add_argument("--end", default="0.45")
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--out", type=Path, default=ROOT / "out" / "study_dam_break")
    ap.add_argument("--doc", type=Path, default=ROOT / "docs" / "tradeoff.md")
    args = ap.parse_args(argv)
    base = [f"time.end={args.end}", "output.format=none"]
    img_dir = ROOT / "docs" / "img"
    img_dir.mkdir(parents=True, exist_ok=True)

    res_out, tol_out = args.out / "resolution_courant", args.out / "tolerance"
    _, res_cmd = run_study(res_out, [f"particles.spacing={args.spacings}", f"time.cfl={args.cfls}"], base,
                           args.jobs)
    _, tol_cmd = run_study(tol_out, [f"ppe.tol={args.tols}"], [*base, f"particles.spacing={args.tol_spacing}"],
                           args.jobs)
    sections = [
        f"Generated by `python tools/study_dam_break.py` (reference `{REFERENCE}`, the experiment's first "
        f"peak at A; every run to t = {args.end} s, no particle output).", "",
        section("Resolution and Courant number", res_out, res_cmd, ["particles.spacing", "time.cfl"],
                img_dir / "tradeoff_resolution_courant.png")]
    if args.fine_spacing:
        fine_out = args.out / "fine"
        _, fine_cmd = run_study(fine_out, [f"time.cfl={args.fine_cfls}"],
                                [*base, f"particles.spacing={args.fine_spacing}"], args.jobs)
        sections.append(section(f"Finer: D0 = {args.fine_spacing} m at the larger Courant numbers", fine_out,
                                fine_cmd, ["time.cfl"], img_dir / "tradeoff_fine.png"))
    sections.append(section(f"PPE tolerance (D0 = {args.tol_spacing} m)", tol_out, tol_cmd, ["ppe.tol"],
                            img_dir / "tradeoff_tolerance.png"))
    generated = "\n".join(sections)
    replace_section(args.doc, "study", generated, title="# Speed-accuracy trade: Hu & Kashiwagi dam break")
    print(f"wrote {args.doc}")


if __name__ == "__main__":
    main()
